#include "stickslip/requests/chart.hpp"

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

std::vector<std::int8_t> ChartRequest::run_region_map(const Parameters& p) const {
  const auto ranges = validate();
  return as_fields<R>([&] { return region_map(p, ranges.first, ranges.second, threads); });
}

}  // namespace stickslip
