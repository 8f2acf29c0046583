// stickslip.cycle_curve(params, type, x, x_range, y, y_range, seed, ..., *, model) -> CycleCurve:
// the curve of folds of cycles (grazing, period doublings, tori) in a plane of two parameters,
// with its Bautin ends and cusps of cycles (bifurcation/cycle_curve.hpp, docs/periodic.md). The
// CLI's `stickslip cycle-curve`.
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"
#include "stickslip/requests/cycle_curve.hpp"

namespace stickslip::python {
namespace {

struct Curve {
  Parameters params;
  CycleCurve curve;
  CycleCurveRequest request;
  std::vector<double> xs, ys, period, amplitude, min_vr;
};

/// The CLI's `cycle-curve --json` summary (apps/stickslip/cmd_cycle_curve.cpp).
nlohmann::json summary(const Curve& c) { return cycle_curve_summary(c.params, c.request, c.curve, {}); }

void setup(py::module_& m) {
  py::class_<Curve>(m, "CycleCurve",
                    "A curve of special points of cycles (fold, grazing, period doubling, torus) in a plane of "
                    "two parameters, with its codimension-two points. Arrays are read-only views into this object.")
      .def_readonly("params", &Curve::params,
                    "the base Parameters (x_param and y_param vary along the curve)")
      .def_property_readonly("type", [](const Curve& c) { return std::string(to_string(c.curve.type)); },
                             "the special points followed: 'fold', 'period_doubling', 'torus' or 'grazing'")
      .def_property_readonly("x_param", [](const Curve& c) { return canonical_name(c.params, c.request.x); },
                             "the name of the x parameter (canonical, also when given by an alias)")
      .def_property_readonly("y_param", [](const Curve& c) { return canonical_name(c.params, c.request.y); },
                             "the name of the y parameter (canonical)")
      .def_property_readonly("x", [](py::object self) { return vec_view(self, self.cast<const Curve&>().xs); },
                             "x along the curve [x's unit], in order")
      .def_property_readonly("y", [](py::object self) { return vec_view(self, self.cast<const Curve&>().ys); },
                             "y along the curve [y's unit]")
      .def_property_readonly("period", [](py::object self) { return vec_view(self, self.cast<const Curve&>().period); },
                             "the special point's cycle period at each point [s]")
      .def_property_readonly("amplitude",
                             [](py::object self) { return vec_view(self, self.cast<const Curve&>().amplitude); },
                             "its amplitude (half the range of state 0) [m]")
      .def_property_readonly("min_vr", [](py::object self) { return vec_view(self, self.cast<const Curve&>().min_vr); },
                             "its smallest relative velocity [m/s] (0 on a grazing curve)")
      .def_property_readonly("special_points", [](const Curve& c) {
        return to_python(summary(c).at("curves").at(0).at("special_points"));
      }, "dicts {type: 'bautin' | 'cusp' | 'fold_grazing' | 'resonance_1_q', x, y, after, spread}")
      .def_property_readonly("end_status", [](const Curve& c) { return c.curve.end_backward + "/" + c.curve.end_forward; },
                             "why each end stopped (decreasing y / increasing y): 'edge', 'hopf' (a Bautin end), "
                             "'step size collapse' or 'max_points'")
      .def("__len__", [](const Curve& c) { return c.curve.points.size(); })
      .def("to_json", [](const Curve& c) { return to_python(summary(c)); },
           "The CLI's `cycle-curve --json` summary as a dict.")
      .def("__repr__", [](const Curve& c) {
        std::string t = fmt::format("<stickslip.CycleCurve: {} curve, {} points in ({}, {}), ends {}/{}",
                                    to_string(c.curve.type), c.curve.points.size(), c.request.x, c.request.y,
                                    c.curve.end_backward, c.curve.end_forward);
        for (const auto& s : c.curve.special)
          t += fmt::format("\n  {}: {} = {:.10g}, {} = {:.10g}", s.type, c.request.x, s.x, c.request.y, s.y);
        return t + ">";
      });

  def_request<CycleCurveRequest>(
      m, "cycle-curve", "cycle_curve",
      "The curve of `type` ('fold', 'grazing', 'period-doubling', 'torus') through the special point of "
      "the one-parameter branch in x at y = seed[1] nearest seed[0], in the window x_range x y_range "
      "(the CLI's `cycle-curve`, same defaults: the paper's fold of cycles). params None: the model's "
      "defaults; model: a Model or name to re-bind params to. Raises InputError (ValueError) for bad input.",
      [](const Parameters& p, const CycleCurveRequest& r) {
        Curve c;
        c.params = p;
        c.request = r;
        const CycleCurveOptions o = r.validate();
        {
          py::gil_scoped_release nogil;
          c.curve = r.run(p, o);
        }
        for (const CycleCurvePoint& q : c.curve.points) {
          c.xs.push_back(q.x);
          c.ys.push_back(q.y);
          c.period.push_back(q.period);
          c.amplitude.push_back(q.amplitude);
          c.min_vr.push_back(q.min_vr);
        }
        return c;
      });
}

STICKSLIP_PY_BINDING(36, setup);

}  // namespace
}  // namespace stickslip::python
