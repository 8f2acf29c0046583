// Eigen-decompositions of small real matrices of a fixed (or run-time) size, compiled once per
// size in the library (src/linear/spectrum.cpp, for n = 2, 3 and run-time sizes; other fixed
// sizes go through the run-time one) rather than in every model's code: Eigen's EigenSolver is
// among the most expensive templates to instantiate. The fixed-size solver is kept for n = 3:
// its arithmetic gives the paper's model's golden values bit for bit (tests/test_golden.cpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>

namespace stickslip {

/// The eigenvalues of a real N x N matrix and, when asked for, its eigenvectors.
template <int N>
struct EigenDecomposition {
  bool ok = false;  ///< the solver converged on a finite matrix
  Eigen::Matrix<std::complex<double>, N, 1> values;  ///< the eigenvalues
  Eigen::Matrix<std::complex<double>, N, N> vectors;  ///< columns (when asked for)
};

namespace detail {
template <int N>
EigenDecomposition<N> eigen_decomposition_compiled(const Eigen::Matrix<double, N, N>& a,
                                                   bool vectors);
extern template EigenDecomposition<2> eigen_decomposition_compiled<2>(const Eigen::Matrix2d&, bool);
extern template EigenDecomposition<3> eigen_decomposition_compiled<3>(const Eigen::Matrix3d&, bool);
extern template EigenDecomposition<Eigen::Dynamic> eigen_decomposition_compiled<Eigen::Dynamic>(
    const Eigen::MatrixXd&, bool);
}  // namespace detail

/// The critical pair of a spectrum at a (candidate) Hopf point: the index of the eigenvalue with
/// positive imaginary part closest to the imaginary axis (the first of equals), -1 when no
/// eigenvalue is complex. One rule for the Hopf scan (hopf.cpp), l1 (lyapunov_impl.hpp) and the
/// start of a cycle branch (periodic.hpp). `values`: anything with size() and operator[] or
/// operator() of std::complex<double> (an Eigen vector, a std::vector).
template <class V>
long critical_pair_index(const V& values) {
  long k = -1;
  double best = 0;
  const long n = static_cast<long>(values.size());
  for (long i = 0; i < n; ++i) {
    const std::complex<double> e = values[static_cast<std::size_t>(i)];
    if (e.imag() > 0 && (k < 0 || std::abs(e.real()) < best)) {
      k = i;
      best = std::abs(e.real());
    }
  }
  return k;
}

/// Eigenvalues (and eigenvectors if `vectors`) of a by Eigen::EigenSolver.
template <int N>
EigenDecomposition<N> eigen_decomposition(const Eigen::Matrix<double, N, N>& a, bool vectors) {
  if constexpr (N == 2 || N == 3 || N == Eigen::Dynamic) {
    return detail::eigen_decomposition_compiled<N>(a, vectors);
  } else {
    const auto d = detail::eigen_decomposition_compiled<Eigen::Dynamic>(Eigen::MatrixXd(a), vectors);
    EigenDecomposition<N> out;
    out.ok = d.ok;
    if (d.ok) {
      out.values = d.values;
      if (vectors) out.vectors = d.vectors;
    }
    return out;
  }
}

/// max |lambda| (infinity if the solver fails).
template <int N>
double spectral_radius_of(const Eigen::Matrix<double, N, N>& a) {
  const EigenDecomposition<N> d = eigen_decomposition<N>(a, false);
  if (!d.ok) return std::numeric_limits<double>::infinity();
  return d.values.cwiseAbs().maxCoeff();
}

/// Every eigenvalue has Re < 0 (false if the solver fails).
template <int N>
bool all_eigenvalues_stable(const Eigen::Matrix<double, N, N>& a) {
  const EigenDecomposition<N> d = eigen_decomposition<N>(a, false);
  return d.ok && (d.values.real().array() < 0).all();
}

}  // namespace stickslip
