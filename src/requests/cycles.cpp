#include "stickslip/requests/cycles.hpp"

#include <fmt/format.h>

#include "stickslip/requests/simulate.hpp"

namespace stickslip {

using R = CyclesRequest;

const FieldTable<CyclesRequest>& CyclesRequest::fields() {
  static const FieldTable<R> t = {
      {&R::param, {.name = "param", .meaning = "Continuation parameter (any parameter of the model)",
                   .allowed = "a parameter of the model"}},
      {&R::from_hopf, {.name = "from_hopf", .meaning = "Start at the Hopf point nearest this value (or `from_simulation`)",
                       .allowed = "finite", .keyword_only = true}},
      {&R::from_simulation, {.name = "from_simulation",
                             .meaning = "Start from the cycle that a simulation from the initial state reaches "
                                        "(`x0`, `y0`, `z0`, `initial`; at most `t_end`, rtol 1e-10), for models "
                                        "and parameters without a Hopf point at hand",
                             .keyword_only = true}},
      {&R::x0, {.name = "x0", .meaning = "Simulation's initial displacement (`from_simulation`; default the model's)",
                .unit = "m", .allowed = "finite", .keyword_only = true}},
      {&R::y0, {.name = "y0", .meaning = "Simulation's initial velocity (`from_simulation`; default the model's)",
                .unit = "m/s", .allowed = "finite", .keyword_only = true}},
      {&R::z0, {.name = "z0", .meaning = "Simulation's initial bristle deflection (`from_simulation`; default the model's)",
                .unit = "m", .allowed = "finite", .keyword_only = true}},
      {&R::initial, {.name = "initial",
                     .meaning = "Simulation's initial value of one state by name, NAME=VALUE, e.g. x_2=0.02 "
                                "(`from_simulation`; repeatable)",
                     .keyword_only = true}},
      {&R::t_end, {.name = "t_end", .meaning = "Longest simulation (`from_simulation`; it stops once the cycle is decided)",
                   .unit = "s", .allowed = "finite, > 0", .keyword_only = true}},
      {&R::to, {.name = "to", .meaning = "End value of the parameter (required)", .allowed = "finite",
                .keyword_only = true, .required = true}},
      {&R::ntst, {.name = "ntst", .meaning = "Mesh intervals (AUTO's NTST)", .min = 2, .max = 20'000}},
      {&R::ncol, {.name = "ncol", .meaning = "Collocation points per interval (AUTO's NCOL)", .min = 2, .max = 7}},
      {&R::ds, {.name = "ds", .meaning = "First arclength step (scaled units)", .allowed = "ds_min <= ds <= ds_max"}},
      {&R::ds_min, {.name = "ds_min", .meaning = "Smallest step", .allowed = "finite, > 0"}},
      {&R::ds_max, {.name = "ds_max", .meaning = "Largest step", .allowed = "finite, >= ds_min"}},
      {&R::max_steps, {.name = "max_steps", .meaning = "Most continuation steps", .min = 1, .max = 100'000}},
      {&R::newton_tol, {.name = "newton_tol", .meaning = "Newton tolerance (scaled max-norm)",
                        .allowed = "0 < newton_tol < 1e-2"}},
      {&R::adapt_every, {.name = "adapt_every", .meaning = "Adapt the mesh every N steps (0: never)", .min = 0,
                         .max = 100'000}},
      {&R::error_estimate, {.name = "error_estimate",
                            .meaning = "Skip the per-point error estimates (each point re-solved on the halved "
                                       "mesh: period_error, amplitude_error, min_vr_error; about a quarter of the "
                                       "run time)",
                            .cli = "--no-error-estimate{false}", .keyword_only = true}},
      {&R::min_cos, {.name = "min_cos", .meaning = "Smallest cosine between successive tangents",
                     .allowed = "-1 < min_cos < 1"}},
      {&R::no_figures, {.name = "no_figures", .meaning = "Write data only (no matplotlib)", .fronts = FrontEnds::cli}},
  };
  return t;
}

CycleOptions CyclesRequest::validate() const {
  if (from_hopf && from_simulation)
    fail<R>({{"from_hopf", value_text(*from_hopf)}}, "and `from_simulation` are two starts of a branch: give one");
  if (!from_hopf && !from_simulation)
    fail<R>({{"from_hopf", ""}}, "is required (or `from_simulation`): where the branch starts");
  if (from_hopf && !std::isfinite(*from_hopf)) fail<R>({{"from_hopf", ""}}, "must be a finite number");
  if (!std::isfinite(to)) fail<R>({{"to", ""}}, "must be a finite number");
  if (!from_simulation && (x0 || y0 || z0 || !initial.empty()))
    fail<R>({{x0 ? "x0" : y0 ? "y0" : z0 ? "z0" : "initial", ""}},
            "is the simulation's initial state: it needs `from_simulation`");
  if (!(t_end > 0) || !std::isfinite(t_end))
    fail<R>({{"t_end", value_text(t_end)}}, "is out of range (allowed: a finite number > 0)");
  auto count = [](const char* name, long long v, long long lo, long long hi) {
    if (v < lo || v > hi)
      fail<R>({{name, fmt::format("{}", v)}}, fmt::format("is out of range (allowed: an integer from {} to {})", lo, hi));
  };
  count("ntst", ntst, 2, 20'000);
  count("ncol", ncol, 2, 7);
  count("max_steps", max_steps, 1, 100'000);
  count("adapt_every", adapt_every, 0, 100'000);
  for (const auto& [name, v] : {std::pair<const char*, double>{"ds", ds}, {"ds_min", ds_min}, {"ds_max", ds_max},
                                {"newton_tol", newton_tol}, {"min_cos", min_cos}})
    if (!std::isfinite(v)) fail<R>({{name, value_text(v)}}, "is out of range (allowed: a finite number)");
  if (!(ds_min > 0)) fail<R>({{"ds_min", value_text(ds_min)}}, "is out of range (allowed: > 0)");
  if (!(ds_max >= ds_min))
    fail<R>({{"ds_max", value_text(ds_max)}}, fmt::format("is out of range (allowed: >= `ds_min` {})", value_text(ds_min)));
  if (!(ds >= ds_min && ds <= ds_max))
    fail<R>({{"ds", value_text(ds)}}, fmt::format("is out of range (allowed: `ds_min` {} <= `=ds` <= `ds_max` {})",
                                                  value_text(ds_min), value_text(ds_max)));
  if (!(newton_tol > 0 && newton_tol < 1e-2))
    fail<R>({{"newton_tol", value_text(newton_tol)}}, "is out of range (allowed: 0 < `=newton_tol` < 1e-2)");
  if (!(min_cos > -1 && min_cos < 1))
    fail<R>({{"min_cos", value_text(min_cos)}}, "is out of range (allowed: -1 < `=min_cos` < 1)");
  CycleOptions o;
  o.ntst = ntst;
  o.ncol = ncol;
  o.continuation.first_step = ds;
  o.continuation.min_step = ds_min;
  o.continuation.max_step = ds_max;
  o.continuation.max_steps = max_steps;
  o.continuation.newton.tolerance = newton_tol;
  o.adapt_every = adapt_every;
  o.continuation.min_cos = min_cos;
  o.param_end = to;
  o.error_estimate = error_estimate;
  return o;
}

CycleRun CyclesRequest::run(const Parameters& p, const CycleOptions& o) const {
  return as_fields<R>([&] {
    if (!from_simulation) return cycles(p, param, *from_hopf, o);
    SimulationStart s;
    s.initial = initial_state_of(p, x0, y0, z0, initial, field_infos<R>());
    s.t_end = t_end;
    return cycles_from_simulation(p, param, s, o);
  });
}

}  // namespace stickslip
