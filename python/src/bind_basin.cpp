// stickslip.basin(params, samples, seed, box, ...) and stickslip.map(params, x, x_range, nx, y,
// y_range, ny, ...), from their requests (requests/basin.hpp): basin stability and attractor maps (integrate/basin.hpp) on threads; the
// CLI's `stickslip basin` and `stickslip map`, with the same results (the same plan, the same
// chunks). The GIL is released while the simulations run.
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/sweep/chunks.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {

// bind_simulate.cpp: the `initial` argument as the CLI's --initial NAME=VALUE texts.
std::vector<std::string> initial_texts(const py::object& initial, const ModelInfo& model);

namespace {

py::dict basin_py(const Parameters& p, const BasinRequest& req) {
  const ModelInfo& info = p.model().info();
  const BasinOptions o = req.validate(p);
  const BasinPlan plan = req.plan(p, o);
  BasinResult r;
  {
    py::gil_scoped_release release;
    r = run(plan);
  }
  // The CLI's summary (one process), with the arrays beside it.
  py::dict d = to_python(basin_summary(p, req, plan, r, 1, {})).cast<py::dict>();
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

py::dict map_py(const Parameters& p, const MapRequest& req) {
  const MapPlan plan = req.plan(p, req.validate(p));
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
  d["summary"] = to_python(map_summary(p, req, plan, r, 1, {}));
  return d;
}

// basin's `box` as the CLI's --box texts: {state: (lo, hi)} -> "state:lo:hi" (shortest
// round-trip numbers, so the values are exact).
void box_arg(BasinRequest& r, py::handle v, const Parameters&) {
  r.box.clear();
  if (v.is_none()) return;
  if (!py::isinstance<py::dict>(v))
    throw py::type_error(fmt::format("basin(): box must be a dict {{state: (lo, hi)}}, not {}", type_name(v)));
  for (const auto& [k, lohi] : v.cast<py::dict>()) {
    std::pair<double, double> range;
    try {
      range = lohi.cast<std::pair<double, double>>();
    } catch (const py::cast_error&) {
      throw py::type_error(fmt::format("basin(): box[{}] must be a pair (lo, hi) of numbers, not {}",
                                       py::repr(k).cast<std::string>(), type_name(lohi)));
    }
    r.box.push_back(py::str(k).cast<std::string>() + ":" + format_double(range.first) + ":" +
                    format_double(range.second));
  }
}

// basin's `initial_states`: an array of shape (samples, states), one initial state per row.
void initial_states_arg(BasinRequest& r, py::handle v, const Parameters&) {
  r.initial_states.clear();
  if (v.is_none()) return;
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a || a.ndim() != 2)
    throw py::type_error(fmt::format("basin(): initial_states must be a 2-D array (samples, states), not {}",
                                     type_name(v)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    Eigen::VectorXd w(a.shape(1));
    for (py::ssize_t j = 0; j < a.shape(1); ++j) w[j] = a.at(i, j);
    r.initial_states.push_back(w);
  }
}

void setup(py::module_& m) {
  def_request<BasinRequest>(
      m, "basin", "basin",
      "Basin stability (the CLI's `stickslip basin`): `samples` initial states uniform in `box` "
      "({state: (lo, hi)}; other states at the model's initial state) or the rows of "
      "`initial_states`, each integrated to its attractor; optionally at n values of `param` from "
      "`start` to `stop`. Returns the --json summary as a dict ({'points': [{'param_value', "
      "'samples', 'undecided', 'attractors': [{'label', 'kind', 'fraction', 'standard_error', "
      "'count', 'period', 'amplitude'}]}], ...}) plus arrays: 'initial_states' (samples, n), and "
      "per (value, sample) 'label', 'kind' (0 equilibrium, 1 cycle, 2 undecided), 'period', "
      "'amplitude', 'stick_fraction', 'min_vr'. threads=0: all cores. Raises InputError "
      "(ValueError), naming the argument.",
      &basin_py, {{"box", &box_arg}, {"initial_states", &initial_states_arg}});
  def_request<MapRequest>(
      m, "map", "map",
      "Attractor map (the CLI's `stickslip map`): the attractor at each cell of the grid of x and y, "
      "from the model's initial state (or `initial`, {state: value}), or with ``continue_=True`` from the "
      "previous cell's attractor along each row. Returns a dict: 'x', 'y' (the axes) and arrays of "
      "shape (ny, nx): 'kind' (0 equilibrium, 1 cycle, 2 undecided), 'amplitude', 'period', "
      "'min_vr', 'stick_fraction', 'linear_label' (the chart's, 0: linearly stable). Raises "
      "InputError (ValueError), naming the argument.",
      &map_py, {{"initial", [](MapRequest& r, py::handle v, const Parameters& p) {
                   r.initial = initial_texts(py::reinterpret_borrow<py::object>(v), p.model().info());
                 }}});
}

STICKSLIP_PY_BINDING(60, setup);

}  // namespace
}  // namespace stickslip::python
