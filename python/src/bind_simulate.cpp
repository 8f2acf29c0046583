// stickslip.simulate(params, x0, y0, z0, t_end, ..., *, initial, model) -> Simulation: one
// trajectory of a model (adaptive dop853 / dopri5 / rodas4 / rodas5p, landing on every switching
// surface, integrate/integrator.hpp) and the attractor it settles on (integrate/attractor.hpp:
// return map on x = x_e, x the model's first state). The CLI's `stickslip simulate`.
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {

// Shared with bind_sweep.cpp: the `initial` argument as the CLI's --initial NAME=VALUE texts.
std::vector<std::string> initial_texts(const py::object& initial, const ModelInfo& model) {
  std::vector<std::string> out;
  if (initial.is_none()) return out;
  if (py::isinstance<py::dict>(initial)) {  // {"x_2": 0.02}
    for (const auto& [k, v] : initial.cast<py::dict>())
      out.push_back(py::str(k).cast<std::string>() + "=" + format_double(v.cast<double>()));
    return out;
  }
  if (py::isinstance<py::str>(initial))
    throw py::type_error("initial must be a dict {state: value}, a list of 'NAME=VALUE' texts or "
                         "a full state (a sequence of numbers), not a str");
  const auto seq = initial.cast<py::sequence>();
  bool texts = seq.size() > 0;
  for (const auto& item : seq) texts = texts && py::isinstance<py::str>(item);
  if (texts) return seq.cast<std::vector<std::string>>();  // the CLI's --initial texts
  // A full state vector (e.g. the final_state of another simulation).
  const auto w = seq.cast<std::vector<double>>();
  if (static_cast<int>(w.size()) != model.dim())
    throw InputError(fmt::format("initial state has {} components (allowed: {}, the states of {})",
                                 w.size(), model.dim(), model.name));
  for (std::size_t i = 0; i < w.size(); ++i)
    out.push_back(model.states[i].name + "=" + format_double(w[i]));
  return out;
}

namespace {

/// The measures of a converged cycle, with the model that names its states.
struct Cycle {
  CycleMeasures measures;
  Model model;
};

struct Simulation {
  Parameters params;
  Eigen::VectorXd w0;
  std::string method;
  double rtol = 0, stick_threshold = 0;
  int user_sections = 0;
  SimulationResult result;
  SimulateRequest request;  ///< and its setup, for the summary
  SimulateSetup setup;
};

const SampleTable& samples(const Simulation& s) { return s.result.integration.samples; }

/// The samples (N, dim), row-major: a contiguous view.
py::array state_view(py::object self) {
  const auto& st = samples(self.cast<const Simulation&>());
  return readonly_view(self, {static_cast<py::ssize_t>(st.size()), st.dim}, st.w.data());
}

/// Column i of the samples (N,): a strided view.
py::array column_view(py::object self, int i) {
  const auto& st = samples(self.cast<const Simulation&>());
  return readonly_view(self, {static_cast<py::ssize_t>(st.size())},
                       st.w.empty() ? nullptr : st.w.data() + i,
                       {static_cast<py::ssize_t>(st.dim * sizeof(double))});
}


/// v_r (which = 0) or the friction force (1) of every contact at every sample, (N, contacts),
/// as the CLI's timeseries.csv columns (a stuck set-valued contact's force: its required force).
py::array contact_series(const Simulation& s, int which) {
  const auto& st = samples(s);
  const Model& model = s.params.model();
  const int nc = contact_count(model.info());
  std::vector<double> out(st.size() * static_cast<std::size_t>(nc));
  {
    py::gil_scoped_release nogil;
    Eigen::MatrixXd vr, force;
    model.impl().sample_contacts(s.params, st, vr, force);
    const Eigen::MatrixXd& v = which == 0 ? vr : force;
    for (std::size_t k = 0; k < st.size(); ++k)
      for (int c = 0; c < nc; ++c) out[k * std::size_t(nc) + std::size_t(c)] = v(Eigen::Index(k), c);
  }
  return owning_array(std::move(out), {static_cast<py::ssize_t>(st.size()), nc});
}

void setup(py::module_& m) {
  py::class_<Cycle>(m, "CycleMeasures", "Measures of a converged cycle over one period.")
      .def_property_readonly("period", [](const Cycle& c) { return c.measures.period; }, "[s]")
      .def_property_readonly("amplitude", [](const Cycle& c) { return c.measures.amplitude; },
                             "(x_max - x_min) / 2 of the first state [m]")
      .def_property_readonly("state_min", [](py::object self) {
        return vec_view(self, self.cast<const Cycle&>().measures.state_min);
      }, "the minimum of each state over the period, shape (dim,)")
      .def_property_readonly("state_max", [](py::object self) {
        return vec_view(self, self.cast<const Cycle&>().measures.state_max);
      }, "the maximum of each state over the period, shape (dim,)")
      .def_property_readonly("min_vr", [](const Cycle& c) { return c.measures.min_vr; },
                             "min v_r of any contact over the period [m/s]")
      .def_property_readonly("stick_fraction", [](const Cycle& c) { return c.measures.stick_fraction; },
                             "fraction of the period during which some contact sticks (abs(v_r) < "
                             "stick_threshold)")
      .def_property_readonly("switchings", [](const Cycle& c) { return c.measures.switchings; },
                             "v_r = 0 crossings per period (all contacts)")
      .def_property_readonly("multiplicity", [](const Cycle& c) { return c.measures.multiplicity; },
                             "section returns per period (m of a period-m cycle; a forced model: "
                             "forcing periods per period)")
      .def_property_readonly("return_gap", [](const Cycle& c) { return c.measures.return_gap; },
                             "how closely the last return agrees with the one a period before, "
                             "max over states of abs(difference) / physical scale, at convergence")
      // <state>_min, <state>_max by the model's state names (x_min .. z_max for the belt).
      .def("__getattr__", [](const Cycle& c, const std::string& name) -> double {
        const ModelInfo& info = c.model.info();
        for (std::size_t i = 0; i < info.states.size(); ++i) {
          if (name == info.states[i].name + "_min") return c.measures.state_min[Eigen::Index(i)];
          if (name == info.states[i].name + "_max") return c.measures.state_max[Eigen::Index(i)];
        }
        throw py::attribute_error(fmt::format("'CycleMeasures' object has no attribute '{}'", name));
      })
      .def("to_json", [](const Cycle& c) { return to_python(cycle_json(c.measures, c.model.info())); },
           "The `cycle` block of the CLI's `simulate --json` summary as a dict.")
      .def("__repr__", [](const Cycle& c) {
        const auto& x = c.measures;
        return fmt::format("CycleMeasures(period={:.6g} s, amplitude={:.6g} m, min_vr={:.6g} m/s, "
                           "stick_fraction={:.6g}, switchings={})",
                           x.period, x.amplitude, x.min_vr, x.stick_fraction, x.switchings);
      });

  py::class_<Simulation>(m, "Simulation",
                         "One trajectory and its attractor. t, state and each state by name (x, "
                         "y, z for the belt) are read-only views of the samples (no copy).")
      .def_readonly("params", &Simulation::params, "the Parameters simulated")
      .def_property_readonly("model", [](const Simulation& s) { return s.params.model(); },
                             "the Model simulated (params.model)")
      .def_property_readonly("state_names", [](const Simulation& s) {
        return state_names(s.params.model().info());
      }, "the model's state names, the columns of `state`")
      .def_property_readonly("t", [](py::object self) {
        return vec_view(self, samples(self.cast<const Simulation&>()).t);
      }, "sample times [s], shape (N,)")
      .def_property_readonly("state", &state_view,
                             "samples, shape (N, dim), columns in the order of state_names (belt: "
                             "x [m], y [m/s], z [m])")
      .def_property_readonly("states", &state_view, "the same as `state`")
      .def("__getattr__", [](py::object self, const std::string& name) {
        const auto& s = self.cast<const Simulation&>();
        const ModelInfo& info = s.params.model().info();
        for (std::size_t i = 0; i < info.states.size(); ++i)
          if (info.states[i].name == name) return column_view(self, static_cast<int>(i));
        throw py::attribute_error(fmt::format("'Simulation' object has no attribute '{}'", name));
      }, "each state by name (sim.x, sim.y_2), shape (N,): a strided view of the samples")
      .def("__getitem__", [](py::object self, const std::string& name) {
        const auto& s = self.cast<const Simulation&>();
        const ModelInfo& info = s.params.model().info();
        for (std::size_t i = 0; i < info.states.size(); ++i)
          if (info.states[i].name == name) return column_view(self, static_cast<int>(i));
        std::string names;
        for (const auto& st : info.states) names += (names.empty() ? "" : ", ") + st.name;
        throw py::key_error(fmt::format("model {} has no state '{}' (its states: {})", info.name,
                                        name, names));
      }, "sim['x_2']: one state by name, shape (N,) (a strided view)")
      .def_property_readonly("v_r", [](const Simulation& s) { return contact_series(s, 0); },
                             "relative velocity of each contact at each sample [m/s], shape (N, "
                             "contacts) (a new array; the CLI's v_r columns)")
      .def_property_readonly("friction_force", [](const Simulation& s) { return contact_series(s, 1); },
                             "friction force of each contact at each sample [N], shape (N, "
                             "contacts) (a new array)")
      .def_property_readonly("stick", [](const Simulation& s) {
        const py::array_t<double> vr = contact_series(s, 0);
        const auto v = vr.unchecked<2>();
        const SampleTable& st = samples(s);
        std::vector<std::uint8_t> out(static_cast<std::size_t>(v.shape(0)));
        for (py::ssize_t k = 0; k < v.shape(0); ++k) {
          const ContactMode* modes = st.modes_at(std::size_t(k));
          for (py::ssize_t c = 0; c < v.shape(1); ++c)
            if (modes ? modes[c] == ContactMode::stick : std::abs(v(k, c)) < s.stick_threshold)
              out[std::size_t(k)] = 1;
        }
        const auto n = static_cast<py::ssize_t>(out.size());
        return owning_array(std::move(out), {n}).attr("view")("bool");
      }, "bool, shape (N,): some contact sticks: its mode (set-valued contacts, friction=coulomb), "
         "else abs(v_r) < stick_threshold (the CLI's stick column)")
      .def_property_readonly("modes", [](const Simulation& s) -> py::object {
        const SampleTable& st = samples(s);
        if (st.modes.empty()) return py::none();
        std::vector<std::int8_t> out(st.modes.size());
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::int8_t>(st.modes[i]);
        return owning_array(std::move(out), {static_cast<py::ssize_t>(st.size()), st.contacts});
      }, "set-valued contacts (friction=coulomb): each contact's mode at each sample, int8 shape "
         "(N, contacts), -1 slip-, 0 stick, +1 slip+; None for other models")
      .def_property_readonly("transitions", [](const Simulation& s) {
        // transitions.csv as arrays.
        const auto& tr = s.result.integration.transitions;
        std::vector<double> t;
        std::vector<std::int32_t> contact;
        std::vector<std::int8_t> from, to;
        for (const ModeTransition& mt : tr) {
          t.push_back(mt.t);
          contact.push_back(mt.contact + 1);
          from.push_back(static_cast<std::int8_t>(mt.from));
          to.push_back(static_cast<std::int8_t>(mt.to));
        }
        const auto n = static_cast<py::ssize_t>(tr.size());
        py::dict d;
        d["t"] = owning_array(std::move(t), {n});
        d["contact"] = owning_array(std::move(contact), {n});
        d["from"] = owning_array(std::move(from), {n});
        d["to"] = owning_array(std::move(to), {n});
        return d;
      }, "set-valued contacts: every change of a contact's mode (the CLI's transitions.csv): t "
         "[s], contact (1-based), from, to (-1 slip-, 0 stick, +1 slip+); empty for other models")
      .def_property_readonly("initial_state", [](py::object self) {
        return vec_view(self, self.cast<const Simulation&>().w0);
      }, "the state the simulation started from, shape (dim,)")
      .def_property_readonly("final_state", [](py::object self) {
        return vec_view(self, self.cast<const Simulation&>().result.integration.w);
      }, "the state reached at t_final, shape (dim,)")
      .def_property_readonly("t_final", [](const Simulation& s) { return s.result.integration.t; },
                             "the time reached [s] (t_end, or earlier when stopped)")
      .def_property_readonly("equilibrium", [](py::object self) {
        return vec_view(self, self.cast<const Simulation&>().result.equilibrium);
      }, "the model's equilibrium (belt: the sliding equilibrium, docs/model.md Eqs. 4, 5)")
      .def_property_readonly("equilibrium_distance",
                             [](const Simulation& s) { return s.result.equilibrium_distance; },
                             "distance of the final state to the model's equilibrium: max over states "
                             "of abs(w - w_e) / physical scale")
      .def_property_readonly("status", [](const Simulation& s) {
        return std::string(status_name(s.result.integration.status));
      }, "integration status: success, stopped, ... (numerical trouble is a status)")
      .def_property_readonly("attractor", [](const Simulation& s) {
        return std::string(attractor_name(s.result.attractor));
      }, "equilibrium, cycle or undecided")
      .def_property_readonly("message", [](const Simulation& s) { return s.result.message; },
                             "how the attractor was decided, or why the integration failed")
      .def_property_readonly("decided_at", [](const Simulation& s) { return s.result.decided_at; },
                             "the time the attractor was decided [s] (0 when undecided)")
      .def_property_readonly("returns", [](const Simulation& s) { return s.result.returns; },
                             "section returns seen after the transient (x = x_e crossed upward; a "
                             "forced model: forcing periods)")
      .def_property_readonly("cycle", [](const Simulation& s) -> py::object {
        if (s.result.attractor != AttractorKind::cycle) return py::none();
        return py::cast(Cycle{s.result.cycle, s.params.model()});
      }, "CycleMeasures of the converged cycle, None unless attractor == 'cycle'")
      .def_property_readonly("stats", [](const Simulation& s) {
        return to_python(stats_json(s.result.integration.stats));
      }, "step, evaluation and event counters (dict)")
      .def_property_readonly("last_method", [](const Simulation& s) {
        return std::string(method_name(s.result.integration.last_method));
      }, "the integration method of the last step: 'dopri5', 'rodas4', 'dop853' or 'rodas5p'")
      .def_property_readonly("stick_threshold", [](const Simulation& s) { return s.stick_threshold; },
                             "abs(v_r) below this counts as sticking [m/s] (the one used; default 1e-2 "
                             "times the model's stick speed, v_b for the belt)")
      .def_property_readonly("events", [](const Simulation& s) {
        // The rows of the CLI's events.csv, as arrays (copies: events are few).
        const auto& ev = s.result.integration.events;
        const ModelInfo& info = s.params.model().info();
        const int contacts = contact_count(info);
        std::vector<double> t, state;
        std::vector<std::int8_t> kind, dir;
        std::vector<std::int32_t> section;
        for (const Event& e : ev) {
          t.push_back(e.t);
          kind.push_back(static_cast<std::int8_t>(event_kind(e, s.user_sections, contacts)));
          section.push_back(e.kind == EventKind::section && e.index < s.user_sections ? e.index : -1);
          dir.push_back(static_cast<std::int8_t>(e.direction));
          state.insert(state.end(), e.w.data(), e.w.data() + e.w.size());
        }
        const auto n = static_cast<py::ssize_t>(ev.size());
        py::dict d;
        d["t"] = owning_array(std::move(t), {n});
        d["kind"] = owning_array(std::move(kind), {n});
        d["section"] = owning_array(std::move(section), {n});
        d["direction"] = owning_array(std::move(dir), {n});
        d["state"] = owning_array(std::move(state), {n, info.dim()});
        return d;
      }, "events.csv as arrays: t [s], kind (0 v_r = 0 crossing of a contact, 1 return to x = "
         "x_e, 2 user section, 3 another kink of the field), section (index in `sections`, else "
         "-1), direction (+1 / -1), state (n, dim)")
      .def_property_readonly("truncated", [](const Simulation& s) {
        return s.result.integration.samples_truncated;
      }, "the samples stopped at max_rows rows (output_step = 0), the series is incomplete "
         "(the JSON's series_truncated)")
      .def("__len__", [](const Simulation& s) { return samples(s).size(); })
      .def("to_json", [](const Simulation& s) {
        return to_python(simulate_summary(s.params, s.request, s.setup, s.result, {}));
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

  def_request<SimulateRequest>(
      m, "simulate", "simulate",
      "One trajectory from the model's initial state (the belt's: the paper's) to t_end and its "
      "attractor (the CLI's `simulate`, same defaults). x0, y0, z0 set the states named x, y, z; "
      "initial (the CLI's --initial) sets states by name: a dict {'x_2': 0.02}, a list of "
      "'NAME=VALUE' texts, or a full state (a sequence of dim numbers). sections: user Poincare "
      "sections as the CLI's --section texts, e.g. ['x:0.012:+1']; their crossings are in "
      "`events`. params None: the model's defaults; model: a Model or name to re-bind params "
      "to. Raises InputError (ValueError) for bad input, naming the argument.",
      [](const Parameters& p, const SimulateRequest& r) {
        const SimulateSetup setup = r.validate(p);
        Simulation s{p, setup.w0, r.method, r.rtol, setup.stick_threshold, setup.user_sections, {}, r, setup};
        {
          py::gil_scoped_release nogil;
          s.result = r.run(p, setup);
        }
        return s;
      },
      {{"initial", [](SimulateRequest& r, py::handle v, const Parameters& p) {
          r.initial = initial_texts(py::reinterpret_borrow<py::object>(v), p.model().info());
        }}});
}

STICKSLIP_PY_BINDING(50, setup);

}  // namespace
}  // namespace stickslip::python
