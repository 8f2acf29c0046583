// stickslip.hopf_points(params, param, start, stop, n, log, rel_tol, *, model) -> HopfScan: every
// Hopf point of one parameter on [start, stop] (bifurcation/hopf.hpp: scan of Delta_(n-1) and, for
// n > 3, of the eigenvalues; TOMS 748 refinement, Liu's criterion, l1). The CLI's `stickslip hopf`.
#include <cmath>
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/hopf.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Scan {
  Parameters params;
  std::string param;  ///< as the caller spelled it (the CLI writes its --param text)
  ParamRange range;
  HopfScan scan;
  HopfRequest request;
  std::vector<double> values, omega, transversality;  ///< accepted points, for array views
};

std::string point_repr(const HopfPoint& h) {
  const std::string l1 = std::isfinite(h.first_lyapunov)
                               ? fmt::format(", l1={:.6g} ({})", h.first_lyapunov, to_string(h.criticality))
                               : std::string();
  // Where the polynomial is not trusted dDelta_(n-1)/dmu means nothing: the eigenvalues' rate.
  const std::string rate =
      h.liu_trusted ? fmt::format("transversality={:.6g}", h.transversality)
                    : fmt::format("dRe(lambda)/d{}={:.6g}", h.param_name, h.eigen_transversality);
  const std::string verdict =
      h.crossing ? (h.simple ? "" : fmt::format(", not simple: {} other unstable", h.unstable_others))
                 : ", rejected: " + h.liu.reason;
  return fmt::format("HopfPoint({}={}, omega={:.6g} rad/s, {}{}{})", h.param_name,
                     format_double(h.value), h.omega, rate, l1, verdict);
}

void setup(py::module_& m) {
  py::class_<HopfPoint>(m, "HopfPoint",
                        "A Hopf point (a complex pair on the imaginary axis) or a rejected zero of "
                        "Delta_(n-1), with Liu's conditions and the spectrum there.")
      .def_readonly("param", &HopfPoint::param_name, "the parameter's name")
      .def_readonly("value", &HopfPoint::value, "parameter value at the zero")
      .def_readonly("omega", &HopfPoint::omega, "frequency of the critical pair [rad/s]")
      .def_readonly("transversality", &HopfPoint::transversality, "dDelta_(n-1)/dmu")
      .def_property_readonly("eigenvalues", [](py::object self) {
        const auto& h = self.cast<const HopfPoint&>();
        return readonly_view(self, {static_cast<py::ssize_t>(h.eigenvalues.size())},
                             h.eigenvalues.data());
      }, "eigenvalues at the point, complex128")
      .def_property_readonly("is_hopf", [](const HopfPoint& h) { return h.liu.hopf; },
                             "every condition of Liu's criterion holds")
      .def_readonly("crossing", &HopfPoint::crossing, "a complex pair is on the imaginary axis here")
      .def_readonly("simple", &HopfPoint::simple,
                    "crossing, and every other eigenvalue has Re < 0 (Liu's simple Hopf case)")
      .def_readonly("unstable_others", &HopfPoint::unstable_others,
                    "eigenvalues besides the pair with Re > 0")
      .def_readonly("liu_trusted", &HopfPoint::liu_trusted,
                    "the characteristic polynomial's roots agree with the eigenvalues here")
      .def_readonly("liu_agrees", &HopfPoint::liu_agrees, "Liu's verdict equals `simple`")
      .def_readonly("detected_by", &HopfPoint::detected_by, "'liu', 'eigenvalues' or 'both'")
      .def_readonly("eigen_transversality", &HopfPoint::eigen_transversality,
                    "d Re(lambda)/dmu of the critical pair [1/s per unit of mu] (NaN: no crossing)")
      .def_property_readonly("reason", [](const HopfPoint& h) { return h.liu.reason; },
                             "empty for a Hopf point, else the failing conditions")
      .def_property_readonly("delta", [](const HopfPoint& h) { return h.liu.delta_n1; },
                             "Delta_(n-1) at the refined value")
      .def_property_readonly("conditions", [](const HopfPoint& h) {
        return conditions_list(h.liu.conditions);
      }, "Liu's conditions with their values: l_j > 0, Delta_k > 0 (k <= n-2), Delta_(n-1) = 0, "
         "dDelta_(n-1)/dmu != 0")
      .def_readonly("first_lyapunov", &HopfPoint::first_lyapunov,
                    "first Lyapunov coefficient l1 (Kuznetsov's formula, <q, q> = 1, raw state "
                    "units; lyapunov.hpp); NaN when it could not be computed")
      .def_property_readonly("criticality", [](const HopfPoint& h) -> py::object {
        // As in the JSON (results_json.cpp): None when l1 is not finite.
        if (!std::isfinite(h.first_lyapunov)) return py::none();
        return py::str(to_string(h.criticality));
      }, "'supercritical' (l1 < 0), 'subcritical' (l1 > 0), 'degenerate' or None")
      .def_property_readonly("lyapunov_status", [](const HopfPoint& h) {
        return to_string(h.lyapunov_status);
      }, "why first_lyapunov is NaN, if it is")
      .def("to_json", [](const HopfPoint& h) { return to_python(to_json(h)); },
           "The point as a dict, as in the CLI's `hopf --json` summary (an entry of hopf_points).")
      .def("__repr__", &point_repr);

  py::class_<NeutralInterval>(m, "NeutralInterval",
                              "A stretch of the parameter over which eigenvalue pairs stay on the "
                              "imaginary axis (an undamped system): no crossing there.")
      .def_readonly("start", &NeutralInterval::from, "the parameter at the lower end")
      .def_readonly("stop", &NeutralInterval::to, "the parameter at the upper end")
      .def_property_readonly("start_end", [](const NeutralInterval& n) { return to_string(n.from_end); },
                             "how it ends below: 'range end', 'coalescence of two eigenvalue "
                             "pairs', 'zero frequency' or 'leaves the axis'")
      .def_property_readonly("stop_end", [](const NeutralInterval& n) { return to_string(n.to_end); },
                             "how it ends above (as start_end)")
      .def_readonly("pairs", &NeutralInterval::pairs, "pairs on the axis over the interval")
      .def_readonly("omega_start", &NeutralInterval::omega_from,
                    "each pair's frequency at the lower end [rad/s]")
      .def_readonly("omega_stop", &NeutralInterval::omega_to,
                    "each pair's frequency at the upper end [rad/s]")
      .def("__repr__", [](const NeutralInterval& n) {
        return fmt::format("NeutralInterval([{}, {}], {} pair(s), ends: {} / {})", format_double(n.from),
                           format_double(n.to), n.pairs, to_string(n.from_end), to_string(n.to_end));
      });

  py::class_<Scan>(m, "HopfScan",
                   "Every Hopf point of one parameter on a range (crossings of a complex pair) "
                   "and the rejected zeros of Delta_(n-1).")
      .def_readonly("params", &Scan::params, "the base Parameters (param takes the scanned values)")
      .def_property_readonly("model", [](const Scan& s) { return s.params.model(); },
                             "the Model scanned (params.model)")
      .def_readonly("param", &Scan::param, "the scanned parameter's name, as given")
      .def_property_readonly("range", [](const Scan& s) {
        return py::make_tuple(s.range.from, s.range.to);
      }, "(start, stop) of the scan, in the parameter's unit")
      .def_property_readonly("n", [](const Scan& s) { return s.range.n; },
                             "the number of samples, ends included")
      .def_property_readonly("log", [](const Scan& s) { return s.range.spacing == Spacing::logarithmic; },
                             "the samples are spaced logarithmically")
      .def_property_readonly("points", [](const Scan& s) { return s.scan.points; },
                             "Hopf points (crossings of a complex pair), increasing in value")
      .def_property_readonly("rejected", [](const Scan& s) { return s.scan.rejected; },
                             "zeros of Delta_(n-1) that are no crossing (e.g. neutral saddles)")
      .def_property_readonly("neutral", [](const Scan& s) { return s.scan.neutral; },
                             "stretches where pairs stay on the imaginary axis (NeutralInterval)")
      .def_property_readonly("evaluations", [](const Scan& s) { return s.scan.evaluations; },
                             "evaluations of Delta_(n-1)")
      .def_property_readonly("eigen_scan", [](const Scan& s) { return s.scan.eigen_scan; },
                             "the eigenvalues were scanned too (n > 3)")
      .def_property_readonly("liu_scan", [](const Scan& s) { return s.scan.liu_scan; },
                             "Liu's scan of Delta_(n-1) ran (always for n <= 3; for n > 3 only "
                             "where the polynomial is trusted)")
      .def_property_readonly("eigen_evaluations",
                             [](const Scan& s) { return s.scan.eigen_evaluations; },
                             "eigenvalue decompositions of the scan and the refinement")
      .def_property_readonly("failed_samples", [](const Scan& s) { return s.scan.failed_samples; },
                             "samples without an equilibrium or with non-finite values")
      .def_property_readonly("values", [](py::object self) {
        const auto& s = self.cast<const Scan&>();
        return readonly_view(self, {static_cast<py::ssize_t>(s.values.size())}, s.values.data());
      }, "parameter values of the Hopf points")
      .def_property_readonly("omega", [](py::object self) {
        const auto& s = self.cast<const Scan&>();
        return readonly_view(self, {static_cast<py::ssize_t>(s.omega.size())}, s.omega.data());
      }, "their frequencies [rad/s]")
      .def_property_readonly("transversality", [](py::object self) {
        const auto& s = self.cast<const Scan&>();
        return readonly_view(self, {static_cast<py::ssize_t>(s.transversality.size())},
                             s.transversality.data());
      }, "their transversality dDelta_(n-1)/dmu")
      .def("__len__", [](const Scan& s) { return s.scan.points.size(); })
      .def("to_json", [](const Scan& s) {
        return to_python(hopf_summary(s.params, s.request, s.scan, {}));
      }, "The CLI's `hopf --json` summary as a dict.")
      .def("__repr__", [](const Scan& s) {
        std::string t = fmt::format("<stickslip.HopfScan: {} on [{}, {}] ({} points{}), {} Hopf "
                                    "point(s), {} rejected zero(s), {} evaluations",
                                    s.param, format_double(s.range.from), format_double(s.range.to),
                                    s.range.n, s.range.spacing == Spacing::logarithmic ? ", log" : "",
                                    s.scan.points.size(), s.scan.rejected.size(), s.scan.evaluations);
        if (s.scan.eigen_scan)
          t += fmt::format(", {} eigenvalue decompositions", s.scan.eigen_evaluations);
        if (!s.scan.liu_scan)
          t += " (Liu's scan skipped: the characteristic polynomial is not trusted here)";
        for (const auto& h : s.scan.points) t += "\n  " + point_repr(h);
        for (const auto& h : s.scan.rejected) t += "\n  " + point_repr(h);
        return t + ">";
      });

  def_request<HopfRequest>(
      m, "hopf", "hopf_points",
      "Every Hopf point of `param` on [start, stop] sampled at n points (the CLI's `hopf`, with "
      "the same defaults). params None: the model's defaults; model: a Model or name to re-bind "
      "params to. Raises InputError (ValueError) for a bad range.",
      [](const Parameters& p, const HopfRequest& r) {
        Scan s{p, r.param, r.range(), {}, r, {}, {}, {}};
        r.validate();
        {
          py::gil_scoped_release nogil;
          s.scan = r.run(p);
        }
        for (const auto& h : s.scan.points) {
          s.values.push_back(h.value);
          s.omega.push_back(h.omega);
          s.transversality.push_back(h.transversality);
        }
        return s;
      });
}

STICKSLIP_PY_BINDING(30, setup);

}  // namespace
}  // namespace stickslip::python
