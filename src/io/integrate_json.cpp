#include "stickslip/io/integrate_json.hpp"

#include <string>

#include "stickslip/io/results_json.hpp"

namespace stickslip {


nlohmann::json stats_json(const IntegrationStats& s) {
  return {{"steps", s.steps},
          {"rejected", s.rejected},
          {"landings", s.landings},
          {"f_evals", s.f_evals},
          {"jacobian_evals", s.jacobian_evals},
          {"lu_decompositions", s.lu_decompositions},
          {"events", s.events},
          {"method_switches", s.method_switches},
          {"steps_explicit", s.steps_explicit},
          {"steps_implicit", s.steps_implicit},
          {"transitions", s.transitions}};
}

nlohmann::json cycle_json(const CycleMeasures& c, const ModelInfo& model) {
  nlohmann::json j = {{"period", c.period},         {"amplitude", c.amplitude},
                      {"min_vr", c.min_vr},         {"stick_fraction", c.stick_fraction},
                      {"switchings_per_period", c.switchings},
                      {"multiplicity", c.multiplicity}, {"return_gap", c.return_gap}};
  for (std::size_t i = 0; i < model.states.size() && Eigen::Index(i) < c.state_min.size(); ++i) {
    j[model.states[i].name + "_min"] = c.state_min[Eigen::Index(i)];
    j[model.states[i].name + "_max"] = c.state_max[Eigen::Index(i)];
  }
  return j;
}

nlohmann::json simulation_json(const SimulationResult& r, const Eigen::VectorXd& w0,
                               std::string_view method, double rtol, double stick_threshold,
                               const ModelInfo& model) {
  const IntegrationResult& ir = r.integration;
  nlohmann::json s;
  s["final_state"] = state_json(ir.w, model);
  s["final_state"]["t"] = ir.t;
  s["initial_state"] = state_json(w0, model);
  s["status"] = status_name(ir.status);
  s["attractor"] = attractor_name(r.attractor);
  s["message"] = r.message;
  s["decided_at"] = r.decided_at;
  s["returns"] = r.returns;
  s["equilibrium"] = state_json(r.equilibrium, model);
  s["equilibrium_distance"] = r.equilibrium_distance;
  if (r.attractor == AttractorKind::equilibrium) s["equilibrium_reached"] = state_json(r.equilibrium_reached, model);
  if (r.attractor == AttractorKind::cycle) s["cycle"] = cycle_json(r.cycle, model);
  s["stats"] = stats_json(ir.stats);
  s["method"] = std::string(method);
  s["last_method"] = method_name(ir.last_method);
  s["rtol"] = rtol;
  s["stick_threshold"] = stick_threshold;
  s["series_rows"] = ir.samples.size();
  s["series_truncated"] = ir.samples_truncated;
  if (!ir.final_modes.empty()) {
    // Set-valued contacts: the modes at the end and the number of mode changes.
    nlohmann::json modes = nlohmann::json::array();
    for (ContactMode m : ir.final_modes) modes.push_back(std::string(mode_name(m)));
    s["final_modes"] = modes;
    s["transitions"] = ir.stats.transitions;
  }
  return s;
}

nlohmann::json sweep_json(const SweepResult& r, const SweepOptions& o, std::string_view direction,
                          std::string_view method, const ModelInfo& model) {
  nlohmann::json points = nlohmann::json::array();
  int n_failed = 0;
  for (const auto* list : {&r.up, &r.down})
    for (const SweepPoint& pt : *list) {
      n_failed += pt.failed ? 1 : 0;
      nlohmann::json j = {{"value", pt.value},
                          {"direction", pt.up ? "up" : "down"},
                          {"attractor", attractor_name(pt.attractor)},
                          {"failed", pt.failed},
                          {"status", status_name(pt.status)},
                          {"message", pt.message},
                          {"t_used", pt.t_end},
                          {"final_state", state_json(pt.final_state, model)},
                          {"stats", stats_json(pt.stats)}};
      if (pt.attractor == AttractorKind::cycle) j["cycle"] = cycle_json(pt.cycle, model);
      points.push_back(std::move(j));
    }
  nlohmann::json s;
  s["param"] = o.param;
  s["range"] = {{"from", o.from}, {"to", o.to}, {"n", o.n}};
  s["direction"] = std::string(direction);
  s["t_end"] = o.duration;
  s["rtol"] = o.integrate.rtol;
  s["method"] = std::string(method);
  s["failed"] = n_failed;
  s["points"] = points;
  return s;
}

namespace {
// A hybrid cycle's segments (empty for a smooth cycle): each with its contacts' modes and duration.
nlohmann::json segments_json(const CyclePoint& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const CycleSegment& s : p.segments) {
    nlohmann::json modes = nlohmann::json::array();
    for (ContactMode m : s.modes) modes.push_back(std::string(mode_name(m)));
    a.push_back({{"modes", modes}, {"duration", s.duration}});
  }
  return a;
}
}  // namespace

nlohmann::json cycles_json(const CycleRun& r, std::string_view param, const CycleOptions& cyc) {
  const CycleBranch& br = r.branch;
  nlohmann::json special = nlohmann::json::array();
  for (const auto& sp : br.special)
    special.push_back({{"type", to_string(sp.type)},
                       {"param", std::string(param)},
                       {"value", sp.point.param},
                       {"period", sp.point.period},
                       {"amplitude", cycle_amplitude(sp.point)},
                       {"min_vr", sp.point.grazing_value},
                       {"period_error", sp.point.period_error},
                       {"amplitude_error", cycle_amplitude_error(sp.point)},
                       {"min_vr_error", sp.point.grazing_error},
                       {"stable", sp.point.stable},
                       {"segments", segments_json(sp.point)},
                       {"zero_multipliers", sp.point.zero_multipliers},
                       {"refined", sp.refined}});
  nlohmann::json s;
  s["param"] = std::string(param);
  // Where the branch starts: the Hopf point ("hopf"), or the simulated cycle ("hopf" null).
  if (r.start == CycleStart::hopf) {
    s["start"] = {{"kind", to_string(r.start)}};
    s["hopf"] = to_json(r.hopf);
  } else {
    s["start"] = {{"kind", to_string(r.start)},
                  {"initial_state", std::vector<double>(r.initial_state.data(),
                                                        r.initial_state.data() + r.initial_state.size())},
                  {"period", r.simulated_period},
                  {"section_time", r.section_time},
                  {"section_state", std::vector<double>(r.section_state.data(),
                                                        r.section_state.data() + r.section_state.size())}};
    s["hopf"] = nullptr;
  }
  s["status"] = to_string(br.status);
  s["message"] = br.message;
  s["special_points"] = special;
  s["points"] = br.points.size();
  if (!br.points.empty()) {
    // The last point with its error estimates (the point at --to when the branch got there).
    const CyclePoint& l = br.points.back();
    s["last_point"] = {{"value", l.param},
                       {"period", l.period},
                       {"period_error", l.period_error},
                       {"amplitude", cycle_amplitude(l)},
                       {"amplitude_error", cycle_amplitude_error(l)},
                       {"min_vr", l.grazing_value},
                       {"min_vr_error", l.grazing_error},
                       {"crossings", l.crossings},
                       {"segments", segments_json(l)},
                       {"zero_multipliers", l.zero_multipliers},
                       {"stable", l.stable}};
  }
  s["counters"] = {{"steps", br.steps},
                   {"rejected", br.rejected},
                   {"newton_iterations", br.newton_iterations},
                   {"factorizations", br.factorizations},
                   {"estimate_iterations", br.estimate_iterations},
                   {"seconds", br.seconds}};
  s["options"] = {{"ntst", cyc.ntst}, {"ncol", cyc.ncol}, {"ds", cyc.continuation.first_step},
                  {"ds_min", cyc.continuation.min_step}, {"ds_max", cyc.continuation.max_step},
                  {"max_steps", cyc.continuation.max_steps}, {"newton_tol", cyc.continuation.newton.tolerance},
                  {"adapt_every", cyc.adapt_every}, {"to", cyc.param_end},
                  {"error_estimate", cyc.error_estimate}, {"kink_tol", cyc.kink_tol},
                  {"segments", true}};  // the crossings are segment ends (docs/periodic.md)
  return s;
}

}  // namespace stickslip
