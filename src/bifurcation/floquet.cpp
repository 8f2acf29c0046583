#include "stickslip/bifurcation/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "stickslip/bifurcation/periodic_types.hpp"

namespace stickslip {

void classify_multipliers(const Eigen::MatrixXd& monodromy, CyclePoint& p, double log_det,
                          double det_sign) {
  p.multipliers.clear();
  if (!monodromy.allFinite()) {
    p.trivial = -1;
    p.stable = false;
    return;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(monodromy, /*computeEigenvectors=*/false);
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) p.multipliers.push_back(es.eigenvalues()(i));
  std::sort(p.multipliers.begin(), p.multipliers.end(),
            [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  p.trivial = 0;
  for (std::size_t i = 1; i < p.multipliers.size(); ++i)
    if (std::abs(p.multipliers[i] - 1.0) < std::abs(p.multipliers[p.trivial] - 1.0)) p.trivial = int(i);
  p.trivial_error = std::abs(p.multipliers[p.trivial] - 1.0);
  const Eigen::Index n = monodromy.rows();
  if (std::isfinite(log_det) && (n == 2 || n == 3)) {
    // Deflate the trivial multiplier 1 exactly (see the header).
    const double det = det_sign * std::exp(log_det);
    std::vector<std::complex<double>> m{1.0};
    if (n == 2) {
      m.push_back(det);
    } else {
      const double b = monodromy.trace() - 1.0;
      const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4 * det));
      // The root of larger modulus from the trace, the other from the product (no cancellation).
      const std::complex<double> big = 0.5 * (b + (b >= 0 ? disc : -disc));
      m.push_back(big);
      m.push_back(std::abs(big) > 0 ? std::complex<double>(det) / big : std::complex<double>(0.0));
      if (disc.imag() != 0) m.back() = std::conj(big);
    }
    std::sort(m.begin(), m.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    p.multipliers = m;
    p.trivial = 0;
    // The trivial one is the exact 1 we put in (first of equal moduli if ties: pick the exact 1).
    for (std::size_t i = 0; i < m.size(); ++i)
      if (m[i] == std::complex<double>(1.0)) p.trivial = int(i);
  }
  p.stable = true;
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial && std::abs(p.multipliers[i]) >= 1.0) p.stable = false;
}

void classify_forced_multipliers(const Eigen::MatrixXd& monodromy, CyclePoint& p, double log_det,
                                 double det_sign) {
  p.multipliers.clear();
  p.trivial = -1;
  p.trivial_error = 0;
  if (!monodromy.allFinite()) {
    p.stable = false;
    return;
  }
  const Eigen::Index n = monodromy.rows();
  if (n == 2) {
    const double det = std::isfinite(log_det) ? det_sign * std::exp(log_det) : monodromy.determinant();
    const double b = monodromy.trace();
    const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4 * det));
    const std::complex<double> big = 0.5 * (b + (b >= 0 ? disc : -disc));
    p.multipliers.push_back(big);
    p.multipliers.push_back(disc.imag() != 0 ? std::conj(big)
                            : std::abs(big) > 0 ? std::complex<double>(det) / big
                                                : std::complex<double>(0.0));
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> es(monodromy, /*computeEigenvectors=*/false);
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) p.multipliers.push_back(es.eigenvalues()(i));
  }
  std::sort(p.multipliers.begin(), p.multipliers.end(),
            [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  p.stable = true;
  for (const auto& m : p.multipliers)
    if (std::abs(m) >= 1.0) p.stable = false;
}

Eigen::MatrixXd saltation_matrix(const Eigen::VectorXd& f_minus, const Eigen::VectorXd& f_plus,
                                 const Eigen::VectorXd& grad_g) {
  const Eigen::Index n = f_minus.size();
  // grad_g . f- = 0 is a grazing (tangential) contact: no transversal crossing, no saltation.
  return Eigen::MatrixXd::Identity(n, n) + (f_plus - f_minus) * grad_g.transpose() / grad_g.dot(f_minus);
}

std::array<double, 4> cycle_test_functions(const CyclePoint& p, double trivial_tol) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 4> t{p.param_rate, nan, nan, p.grazing_value};
  if (p.multipliers.empty() || !(p.trivial_error <= trivial_tol)) return t;
  std::vector<std::complex<double>> nt;
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial) nt.push_back(p.multipliers[i]);
  // A multiplier above 1e6 (canard cycles reach 1e12: docs/periodic.md) is known only as "large":
  // its sign and the product of the others are rounding, so no PD or torus test there (it made
  // spurious period doublings in the canard explosion once the mesh followed the crossings).
  for (const auto& q : nt)
    if (std::abs(q) > 1e6) return t;
  std::complex<double> pd = 1.0, tr = 1.0;
  for (std::size_t i = 0; i < nt.size(); ++i) {
    pd *= nt[i] + 1.0;
    for (std::size_t k = i + 1; k < nt.size(); ++k) tr *= nt[i] * nt[k] - 1.0;
  }
  t[1] = pd.real();
  t[2] = tr.real();
  return t;
}

bool has_complex_nontrivial_pair_on_circle(const CyclePoint& p) {
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial && std::abs(p.multipliers[i].imag()) > 1e-6 &&
        std::abs(std::abs(p.multipliers[i]) - 1.0) < 1e-2)
      return true;
  return false;
}

}  // namespace stickslip
