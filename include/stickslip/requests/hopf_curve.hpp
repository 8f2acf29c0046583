// A Hopf curve through a point of a plane of two parameters, as `stickslip hopf-curve` and
// Python's stickslip.hopf_curve take it (bifurcation/hopf_curve.hpp), with its field table
// (requests/field.hpp). The default seed is the paper's S2.
#pragma once

#include <string>
#include <utility>

#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A Hopf curve as `stickslip hopf-curve` and Python's stickslip.hopf_curve take it (fields();
/// bifurcation/hopf_curve.hpp).
struct HopfCurveRequest {
  /// @var HopfCurveRequest::x
  /// The parameter on the x axis.
  /// @var HopfCurveRequest::y
  /// The parameter on the y axis.
  std::string x = "sigma2", y = "vb";
  /// @var HopfCurveRequest::x_range
  /// The x window (A, B).
  /// @var HopfCurveRequest::y_range
  /// The y window (A, B).
  std::pair<double, double> x_range{0, 200}, y_range{1e-3, 3e-3};
  std::pair<double, double> seed{86.7572258123068, 1.75e-3};  ///< (x, y) on or near the curve
  /// @var HopfCurveRequest::log_x
  /// A logarithmic x axis.
  /// @var HopfCurveRequest::log_y
  /// A logarithmic y axis.
  bool log_x = false, log_y = false;
  double max_step = 0.01;  ///< largest continuation step in window units, 0 < max_step <= 0.1

  static const FieldTable<HopfCurveRequest>& fields();  ///< the request's fields (field.hpp)
  /// @throws RequestError naming the field.
  void validate() const;
  /// The curve through `seed` in the window (hopf_curve); its errors about --x-range, --y-range
  /// are RequestErrors about those fields.
  HopfCurve run(const Parameters& p) const;
};

}  // namespace stickslip
