#include "stickslip/linear/polynomial.hpp"

#include "stickslip/linear/spectrum.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

namespace stickslip {

std::string condition_name(int index, int degree) {
  if (index < degree) return fmt::format("l{} > 0", index);
  return fmt::format("Delta_{} > 0", index - degree + 2);
}

std::vector<Condition> routh_hurwitz_conditions(const Vector<double>& coeffs,
                                                const Vector<double>& delta) {
  const int n = static_cast<int>(coeffs.size()) - 1;
  std::vector<Condition> out;
  for (int j = 0; j < n; ++j) {
    const double v = coeffs(n - j);
    out.push_back({condition_name(j, n), v, v > 0});
  }
  for (int k = 2; k <= n - 1; ++k) {
    const double v = delta(k - 1);
    out.push_back({condition_name(n + k - 2, n), v, v > 0});
  }
  return out;
}

namespace {
void sort_spectrum(std::vector<std::complex<double>>& v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
}
}  // namespace

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& a) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::complex<double>> out(static_cast<std::size_t>(a.rows()), {nan, nan});
  if (!a.allFinite()) return out;
  const EigenDecomposition<Eigen::Dynamic> d = eigen_decomposition<Eigen::Dynamic>(a, false);
  // Without this check a failed decomposition leaves uninitialised values.
  if (!d.ok) return out;
  const Eigen::VectorXcd& ev = d.values;
  out.assign(ev.data(), ev.data() + ev.size());
  sort_spectrum(out);
  return out;
}

bool eigenvalues_ok(const std::vector<std::complex<double>>& ev) {
  for (const auto& e : ev)
    if (!std::isfinite(e.real()) || !std::isfinite(e.imag())) return false;
  return true;
}

std::complex<double> eigenvalue_derivative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& da,
                                           std::complex<double> near) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!a.allFinite() || !da.allFinite()) return {nan, nan};
  const EigenDecomposition<Eigen::Dynamic> es = eigen_decomposition<Eigen::Dynamic>(a, true);
  if (!es.ok) return {nan, nan};
  Eigen::Index k = 0;
  (es.values.array() - near).abs().minCoeff(&k);
  const Eigen::MatrixXcd& vecs = es.vectors;
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(vecs);
  if (!lu.isInvertible()) return {nan, nan};
  // Row k of V^-1 is the left eigenvector v^T normalised so that v^T u = 1.
  const Eigen::RowVectorXcd left = lu.inverse().row(k);
  const Eigen::VectorXcd right = vecs.col(k);
  return std::complex<double>(left * da.cast<std::complex<double>>() * right) /
         std::complex<double>(left * right);
}

std::vector<std::complex<double>> polynomial_roots(const Vector<double>& coeffs) {
  const Eigen::Index n = coeffs.size() - 1;
  if (n < 1) return {};
  // Companion matrix of the monic polynomial: its eigenvalues are the roots.
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) c(0, j) = -coeffs(j + 1) / coeffs(0);
  for (Eigen::Index i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  return eigenvalues(c);
}

}  // namespace stickslip
