// stickslip.chart(...) -> Chart and stickslip.region_map(...) -> ndarray: the stability chart of a
// model in a plane of two parameters (bifurcation/chart.hpp; paper Fig. 4). The CLI's `stickslip
// chart` (region_map is its --no-boundaries fast path, without the result object).
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/chart.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Chart {
  Parameters params;
  StabilityChart chart;
  std::vector<double> xs, ys;
};

/// One boundary branch; keeps its chart alive so that `points` can be a view into it.
struct Boundary {
  std::shared_ptr<const Chart> owner;
  std::size_t index = 0;
  const BoundaryBranch& branch() const { return owner->chart.boundaries[index]; }
};

void setup(py::module_& m) {
  py::class_<Boundary>(m, "Boundary", "One traced boundary branch of a stability chart.")
      .def_property_readonly("kind", [](const Boundary& b) { return to_string(b.branch().kind); },
                             "'hopf' (Delta_(n-1) = 0 with a pair +-i omega, the others stable), "
                             "'neutral_saddle' (Delta_(n-1) = 0 otherwise: no stability boundary) "
                             "or 'zero_eigenvalue' (a_n = 0)")
      .def_property_readonly("closed", [](const Boundary& b) { return b.branch().closed; },
                             "the branch is a closed curve inside the window")
      .def_property_readonly("end_status", [](const Boundary& b) { return to_string(b.branch().ends); },
                             "why the tracing stopped at each end: 'edge', 'closed', 'max_points', "
                             "'step size collapse', 'bad seed' or 'split at a change of Liu's side "
                             "conditions' ('edge/max_points' when the two ends differ)")
      .def_property_readonly("points", [](py::object self) {
        const auto& b = self.cast<const Boundary&>();
        const auto& pts = b.branch().points;
        return readonly_view(self, {static_cast<py::ssize_t>(pts.size()), 2},
                             pts.empty() ? nullptr : pts.front().data());
      }, "(x, y) in parameter units, shape (N, 2)")
      .def_property_readonly("first_lyapunov", [](py::object self) {
        return vec_view(self, self.cast<const Boundary&>().branch().first_lyapunov);
      }, "Hopf branches: l1 at each point, shape (N,) (NaN where not computable); empty otherwise")
      .def_property_readonly("criticality", [](const Boundary& b) {
        py::list out;
        const auto& br = b.branch();
        for (std::size_t k = 0; k < br.criticality.size() && k < br.first_lyapunov.size(); ++k)
          out.append(std::isfinite(br.first_lyapunov[k]) ? py::object(py::str(to_string(br.criticality[k])))
                                                          : py::object(py::none()));
        return out;
      }, "Hopf branches: 'supercritical', 'subcritical', 'degenerate' or None per point")
      .def("__len__", [](const Boundary& b) { return b.branch().points.size(); })
      .def("__repr__", [](const Boundary& b) {
        const auto& br = b.branch();
        if (br.points.empty()) return fmt::format("<Boundary {}: empty, {}>", to_string(br.kind), to_string(br.ends));
        return fmt::format("<Boundary {}: {} points from ({:.6g}, {:.6g}) to ({:.6g}, {:.6g}), {}>",
                           to_string(br.kind), br.points.size(), br.points.front()[0],
                           br.points.front()[1], br.points.back()[0], br.points.back()[1],
                           to_string(br.ends));
      });

  py::class_<Chart, std::shared_ptr<Chart>>(
      m, "Chart", "Stability chart: region labels on a grid and the traced boundary branches.")
      .def_readonly("params", &Chart::params,
                    "the base Parameters (x_param and y_param take the grid's values)")
      .def_property_readonly("model", [](const Chart& c) { return c.params.model(); },
                             "the Model charted (params.model)")
      .def_property_readonly("x_param", [](const Chart& c) { return canonical_name(c.params, c.chart.x.param); },
                             "the name of the x parameter (canonical, also when given by an alias)")
      .def_property_readonly("y_param", [](const Chart& c) { return canonical_name(c.params, c.chart.y.param); },
                             "the name of the y parameter (canonical)")
      .def_property_readonly("x", [](py::object self) {
        const auto& c = self.cast<const Chart&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.xs.size())}, c.xs.data());
      }, "x samples, shape (nx,)")
      .def_property_readonly("y", [](py::object self) {
        const auto& c = self.cast<const Chart&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.ys.size())}, c.ys.data());
      }, "y samples, shape (ny,)")
      .def_property_readonly("labels", [](py::object self) {
        const auto& c = self.cast<const Chart&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.chart.y.n),
                                    static_cast<py::ssize_t>(c.chart.x.n)}, c.chart.labels.data());
      }, "int8 region labels, shape (ny, nx): labels[j, i] at (x[i], y[j]); 0 = stable, "
         "1 + i = condition i fails (label_name), -1 = no equilibrium or not finite")
      .def_property_readonly("boundaries", [](const std::shared_ptr<Chart>& c) {
        std::vector<Boundary> out;
        for (std::size_t i = 0; i < c->chart.boundaries.size(); ++i) out.push_back({c, i});
        return out;
      }, "the traced boundary branches, a list of Boundary")
      .def_property_readonly("evaluations", [](const Chart& c) { return c.chart.stats.evaluations; },
                             "of the boundary functions: region map, seed grid and tracing")
      .def_property_readonly("stats", [](const Chart& c) { return to_python(to_json(c.chart.stats)); },
                             "counters: dict {evaluations (as .evaluations), the tracing's newton_iterations, "
                             "steps, rejected}")
      .def_property_readonly("degree", [](const Chart& c) { return c.chart.degree; },
                             "n, the degree of the characteristic polynomial (for label_name)")
      .def_property_readonly("polynomial_trusted", [](const Chart& c) {
        return c.chart.polynomial_trusted;
      }, "the polynomial's roots matched the eigenvalues at the window's corners and centre")
      .def_property_readonly("special_points", [](const Chart& c) {
        return to_python(to_json(c.chart, c.params.set()).at("special_points"));
      }, "codimension-two points on the boundaries: dicts {type: 'bautin', x, y, omega, branch}")
      .def("label_name", [](const Chart& c, int label) { return label_name(label, c.chart.degree); },
           py::arg("label"), "The name of a region label of this chart.")
      .def("to_json", [](const Chart& c) {
        return to_python(chart_summary(c.params, c.chart, {}));
      }, "The CLI's `chart --json` summary as a dict.")
      .def("__repr__", [](const Chart& c) {
        std::size_t stable = 0;
        for (auto l : c.chart.labels) stable += l == 0;
        std::string t = fmt::format(
            "<stickslip.Chart: {} x {} grid of {} in [{}, {}]{} x {} in [{}, {}]{}, {} stable "
            "cells, {} boundary branch(es)",
            c.chart.x.n, c.chart.y.n, canonical_name(c.params, c.chart.x.param), format_double(c.chart.x.from),
            format_double(c.chart.x.to), c.chart.x.spacing == Spacing::logarithmic ? " (log)" : "",
            canonical_name(c.params, c.chart.y.param), format_double(c.chart.y.from), format_double(c.chart.y.to),
            c.chart.y.spacing == Spacing::logarithmic ? " (log)" : "", stable,
            c.chart.boundaries.size());
        for (const auto& b : c.chart.boundaries)
          t += fmt::format("\n  {}: {} points, {}", to_string(b.kind), b.points.size(), to_string(b.ends));
        return t + ">";
      });

  def_request<ChartRequest>(
      m, "chart", "chart",
      "Stability chart in the (x, y) plane (the CLI's `chart`, same defaults). threads = 0: all "
      "cores. boundaries = False: region map only (--no-boundaries). params None: the model's "
      "defaults; model: a Model or name to re-bind params to.",
      [](const Parameters& p, const ChartRequest& r) {
        const auto [xr, yr] = r.validate();
        auto c = std::make_shared<Chart>(Chart{p, {}, xr.samples(), yr.samples()});
        {
          py::gil_scoped_release nogil;
          c->chart = r.run(p);
        }
        return c;
      });

  // The chart's request without `boundaries`: its checks and messages (Python's spelling).
  m.def("region_map",
        [](const std::optional<Parameters>& params, const std::string& x, std::pair<double, double> x_range,
           const std::string& y, std::pair<double, double> y_range, std::size_t nx,
           std::size_t ny, bool log_x, bool log_y, std::size_t threads, const py::object& model) {
          const Parameters p = resolve_params(params, model);
          ChartRequest r;
          r.x = x;
          r.y = y;
          r.x_range = x_range;
          r.y_range = y_range;
          r.nx = nx;
          r.ny = ny;
          r.log_x = log_x;
          r.log_y = log_y;
          r.threads = threads;
          r.boundaries = false;
          std::vector<std::int8_t> labels;
          try {
            py::gil_scoped_release nogil;
            labels = r.run_region_map(p);
          } catch (const RequestError& e) {
            throw InputError(e.spelled(Spelling::python));
          }
          return owning_array(std::move(labels), {static_cast<py::ssize_t>(ny),
                                                  static_cast<py::ssize_t>(nx)});
        },
        py::arg("params") = py::none(), py::arg("x") = "sigma2",
        py::arg("x_range") = std::make_pair(0.0, 200.0), py::arg("y") = "vb",
        py::arg("y_range") = std::make_pair(1e-3, 3e-3), py::arg("nx") = 201, py::arg("ny") = 201,
        py::arg("log_x") = false, py::arg("log_y") = false, py::arg("threads") = 0,
        py::kw_only(), py::arg("model") = py::none(),
        "Region labels only, int8 array of shape (ny, nx) (the fast path of chart).");

  m.def("label_name", &label_name, py::arg("label"), py::arg("degree") = 3,
        "Name of a region label for a characteristic polynomial of degree n (the model's dim; "
        "Chart.degree): 'stable' or 'unstable: <condition> fails'.");
}

STICKSLIP_PY_BINDING(40, setup);

}  // namespace
}  // namespace stickslip::python
