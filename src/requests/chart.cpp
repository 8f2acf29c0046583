#include "stickslip/requests/chart.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>

namespace stickslip {

using R = ChartRequest;

const FieldTable<ChartRequest>& ChartRequest::fields() {
  static const FieldTable<R> t = {
      {&R::x, {.name = "x", .meaning = "Parameter on the x axis", .allowed = "a parameter of the model"}},
      {&R::x_range, {.name = "x_range", .meaning = "x range A:B", .allowed = "finite A < B"}},
      {&R::y, {.name = "y", .meaning = "Parameter on the y axis", .allowed = "a parameter of the model, not x"}},
      {&R::y_range, {.name = "y_range", .meaning = "y range A:B", .allowed = "finite A < B"}},
      {&R::nx, {.name = "nx", .meaning = "Grid points in x (nx * ny <= 100000000)", .min = 2, .max = 100'000}},
      {&R::ny, {.name = "ny", .meaning = "Grid points in y (nx * ny <= 100000000)", .min = 2, .max = 100'000}},
      {&R::log_x, {.name = "log_x", .meaning = "Logarithmic x axis"}},
      {&R::log_y, {.name = "log_y", .meaning = "Logarithmic y axis"}},
      {&R::threads, {.name = "threads", .meaning = "Threads for the region map (0: all cores)", .min = 0,
                     .max = 256}},
      {&R::boundaries, {.name = "boundaries", .meaning = "Region map only", .cli = "--no-boundaries"}},
      {&R::cycles, {.name = "cycles",
                    .meaning = "Also the fold and grazing curves of cycles from the subcritical Hopf boundary and "
                               "the bistable region (stable equilibrium beside a stable stick-slip cycle), with "
                               "the figure stability_chart (Python: stickslip.cycle_curve)",
                    .fronts = FrontEnds::cli}},
      {&R::cycles_ntst, {.name = "cycles_ntst", .meaning = "Mesh intervals of the curves' cycles (`cycles`)",
                         .min = 10, .max = 20'000, .fronts = FrontEnds::cli}},
      {&R::map_dir, {.name = "map_dir", .meaning = "A `stickslip map` output folder whose attractors are drawn under "
                                                   "the chart (figure stability_chart)",
                     .allowed = "a folder with map.csv", .cli = "--map", .fronts = FrontEnds::cli}},
  };
  return t;
}

std::pair<ParamRange, ParamRange> ChartRequest::validate() const {
  constexpr std::size_t max_cells = 100'000'000;
  if (nx < 2 || ny < 2 || nx * ny > max_cells)
    fail<R>({{"nx", fmt::format("{}", nx)}, {"ny", fmt::format("{}", ny)}},
            fmt::format(": grid out of range (allowed: nx, ny >= 2 and nx * ny <= {})", max_cells));
  return {ParamRange{x, x_range.first, x_range.second, nx, log_x ? Spacing::logarithmic : Spacing::linear},
          ParamRange{y, y_range.first, y_range.second, ny, log_y ? Spacing::logarithmic : Spacing::linear}};
}

StabilityChart ChartRequest::run(const Parameters& p) const {
  // A pair, not a structured binding: clang 14 (the sanitized build) refuses a binding captured by
  // a lambda.
  const auto ranges = validate();
  ChartOptions co;
  co.threads = threads;
  co.trace_boundaries = boundaries;
  return as_fields<R>([&] { return stability_chart(p, ranges.first, ranges.second, co); });
}

ChartRequest::Cycles ChartRequest::run_cycles(const Parameters& p, const StabilityChart& chart,
                                              const std::function<void(double)>& progress) const {
  Cycles out;
  // The seed: the subcritical Hopf point of the boundaries nearest the window's middle in y.
  const double ymid = 0.5 * (y_range.first + y_range.second);
  const std::array<double, 2>* seed = nullptr;
  for (const BoundaryBranch& b : chart.boundaries)
    for (std::size_t k = 0; k < b.points.size() && k < b.criticality.size(); ++k)
      if (b.kind == BoundaryKind::hopf && b.criticality[k] == Criticality::subcritical &&
          (!seed || std::abs(b.points[k][1] - ymid) < std::abs((*seed)[1] - ymid)))
        seed = &b.points[k];
  if (!seed) {
    out.note = "no subcritical Hopf point on the chart's boundaries: no fold of cycles is born on them";
    return out;
  }
  CycleCurveOptions o;
  o.x_min = x_range.first;
  o.x_max = x_range.second;
  o.y_min = y_range.first;
  o.y_max = y_range.second;
  o.cycle.ntst = int(cycles_ntst);
  o.max_step = 0.1;  // ten steps across the window: the figure's curves are nearly straight there
  double done = 0;
  o.on_point = [&](double) {
    done += 1;
    if (progress) progress(std::min(0.99, done / 200.0));
  };
  for (auto [type, curve] : {std::pair{CycleCurveType::fold, &out.fold}, std::pair{CycleCurveType::grazing, &out.grazing}}) {
    o.type = type;
    try {
      *curve = cycle_curve(p, x, y, (*seed)[0], (*seed)[1], o);
    } catch (const InputError& e) {
      out.note += std::string(e.what()) + "; ";
    }
  }
  return out;
}

std::vector<std::int8_t> ChartRequest::run_region_map(const Parameters& p) const {
  const auto ranges = validate();
  return as_fields<R>([&] { return region_map(p, ranges.first, ranges.second, threads); });
}

}  // namespace stickslip
