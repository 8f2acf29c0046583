#include "stickslip/bifurcation/cycles.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

double parameter_scale(const Parameters& base, std::size_t which, double near) {
  const double s = std::max({std::abs(near), std::abs(base.values()[which]),
                             std::abs(base.set().info(which).default_value)});
  return s > 0 && std::isfinite(s) ? s : 1.0;
}

ParamRange hopf_search_range(const Parameters& base, std::size_t which, double near) {
  const double half =
      near != 0 ? 0.5 * std::max(std::abs(near), 1e-6 * parameter_scale(base, which, near)) : 1.0;
  ParamRange range{base.name(which), near - half, near + half, 4001, Spacing::linear};
  // Keep the search inside the parameter's valid set (e.g. sigma2 >= 0).
  const ParameterInfo& info = base.set().info(which);
  if (range.from < info.min || (info.min_open && range.from <= info.min))
    range.from = info.min_open ? info.min + std::max(std::abs(near) * 1e-3, 1e-12) : info.min;
  if (range.to > info.max || (info.max_open && range.to >= info.max))
    range.to = info.max_open ? info.max - std::max(std::abs(near) * 1e-3, 1e-12) : info.max;
  return range;
}

const char* to_string(CycleStart s) { return s == CycleStart::hopf ? "hopf" : "simulation"; }

namespace {
// The branch stops at param_end: a value outside the parameter's valid set (sigma2 = -5) would
// continue into parameters the model refuses everywhere else.
void check_branch_end(const Parameters& base, const std::string& param, const CycleOptions& opt) {
  if (std::isnan(opt.param_end)) return;
  std::vector<double> values = base.values();
  values[base.index(param)] = opt.param_end;
  base.set().validate(values, "the end of the cycle branch (--to)");
}

// One period of the simulated cycle from its section return, at the nodes of a uniform mesh of
// `ntst` intervals and degree `ncol` (node j ncol + i at t = (j + i / ncol) / ntst of the period:
// periodic.hpp's layout), read from the integrator's dense output of each step.
PeriodicOrbit sampled_orbit(const Parameters& base, const Eigen::VectorXd& w0, double period,
                            int ntst, int ncol, const IntegrateOptions& io) {
  PeriodicOrbit o;
  o.ncol = ncol;
  o.period = period;
  o.mesh.resize(std::size_t(ntst) + 1);
  for (int j = 0; j <= ntst; ++j) o.mesh[std::size_t(j)] = double(j) / ntst;
  const int nodes = ntst * ncol + 1;
  o.nodes.resize(w0.size(), nodes);
  int next = 0;
  auto observer = [&](const StepView& v) {
    const double t_end = v.dense.t0 + v.dense.h;
    for (; next < nodes; ++next) {
      const double t = period * double(next) / double(nodes - 1);
      if (t > t_end) break;
      const double th = v.dense.h > 0 ? std::clamp((t - v.dense.t0) / v.dense.h, 0.0, 1.0) : 1.0;
      o.nodes.col(next) = v.dense.at_theta(th);
    }
    return true;
  };
  const IntegrationResult r = integrate(base, w0, 0.0, period, io, observer);
  for (; next < nodes; ++next) o.nodes.col(next) = r.w;  // t = period, past the last step's end by rounding
  return o;
}
}  // namespace

CycleRun cycles(const Parameters& base, const std::string& param, double near, CycleOptions opt) {
  check_branch_end(base, param, opt);
  const std::size_t which = base.index(param);
  return with_field(base.model(),
                    [&](const auto& f) { return generic::cycles(f, base, which, near, opt); });
}

CycleRun cycles_from_simulation(const Parameters& base, const std::string& param,
                                const SimulationStart& start, CycleOptions opt) {
  check_branch_end(base, param, opt);
  const std::size_t which = base.index(param);
  validate(opt, base.model().dim());
  if (!(start.t_end > 0) || !std::isfinite(start.t_end))
    throw InputError(fmt::format("--t-end {} is out of range (allowed: a finite number > 0)",
                                 format_double(start.t_end)));
  IntegrateOptions io;
  io.rtol = start.rtol;
  AttractorOptions ao;
  ao.transient = start.transient;
  ao.stop_when_converged = true;
  const SimulationResult sim = simulate(base, start.initial, 0.0, start.t_end, io, ao);
  if (sim.attractor != AttractorKind::cycle)
    throw InputError(fmt::format(
        "--from-simulation: the simulation from the initial state reached {} by t = {} s, not a "
        "cycle to start the branch from{}",
        sim.attractor == AttractorKind::equilibrium ? "an equilibrium" : "no decided attractor",
        format_double(sim.integration.t), sim.message.empty() ? "" : " (" + sim.message + ")"));
  // A contact that sticks during the last period (set-valued friction): a hybrid orbit. A
  // crossing of v_r = 0 from one slip to the other is a segment end of the one field, allowed.
  const double last_period_from = sim.cycle.section_time - 1.000001 * sim.cycle.period;
  const bool sticks = std::any_of(sim.integration.transitions.begin(), sim.integration.transitions.end(),
                                  [&](const ModeTransition& m) {
                                    return m.to == ContactMode::stick && m.t >= last_period_from;
                                  });
  if (sticks)
    throw InputError(
        "--from-simulation: the simulated cycle has stick phases (a contact of set-valued friction at rest): a hybrid "
        "orbit, which the collocation of one vector field does not represent (not supported yet)");
  // Sampled on four times the branch's mesh, so that solve_cycle_at adapts its ntst intervals to
  // the orbit (a stick-slip cycle's fast slip needs them bunched) rather than to a coarse guess.
  const int fine = std::min(4 * opt.ntst, 20'000);
  PeriodicOrbit guess =
      sampled_orbit(base, sim.cycle.section_state, sim.cycle.period, fine, opt.ncol, io);
  guess.param = base.values()[which];
  CycleRun out;
  out.start = CycleStart::simulation;
  out.initial_state = start.initial;
  out.simulated_period = sim.cycle.period;
  out.section_state = sim.cycle.section_state;
  out.section_time = sim.cycle.section_time;
  out.branch = with_field(base.model(), [&](const auto& f) {
    return generic::cycles_from_orbit(f, base, which, guess, opt);
  });
  return out;
}

}  // namespace stickslip
