// stickslip.cycles(params, param, ntst, ..., *, from_hopf | from_simulation, to, ..., model) ->
// CycleBranch: the branch of periodic orbits born at the Hopf point nearest from_hopf, or through
// the cycle a simulation reaches, by orthogonal collocation
// (bifurcation/periodic.hpp, cycles.hpp), with Floquet multipliers and special points. The CLI's
// `stickslip cycles`.
#include <cmath>
#include <complex>
#include <cstdint>
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/cycles.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Cycles {
  Parameters params;
  std::string param;  ///< as the caller spelled it (the CLI writes its --param text)
  CycleOptions options;
  CycleRun result;
  CyclesRequest request;
  std::vector<double> mu, period, amplitude, min_vr;
  std::vector<double> period_error, amplitude_error, min_vr_error;  ///< NaN: not estimated
  std::vector<double> state_min, state_max;       ///< (N, dim)
  std::vector<std::uint8_t> stable;
  std::vector<std::complex<double>> multipliers;  ///< (N, dim), NaN-padded
  int dim = 0;
};

void setup(py::module_& m) {
  py::class_<Cycles>(m, "CycleBranch",
                     "Branch of periodic orbits from a Hopf point. Arrays (one entry per branch "
                     "point) are read-only views into this object.")
      .def_readonly("params", &Cycles::params,
                    "the base Parameters (the continuation parameter varies along the branch)")
      .def_property_readonly("model", [](const Cycles& c) { return c.params.model(); },
                             "the Model of the branch (params.model)")
      .def_readonly("param_name", &Cycles::param,
                    "the continuation parameter's name, as given (the values are `param`)")
      .def_property_readonly("param", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().mu); },
                             "continuation parameter at each point")
      .def_property_readonly("period", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().period); },
                             "[s]")
      .def_property_readonly("amplitude", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().amplitude); },
                             "(x_max - x_min) / 2 of the first state [m]")
      .def_property_readonly("min_vr", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().min_vr); },
                             "min v_r of any contact over the orbit [m/s] (< 0: the orbit would "
                             "stick)")
      .def_property_readonly("period_error", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().period_error); },
                             "error estimate of period [s]: abs(T - T on the halved mesh) (NaN: not "
                             "estimated)")
      .def_property_readonly("amplitude_error", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().amplitude_error); },
                             "error estimate of amplitude [m]")
      .def_property_readonly("min_vr_error", [](py::object self) { return vec_view(self, self.cast<const Cycles&>().min_vr_error); },
                             "error estimate of min_vr [m/s]")
      .def_property_readonly("state_min", [](py::object self) {
        const auto& c = self.cast<const Cycles&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.mu.size()), c.dim}, c.state_min.data());
      }, "the minimum of each state over each orbit, shape (N, dim)")
      .def_property_readonly("state_max", [](py::object self) {
        const auto& c = self.cast<const Cycles&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.mu.size()), c.dim}, c.state_max.data());
      }, "the maximum of each state over each orbit, shape (N, dim)")
      .def_property_readonly("stable", [](py::object self) {
        const auto& c = self.cast<const Cycles&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.stable.size())},
                             reinterpret_cast<const bool*>(c.stable.data()));
      }, "bool: every nontrivial Floquet multiplier inside the unit circle")
      .def_property_readonly("multipliers", [](py::object self) {
        const auto& c = self.cast<const Cycles&>();
        return readonly_view(self, {static_cast<py::ssize_t>(c.mu.size()), c.dim}, c.multipliers.data());
      }, "Floquet multipliers, complex128 (N, dim), decreasing modulus")
      .def_property_readonly("hopf", [](const Cycles& c) -> py::object {
        if (c.result.start != CycleStart::hopf) return py::none();
        return py::cast(c.result.hopf);
      }, "the HopfPoint the branch starts from (None when it starts from a simulation)")
      .def_property_readonly("start", [](const Cycles& c) {
        return to_python(cycles_json(c.result, c.param, c.options).at("start"));
      }, "where the branch starts: {kind: 'hopf'}, or {kind: 'simulation', initial_state, period, "
         "section_time, section_state} (the simulated cycle's period and the return it started from)")
      .def_property_readonly("segments", [](const Cycles& c) {
        py::list out;
        for (const CyclePoint& pt : c.result.branch.points) {
          py::list segs;
          for (const CycleSegment& s : pt.segments) {
            py::list modes;
            for (ContactMode mode : s.modes) modes.append(std::string(mode_name(mode)));
            py::dict d;
            d["modes"] = modes;
            d["duration"] = s.duration;
            segs.append(d);
          }
          out.append(segs);
        }
        return out;
      }, "per point, the segments of a hybrid cycle (contacts that stick, friction=coulomb): a list "
         "of dicts {modes: ['stick' | 'slip+' | 'slip-', one per contact], duration [s]}, from the "
         "first event; [] for a smooth cycle")
      .def_property_readonly("zero_multipliers", [](const Cycles& c) {
        std::vector<int> z;
        for (const CyclePoint& pt : c.result.branch.points) z.push_back(pt.zero_multipliers);
        return z;
      }, "per point, how many Floquet multipliers are exactly 0 (a stick phase removes that many "
         "directions; they are listed as 0 in multipliers)")
      .def_property_readonly("status", [](const Cycles& c) { return std::string(to_string(c.result.branch.status)); },
                             "why the branch ended: 'reached_end', 'parameter_bound', 'max_steps', "
                             "'step_too_small', 'period_limit', 'start_failed', 'grazing_stop', "
                             "'sequence_change', 'hopf_point' or 'closed'")
      .def_property_readonly("message", [](const Cycles& c) { return c.result.branch.message; },
                             "the status's detail, for people")
      .def_property_readonly("special_points", [](const Cycles& c) {
        return to_python(cycles_json(c.result, c.param, c.options).at("special_points"));
      }, "list of dicts {type, param, value, period, amplitude, min_vr, stable, refined}")
      .def_property_readonly("counters", [](const Cycles& c) {
        return to_python(cycles_json(c.result, c.param, c.options).at("counters"));
      }, "the continuation's counters: dict {steps, rejected, newton_iterations, factorizations, "
         "estimate_iterations, seconds (wall time [s])}")
      .def("__len__", [](const Cycles& c) { return c.mu.size(); })
      .def("to_json", [](const Cycles& c) {
        return to_python(cycles_summary(c.params, c.request, c.options, c.result, {}));
      }, "The CLI's `cycles --json` summary as a dict.")
      .def("__repr__", [](const Cycles& c) {
        const auto& br = c.result.branch;
        const std::string from =
            c.result.start == CycleStart::hopf
                ? fmt::format("the Hopf point {} = {}", c.param, format_double(c.result.hopf.value))
                : fmt::format("the simulated cycle at {} = {} (T = {:.6g} s)", c.param,
                              format_double(c.params.values()[c.params.index(c.param)]),
                              c.result.simulated_period);
        std::string t = fmt::format("<stickslip.CycleBranch: from {} to {}: {} points, status {} ({})",
                                    from, format_double(c.options.param_end), br.points.size(),
                                    to_string(br.status), br.message);
        for (const auto& sp : br.special)
          t += fmt::format("\n  {}: {} = {:.8g}, T = {:.6g} s, amplitude = {:.6g} m{}",
                           to_string(sp.type), c.param, sp.point.param, sp.point.period,
                           cycle_amplitude(sp.point), sp.refined ? "" : " (not refined)");
        return t + ">";
      });

  def_request<CyclesRequest>(
      m, "cycles", "cycles",
      "The branch of periodic orbits from the Hopf point of `param` nearest from_hopf, or from the "
      "cycle a simulation reaches (from_simulation=True, initial state x0, y0, z0, initial), up to "
      "`to` (the CLI's `cycles`, same defaults). params None: the model's defaults; model: a "
      "Model or name to re-bind params to. Raises InputError (ValueError), naming the argument, "
      "if no Hopf point is found or for bad options. error_estimate: each point re-solved on the "
      "halved mesh for period_error, amplitude_error, min_vr_error (about a quarter of the cost).",
      [](const Parameters& p, const CyclesRequest& r) {
        p.index(r.param);  // unknown names first, as the CLI
        Cycles c;
        c.params = p;
        c.param = r.param;
        c.request = r;
        // A forced model's time (its last state) has no multiplier and no extremes of interest.
        c.dim = p.model().dim() - (p.model().info().forced() ? 1 : 0);
        c.options = r.validate();
        {
          py::gil_scoped_release nogil;
          c.result = r.run(p, c.options);
        }
        const auto nd = static_cast<std::size_t>(c.dim);
        for (const auto& pt : c.result.branch.points) {
          c.mu.push_back(pt.param);
          c.period.push_back(pt.period);
          c.amplitude.push_back(cycle_amplitude(pt));
          c.min_vr.push_back(pt.grazing_value);
          c.period_error.push_back(pt.period_error);
          c.amplitude_error.push_back(cycle_amplitude_error(pt));
          c.min_vr_error.push_back(pt.grazing_error);
          c.stable.push_back(pt.stable ? 1 : 0);
          for (std::size_t i = 0; i < nd; ++i) {
            c.multipliers.push_back(i < pt.multipliers.size() ? pt.multipliers[i]
                                                              : std::complex<double>(NAN, NAN));
            c.state_min.push_back(Eigen::Index(i) < pt.min.size() ? pt.min[Eigen::Index(i)] : NAN);
            c.state_max.push_back(Eigen::Index(i) < pt.max.size() ? pt.max[Eigen::Index(i)] : NAN);
          }
        }
        return c;
      });
}

STICKSLIP_PY_BINDING(70, setup);

}  // namespace
}  // namespace stickslip::python
