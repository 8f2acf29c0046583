// A scan for Hopf points of one parameter, as `stickslip hopf` and Python's
// stickslip.hopf_points take it (bifurcation/hopf.hpp), with its field table (requests/field.hpp).
#pragma once

#include <cstddef>
#include <string>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A Hopf scan as `stickslip hopf` and Python's stickslip.hopf_points take it (fields();
/// bifurcation/hopf.hpp).
struct HopfRequest {
  std::string param = "sigma2";  ///< the bifurcation parameter (any parameter of the model)
  /// @var HopfRequest::from
  /// The start of the interval.
  /// @var HopfRequest::to
  /// The end of the interval.
  double from = 0, to = 200;
  std::size_t n = 2001;   ///< scan points
  bool log = false;       ///< logarithmic spacing (needs 0 < from)
  double rel_tol = 1e-12; ///< of the refined value, 0 < rel_tol < 1e-2

  static const FieldTable<HopfRequest>& fields();  ///< the request's fields (field.hpp)
  ParamRange range() const;  ///< the scanned range: param on [from, to], n points

  /// @throws RequestError naming the field (the range is checked by hopf_points).
  void validate() const;
  /// hopf_points of p's model on range() with rel_tol.
  HopfScan run(const Parameters& p) const;
};

}  // namespace stickslip
