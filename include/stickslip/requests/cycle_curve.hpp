// A curve of special points of cycles (folds, period doublings, tori, grazing) in a plane of two
// parameters, as `stickslip cycle-curve` and Python's stickslip.cycle_curve take it
// (bifurcation/cycle_curve.hpp), with its field table (requests/field.hpp). The default seed is
// the fold of cycles of the paper's model at its belt speed (sigma2 = 86.905, vb = 1.75e-3).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A curve of special points of cycles as `stickslip cycle-curve` and Python's
/// stickslip.cycle_curve take it (fields(); bifurcation/cycle_curve.hpp).
struct CycleCurveRequest {
  std::string type = "fold";  ///< fold, grazing, period-doubling, torus
  /// @var CycleCurveRequest::x
  /// The parameter on the x axis (the one-parameter branches').
  /// @var CycleCurveRequest::y
  /// The parameter on the y axis (the curve is followed in it).
  std::string x = "sigma2", y = "vb";
  /// @var CycleCurveRequest::x_range
  /// The x window (A, B); the branches are bounded by it.
  /// @var CycleCurveRequest::y_range
  /// The y window (A, B).
  std::pair<double, double> x_range{50, 150}, y_range{1.5e-3, 1.85e-3};
  /// (x, y): x near the special point on the branch at the seed's y.
  std::pair<double, double> seed{86.905, 1.75e-3};
  std::vector<std::string> y_marks;  ///< values of y where the curve has a point (its intersections)
  int ntst = 200;                    ///< mesh intervals of every cycle, 10 .. 20000
  double max_step = 0.02;            ///< largest step in y, window units, 0 < max_step <= 0.2
  bool no_figures = false;           ///< CLI only

  static const FieldTable<CycleCurveRequest>& fields();  ///< the request's fields (field.hpp)
  /// The library's options. @throws RequestError naming the field.
  CycleCurveOptions validate() const;
  /// `o` from validate(), with the front end's on_point.
  CycleCurve run(const Parameters& p, const CycleCurveOptions& o) const;
};

/// "fold", "grazing", "period-doubling", "torus" (the CLI's spelling of CycleCurveType).
CycleCurveType cycle_curve_type(const std::string& name);

}  // namespace stickslip
