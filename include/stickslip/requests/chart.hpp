// A stability chart in a plane of two parameters, as `stickslip chart` and Python's
// stickslip.chart take it (bifurcation/chart.hpp), with its field table (requests/field.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

struct ChartRequest {
  std::string x = "sigma2", y = "vb";
  std::pair<double, double> x_range{0, 200}, y_range{1e-3, 3e-3};
  std::size_t nx = 201, ny = 201;  ///< grid points, nx * ny <= 1e8
  bool log_x = false, log_y = false;
  std::size_t threads = 0;         ///< of the region map, 0: all cores
  bool boundaries = true;          ///< trace the boundaries (false: region map only)

  static const FieldTable<ChartRequest>& fields();
  /// The two axes. @throws RequestError for a grid out of range.
  std::pair<ParamRange, ParamRange> validate() const;
  /// The ranges are checked by stability_chart (its errors about --x-range, --y-range are
  /// RequestErrors about those fields).
  StabilityChart run(const Parameters& p) const;
  /// The region map only (Python's region_map).
  std::vector<std::int8_t> run_region_map(const Parameters& p) const;
};

}  // namespace stickslip
