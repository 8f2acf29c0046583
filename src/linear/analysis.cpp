#include "stickslip/linear/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "stickslip/model/model_concept.hpp"

namespace stickslip {

std::string_view status_name(AnalysisStatus s) {
  switch (s) {
    case AnalysisStatus::ok: return "ok";
    case AnalysisStatus::no_equilibrium: return "no_equilibrium";
    case AnalysisStatus::not_finite: return "not_finite";
    case AnalysisStatus::eigen_failed: return "eigen_failed";
  }
  return "?";
}

double polynomial_root_error(const Vector<double>& coefficients,
                             const std::vector<std::complex<double>>& ev) {
  if (!coefficients.allFinite() || !eigenvalues_ok(ev)) return INFINITY;
  const std::vector<std::complex<double>> roots = polynomial_roots(coefficients);
  if (!eigenvalues_ok(roots)) return INFINITY;
  double rho = 1.0;
  for (const auto& e : ev) rho = std::max(rho, std::abs(e));
  double worst = 0.0;
  for (const auto& e : ev) {
    double nearest = INFINITY;
    for (const auto& r : roots) nearest = std::min(nearest, std::abs(r - e));
    worst = std::max(worst, nearest);
  }
  return worst / rho;
}

void finish_analysis(LinearAnalysis& r) {
  if (!r.equilibrium.allFinite() || !r.jacobian.allFinite() || !r.coefficients.allFinite()) {
    r.status = AnalysisStatus::not_finite;
    r.message = "the equilibrium, its Jacobian or the characteristic polynomial is not finite "
                "(an overflow at these parameters): no verdict";
    r.eigenvalues = eigenvalues(r.jacobian);
    r.stable = false;
    r.polynomial_trusted = false;
    r.verdict = "none";
    return;
  }
  r.hurwitz = hurwitz_determinants(r.coefficients);
  r.conditions = routh_hurwitz_conditions(r.coefficients, r.hurwitz);
  r.failed_condition = first_failed_condition(r.coefficients, r.hurwitz);
  r.routh_hurwitz_stable = r.failed_condition < 0;
  r.eigenvalues = eigenvalues(r.jacobian);
  if (!eigenvalues_ok(r.eigenvalues)) {
    r.status = AnalysisStatus::eigen_failed;
    r.message = "the eigenvalue solver did not converge";
    r.polynomial_trusted = false;
    r.stable = r.routh_hurwitz_stable;
    return;
  }
  r.eigenvalues_stable = std::all_of(r.eigenvalues.begin(), r.eigenvalues.end(),
                                     [](const std::complex<double>& e) { return e.real() < 0; });
  r.polynomial_error = polynomial_root_error(r.coefficients, r.eigenvalues);
  r.polynomial_trusted = r.polynomial_error <= polynomial_tol;
  r.stable = r.polynomial_trusted ? r.routh_hurwitz_stable : r.eigenvalues_stable;
  r.verdict = r.polynomial_trusted ? "routh_hurwitz" : "eigenvalues";
}

LinearAnalysis analyze(const Parameters& p) {
  return with_field(p.model(), [&](const auto& f) { return generic::analyze(f, p.data()); });
}

Eigen::VectorXd equilibrium(const Parameters& p) {
  Eigen::VectorXd w;
  std::string why;
  if (!p.model().impl().equilibrium(p, w, why)) throw InputError(why);
  return w;
}

void require_equilibrium(const Parameters& p, std::string_view context) {
  Eigen::VectorXd w;
  std::string why;
  if (!p.model().impl().equilibrium(p, w, why))
    throw InputError((context.empty() ? std::string() : std::string(context) + ": ") + why);
}

}  // namespace stickslip
