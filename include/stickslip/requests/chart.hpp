// A stability chart in a plane of two parameters, as `stickslip chart` and Python's
// stickslip.chart take it (bifurcation/chart.hpp), with its field table (requests/field.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A stability chart as `stickslip chart` and Python's stickslip.chart take it (fields();
/// bifurcation/chart.hpp).
struct ChartRequest {
  /// @var ChartRequest::x
  /// The parameter on the x axis.
  /// @var ChartRequest::y
  /// The parameter on the y axis.
  std::string x = "sigma2", y = "vb";
  /// @var ChartRequest::x_range
  /// The x range (A, B).
  /// @var ChartRequest::y_range
  /// The y range (A, B).
  std::pair<double, double> x_range{0, 200}, y_range{1e-3, 3e-3};
  /// @var ChartRequest::nx
  /// Grid points in x (see ny).
  std::size_t nx = 201, ny = 201;  ///< grid points, nx * ny <= 1e8
  /// @var ChartRequest::log_x
  /// A logarithmic x axis.
  /// @var ChartRequest::log_y
  /// A logarithmic y axis.
  bool log_x = false, log_y = false;
  std::size_t threads = 0;         ///< of the region map, 0: all cores
  bool boundaries = true;          ///< trace the boundaries (false: region map only)
  /// The fold and grazing curves of cycles from the chart's subcritical Hopf boundary
  /// (cycle_curve.hpp), and the bistable region between them and the Hopf curve (run_cycles).
  bool cycles = false;
  std::optional<std::string> map_dir;  ///< CLI only: a `map` output folder drawn under the chart
  std::size_t cycles_ntst = 200;       ///< mesh intervals of the curves' cycles

  static const FieldTable<ChartRequest>& fields();  ///< the request's fields (field.hpp)
  /// The two axes. @throws RequestError for a grid out of range.
  std::pair<ParamRange, ParamRange> validate() const;
  /// The ranges are checked by stability_chart (its errors about --x-range, --y-range are
  /// RequestErrors about those fields).
  StabilityChart run(const Parameters& p) const;
  /// The fold and grazing curves in the chart's window, seeded at the subcritical point of its
  /// Hopf boundaries nearest the window's middle in y; none (and `note` says why) without one.
  struct Cycles {
    /// @var Cycles::fold
    /// The fold curve of cycles.
    /// @var Cycles::grazing
    /// The grazing curve of cycles.
    CycleCurve fold, grazing;
    std::string note;  ///< why a curve is missing (empty: both traced)
  };
  /// The fold and grazing curves (see Cycles); `progress` sees the fraction done.
  Cycles run_cycles(const Parameters& p, const StabilityChart& chart,
                    const std::function<void(double)>& progress = {}) const;
  /// The region map only (Python's region_map).
  std::vector<std::int8_t> run_region_map(const Parameters& p) const;
};

}  // namespace stickslip
