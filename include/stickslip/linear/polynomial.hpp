// Characteristic polynomial, Hurwitz determinants and the Routh-Hurwitz verdict, for any dimension.
//
// Characteristic polynomial of an n x n matrix A, monic, highest power first:
//   det(lambda I - A) = a_0 lambda^n + a_1 lambda^(n-1) + ... + a_n,   a_0 = 1.
// In the paper's notation for n = 3 (Eq. 10): a_1 = l2, a_2 = l1, a_3 = l0, i.e. a_i = l_(n-i).
// Computed by the Faddeev-LeVerrier recursion (M_0 = 0; M_k = A M_(k-1) + a_(k-1) I,
// a_k = -tr(A M_k) / k), which uses only ring operations and so works with AutoDiff scalars.
//
// Hurwitz matrix H (n x n), H_ij = a_(2j - i) (1-based, a_k = 0 outside 0..n); the Hurwitz
// determinants are its leading principal minors Delta_k, k = 1..n. For n = 3:
//   Delta_1 = a_1 = l2,  Delta_2 = a_1 a_2 - a_0 a_3 = l1 l2 - l0,  Delta_3 = a_3 Delta_2.
// NB: the paper's figures label these one higher (its Fig. 2 "Delta_2" is our Delta_1 = l2, its
// Fig. 3 "Delta_3" is our Delta_2 = l1 l2 - l0). We use the standard indexing, as Liu (1994) does.
//
// Routh-Hurwitz (a_0 > 0): all roots have negative real part iff Delta_k > 0 for k = 1..n.
// Reported as conditions: l_j > 0 for j = 0..n-1 (necessary), then Delta_k > 0 for k = 2..n-1
// (Delta_1 = l_(n-1) and Delta_n = l_0 Delta_(n-1) add nothing new); stable iff all hold.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <complex>
#include <string>
#include <vector>

namespace stickslip {

/// A run-time-sized column vector of scalar S (coefficients, Hurwitz determinants).
template <class S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// Coefficients of det(lambda I - A), highest power first, a_0 = 1 included (size n + 1).
/// Faddeev-LeVerrier for any n (a dynamic-size matrix always takes it); invariants for fixed n = 3.
template <class Derived>
auto characteristic_polynomial(const Eigen::MatrixBase<Derived>& a) {
  using S = typename Derived::Scalar;
  constexpr int N = Derived::RowsAtCompileTime;
  constexpr int NP1 = (N == Eigen::Dynamic) ? Eigen::Dynamic : N + 1;
  using Mat = Eigen::Matrix<S, N, N>;
  const Eigen::Index n = a.rows();
  Eigen::Matrix<S, NP1, 1> c(n + 1);
  c(0) = S(1.0);
  if constexpr (N == 3) {
    // The same coefficients from the invariants (-trace, sum of principal 2x2 minors, -det):
    // exact for any 3x3 matrix and ~10x cheaper than the recursion in region maps. Tests check
    // that both paths agree.
    c(1) = -(a(0, 0) + a(1, 1) + a(2, 2));
    c(2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0) + a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0) +
           a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
    c(3) = -(a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
             a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
             a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0)));
  } else {
    // (An else branch, not code after a return: the recursion's matrix products are then not
    // instantiated for n = 3, which keeps Eigen's product kernels out of every model's code.)
    Mat m = Mat::Zero(n, n);
    const Mat ad = a;
    for (Eigen::Index k = 1; k <= n; ++k) {
      m = ad * m;
      m.diagonal().array() += c(k - 1);
      const Mat am = ad * m;
      c(k) = -am.trace() / S(static_cast<double>(k));
    }
  }
  return c;
}

/// Hurwitz determinants Delta_1 .. Delta_n of a polynomial given highest power first (size n+1).
template <class Derived>
auto hurwitz_determinants(const Eigen::MatrixBase<Derived>& coeffs) {
  using S = typename Derived::Scalar;
  constexpr int NP1 = Derived::RowsAtCompileTime;
  constexpr int N = (NP1 == Eigen::Dynamic) ? Eigen::Dynamic : NP1 - 1;
  const Eigen::Index n = coeffs.size() - 1;
  auto a = [&](Eigen::Index i) -> S { return (i >= 0 && i <= n) ? S(coeffs(i)) : S(0.0); };
  Eigen::Matrix<S, N, 1> delta(n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    if (k == 1) {
      delta(0) = a(1);
    } else if (k == 2) {
      delta(1) = a(1) * a(2) - a(0) * a(3);
    } else if (k == n) {
      delta(k - 1) = a(n) * delta(k - 2);  // the last column of H is (0, ..., 0, a_n)
    } else if constexpr (N == Eigen::Dynamic || N > 3) {
      Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> h(k, k);
      for (Eigen::Index i = 0; i < k; ++i)
        for (Eigen::Index j = 0; j < k; ++j) h(i, j) = a(2 * (j + 1) - (i + 1));
      delta(k - 1) = h.determinant();
    }
  }
  return delta;
}

/// One condition of the Routh-Hurwitz test, e.g. "l0 > 0" or "Delta_2 > 0".
struct Condition {
  std::string name;     ///< e.g. "l0 > 0"
  double value = 0;     ///< the coefficient or determinant
  bool holds = false;   ///< value > 0
};

/// Index of the first Routh-Hurwitz condition that fails, or -1 if the polynomial is Hurwitz
/// (stable). Index j < n is "l_j > 0"; index n + k - 2 is "Delta_k > 0" (k = 2..n-1). No allocation:
/// this is the inner loop of region maps.
template <class C, class D>
int first_failed_condition(const Eigen::MatrixBase<C>& coeffs, const Eigen::MatrixBase<D>& delta) {
  const Eigen::Index n = coeffs.size() - 1;
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(coeffs(n - j) > 0)) return static_cast<int>(j);
  for (Eigen::Index k = 2; k <= n - 1; ++k)
    if (!(delta(k - 1) > 0)) return static_cast<int>(n + k - 2);
  return -1;
}

/// Name of condition index i for a degree-n polynomial ("l0 > 0", "Delta_2 > 0").
std::string condition_name(int index, int degree);

/// Every Routh-Hurwitz condition with its value (see first_failed_condition for the order).
std::vector<Condition> routh_hurwitz_conditions(const Vector<double>& coeffs,
                                                const Vector<double>& delta);

/// Roots of the polynomial (highest power first), as eigenvalues of its companion matrix, sorted
/// by decreasing real part, then decreasing imaginary part.
std::vector<std::complex<double>> polynomial_roots(const Vector<double>& coeffs);

/// Eigenvalues of a real square matrix (Eigen::EigenSolver), sorted like polynomial_roots. A
/// matrix with non-finite entries, or one on which the solver does not converge, gives NaN
/// eigenvalues (never uninitialised values); eigenvalues_ok says which.
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& a);
/// All finite (the solver converged on a finite matrix).
bool eigenvalues_ok(const std::vector<std::complex<double>>& ev);

/// d lambda / dmu = (v^T (dA/dmu) u) / (v^T u) for the eigenvalue lambda of a nearest `near`, with
/// u and v its right and left eigenvectors (first-order perturbation of a simple eigenvalue).
/// NaN if the solver fails or v^T u = 0 (a defective eigenvalue).
std::complex<double> eigenvalue_derivative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& da,
                                           std::complex<double> near);

}  // namespace stickslip
