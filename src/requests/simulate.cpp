#include "stickslip/requests/simulate.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

#include "stickslip/model/model_concept.hpp"

namespace stickslip {

using R = SimulateRequest;

// Table order is the Python function's order of positional arguments and the CLI's --help order.
const FieldTable<SimulateRequest>& SimulateRequest::fields() {
  static const FieldTable<R> t = {
      {&R::x0, {.name = "x0", .meaning = "Initial displacement [m] (default 0.01, the paper's)", .unit = "m",
                .allowed = "finite"}},
      {&R::y0, {.name = "y0", .meaning = "Initial velocity [m/s] (default v_b, the paper's)", .unit = "m/s",
                .allowed = "finite"}},
      {&R::z0, {.name = "z0", .meaning = "Initial bristle deflection [m] (default 1.1e-5, the paper's)",
                .unit = "m", .allowed = "finite"}},
      {&R::initial, {.name = "initial",
                     .meaning = "Initial value of one state by name, NAME=VALUE, e.g. x_2=0.02 (repeatable; "
                                "states not given start at the model's initial state)",
                     .allowed = "state names of the model", .keyword_only = true}},
      {&R::t_end, {.name = "t_end", .meaning = "End time [s] (> 0; the run starts at t = 0)", .unit = "s",
                   .allowed = "finite, > 0"}},
      {&R::rtol, {.name = "rtol",
                  .meaning = "Relative tolerance (1e-14 .. 1e-2); absolute tolerances are rtol times the "
                             "model's state scales (the belt: F_S/k, max(v_b, v_s), F_S/sigma0)",
                  .allowed = "1e-14 <= rtol <= 1e-2"}},
      {&R::method, {.name = "method",
                    .meaning = "auto (explicit dop853, switching to implicit rodas4, or rodas5p when rtol <= "
                               "1e-8, when stiff and it pays), explicit (= dopri5), dop853, implicit (= "
                               "rodas4), rodas5p",
                    .allowed = "auto, explicit, dop853, implicit, rodas5p"}},
      {&R::output_step, {.name = "output_step",
                         .meaning = "Time-series step [s] (dense output); 0 = every accepted step",
                         .unit = "s", .allowed = ">= 0"}},
      {&R::max_rows, {.name = "max_rows",
                      .meaning = "Limit of time-series rows (an `output_step` that gives more is an error; "
                                 "raise this to allow it)",
                      .min = 1, .max = 10'000'000}},
      {&R::cycle_tol, {.name = "cycle_tol",
                       .meaning = "Returns agree to this (relative to physical scales) for a converged cycle",
                       .allowed = "> 0"}},
      {&R::stick_threshold, {.name = "stick_threshold",
                             .meaning = "abs(v_r) below this is sticking [m/s] (default 1e-2 v_b; friction=coulomb: "
                                        "the contact's mode instead)",
                             .unit = "m/s", .allowed = ">= 0"}},
      {&R::transient, {.name = "transient", .meaning = "Returns before this time are not used [s]", .unit = "s",
                       .allowed = ">= 0"}},
      {&R::stop_when_converged, {.name = "stop_when_converged",
                                 .meaning = "Stop as soon as the attractor is decided (default: run to `t_end`)"}},
      {&R::max_steps, {.name = "max_steps",
                       .meaning = "Accepted steps allowed per run (more: status max_steps, a failed point in a "
                                  "sweep)",
                       .min = 1, .max = 1'000'000'000}},
      {&R::sections, {.name = "sections",
                      .meaning = "User Poincare section STATE:VALUE:DIRECTION, e.g. x:0.012:+1 (a state of the "
                                 "model; direction +1 up, -1 down, 0 both); repeatable; events.csv kind 2",
                      .allowed = "STATE:VALUE:DIRECTION", .cli = "--section"}},
  };
  return t;
}

Section parse_section(const std::string& text, const ModelInfo& model) {
  std::string names;
  for (const StateInfo& st : model.states) names += (names.empty() ? "" : ", ") + st.name;
  auto bad = [&] {
    return RequestError(field_infos<R>(), {{"sections", "'" + text + "'"}},
                        fmt::format("is not STATE:VALUE:DIRECTION (state one of {}; a finite value; "
                                    "direction +1, -1 or 0)",
                                    names));
  };
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string::npos) throw bad();
  const std::string comp = text.substr(0, c1), val = text.substr(c1 + 1, c2 - c1 - 1),
                    dir = text.substr(c2 + 1);
  Section sec;
  sec.component = -1;
  for (std::size_t i = 0; i < model.states.size(); ++i)
    if (model.states[i].name == comp) sec.component = static_cast<int>(i);
  if (sec.component < 0) throw bad();
  char* end = nullptr;
  sec.value = std::strtod(val.c_str(), &end);
  if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(sec.value)) throw bad();
  if (dir == "+1" || dir == "1")
    sec.direction = 1;
  else if (dir == "-1")
    sec.direction = -1;
  else if (dir == "0")
    sec.direction = 0;
  else
    throw bad();
  return sec;
}

Eigen::VectorXd initial_state_of(const Parameters& p, const std::optional<double>& x0,
                                 const std::optional<double>& y0, const std::optional<double>& z0,
                                 const std::vector<std::string>& initial,
                                 const std::vector<FieldInfo>& fields) {
  const ModelInfo& info = p.model().info();
  Eigen::VectorXd w = paper_initial_state(p);
  auto set = [&](const std::string& name, double value, const std::string& field) {
    int k = -1;
    for (std::size_t i = 0; i < info.states.size(); ++i)
      if (info.states[i].name == name) k = static_cast<int>(i);
    if (k < 0) {
      std::string names;
      for (const StateInfo& st : info.states) names += (names.empty() ? "" : ", ") + st.name;
      throw RequestError(fields, {{field, ""}},
                         fmt::format(": model {} has no state '{}' (its states: {})", info.name, name, names));
    }
    if (!std::isfinite(value)) throw RequestError(fields, {{field, format_double(value)}}, "is not finite");
    w[k] = value;
  };
  if (x0) set("x", *x0, "x0");
  if (y0) set("y", *y0, "y0");
  if (z0) set("z", *z0, "z0");
  for (const std::string& a : initial) {
    const auto eq = a.find('=');
    char* end = nullptr;
    const std::string value = eq == std::string::npos ? std::string() : a.substr(eq + 1);
    const double v = std::strtod(value.c_str(), &end);
    if (eq == std::string::npos || eq == 0 || value.empty() || end != value.c_str() + value.size())
      throw RequestError(fields, {{"initial", "'" + a + "'"}},
                         "is not NAME=VALUE with a state name and a number (e.g. `initial` x=0.02)");
    set(a.substr(0, eq), v, "initial");
  }
  return w;
}

SimulateSetup SimulateRequest::validate(const Parameters& p) const {
  SimulateSetup s;
  s.w0 = initial_state_of(p, x0, y0, z0, initial, field_infos<R>());
  if (!(t_end > 0) || !std::isfinite(t_end))
    fail<R>({{"t_end", value_text(t_end)}}, "is out of range (allowed: finite, > 0)");
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    fail<R>({{"rtol", value_text(rtol)}}, "is out of range (allowed: 1e-14 <= `=rtol` <= 1e-2)");
  if (!(output_step >= 0) || !std::isfinite(output_step))
    fail<R>({{"output_step", value_text(output_step)}}, "is out of range (allowed: >= 0, 0 = every step)");
  if (max_rows < 1) fail<R>({{"max_rows", fmt::format("{}", max_rows)}}, "is out of range (allowed: >= 1)");
  if (output_step > 0) {
    const double rows = std::floor(t_end / output_step) + 1;
    if (rows > static_cast<double>(max_rows))
      fail<R>({{"output_step", value_text(output_step)}},
              fmt::format("would write {} rows, more than `max_rows` {} (raise `max_rows` to allow it)", rows,
                          max_rows));
  }
  if (max_steps < 1) fail<R>({{"max_steps", fmt::format("{}", max_steps)}}, "is out of range (allowed: >= 1)");
  s.t_end = t_end;
  IntegrateOptions& io = s.integrate;
  io.method = method_from_name(method);
  io.rtol = rtol;
  io.output = output_step > 0 ? OutputMode::uniform : OutputMode::every_step;
  io.output_step = output_step;
  io.max_samples = max_rows;
  io.max_steps = max_steps;
  for (const std::string& text : sections) io.sections.push_back(parse_section(text, p.model().info()));
  s.user_sections = static_cast<int>(io.sections.size());
  AttractorOptions& ao = s.attractor;
  ao.cycle_tol = cycle_tol;
  ao.equilibrium_tol = cycle_tol;
  ao.stick_threshold = stick_threshold.value_or(std::nan(""));
  ao.transient = transient;
  ao.stop_when_converged = stop_when_converged;
  s.stick_threshold = stick_threshold ? *stick_threshold : 1e-2 * p.model().impl().stick_speed(p);
  return s;
}

SimulationResult SimulateRequest::run(const Parameters& p, const SimulateSetup& s) const {
  return simulate(p, s.w0, 0.0, s.t_end, s.integrate, s.attractor);
}

int event_kind(const Event& e, int user_sections, int contacts) {
  if (e.kind == EventKind::switching) return e.index < contacts ? 0 : 3;
  return e.index >= user_sections ? 1 : 2;
}

}  // namespace stickslip
