// The linear analysis of the equilibrium at one parameter point, as `stickslip analyze` and
// Python's stickslip.analyze take it (linear/analysis.hpp): no options beyond the parameters.
#pragma once

#include "stickslip/linear/analysis.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

struct AnalyzeRequest {
  static const FieldTable<AnalyzeRequest>& fields();
  LinearAnalysis run(const Parameters& p) const { return analyze(p); }
};

}  // namespace stickslip
