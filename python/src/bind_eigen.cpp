// stickslip.eigenvalues(params, param, start, stop, n, log, *, model) -> EigenTrack: eigenvalues
// of the Jacobian at the equilibrium against one parameter, tracked continuously
// (linear/eigen_track.hpp; paper Figs. 8, 9). The CLI's `stickslip eigen`.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "bindings.hpp"
#include "request_binding.hpp"
#include "stickslip/requests/eigen.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::python {
namespace {

struct Track {
  Parameters params;
  std::string param;
  EigenTrack track;
  std::vector<std::complex<double>> roots;  ///< row-major (sample, branch), for one view
  std::size_t branches = 0;
};

void setup(py::module_& m) {
  py::class_<Track>(m, "EigenTrack",
                    "Eigenvalues against one parameter; column i of `roots` is one continuous "
                    "branch lambda_i(mu).")
      .def_readonly("params", &Track::params, "the base Parameters (param takes the sampled values)")
      .def_property_readonly("model", [](const Track& t) { return t.params.model(); },
                             "the Model tracked (params.model)")
      .def_readonly("param", &Track::param, "the parameter's name, as given (the samples are `values`)")
      .def_property_readonly("failed", [](const Track& t) { return t.track.failed; },
                             "samples without an equilibrium or with a failed eigenvalue solve "
                             "(NaN eigenvalues there)")
      .def_property_readonly("values", [](py::object self) {
        const auto& t = self.cast<const Track&>();
        return readonly_view(self, {static_cast<py::ssize_t>(t.track.values.size())},
                             t.track.values.data());
      }, "parameter samples, shape (n,)")
      .def_property_readonly("roots", [](py::object self) {
        const auto& t = self.cast<const Track&>();
        return readonly_view(self, {static_cast<py::ssize_t>(t.track.values.size()),
                                    static_cast<py::ssize_t>(t.branches)}, t.roots.data());
      }, "eigenvalues [1/s], complex128, shape (n, dim): roots[k, i] is branch i at values[k]")
      .def("to_json", [](const Track& t) {
        // The CLI's `eigen --json` summary (apps/stickslip/cmd_eigen.cpp).
        return to_python(eigen_summary(t.params, t.track, {}));
      }, "The CLI's `eigen --json` summary as a dict.")
      .def("__repr__", [](const Track& t) {
        std::string s = fmt::format("<stickslip.EigenTrack: {} samples of {} in [{}, {}], {} branches",
                                    t.track.values.size(), t.param, format_double(t.track.range.from),
                                    format_double(t.track.range.to), t.branches);
        for (std::size_t i = 0; i < t.branches; ++i)
          s += fmt::format("\n  branch {}: {} -> {}", i + 1, complex_text(t.track.roots.front()[i]),
                           complex_text(t.track.roots.back()[i]));
        return s + ">";
      });

  def_request<EigenRequest>(
      m, "eigen", "eigenvalues",
      "Eigenvalues at the equilibrium against `param` on [start, stop] (the CLI's `eigen`, "
      "same defaults). params None: the model's defaults; model: a Model or name to re-bind "
      "params to. Raises InputError (ValueError) for a bad range.",
      [](const Parameters& p, const EigenRequest& r) {
        Track t{p, r.param, {}, {}, 0};
        {
          py::gil_scoped_release nogil;
          t.track = r.run(p);
          t.branches = t.track.roots.front().size();
          t.roots.reserve(t.track.roots.size() * t.branches);
          for (const auto& roots : t.track.roots) t.roots.insert(t.roots.end(), roots.begin(), roots.end());
        }
        return t;
      });
}

STICKSLIP_PY_BINDING(50, setup);

}  // namespace
}  // namespace stickslip::python
