// stickslip.sweep(params, param, start, stop, n, direction, ..., *, initial, model) -> Sweep:
// brute-force bifurcation diagram by simulation with continuation of attractors
// (integrate/sweep.hpp). The CLI's `stickslip sweep`.
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <optional>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/requests/sweep.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {

// bind_simulate.cpp: the `initial` argument as the CLI's --initial NAME=VALUE texts.
std::vector<std::string> initial_texts(const py::object& initial, const ModelInfo& model);

namespace {

struct Sweep {
  Parameters params;
  SweepOptions options;
  std::string direction, method;
  SweepResult result;
  SweepRequest request;
  // Per point (up points first, then down, as in the CLI's sweep.csv and JSON):
  std::vector<double> value, amplitude, period, min_vr;
  std::vector<std::int8_t> attractor, dir;  ///< 0 equilibrium, 1 cycle, 2 undecided; +1 / -1
  std::vector<std::uint8_t> failed;
};

void setup(py::module_& m) {
  py::class_<Sweep>(m, "Sweep",
                    "Attractor at each value of one parameter (up points first, then down). "
                    "Arrays are read-only views into this object.")
      .def_readonly("params", &Sweep::params, "the base Parameters (param takes the swept values)")
      .def_property_readonly("model", [](const Sweep& s) { return s.params.model(); },
                             "the Model swept (params.model)")
      .def_property_readonly("param", [](const Sweep& s) { return canonical_name(s.params, s.options.param); },
                             "the swept parameter's name (canonical, also when given by an alias)")
      .def_readonly("direction", &Sweep::direction, "'up', 'down' or 'both', as given")
      .def_property_readonly("value", [](py::object self) { return vec_view(self, self.cast<const Sweep&>().value); },
                             "parameter value of each point")
      .def_property_readonly("amplitude", [](py::object self) { return vec_view(self, self.cast<const Sweep&>().amplitude); },
                             "cycle amplitude [m] of the first state (0 for an equilibrium or "
                             "undecided point)")
      .def_property_readonly("period", [](py::object self) { return vec_view(self, self.cast<const Sweep&>().period); },
                             "cycle period [s] (NaN if not a cycle)")
      .def_property_readonly("min_vr", [](py::object self) { return vec_view(self, self.cast<const Sweep&>().min_vr); },
                             "min v_r over the cycle [m/s] (NaN if not a cycle)")
      .def_property_readonly("attractor", [](py::object self) { return vec_view(self, self.cast<const Sweep&>().attractor); },
                             "int8: 0 equilibrium, 1 cycle, 2 undecided")
      .def_property_readonly("up", [](py::object self) {
        return vec_view(self, self.cast<const Sweep&>().dir);
      }, "int8: +1 for a point of the sweep up, -1 down")
      .def_property_readonly("failed", [](py::object self) {
        const auto& s = self.cast<const Sweep&>();
        return readonly_view(self, {static_cast<py::ssize_t>(s.failed.size())},
                             reinterpret_cast<const bool*>(s.failed.data()));
      }, "bool: the integration of the point failed")
      .def_property_readonly("n_failed", [](const Sweep& s) {
        std::size_t k = 0;
        for (auto f : s.failed) k += f;
        return k;
      }, "the number of points whose integration failed")
      .def("__len__", [](const Sweep& s) { return s.value.size(); })
      .def("to_json", [](const Sweep& s) {
        return to_python(sweep_summary(s.params, s.request, s.options, s.result, {}));
      }, "The CLI's `sweep --json` summary as a dict.")
      .def("__repr__", [](const Sweep& s) {
        int c[3] = {0, 0, 0};
        for (auto a : s.attractor) ++c[static_cast<int>(a)];
        std::size_t nf = 0;
        for (auto f : s.failed) nf += f;
        return fmt::format("<stickslip.Sweep: {} from {} to {} ({}), {} points: {} cycle, {} "
                           "equilibrium, {} undecided, {} failed>",
                           canonical_name(s.params, s.options.param), format_double(s.options.from),
                           format_double(s.options.to), s.direction, s.value.size(), c[1], c[0],
                           c[2], nf);
      });

  static_assert(sizeof(bool) == sizeof(std::uint8_t));
  def_request<SweepRequest>(
      m, "sweep", "sweep",
      "The attractor at n values of `param` on [start, stop], each point starting from the "
      "previous attractor (the CLI's `sweep`, same defaults). x0, y0, z0 and initial (as for "
      "simulate) set the start of the first point. params None: the model's defaults; model: a "
      "Model or name to re-bind params to. Raises InputError (ValueError), naming the argument.",
      [](const Parameters& p, const SweepRequest& r) {
        Sweep s;
        s.params = p;
        s.direction = r.direction;
        s.method = r.method;
        s.request = r;
        s.options = r.validate(p);
        {
          py::gil_scoped_release nogil;
          s.result = r.run(p, s.options);
        }
        for (const auto* list : {&s.result.up, &s.result.down})
          for (const SweepPoint& pt : *list) {
            const bool cyc = pt.attractor == AttractorKind::cycle;
            s.value.push_back(pt.value);
            s.dir.push_back(pt.up ? 1 : -1);
            s.attractor.push_back(pt.attractor == AttractorKind::equilibrium ? 0 : (cyc ? 1 : 2));
            s.failed.push_back(pt.failed ? 1 : 0);
            s.amplitude.push_back(cyc ? pt.cycle.amplitude : 0.0);
            s.period.push_back(cyc ? pt.cycle.period : std::nan(""));
            s.min_vr.push_back(cyc ? pt.cycle.min_vr : std::nan(""));
          }
        return s;
      },
      {{"initial", [](SweepRequest& r, py::handle v, const Parameters& p) {
          r.initial = initial_texts(py::reinterpret_borrow<py::object>(v), p.model().info());
        }}});
}

STICKSLIP_PY_BINDING(60, setup);

}  // namespace
}  // namespace stickslip::python
