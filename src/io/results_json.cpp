#include "stickslip/io/results_json.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace stickslip {

nlohmann::json complex_list_json(const std::vector<std::complex<double>>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : v) out.push_back({{"re", z.real()}, {"im", z.imag()}});
  return out;
}

namespace {
nlohmann::json conditions_json(const std::vector<Condition>& cs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : cs) out.push_back({{"name", c.name}, {"value", c.value}, {"holds", c.holds}});
  return out;
}
std::vector<double> to_vec(const Vector<double>& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

nlohmann::json state_json(const Eigen::VectorXd& w, const ModelInfo& model) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < model.states.size() && Eigen::Index(i) < w.size(); ++i)
    j[model.states[i].name] = w[Eigen::Index(i)];
  return j;
}

nlohmann::json model_json(const ModelInfo& model) {
  nlohmann::json opts = nlohmann::json::object();
  for (const auto& [k, v] : model.options) opts[k] = v;
  nlohmann::json states = nlohmann::json::array();
  for (const auto& s : model.states) states.push_back({{"name", s.name}, {"unit", s.unit}});
  return {{"name", model.name}, {"options", opts}, {"states", states}};
}

nlohmann::json parameters_list_json(const ParameterSet& set) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < set.size(); ++i) {
    const ParameterInfo& p = set.info(i);
    std::string range = set.range_text(i);
    // The relations that constrain this parameter (e.g. Fs >= Fc).
    std::vector<double> d = set.defaults();
    for (const auto& c : set.constraints())
      if (c.param == i) range = range == "a finite number" ? c.allowed(d) : range + ", " + c.allowed(d);
    out.push_back({{"name", p.name},
                   {"unit", p.unit},
                   {"default", p.default_value},
                   {"range", range},
                   {"description", p.description},
                   {"aliases", p.aliases}});
  }
  return out;
}

nlohmann::json models_json() {
  nlohmann::json models = nlohmann::json::array();
  for (const ModelEntry& e : registered_models()) {
    const Model m = make_model(e.name);
    nlohmann::json options = nlohmann::json::array();
    for (const ModelOption& o : e.options)
      options.push_back({{"name", o.name}, {"description", o.description},
                         {"default", o.default_value}, {"choices", o.choices}});
    nlohmann::json states = nlohmann::json::array();
    for (const StateInfo& s : m.info().states) states.push_back({{"name", s.name}, {"unit", s.unit}});
    models.push_back({{"name", e.name},
                      {"description", e.description},
                      {"options", options},
                      {"states", states},
                      {"parameters", parameters_list_json(m.parameter_set())}});
  }
  nlohmann::json laws = nlohmann::json::array();
  for (const FrictionLawInfo& f : friction_laws())
    laws.push_back({{"name", f.name},
                    {"description", f.description},
                    {"source", f.source},
                    {"parameters", parameters_list_json(ParameterSet(f.parameters))}});
  return {{"models", models}, {"friction_laws", laws}};
}

nlohmann::json to_json(const LinearAnalysis& a, const ModelInfo& model) {
  nlohmann::json jac = nlohmann::json::array();
  for (int i = 0; i < a.jacobian.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < a.jacobian.cols(); ++j) row.push_back(a.jacobian(i, j));
    jac.push_back(row);
  }
  const bool ok = a.ok();
  return {{"status", status_name(a.status)},
          {"message", a.message},
          {"equilibrium", state_json(a.equilibrium, model)},
          {"jacobian", jac},
          {"characteristic", to_vec(a.coefficients)},
          {"hurwitz", to_vec(a.hurwitz)},
          {"conditions", conditions_json(a.conditions)},
          {"eigenvalues", complex_list_json(a.eigenvalues)},
          {"stable", ok ? nlohmann::json(a.stable) : nlohmann::json(nullptr)},
          {"failed_condition",
           a.failed_condition < 0 ? nlohmann::json(nullptr)
                                  : nlohmann::json(a.conditions[a.failed_condition].name)},
          {"verdict", a.verdict},
          {"routh_hurwitz_stable", a.routh_hurwitz_stable},
          {"eigenvalues_stable", a.eigenvalues_stable},
          {"polynomial_error", a.polynomial_error},
          {"polynomial_trusted", a.polynomial_trusted}};
}

nlohmann::json to_json(const HopfPoint& h) {
  auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"param", h.param_name},
          {"value", h.value},
          {"omega", h.omega},
          {"transversality", h.transversality},
          {"transversality_sign", h.transversality > 0 ? 1 : (h.transversality < 0 ? -1 : 0)},
          {"eigen_transversality", finite_or_null(h.eigen_transversality)},
          {"eigenvalues", complex_list_json(h.eigenvalues)},
          {"conditions", conditions_json(h.liu.conditions)},
          {"crossing", h.crossing},
          {"simple", h.simple},
          {"unstable_others", h.unstable_others},
          {"liu_trusted", h.liu_trusted},
          {"liu_agrees", h.liu_agrees},
          {"detected_by", h.detected_by},
          {"first_lyapunov", finite_or_null(h.first_lyapunov)},
          {"lyapunov_status", to_string(h.lyapunov_status)},
          // null where l1 is not computable (no complex critical pair: a neutral saddle).
          {"criticality", std::isfinite(h.first_lyapunov) ? nlohmann::json(to_string(h.criticality))
                                                          : nlohmann::json(nullptr)}};
}

nlohmann::json to_json(const HopfScan& s) {
  nlohmann::json pts = nlohmann::json::array(), rej = nlohmann::json::array();
  for (const auto& h : s.points) pts.push_back(to_json(h));
  for (const auto& h : s.rejected) {
    nlohmann::json j = to_json(h);
    j["reason"] = h.liu.reason;
    rej.push_back(j);
  }
  nlohmann::json neutral = nlohmann::json::array();
  for (const auto& ni : s.neutral)
    neutral.push_back({{"from", ni.from},
                       {"to", ni.to},
                       {"from_end", to_string(ni.from_end)},
                       {"to_end", to_string(ni.to_end)},
                       {"pairs", ni.pairs},
                       {"omega_from", ni.omega_from},
                       {"omega_to", ni.omega_to}});
  return {{"hopf_points", pts},
          {"rejected", rej},
          {"neutral_intervals", neutral},
          {"evaluations", s.evaluations},
          {"eigen_scan", s.eigen_scan},
          {"liu_scan", s.liu_scan},
          {"eigen_evaluations", s.eigen_evaluations},
          {"failed_samples", s.failed_samples}};
}

nlohmann::json to_json(const ContinuationStats& s) {
  return {{"evaluations", s.evaluations}, {"newton_iterations", s.newton_iterations},
          {"steps", s.steps}, {"rejected", s.rejected}};
}

nlohmann::json to_json(const StabilityChart& c, const ParameterSet& params) {
  auto axis = [&params](const ParamRange& r) {
    const ParameterInfo& info = params.info(params.index(r.param));
    return nlohmann::json{{"param", info.name},
                          {"unit", info.unit},
                          {"from", r.from},
                          {"to", r.to},
                          {"n", r.n},
                          {"log", r.spacing == Spacing::logarithmic}};
  };
  nlohmann::json branches = nlohmann::json::array();
  for (const auto& b : c.boundaries) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : b.points) pts.push_back({p[0], p[1]});
    nlohmann::json branch = {{"kind", to_string(b.kind)},
                             {"closed", b.closed},
                             {"end_status", to_string(b.ends)},
                             {"points", pts}};
    if (!b.first_lyapunov.empty()) {
      nlohmann::json l1 = nlohmann::json::array(), crit = nlohmann::json::array();
      for (std::size_t k = 0; k < b.first_lyapunov.size(); ++k) {
        const bool finite = std::isfinite(b.first_lyapunov[k]);
        l1.push_back(finite ? nlohmann::json(b.first_lyapunov[k]) : nlohmann::json(nullptr));
        crit.push_back(finite ? nlohmann::json(to_string(b.criticality[k])) : nlohmann::json(nullptr));
      }
      branch["first_lyapunov"] = l1;
      branch["criticality"] = crit;
    }
    branches.push_back(std::move(branch));
  }
  nlohmann::json special = nlohmann::json::array();
  for (const auto& sp : c.special_points)
    special.push_back({{"type", to_string(sp.type)}, {"x", sp.x}, {"y", sp.y}, {"omega", sp.omega},
                       {"branch", sp.branch}});
  std::map<int, std::size_t> counts;
  for (auto l : c.labels) ++counts[l];
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& [label, n] : counts)
    regions.push_back({{"label", label}, {"name", label_name(label, c.degree)}, {"cells", n}});
  return {{"x", axis(c.x)},          {"y", axis(c.y)},
          {"boundaries", branches},  {"regions", regions},
          {"special_points", special}, {"polynomial_trusted", c.polynomial_trusted},
          {"degree", c.degree},      {"evaluations", c.stats.evaluations},
          {"stats", to_json(c.stats)}};
}

nlohmann::json to_json(const EigenTrack& t) {
  const std::size_t n = t.roots.empty() ? 0 : t.roots.front().size();
  nlohmann::json branches = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    // NaN roots (failed samples) do not count: std::max keeps the first argument then.
    double max_re = -INFINITY;
    for (const auto& r : t.roots) max_re = std::max(max_re, r[i].real());
    branches.push_back({{"branch", i + 1}, {"max_re", max_re}});
  }
  const auto ends = [&t](bool last) {
    return t.roots.empty() ? nlohmann::json::array()
                           : complex_list_json(last ? t.roots.back() : t.roots.front());
  };
  return {{"param", t.range.param},
          {"range", {{"from", t.range.from}, {"to", t.range.to}, {"n", t.range.n}}},
          {"branches", branches},
          {"first", ends(false)},
          {"last", ends(true)}};
}

nlohmann::json to_json(const HopfCurve& c, const std::string& x, const std::string& y) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json pts = nlohmann::json::array(), special = nlohmann::json::array();
  for (std::size_t k = 0; k < c.points.size(); ++k)
    pts.push_back({{"x", c.points[k][0]}, {"y", c.points[k][1]}, {"omega", num(c.omega[k])},
                   {"first_lyapunov", num(c.first_lyapunov[k])},
                   {"criticality", std::isfinite(c.first_lyapunov[k])
                                       ? nlohmann::json(to_string(c.criticality[k]))
                                       : nlohmann::json(nullptr)}});
  for (const auto& b : c.bautin)
    special.push_back({{"type", to_string(ChartPointType::bautin)}, {"x", b.param[0]}, {"y", b.param[1]}, {"omega", b.omega}});
  return {{"x", x}, {"y", y}, {"end_status", to_string(c.ends)}, {"closed", c.closed},
          {"steps", c.stats.steps}, {"points", pts}, {"special_points", special},
          {"stats", to_json(c.stats)}};
}

nlohmann::json to_json(const CycleCurve& c, const std::string& x, const std::string& y) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json pts = nlohmann::json::array(), special = nlohmann::json::array();
  for (const CycleCurvePoint& p : c.points)
    pts.push_back({{"x", p.x}, {"y", p.y}, {"period", p.period}, {"amplitude", p.amplitude},
                   {"min_vr", num(p.min_vr)}, {"test", num(p.test)}, {"stable", p.stable}});
  for (const CycleCurveSpecial& s : c.special)
    special.push_back({{"type", s.type}, {"x", s.x}, {"y", s.y}, {"after", s.after}, {"spread", s.spread}});
  const nlohmann::json seed = {{"type", to_string(c.seed.type)}, {"x", c.seed.point.param},
                               {"period", c.seed.point.period}, {"refined", c.seed.refined},
                               {"curve_index", c.seed_index}};
  nlohmann::json curve = {{"type", to_string(c.type)},     {"x", x},
                          {"y", y},                        {"points", pts},
                          {"special_points", special},     {"end", c.end_backward + "/" + c.end_forward},
                          {"end_backward", c.end_backward}, {"end_forward", c.end_forward},
                          {"seed", seed},                  {"evaluations", c.evaluations},
                          {"seconds", c.seconds}};
  return {{"curves", nlohmann::json::array({curve})}};
}

}  // namespace stickslip
