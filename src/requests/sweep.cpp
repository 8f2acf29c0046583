#include "stickslip/requests/sweep.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stickslip/requests/simulate.hpp"

namespace stickslip {

using R = SweepRequest;

const FieldTable<SweepRequest>& SweepRequest::fields() {
  static const FieldTable<R> t = {
      {&R::param, {.name = "param", .meaning = "Swept parameter (any parameter of the model)",
                   .allowed = "a parameter of the model"}},
      {&R::from, {.name = "from", .meaning = "First value", .allowed = "finite, != to", .python = "start"}},
      {&R::to, {.name = "to", .meaning = "Last value", .allowed = "finite, != from", .python = "stop"}},
      {&R::n, {.name = "n", .meaning = "Number of values", .min = 2, .max = 100'000}},
      {&R::direction, {.name = "direction", .meaning = "up, down or both (both: two independent runs)",
                       .allowed = "up, down, both"}},
      {&R::t_end, {.name = "t_end",
                   .meaning = "Simulated time allowed per point [s]; a point stops early once its attractor "
                              "has converged",
                   .unit = "s", .allowed = "finite, > 0"}},
      {&R::rtol, {.name = "rtol", .meaning = "Relative tolerance (1e-14 .. 1e-2)",
                  .allowed = "1e-14 <= rtol <= 1e-2"}},
      {&R::method, {.name = "method", .meaning = "auto, explicit (= dopri5), dop853, implicit (= rodas4) or rodas5p",
                    .allowed = "auto, explicit, dop853, implicit, rodas5p"}},
      {&R::cycle_tol, {.name = "cycle_tol", .meaning = "Agreement of section returns for a converged cycle",
                       .allowed = "> 0"}},
      {&R::stick_threshold, {.name = "stick_threshold",
                             .meaning = "abs(v_r) below this is sticking [m/s] (default 1e-2 v_b)", .unit = "m/s",
                             .allowed = ">= 0"}},
      {&R::transient, {.name = "transient", .meaning = "Returns before this time are not used [s]", .unit = "s",
                       .allowed = ">= 0"}},
      {&R::threads, {.name = "threads", .meaning = "1 or 2: run up and down on separate threads", .min = 1,
                     .max = 2}},
      {&R::x0, {.name = "x0", .meaning = "Initial displacement of the first point [m] (default 0.01)",
                .unit = "m", .allowed = "finite"}},
      {&R::y0, {.name = "y0", .meaning = "Initial velocity of the first point [m/s] (default v_b)",
                .unit = "m/s", .allowed = "finite"}},
      {&R::z0, {.name = "z0", .meaning = "Initial bristle deflection of the first point [m] (default 1.1e-5)",
                .unit = "m", .allowed = "finite"}},
      {&R::initial, {.name = "initial",
                     .meaning = "Initial value of one state of the first point, NAME=VALUE (repeatable)",
                     .allowed = "state names of the model", .keyword_only = true}},
      {&R::max_steps, {.name = "max_steps",
                       .meaning = "Accepted steps allowed per run (more: status max_steps, a failed point in a "
                                  "sweep)",
                       .min = 1, .max = 1'000'000'000}},
  };
  return t;
}

SweepOptions SweepRequest::validate(const Parameters& p) const {
  SweepOptions so;
  so.param = p.name(p.index(param));
  if (n < 2) fail<R>({{"n", fmt::format("{}", n)}}, "is out of range (allowed: >= 2)");
  if (!std::isfinite(from) || !std::isfinite(to) || from == to)
    fail<R>({{"from", value_text(from)}, {"to", value_text(to)}},
            ": need finite values with `=from` != `=to`");
  so.from = from;
  so.to = to;
  so.n = n;
  so.direction = direction_from_name(direction);
  if (!(t_end > 0) || !std::isfinite(t_end))
    fail<R>({{"t_end", value_text(t_end)}}, "is out of range (allowed: finite, > 0)");
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    fail<R>({{"rtol", value_text(rtol)}}, "is out of range (allowed: 1e-14 <= `=rtol` <= 1e-2)");
  if (threads < 1 || threads > 2)
    fail<R>({{"threads", fmt::format("{}", threads)}}, "is out of range (allowed: 1, 2)");
  if (max_steps < 1) fail<R>({{"max_steps", fmt::format("{}", max_steps)}}, "is out of range (allowed: >= 1)");
  so.duration = t_end;
  so.integrate.rtol = rtol;
  so.integrate.method = method_from_name(method);
  so.integrate.record_switching = false;
  so.integrate.max_steps = max_steps;
  so.attractor.cycle_tol = cycle_tol;
  so.attractor.equilibrium_tol = cycle_tol;
  so.attractor.stick_threshold = stick_threshold.value_or(std::nan(""));
  so.attractor.transient = transient;
  so.attractor.stop_when_converged = true;  // a point ends once its attractor has converged
  so.threads = threads;
  if (x0 || y0 || z0 || !initial.empty()) so.w0 = initial_state_of(p, x0, y0, z0, initial, field_infos<R>());
  return so;
}

SweepResult SweepRequest::run(const Parameters& p, const SweepOptions& o,
                              const std::function<void(double)>& progress) const {
  return sweep(p, o, progress);
}

}  // namespace stickslip
