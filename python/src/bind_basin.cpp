// stickslip.basin(params, samples, seed, box, ...) and stickslip.map(params, x, x_range, nx, y,
// y_range, ny, ...): basin stability and attractor maps (integrate/basin.hpp) on threads; the
// CLI's `stickslip basin` and `stickslip map`, with the same results (the same plan, the same
// chunks). The GIL is released while the simulations run.
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "bindings.hpp"
#include "stickslip/integrate/basin.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace stickslip::python {
namespace {

py::dict basin_py(const std::optional<Parameters>& params, std::size_t samples, long long seed,
                  const py::dict& box, const py::object& initial_states, const std::optional<std::string>& param,
                  std::optional<double> start, std::optional<double> stop, std::size_t n, double t_end, double rtol,
                  const std::string& method, double match_tol, std::size_t chunk, int threads,
                  const py::object& model) {
  const Parameters p = resolve_params(params, model);
  const ModelInfo& info = p.model().info();
  BasinOptions o;
  o.samples = samples;
  if (seed < 0) throw InputError(fmt::format("--seed {} is out of range (allowed: an integer >= 0)", seed));
  o.seed = static_cast<std::uint64_t>(seed);
  for (const auto& [k, v] : box) {
    const auto lohi = v.cast<std::pair<double, double>>();
    o.boxes.push_back({k.cast<std::string>(), lohi.first, lohi.second});
  }
  if (!initial_states.is_none()) {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(initial_states);
    if (!a || a.ndim() != 2 || a.shape(1) != info.dim())
      throw InputError(fmt::format("initial_states must be an array of shape (samples, {}) (the states of {})",
                                   info.dim(), info.name));
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      Eigen::VectorXd w(info.dim());
      for (int j = 0; j < info.dim(); ++j) w[j] = a.at(i, j);
      o.initial_states.push_back(w);
    }
  }
  if (param) {
    if (!start || !stop) throw InputError("--param needs --from and --to (and --n, default 11)");
    o.param = *param;
    o.from = *start;
    o.to = *stop;
    o.n = n;
  }
  o.t_end = t_end;
  o.integrate.rtol = rtol;
  o.integrate.method = method_from_name(method);
  o.match_tol = match_tol;
  o.chunk = chunk;
  o.threads = thread_count(threads);
  const BasinPlan plan(p, o);
  BasinResult r;
  {
    py::gil_scoped_release release;
    r = run(plan);
  }
  nlohmann::json j = basin_json(r, plan);
  j["model"] = model_json(info);
  j["parameters"] = parameters_json(p);
  j["metadata"] = python_metadata("basin", p);
  j["metadata"]["seeds"] = {o.seed};
  py::dict d = to_python(j).cast<py::dict>();
  const auto K = static_cast<py::ssize_t>(r.points.size()), N = static_cast<py::ssize_t>(plan.samples());
  std::vector<double> w0;
  for (const auto& w : r.initial_states)
    for (double v : w) w0.push_back(v);
  d["initial_states"] = owning_array(std::move(w0), {N, info.dim()});
  std::vector<int> label;
  std::vector<std::int8_t> kind;
  std::vector<double> period, amp, stick, minvr;
  for (const BasinPoint& pt : r.points)
    for (const BasinSample& s : pt.results) {
      label.push_back(s.label);
      kind.push_back(static_cast<std::int8_t>(s.kind == AttractorKind::equilibrium ? 0 : s.kind == AttractorKind::cycle ? 1 : 2));
      period.push_back(s.period);
      amp.push_back(s.amplitude);
      stick.push_back(s.stick_fraction);
      minvr.push_back(s.min_vr);
    }
  d["label"] = owning_array(std::move(label), {K, N});
  d["kind"] = owning_array(std::move(kind), {K, N});
  d["period"] = owning_array(std::move(period), {K, N});
  d["amplitude"] = owning_array(std::move(amp), {K, N});
  d["stick_fraction"] = owning_array(std::move(stick), {K, N});
  d["min_vr"] = owning_array(std::move(minvr), {K, N});
  return d;
}

std::pair<double, double> range_arg(const py::object& r, const char* name) {
  try {
    return r.cast<std::pair<double, double>>();
  } catch (const py::cast_error&) {
    throw InputError(fmt::format("{} must be a pair (from, to)", name));
  }
}

py::dict map_py(const std::optional<Parameters>& params, const std::string& x, const py::object& x_range,
                std::size_t nx, const std::string& y, const py::object& y_range, std::size_t ny, bool log_x,
                bool log_y, bool continue_, const py::object& initial, double t_end, double rtol,
                const std::string& method, int threads, const py::object& model) {
  const Parameters p = resolve_params(params, model);
  const ModelInfo& info = p.model().info();
  const auto [x0, x1] = range_arg(x_range, "x_range");
  const auto [y0, y1] = range_arg(y_range, "y_range");
  MapOptions o;
  o.x = {x, x0, x1, nx, log_x ? Spacing::logarithmic : Spacing::linear};
  o.y = {y, y0, y1, ny, log_y ? Spacing::logarithmic : Spacing::linear};
  o.continue_from_neighbour = continue_;
  if (!initial.is_none()) {
    Eigen::VectorXd w = paper_initial_state(p);
    for (const auto& [k, v] : initial.cast<py::dict>()) w[info.state_index(k.cast<std::string>())] = v.cast<double>();
    o.w0 = w;
  }
  o.t_end = t_end;
  o.integrate.rtol = rtol;
  o.integrate.method = method_from_name(method);
  o.threads = thread_count(threads);
  const MapPlan plan(p, o);
  MapResult r;
  {
    py::gil_scoped_release release;
    r = run(plan);
  }
  py::dict d;
  d["x"] = owning_array(plan.options().x.samples(), {static_cast<py::ssize_t>(r.nx)});
  d["y"] = owning_array(plan.options().y.samples(), {static_cast<py::ssize_t>(r.ny)});
  d["x_param"] = plan.options().x.param;
  d["y_param"] = plan.options().y.param;
  std::vector<std::int8_t> kind, lin;
  std::vector<double> amp, period, minvr, stick;
  for (const MapCell& c : r.cells) {
    kind.push_back(static_cast<std::int8_t>(
        c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : 2));
    lin.push_back(c.linear_label);
    amp.push_back(c.result.amplitude);
    period.push_back(c.result.period);
    minvr.push_back(c.result.min_vr);
    stick.push_back(c.result.stick_fraction);
  }
  const std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(r.ny), static_cast<py::ssize_t>(r.nx)};
  d["kind"] = owning_array(std::move(kind), shape);
  d["linear_label"] = owning_array(std::move(lin), shape);
  d["amplitude"] = owning_array(std::move(amp), shape);
  d["period"] = owning_array(std::move(period), shape);
  d["min_vr"] = owning_array(std::move(minvr), shape);
  d["stick_fraction"] = owning_array(std::move(stick), shape);
  d["metadata"] = to_python(python_metadata("map", p));
  return d;
}

void setup(py::module_& m) {
  m.def("basin", &basin_py, py::arg("params") = py::none(), py::arg("samples") = 1000, py::arg("seed") = 1,
        py::arg("box") = py::dict(), py::arg("initial_states") = py::none(), py::arg("param") = py::none(),
        py::arg("start") = py::none(), py::arg("stop") = py::none(), py::arg("n") = 11, py::arg("t_end") = 500.0,
        py::arg("rtol") = 1e-8, py::arg("method") = "auto", py::arg("match_tol") = 1e-3, py::arg("chunk") = 32,
        py::arg("threads") = 0, py::kw_only(), py::arg("model") = py::none(),
        "Basin stability (the CLI's `stickslip basin`): `samples` initial states uniform in `box` "
        "({state: (lo, hi)}; other states at the model's initial state) or the rows of "
        "`initial_states`, each integrated to its attractor; optionally at n values of `param` from "
        "`start` to `stop`. Returns the --json summary as a dict ({'points': [{'param_value', "
        "'samples', 'undecided', 'attractors': [{'label', 'kind', 'fraction', 'standard_error', "
        "'count', 'period', 'amplitude'}]}], ...}) plus arrays: 'initial_states' (samples, n), and "
        "per (value, sample) 'label', 'kind' (0 equilibrium, 1 cycle, 2 undecided), 'period', "
        "'amplitude', 'stick_fraction', 'min_vr'. threads=0: all cores.");
  m.def("map", &map_py, py::arg("params") = py::none(), py::arg("x") = "sigma2",
        py::arg("x_range") = py::make_tuple(0.0, 200.0), py::arg("nx") = 41, py::arg("y") = "vb",
        py::arg("y_range") = py::make_tuple(0.0005, 0.005), py::arg("ny") = 31, py::arg("log_x") = false,
        py::arg("log_y") = false, py::arg("continue_") = false, py::arg("initial") = py::none(),
        py::arg("t_end") = 500.0, py::arg("rtol") = 1e-8, py::arg("method") = "auto", py::arg("threads") = 0,
        py::kw_only(), py::arg("model") = py::none(),
        "Attractor map (the CLI's `stickslip map`): the attractor at each cell of the grid of x and y, "
        "from the model's initial state (or `initial`, {state: value}), or with continue_=True from the "
        "previous cell's attractor along each row. Returns a dict: 'x', 'y' (the axes) and arrays of "
        "shape (ny, nx): 'kind' (0 equilibrium, 1 cycle, 2 undecided), 'amplitude', 'period', "
        "'min_vr', 'stick_fraction', 'linear_label' (the chart's, 0: linearly stable).");
}

STICKSLIP_PY_BINDING(60, setup);

}  // namespace
}  // namespace stickslip::python
