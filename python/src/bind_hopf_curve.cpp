// stickslip.hopf_curve(params, x, x_range, y, y_range, seed, ..., *, model) -> HopfCurve: the Hopf
// curve through a point of a plane of two parameters by pseudo-arclength continuation, with omega
// and the first Lyapunov coefficient along it and the Bautin points where l1 changes sign
// (bifurcation/hopf_curve.hpp, docs/lyapunov.md). The CLI's `stickslip hopf-curve`.
#include <cmath>
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/hopf_curve.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Curve {
  Parameters params;
  std::string x, y;  ///< as the caller spelled them (the CLI writes its --x, --y texts)
  ParamRange xr, yr;
  HopfCurve curve;
  HopfCurveRequest request;
};

/// The CLI's `hopf-curve --json` summary (apps/stickslip/cmd_hopf_curve.cpp).
nlohmann::json summary(const Curve& c) {
  return hopf_curve_summary(c.params, c.request, c.curve, {});
}

void setup(py::module_& m) {
  py::class_<Curve>(m, "HopfCurve",
                    "A Hopf curve in a plane of two parameters, with omega and l1 along it and the "
                    "Bautin points. Arrays are read-only views into this object.")
      .def_readonly("params", &Curve::params,
                    "the base Parameters (x_param and y_param vary along the curve)")
      .def_property_readonly("model", [](const Curve& c) { return c.params.model(); },
                             "the Model of the curve (params.model)")
      .def_property_readonly("x_param", [](const Curve& c) { return canonical_name(c.params, c.x); },
                             "the name of the x parameter (canonical, also when given by an alias)")
      .def_property_readonly("y_param", [](const Curve& c) { return canonical_name(c.params, c.y); },
                             "the name of the y parameter (canonical)")
      .def_property_readonly("points", [](py::object self) {
        const auto& p = self.cast<const Curve&>().curve.points;
        return readonly_view(self, {static_cast<py::ssize_t>(p.size()), 2},
                             p.empty() ? nullptr : p.front().data());
      }, "(x, y) along the curve in parameter units, shape (N, 2)")
      .def_property_readonly("omega", [](py::object self) {
        return vec_view(self, self.cast<const Curve&>().curve.omega);
      }, "frequency of the critical pair at each point [rad/s] (NaN: no complex pair)")
      .def_property_readonly("first_lyapunov", [](py::object self) {
        return vec_view(self, self.cast<const Curve&>().curve.first_lyapunov);
      }, "l1 at each point (NaN: not computable)")
      .def_property_readonly("criticality", [](const Curve& c) {
        py::list out;
        for (std::size_t k = 0; k < c.curve.criticality.size(); ++k)
          out.append(std::isfinite(c.curve.first_lyapunov[k])
                         ? py::object(py::str(to_string(c.curve.criticality[k])))
                         : py::object(py::none()));
        return out;
      }, "'supercritical', 'subcritical', 'degenerate' or None per point")
      .def_property_readonly("bautin", [](const Curve& c) {
        return to_python(summary(c).at("special_points"));
      }, "the Bautin points (l1 = 0): dicts {type: 'bautin', x, y, omega}")
      .def_property_readonly("closed", [](const Curve& c) { return c.curve.closed; },
                             "the curve came back to its start (a closed curve inside the window)")
      .def_property_readonly("end_status", [](const Curve& c) { return to_string(c.curve.ends); },
                             "why each end stopped: 'edge', 'closed', 'step size collapse', 'max_points' or 'bad seed' "
                             "('edge/max_points' when the two ends differ)")
      .def_property_readonly("steps", [](const Curve& c) { return c.curve.stats.steps; },
                             "accepted continuation steps (as stats['steps'])")
      .def_property_readonly("stats", [](const Curve& c) { return to_python(to_json(c.curve.stats)); },
                             "the tracing's counters: dict {evaluations, newton_iterations, steps, rejected}")
      .def("__len__", [](const Curve& c) { return c.curve.points.size(); })
      .def("to_json", [](const Curve& c) { return to_python(summary(c)); },
           "The CLI's `hopf-curve --json` summary as a dict.")
      .def("__repr__", [](const Curve& c) {
        std::string t = fmt::format("<stickslip.HopfCurve: {} points in ({}, {}), {}", c.curve.points.size(),
                                    c.x, c.y, to_string(c.curve.ends));
        for (const auto& b : c.curve.bautin)
          t += fmt::format("\n  bautin point: {} = {:.10g}, {} = {:.10g} (omega = {:.6g} rad/s)", c.x,
                           b.param[0], c.y, b.param[1], b.omega);
        return t + ">";
      });

  def_request<HopfCurveRequest>(
      m, "hopf-curve", "hopf_curve",
      "The Hopf curve through `seed` = (x, y) (a point on or near it, e.g. a Hopf point) in the "
      "window x_range x y_range (the CLI's `hopf-curve`, same defaults: the paper's S2). "
      "params None: the model's defaults; model: a Model or name to re-bind params to. Raises "
      "InputError (ValueError) for bad input.",
      [](const Parameters& p, const HopfCurveRequest& r) {
        Curve c;
        c.params = p;
        c.x = r.x;
        c.y = r.y;
        c.request = r;
        r.validate();
        {
          py::gil_scoped_release nogil;
          c.curve = r.run(p);
        }
        return c;
      });
}

STICKSLIP_PY_BINDING(35, setup);

}  // namespace
}  // namespace stickslip::python
