// stickslip.analyze(params, *, model) -> Analysis: the equilibrium of a model at one parameter
// point (linear/analysis.hpp): equilibrium (for the belt paper Eq. 5), Jacobian (Eqs. 8, 9),
// characteristic polynomial (Eqs. 10-12), Hurwitz determinants and Routh-Hurwitz verdict (Eq. 13),
// eigenvalues, and which verdict is trusted. The CLI's `stickslip analyze`.
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/analyze.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Analysis {
  Parameters params;
  LinearAnalysis result;
};

py::object failed_name(const Analysis& a) {
  if (a.result.failed_condition < 0) return py::none();
  return py::str(a.result.conditions[a.result.failed_condition].name);
}

std::string verdict_text(const LinearAnalysis& r) {
  if (!r.ok()) return "no verdict: " + r.message;
  if (r.stable) return r.verdict == "routh_hurwitz" ? "stable" : "stable (eigenvalues)";
  if (r.verdict == "routh_hurwitz" && r.failed_condition >= 0)
    return "unstable (" + r.conditions[r.failed_condition].name + " fails)";
  return "unstable (eigenvalues)";
}

std::string repr(const Analysis& a) {
  const auto& r = a.result;
  const ModelInfo& info = a.params.model().info();
  std::string eq;
  for (std::size_t i = 0; i < info.states.size() && Eigen::Index(i) < r.equilibrium.size(); ++i)
    eq += fmt::format("{}{}={:.6g}{}", i ? ", " : "", info.states[i].name,
                      r.equilibrium[Eigen::Index(i)], unit_suffix(info.states[i].unit));
  const Eigen::Index n = r.coefficients.size() - 1;
  std::string poly = fmt::format("lambda^{}", n);
  for (Eigen::Index i = 1; i <= n; ++i) {
    const Eigen::Index power = n - i;
    poly += fmt::format(" {:+.6g}{}", r.coefficients(i),
                        power == 0 ? "" : power == 1 ? " lambda" : fmt::format(" lambda^{}", power));
  }
  std::string ev;
  for (const auto& e : r.eigenvalues) ev += (ev.empty() ? "" : ", ") + complex_text(e);
  const std::string delta = n >= 2 ? fmt::format("\n  Delta_{}={:.6g}", n - 1, r.hurwitz(n - 2)) : "";
  return fmt::format("<stickslip.Analysis: {}\n  equilibrium {}\n  {}{}\n  eigenvalues [{}] 1/s>",
                     verdict_text(r), eq, poly, delta, ev);
}

void setup(py::module_& m) {
  py::class_<Analysis>(m, "Analysis",
                       "Linear stability of the equilibrium at one parameter point. Arrays are "
                       "read-only views into this object.")
      .def_readonly("params", &Analysis::params, "the Parameters of the analysed point")
      .def_property_readonly("model", [](const Analysis& a) { return a.params.model(); },
                             "the Model analysed (params.model)")
      .def_property_readonly("state_names", [](const Analysis& a) {
        return state_names(a.params.model().info());
      }, "the model's state names, in the order of equilibrium")
      .def_property_readonly("equilibrium", [](py::object self) {
        return vec_view(self, self.cast<const Analysis&>().result.equilibrium);
      }, "the equilibrium, shape (n,), in the model's states (belt: x_e [m], y_e [m/s], z_e [m])")
      .def_property_readonly("jacobian", [](py::object self) {
        const auto& j = self.cast<const Analysis&>().result.jacobian;
        // Eigen stores column-major: element (i, j) at i + n j.
        return readonly_view(self, {j.rows(), j.cols()}, j.data(),
                             {sizeof(double), static_cast<py::ssize_t>(j.rows() * sizeof(double))});
      }, "Jacobian at the equilibrium, shape (n, n)")
      .def_property_readonly("coefficients", [](py::object self) {
        const auto& c = self.cast<const Analysis&>().result.coefficients;
        return readonly_view(self, {c.size()}, c.data());
      }, "characteristic polynomial a_0 = 1, a_1 .. a_n (highest power first; belt: 1, l2, l1, l0)")
      .def_property_readonly("hurwitz", [](py::object self) {
        const auto& h = self.cast<const Analysis&>().result.hurwitz;
        return readonly_view(self, {h.size()}, h.data());
      }, "Hurwitz determinants Delta_1 .. Delta_n (belt: Delta_2 = l1 l2 - l0)")
      .def_property_readonly("eigenvalues", [](py::object self) {
        return vec_view(self, self.cast<const Analysis&>().result.eigenvalues);
      }, "eigenvalues [1/s], complex128, by decreasing real part")
      .def_property_readonly("conditions", [](const Analysis& a) {
        return conditions_list(a.result.conditions);
      }, "Routh-Hurwitz conditions with their values")
      .def_property_readonly("stable", [](const Analysis& a) -> py::object {
        if (!a.result.ok()) return py::none();
        return py::bool_(a.result.stable);
      }, "the trusted verdict (see verdict); None when status is not 'ok'")
      .def_property_readonly("failed_condition", &failed_name,
                             "name of the first failing Routh-Hurwitz condition, None when the "
                             "polynomial is Hurwitz")
      .def_property_readonly("status", [](const Analysis& a) {
        return std::string(status_name(a.result.status));
      }, "'ok', or why there is no verdict ('not_finite', 'eigen_failed')")
      .def_property_readonly("message", [](const Analysis& a) { return a.result.message; },
                             "why there is no verdict when status is not 'ok' (empty otherwise)")
      .def_property_readonly("verdict", [](const Analysis& a) { return a.result.verdict; },
                             "which test `stable` is: 'routh_hurwitz' (the polynomial is trusted) "
                             "or 'eigenvalues'")
      .def_property_readonly("routh_hurwitz_stable",
                             [](const Analysis& a) { return a.result.routh_hurwitz_stable; },
                             "every Routh-Hurwitz condition holds (the polynomial's verdict)")
      .def_property_readonly("eigenvalues_stable",
                             [](const Analysis& a) { return a.result.eigenvalues_stable; },
                             "Re lambda < 0 for every eigenvalue (the eigenvalues' verdict)")
      .def_property_readonly("polynomial_error", [](const Analysis& a) {
        return a.result.polynomial_error;
      }, "max distance of an eigenvalue to the nearest polynomial root, relative to max(1, rho)")
      .def_property_readonly("polynomial_trusted",
                             [](const Analysis& a) { return a.result.polynomial_trusted; },
                             "polynomial_error <= 1e-6: the characteristic polynomial's roots match "
                             "the eigenvalues (its Routh-Hurwitz verdict is trusted)")
      .def("to_json", [](const Analysis& a) {
        return to_python(analyze_summary(a.params, a.result, {}));
      }, "The CLI's `analyze --json` summary as a dict.")
      .def("__repr__", &repr);

  def_request<AnalyzeRequest>(
      m, "analyze", "analyze",
      "Everything about the equilibrium at `params` (the CLI's `analyze`). params None: the "
      "model's defaults; model: a Model or name to re-bind params to (docs/python.md). Raises "
      "InputError (ValueError) where the model has no isolated equilibrium (e.g. vb = 0).",
      [](const Parameters& p, const AnalyzeRequest& r) {
        Analysis a{p, {}};
        {
          py::gil_scoped_release nogil;
          a.result = r.run(p);
        }
        return a;
      });
}

STICKSLIP_PY_BINDING(20, setup);

}  // namespace
}  // namespace stickslip::python
