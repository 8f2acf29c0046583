// stickslip.simulate(params, x0, y0, z0, t_end, ...) -> Simulation: one trajectory (adaptive
// dop853 / dopri5 / rodas4 / rodas5p, landing on v_r = 0, integrate/integrator.hpp) and the attractor it settles on
// (integrate/attractor.hpp: return map on x = x_e). The CLI's `stickslip simulate`.
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "bindings.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/simulate_request.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/output.hpp"

namespace stickslip::python {
namespace {

struct Simulation {
  Parameters params;
  State<double> w0{};
  std::string method;
  double rtol = 0, stick_threshold = 0;
  int user_sections = 0;
  SimulationResult result;
};

const double* samples_base(const std::vector<Sample>& s, std::size_t field) {
  // An empty series still needs a valid pointer for its (0,) / (0, 3) views.
  static const double empty[4] = {0, 0, 0, 0};
  if (s.empty()) return empty;
  return field == 0 ? &s[0].t : s[0].w.data() + (field - 1);
}

py::array sample_view(py::object self, std::size_t field, bool matrix) {
  const auto& s = self.cast<const Simulation&>().result.integration.samples;
  const auto n = static_cast<py::ssize_t>(s.size());
  const auto stride = static_cast<py::ssize_t>(sizeof(Sample));
  if (matrix)
    return readonly_view(self, {n, 3}, samples_base(s, 1),
                         {stride, static_cast<py::ssize_t>(sizeof(double))});
  return readonly_view(self, {n}, samples_base(s, field), {stride});
}

void setup(py::module_& m) {
  py::class_<CycleMeasures>(m, "CycleMeasures", "Measures of a converged cycle over one period.")
      .def_readonly("period", &CycleMeasures::period, "[s]")
      .def_readonly("amplitude", &CycleMeasures::amplitude, "(x_max - x_min) / 2 [m]")
      .def_readonly("x_min", &CycleMeasures::x_min)
      .def_readonly("x_max", &CycleMeasures::x_max)
      .def_readonly("y_min", &CycleMeasures::y_min)
      .def_readonly("y_max", &CycleMeasures::y_max)
      .def_readonly("z_min", &CycleMeasures::z_min)
      .def_readonly("z_max", &CycleMeasures::z_max)
      .def_readonly("min_vr", &CycleMeasures::min_vr, "min v_r over the period [m/s]")
      .def_readonly("stick_fraction", &CycleMeasures::stick_fraction)
      .def_readonly("switchings", &CycleMeasures::switchings, "v_r = 0 crossings per period")
      .def_readonly("multiplicity", &CycleMeasures::multiplicity)
      .def_readonly("return_gap", &CycleMeasures::return_gap)
      .def("to_json", [](const CycleMeasures& c) { return to_python(cycle_json(c)); })
      .def("__repr__", [](const CycleMeasures& c) {
        return fmt::format("CycleMeasures(period={:.6g} s, amplitude={:.6g} m, min_vr={:.6g} m/s, "
                           "stick_fraction={:.6g}, switchings={})",
                           c.period, c.amplitude, c.min_vr, c.stick_fraction, c.switchings);
      });

  py::class_<Simulation>(m, "Simulation",
                         "One trajectory and its attractor. t, state, x, y, z are read-only "
                         "strided views of the samples (no copy).")
      .def_readonly("params", &Simulation::params)
      .def_property_readonly("t", [](py::object self) { return sample_view(self, 0, false); },
                             "sample times [s], shape (N,)")
      .def_property_readonly("state", [](py::object self) { return sample_view(self, 1, true); },
                             "samples (x [m], y [m/s], z [m]), shape (N, 3)")
      .def_property_readonly("x", [](py::object self) { return sample_view(self, 1, false); })
      .def_property_readonly("y", [](py::object self) { return sample_view(self, 2, false); })
      .def_property_readonly("z", [](py::object self) { return sample_view(self, 3, false); })
      .def_property_readonly("initial_state", [](py::object self) {
        return readonly_view(self, {3}, self.cast<const Simulation&>().w0.data());
      })
      .def_property_readonly("final_state", [](py::object self) {
        return readonly_view(self, {3}, self.cast<const Simulation&>().result.integration.w.data());
      })
      .def_property_readonly("t_final", [](const Simulation& s) { return s.result.integration.t; })
      .def_property_readonly("equilibrium", [](py::object self) {
        return readonly_view(self, {3}, self.cast<const Simulation&>().result.equilibrium.data());
      }, "the sliding equilibrium (MODEL.md Eq. 4, 5)")
      .def_property_readonly("equilibrium_distance",
                             [](const Simulation& s) { return s.result.equilibrium_distance; })
      .def_property_readonly("status", [](const Simulation& s) {
        return std::string(status_name(s.result.integration.status));
      }, "integration status: success, stopped, ... (numerical trouble is a status)")
      .def_property_readonly("attractor", [](const Simulation& s) {
        return std::string(attractor_name(s.result.attractor));
      }, "equilibrium, cycle or undecided")
      .def_property_readonly("message", [](const Simulation& s) { return s.result.message; })
      .def_property_readonly("decided_at", [](const Simulation& s) { return s.result.decided_at; })
      .def_property_readonly("returns", [](const Simulation& s) { return s.result.returns; })
      .def_property_readonly("cycle", [](const Simulation& s) -> py::object {
        if (s.result.attractor != AttractorKind::cycle) return py::none();
        return py::cast(s.result.cycle);
      }, "CycleMeasures of the converged cycle, None unless attractor == 'cycle'")
      .def_property_readonly("stats", [](const Simulation& s) {
        return to_python(stats_json(s.result.integration.stats));
      }, "step, evaluation and event counters (dict)")
      .def_property_readonly("last_method", [](const Simulation& s) {
        return std::string(method_name(s.result.integration.last_method));
      })
      .def_property_readonly("stick_threshold", [](const Simulation& s) { return s.stick_threshold; })
      .def_property_readonly("events", [](const Simulation& s) {
        // The rows of the CLI's events.csv, as arrays (copies: events are few).
        const auto& ev = s.result.integration.events;
        std::vector<double> t, state;
        std::vector<std::int8_t> kind, dir;
        std::vector<std::int32_t> section;
        for (const Event& e : ev) {
          t.push_back(e.t);
          kind.push_back(static_cast<std::int8_t>(event_kind(e, s.user_sections)));
          section.push_back(e.kind == EventKind::section && e.index < s.user_sections ? e.index : -1);
          dir.push_back(static_cast<std::int8_t>(e.direction));
          state.insert(state.end(), e.w.begin(), e.w.end());
        }
        const auto n = static_cast<py::ssize_t>(ev.size());
        py::dict d;
        d["t"] = owning_array(std::move(t), {n});
        d["kind"] = owning_array(std::move(kind), {n});
        d["section"] = owning_array(std::move(section), {n});
        d["direction"] = owning_array(std::move(dir), {n});
        d["state"] = owning_array(std::move(state), {n, 3});
        return d;
      }, "events.csv as arrays: t [s], kind (0 v_r = 0 crossing, 1 return to x = x_e, 2 user "
         "section), section (index in `sections`, else -1), direction (+1 / -1), state (n, 3)")
      .def_property_readonly("truncated", [](const Simulation& s) {
        return s.result.integration.samples_truncated;
      })
      .def("__len__", [](const Simulation& s) { return s.result.integration.samples.size(); })
      .def("to_json", [](const Simulation& s) {
        nlohmann::json j = simulation_json(s.result, s.w0, s.method, s.rtol, s.stick_threshold);
        j["parameters"] = parameters_json(s.params);
        j["metadata"] = python_metadata("simulate", s.params);
        return to_python(j);
      }, "The CLI's `simulate --json` summary as a dict.")
      .def("__repr__", [](const Simulation& s) {
        const auto& ir = s.result.integration;
        std::string t = fmt::format("<stickslip.Simulation: status {} at t = {:.6g} s, attractor {} "
                                    "({}), {} samples, {} steps",
                                    status_name(ir.status), ir.t, attractor_name(s.result.attractor),
                                    s.result.message, ir.samples.size(), ir.stats.steps);
        if (s.result.attractor == AttractorKind::cycle)
          t += fmt::format("\n  cycle: period {:.6g} s, amplitude {:.6g} m, min v_r {:.6g} m/s",
                           s.result.cycle.period, s.result.cycle.amplitude, s.result.cycle.min_vr);
        return t + ">";
      });

  m.def("simulate",
        [](const Parameters& p, std::optional<double> x0, std::optional<double> y0,
           std::optional<double> z0, double t_end, double rtol, const std::string& method,
           double output_step, std::size_t max_rows, double cycle_tol,
           std::optional<double> stick_threshold, double transient, bool stop_when_converged,
           long long max_steps, std::vector<std::string> sections) {
          // The CLI's request and checks (integrate/simulate_request.hpp), same messages.
          SimulateRequest r;
          r.x0 = x0;
          r.y0 = y0;
          r.z0 = z0;
          r.t_end = t_end;
          r.rtol = rtol;
          r.method = method;
          r.output_step = output_step;
          r.max_rows = max_rows;
          r.cycle_tol = cycle_tol;
          r.stick_threshold = stick_threshold.value_or(std::nan(""));
          r.transient = transient;
          r.stop_when_converged = stop_when_converged;
          r.max_steps = max_steps;
          r.sections = std::move(sections);
          const SimulateSetup setup = prepare_simulation(p, r);
          Simulation s{p, setup.w0, method, rtol, setup.stick_threshold, setup.user_sections, {}};
          {
            py::gil_scoped_release nogil;
            s.result = simulate(p, setup.w0, 0.0, setup.t_end, setup.integrate, setup.attractor);
          }
          return s;
        },
        py::arg("params") = Parameters(), py::arg("x0") = py::none(), py::arg("y0") = py::none(),
        py::arg("z0") = py::none(), py::arg("t_end") = 100.0, py::arg("rtol") = 1e-8,
        py::arg("method") = "auto", py::arg("output_step") = 0.0,
        py::arg("max_rows") = std::size_t{1'000'000}, py::arg("cycle_tol") = 1e-6,
        py::arg("stick_threshold") = py::none(), py::arg("transient") = 0.0,
        py::arg("stop_when_converged") = false, py::arg("max_steps") = 50'000'000LL,
        py::arg("sections") = std::vector<std::string>{},
        "One trajectory from (x0, y0, z0) (default: the paper's initial state) to t_end and its "
        "attractor (the CLI's `simulate`, same defaults). sections: user Poincare sections as the "
        "CLI's --section texts, e.g. ['x:0.012:+1']; their crossings are in `events`. Raises "
        "InputError (ValueError) for bad input.");
}

STICKSLIP_PY_BINDING(50, setup);

}  // namespace
}  // namespace stickslip::python
