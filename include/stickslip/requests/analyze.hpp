// The linear analysis of the equilibrium at one parameter point, as `stickslip analyze` and
// Python's stickslip.analyze take it (linear/analysis.hpp): no options beyond the parameters.
#pragma once

#include "stickslip/linear/analysis.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// The linear analysis as `stickslip analyze` and Python's stickslip.analyze take it (see the file
/// comment).
struct AnalyzeRequest {
  static const FieldTable<AnalyzeRequest>& fields();  ///< the request's fields (none)
  LinearAnalysis run(const Parameters& p) const { return analyze(p); }  ///< analyze(p)
};

}  // namespace stickslip
