#include "stickslip/io/summaries.hpp"

#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/requests/chart.hpp"
#include "stickslip/requests/cycle_curve.hpp"
#include "stickslip/requests/cycles.hpp"
#include "stickslip/requests/hopf.hpp"
#include "stickslip/requests/hopf_curve.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/requests/sweep.hpp"

namespace stickslip {
namespace {

// What every summary has: the model, the parameters, the run's metadata.
nlohmann::json with_run(nlohmann::json j, const char* command, const Parameters& p, const Argv& argv) {
  j["model"] = model_json(p.model().info());
  j["parameters"] = parameters_json(p);
  j["metadata"] = metadata_json(command, p, argv);
  return j;
}

nlohmann::json axis_json(const ParamRange& r) {
  return {{"param", r.param}, {"from", r.from}, {"to", r.to}, {"n", r.n}, {"log", r.spacing == Spacing::logarithmic}};
}

}  // namespace

nlohmann::json analyze_summary(const Parameters& p, const LinearAnalysis& a, const Argv& argv) {
  return with_run(to_json(a, p.model().info()), "analyze", p, argv);
}

nlohmann::json hopf_summary(const Parameters& p, const HopfRequest& r, const HopfScan& scan, const Argv& argv) {
  nlohmann::json j = to_json(scan);
  j["param"] = r.param;
  j["range"] = {{"from", r.from}, {"to", r.to}, {"n", r.n}, {"log", r.log}};
  return with_run(std::move(j), "hopf", p, argv);
}

nlohmann::json cycle_curve_summary(const Parameters& p, const CycleCurveRequest& r, const CycleCurve& c,
                                   const Argv& argv) {
  return with_run(to_json(c, r.x, r.y), "cycle-curve", p, argv);
}

nlohmann::json hopf_curve_summary(const Parameters& p, const HopfCurveRequest& r, const HopfCurve& c,
                                  const Argv& argv) {
  return with_run(to_json(c, r.x, r.y), "hopf-curve", p, argv);
}

nlohmann::json chart_summary(const Parameters& p, const StabilityChart& c, const Argv& argv) {
  return with_run(to_json(c, p.set()), "chart", p, argv);
}

nlohmann::json eigen_summary(const Parameters& p, const EigenTrack& t, const Argv& argv) {
  return with_run(to_json(t), "eigen", p, argv);
}

nlohmann::json simulate_summary(const Parameters& p, const SimulateRequest& r, const SimulateSetup& s,
                                const SimulationResult& res, const Argv& argv) {
  return with_run(simulation_json(res, s.w0, r.method, r.rtol, s.stick_threshold, p.model().info()), "simulate",
                  p, argv);
}

nlohmann::json sweep_summary(const Parameters& p, const SweepRequest& r, const SweepOptions& o,
                             const SweepResult& res, const Argv& argv) {
  return with_run(sweep_json(res, o, r.direction, r.method, p.model().info()), "sweep", p, argv);
}

nlohmann::json cycles_summary(const Parameters& p, const CyclesRequest& r, const CycleOptions& o,
                              const CycleRun& run, const Argv& argv) {
  return with_run(cycles_json(run, r.param, o), "cycles", p, argv);
}

nlohmann::json basin_summary(const Parameters& p, const BasinRequest& r, const BasinPlan& plan,
                             const BasinResult& res, int processes, const Argv& argv) {
  const ModelInfo& model = p.model().info();
  const auto plane = r.plane_states(model);
  nlohmann::json j = basin_json(res, plan);
  j["plane"] = {model.states[std::size_t(plane[0])].name, model.states[std::size_t(plane[1])].name};
  j["processes"] = processes;
  j["threads"] = plan.options().threads;
  j = with_run(std::move(j), "basin", p, argv);
  j["metadata"]["seeds"] = {plan.options().seed};
  return j;
}

nlohmann::json map_summary(const Parameters& p, const MapRequest& r, const MapPlan& plan, const MapResult& res,
                           int processes, const Argv& argv) {
  std::size_t counts[3] = {0, 0, 0}, eq_unstable = 0;
  for (const MapCell& c : res.cells) {
    ++counts[c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : 2];
    if (c.result.kind == AttractorKind::equilibrium && c.linear_label != 0) ++eq_unstable;
  }
  const MapOptions& o = plan.options();
  const nlohmann::json j = {{"x", axis_json(o.x)},
                            {"y", axis_json(o.y)},
                            {"continue", r.continue_from_neighbour},
                            {"cells", res.cells.size()},
                            {"equilibrium", counts[0]},
                            {"cycle", counts[1]},
                            {"undecided", counts[2]},
                            {"equilibrium_where_linearly_unstable", eq_unstable},
                            {"t_end", o.t_end},
                            {"rtol", o.integrate.rtol},
                            {"processes", processes},
                            {"threads", o.threads}};
  return with_run(j, "map", p, argv);
}

}  // namespace stickslip
