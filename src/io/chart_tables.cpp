#include "stickslip/io/chart_tables.hpp"

#include <cmath>
#include <fmt/format.h>

namespace stickslip {

CsvTable region_map_table(const StabilityChart& chart, const ParameterSet& params) {
  const ParameterInfo& ix = params.info(params.index(chart.x.param));
  const ParameterInfo& iy = params.info(params.index(chart.y.param));
  std::vector<double> xs, ys, labels;
  xs.reserve(chart.labels.size());
  ys.reserve(chart.labels.size());
  labels.reserve(chart.labels.size());
  for (std::size_t j = 0; j < chart.y.n; ++j)
    for (std::size_t i = 0; i < chart.x.n; ++i) {
      xs.push_back(chart.x.at(i));
      ys.push_back(chart.y.at(j));
      labels.push_back(chart.label(i, j));
    }
  CsvTable t;
  t.add_column(ix.name, ix.unit, xs);
  t.add_column(iy.name, iy.unit, ys);
  t.add_column("label", "", labels);
  return t;
}

CsvTable boundary_table(const StabilityChart& chart, const ParameterSet& params) {
  const ParameterInfo& ix = params.info(params.index(chart.x.param));
  const ParameterInfo& iy = params.info(params.index(chart.y.param));
  std::vector<double> branch, kind, l1, bx, by;
  for (std::size_t b = 0; b < chart.boundaries.size(); ++b) {
    const BoundaryBranch& br = chart.boundaries[b];
    for (std::size_t k = 0; k < br.points.size(); ++k) {
      branch.push_back(static_cast<double>(b));
      kind.push_back(static_cast<double>(br.kind));
      l1.push_back(k < br.first_lyapunov.size() ? br.first_lyapunov[k] : std::nan(""));
      bx.push_back(br.points[k][0]);
      by.push_back(br.points[k][1]);
    }
  }
  CsvTable t;
  t.add_column("branch", "", branch);
  t.add_column("kind", "0=hopf 1=zero_eigenvalue 2=neutral_saddle", kind);
  t.add_column("first_lyapunov", "", l1);
  t.add_column(ix.name, ix.unit, bx);
  t.add_column(iy.name, iy.unit, by);
  return t;
}

CsvTable eigen_track_table(const EigenTrack& track, const std::string& param_column,
                           const ParameterSet& params, const std::string& rate_unit) {
  CsvTable t;
  t.add_column(param_column, params.info(params.index(track.range.param)).unit, track.values);
  const std::size_t n = track.roots.empty() ? 0 : track.roots.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> re, im;
    for (const auto& r : track.roots) {
      re.push_back(r[i].real());
      im.push_back(r[i].imag());
    }
    t.add_column(fmt::format("re_{}", i + 1), rate_unit, re);
    t.add_column(fmt::format("im_{}", i + 1), rate_unit, im);
  }
  return t;
}

}  // namespace stickslip
