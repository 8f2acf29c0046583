// CSV tables of a stability chart (chart.hpp) and of an eigenvalue track (eigen_track.hpp), shared
// by `chart`, `eigen` and `reproduce`:
//   region map: x, y, label (0 stable, 1 + i: Routh-Hurwitz condition i fails first);
//   boundaries: branch, kind (0 hopf, 1 zero_eigenvalue, 2 neutral_saddle), first_lyapunov
//   (NaN where not computed), x, y. Axis columns use the parameters' names and units;
//   eigenvalues: the parameter, then re_i, im_i [1/s] of each tracked branch i = 1, 2, ...
#pragma once

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/linear/eigen_track.hpp"

namespace stickslip {

/// The region map: x, y, label per cell (see the file comment).
CsvTable region_map_table(const StabilityChart& chart, const ParameterSet& params);
/// The boundaries: branch, kind, first_lyapunov, x, y per point (see the file comment).
CsvTable boundary_table(const StabilityChart& chart, const ParameterSet& params);
/// `param_column`: the header of the parameter column (e.g. the name the user gave); `rate_unit`:
/// the eigenvalues' unit ("1/s"; OutputUnits::rate, none for a dimensionless model file).
CsvTable eigen_track_table(const EigenTrack& track, const std::string& param_column,
                           const ParameterSet& params, const std::string& rate_unit);

}  // namespace stickslip
