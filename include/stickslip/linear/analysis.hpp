// Linear stability of the equilibrium of a model at one parameter point: the equilibrium, the
// Jacobian J = df/dw there (automatic differentiation of the model's one vector field), the
// characteristic polynomial det(lambda I - J) (Faddeev-LeVerrier; invariants for n = 3), its
// Hurwitz determinants and the Routh-Hurwitz verdict (paper Eqs. 8-13 for the belt oscillator),
// and the eigenvalues.
//
// Two verdicts, and which one is trusted: the Routh-Hurwitz test reads the coefficients of the
// polynomial, which are ill-conditioned functions of J for n in the tens (a 10-block chain has n =
// 30); the eigenvalues of J are backward stable. The polynomial is trusted when its roots agree
// with the eigenvalues to polynomial_tol relative to the spectral radius; then `stable` is the
// Routh-Hurwitz verdict (the paper's method), otherwise it is the eigenvalues' (Re lambda < 0 for
// all), and `verdict` says which. Never a silent wrong answer: `status` is not ok when something
// is not finite (e.g. an overflow at extreme parameters), and then there is no verdict.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/linear/polynomial.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// Relative agreement of polynomial roots and eigenvalues below which the polynomial is trusted.
inline constexpr double polynomial_tol = 1e-6;

/// Whether a linear analysis has a verdict.
enum class AnalysisStatus {
  ok,               ///< everything finite, eigenvalues computed
  no_equilibrium,   ///< the model has no isolated equilibrium here (message says why)
  not_finite,       ///< the equilibrium, the Jacobian or the coefficients are not finite
  eigen_failed,     ///< the eigenvalue solver did not converge
};
/// "ok", "no_equilibrium", "not_finite", "eigen_failed".
std::string_view status_name(AnalysisStatus s);

/// The linear stability of an equilibrium (see the file comment).
struct LinearAnalysis {
  AnalysisStatus status = AnalysisStatus::ok;  ///< ok, or why there is no verdict
  std::string message;          ///< why, when status is not ok
  Eigen::VectorXd equilibrium;  ///< the equilibrium w_e
  Eigen::MatrixXd jacobian;     ///< J = df/dw at w_e
  Vector<double> coefficients;  ///< a_0 .. a_n, highest power first (a_0 = 1)
  Vector<double> hurwitz;       ///< Delta_1 .. Delta_n
  std::vector<Condition> conditions;  ///< the Routh-Hurwitz conditions with their values
  std::vector<std::complex<double>> eigenvalues;  ///< sorted by decreasing real part
  bool stable = false;          ///< the trusted verdict (see the file comment)
  int failed_condition = -1;    ///< index into conditions, -1 when the polynomial is Hurwitz
  bool routh_hurwitz_stable = false;  ///< every Routh-Hurwitz condition holds
  bool eigenvalues_stable = false;    ///< Re lambda < 0 for every eigenvalue
  double polynomial_error = 0;  ///< max over eigenvalues of |nearest root - lambda| / max(1, rho)
  bool polynomial_trusted = true;  ///< polynomial_error <= polynomial_tol
  std::string verdict = "routh_hurwitz";  ///< "routh_hurwitz" or "eigenvalues"
  bool ok() const { return status == AnalysisStatus::ok; }  ///< status is ok: there is a verdict
};

/// Everything about the equilibrium at p (a model's, p.model()). @throws InputError if the model
/// has no isolated equilibrium at p (the model's reason, e.g. v_b = 0).
LinearAnalysis analyze(const Parameters& p);

/// The equilibrium at p. @throws InputError as analyze.
Eigen::VectorXd equilibrium(const Parameters& p);

/// Throws InputError unless the model has an isolated equilibrium at p; `context` prefixes the
/// message.
void require_equilibrium(const Parameters& p, std::string_view context = {});

/// max over the eigenvalues of the distance to the nearest polynomial root, relative to
/// max(1, spectral radius) (how far the coefficients can be trusted).
double polynomial_root_error(const Vector<double>& coefficients,
                             const std::vector<std::complex<double>>& eigenvalues);

/// The verdicts and the checks of LinearAnalysis from its Jacobian and coefficients (shared by
/// every model; fills everything after `coefficients`).
void finish_analysis(LinearAnalysis& a);

namespace generic {

/// Characteristic-polynomial coefficients (a_0 = 1, ..., a_n) of the Jacobian at the equilibrium,
/// for any scalar type (automatic differentiation through equilibrium and Jacobian). The
/// equilibrium is assumed to exist (not checked).
template <class M, class S>
auto model_coefficients(const M& model, const S* p) {
  StateVec<S, M::dim> w(model.size());
  if (!equilibrium_of(model, p, w.data()))
    w.setConstant(S(std::numeric_limits<double>::quiet_NaN()));  // no equilibrium: NaN, no verdict
  return characteristic_polynomial(state_jacobian(model, p, w.data()));
}

/// The same for a model's erased field: the model's own code computes them (field.hpp).
template <int N, class S>
typename Field<N>::template Coefficients<S> model_coefficients(const Field<N>& field, const S* p) {
  return field.coefficients(p);
}

/// The coefficients with parameter `which` = mu (other parameters from p).
template <class M, class S>
auto model_coefficients_at(const M& model, const double* p, std::size_t which, const S& mu) {
  const auto ps = promote(model, p, which, mu);
  return model_coefficients(model, ps.data());
}

/// The same for a model's erased field: the model's own code computes them (field.hpp).
template <int N, class S>
typename Field<N>::template Coefficients<S> model_coefficients_at(const Field<N>& field,
                                                                  const double* p,
                                                                  std::size_t which, const S& mu) {
  return field.coefficients_at(p, which, mu);
}

/// The equilibrium, or the model's reason why there is none (InputError).
template <class M>
Eigen::VectorXd require_equilibrium(const M& model, const double* p, std::string_view context = {}) {
  StateVec<double, M::dim> w(model.size());
  EquilibriumSolve r;
  if (!equilibrium_of(model, p, w.data(), nullptr, &r))
    throw InputError((context.empty() ? std::string() : std::string(context) + ": ") + r.message);
  return w;
}

template <class M>
LinearAnalysis analyze(const M& model, const double* p) {
  LinearAnalysis r;
  const StateVec<double, M::dim> w = require_equilibrium(model, p);
  r.equilibrium = w;
  const StateMat<double, M::dim> jac = state_jacobian(model, p, w.data());
  r.jacobian = jac;
  r.coefficients = characteristic_polynomial(jac);
  finish_analysis(r);
  return r;
}

// Compiled once per state size, on the erased field (src/linear/analysis_2.cpp, _3, _dyn).
extern template LinearAnalysis analyze<Field<2>>(const Field<2>&, const double*);
extern template LinearAnalysis analyze<Field<3>>(const Field<3>&, const double*);
extern template LinearAnalysis analyze<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&,
                                                              const double*);

}  // namespace generic
}  // namespace stickslip
