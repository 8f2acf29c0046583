#include <cmath>
#include <fmt/format.h>

#include "stickslip/bifurcation/hopf_curve.hpp"  // max_plane_cells
#include "stickslip/requests/basin.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace stickslip {

using R = MapRequest;

const FieldTable<MapRequest>& MapRequest::fields() {
  static const FieldTable<R> t = {
      {&R::x, {.name = "x", .meaning = "x parameter", .allowed = "a parameter of the model"}},
      {&R::x_range, {.name = "x_range", .meaning = "x range A:B", .allowed = "finite A < B"}},
      {&R::nx, {.name = "nx", .meaning = "Grid points in x (nx * ny <= 100000000)", .min = 2, .max = 100'000}},
      {&R::y, {.name = "y", .meaning = "y parameter", .allowed = "a parameter of the model, not x"}},
      {&R::y_range, {.name = "y_range", .meaning = "y range C:D", .allowed = "finite C < D"}},
      {&R::ny, {.name = "ny",
                .meaning = "Grid points in y, the rows (one unit of work each; nx * ny <= 100000000)", .min = 2,
                .max = 100'000}},
      {&R::log_x, {.name = "log_x", .meaning = "Logarithmic x axis"}},
      {&R::log_y, {.name = "log_y", .meaning = "Logarithmic y axis"}},
      {&R::continue_from_neighbour,
       {.name = "continue_from_neighbour",
        .meaning = "Start each cell from the previous cell's attractor (rows in increasing x): hysteresis shows",
        .cli = "--continue", .python = "continue_"}},
      {&R::initial, {.name = "initial",
                     .meaning = "Initial value of one state, NAME=VALUE (repeatable; the others: the model's "
                                "initial state at the cell)",
                     .allowed = "state names of the model (Python: {NAME: VALUE})"}},
      {&R::t_end, {.name = "t_end", .meaning = "Simulated time allowed per cell [s]; a cell stops once decided",
                   .unit = "s", .allowed = "finite, > 0"}},
      {&R::rtol, {.name = "rtol", .meaning = "Relative tolerance (1e-14 .. 1e-2)",
                  .allowed = "1e-14 <= rtol <= 1e-2"}},
      {&R::method, {.name = "method", .meaning = "auto, explicit (= dopri5), dop853, implicit (= rodas4) or rodas5p",
                    .allowed = "auto, explicit, dop853, implicit, rodas5p"}},
      {&R::threads, {.name = "threads", .meaning = "Threads per process (0: all cores, 1 per process under mpirun)",
                     .min = 0, .max = 1024}},
      {&R::checkpoint, {.name = "checkpoint",
                        .meaning = "Folder that keeps the finished rows (for --resume): new or empty, or this run's "
                                   "(its run.key) with --resume; not inside --out",
                        .fronts = FrontEnds::cli}},
      {&R::resume, {.name = "resume", .meaning = "Finish the run of --checkpoint, computing only the unfinished rows",
                    .fronts = FrontEnds::cli}},
      {&R::no_figures, {.name = "no_figures", .meaning = "Write data only (no matplotlib)", .fronts = FrontEnds::cli}},
  };
  return t;
}

MapOptions MapRequest::validate(const Parameters& p) const {
  // The grid's counts as MapPlan checks them (the chart's rules), here to name the fields.
  for (const auto& [name, v] : {std::pair<const char*, std::size_t>{"nx", nx}, {"ny", ny}})
    if (v < 2 || v > max_map_axis)
      fail<R>({{name, fmt::format("{}", v)}},
              fmt::format("is out of range (allowed: an integer from 2 to {})", max_map_axis));
  if (nx > max_plane_cells / ny)
    fail<R>({{"nx", fmt::format("{}", nx)}, {"ny", fmt::format("{}", ny)}},
            fmt::format(": grid out of range (allowed: nx, ny >= 2 and nx * ny <= {})", max_plane_cells));
  const std::size_t ix = p.index(x), iy = p.index(y);
  if (ix == iy) fail<R>({}, fmt::format("`x` and `y` name the same parameter ({})", p.name(ix)));
  if (!(std::isfinite(t_end) && t_end > 0))
    fail<R>({{"t_end", value_text(t_end)}}, "is out of range (allowed: finite, > 0)");
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    fail<R>({{"rtol", value_text(rtol)}}, "is out of range (allowed: 1e-14 <= `=rtol` <= 1e-2)");
  if (threads < 0 || threads > 1024)
    fail<R>({{"threads", fmt::format("{}", threads)}}, "is out of range (allowed: an integer from 0 to 1024)");
  MapOptions o;
  o.x = {x, x_range.first, x_range.second, nx, log_x ? Spacing::logarithmic : Spacing::linear};
  o.y = {y, y_range.first, y_range.second, ny, log_y ? Spacing::logarithmic : Spacing::linear};
  o.continue_from_neighbour = continue_from_neighbour;
  if (!initial.empty()) o.w0 = initial_state_of(p, {}, {}, {}, initial, field_infos<R>());
  o.t_end = t_end;
  o.integrate.rtol = rtol;
  o.integrate.method = method_from_name(method);
  o.threads = thread_count(threads);
  return o;
}

MapPlan MapRequest::plan(const Parameters& p, const MapOptions& o) const {
  return as_fields<R>([&] { return MapPlan(p, o); });
}

}  // namespace stickslip
