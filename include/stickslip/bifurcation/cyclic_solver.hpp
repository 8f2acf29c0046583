// Direct solver for the bordered cyclic block-bidiagonal systems of periodic boundary value
// problems (the condensed collocation system of periodic.hpp), by sequential Householder
// elimination of the mesh unknowns.
//
// System, with unknowns x_0 .. x_n (blocks of N) and p (B border unknowns, e.g. period and
// parameter):
//     A_j x_j + C_j x_(j+1) + P_j p = r_j          j = 0 .. n-1      (N rows each)
//     E_0 x_0 + E_n x_n + E_p p     = r_c                            (N closing rows, x_0 - x_n)
//     sum_j W_j x_j + W_p p         = r_b                            (B dense border rows)
// Rows are numbered in that order (block rows, closing rows, border rows); unknowns as x_0 .. x_n,
// then p.
//
// Method (Wright, "Stable parallel elimination for boundary value ODEs", Numer. Math. 67 (1994)
// 521-535, in its sequential form; AUTO-07p's reduction of the condensed system is the same idea):
// keep N rows that couple x_0, the current x_j and p; stack them on block j; a Householder QR of
// the 2N x N columns of x_j eliminates x_j (its N pivot rows are kept for back-substitution) and
// leaves N rows in x_0, x_(j+1), p. Orthogonal transformations only, so no growth of the entries
// even when the monodromy matrix has entries of size 1e12 (a stiff cycle), where a shooting
// recursion x_(j+1) = -C_j^-1 (A_j x_j + ...) is hopelessly unstable. The border rows are folded
// onto the remaining unknowns with the same pivot rows. What is left is a dense (2N + B) system in
// x_0, x_n, p, solved by LU with full pivoting. Cost O(n N^3), memory O(n N (N + B)), and every
// matrix has a fixed size, so nothing is allocated per block.
//
// SparseLU on the same system (what periodic.hpp used before) costs about ten times as much for
// N = 3 (tests/test_cyclic_solver.cpp checks the two against each other and against a dense LU).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <vector>

namespace stickslip {

/// N: the block size (Eigen::Dynamic: set at run time from the blocks); B: border unknowns.
template <int N, int B>
class CyclicBorderedSolver {
 public:
  static constexpr bool fixed = N != Eigen::Dynamic;  ///< the block size is known at compile time
  static constexpr int N2 = fixed ? 2 * N : Eigen::Dynamic;  ///< rows of a stacked pair 2N
  static constexpr int W = fixed ? 2 * N + B : Eigen::Dynamic;  ///< columns of a block row
  using Block = Eigen::Matrix<double, N, W>;                    ///< [A_j C_j P_j]
  using Border = Eigen::Matrix<double, B, Eigen::Dynamic>;  ///< B x ((n + 1) N + B)
  using Vec = Eigen::VectorXd;  ///< a right-hand side or a solution

  /// Factorise. blocks[j] = [A_j C_j P_j]; closing = [E_0 E_n E_p]; border = [W_0 .. W_n W_p].
  /// Returns false if the system is singular to working precision or has non-finite entries.
  bool factorize(const std::vector<Block>& blocks, const Block& closing, const Border& border);

  /// Solve with the last factorisation; rhs and result in the row / unknown order above.
  Vec solve(const Vec& rhs) const;

  int blocks() const { return n_; }  ///< n, the block rows of the last factorisation

 private:
  int nd() const {
    if constexpr (fixed)
      return N;
    else
      return nd_;
  }
  struct Step {
    Eigen::HouseholderQR<Eigen::Matrix<double, N2, N>> qr;
    Eigen::Matrix<double, N, N> r;  // upper triangular pivot block
    Eigen::Matrix<double, N, W> s;  // pivot rows on x_0, x_(j+1), p
    Eigen::Matrix<double, B, N> g;  // border multipliers W_j R^-1
  };
  int n_ = 0;
  int nd_ = 0;
  std::vector<Step> steps_;
  Eigen::FullPivLU<Eigen::Matrix<double, W, W>> lu_;
};

// Out of the class, so that the explicit instantiations below are the only ones: instantiating
// Eigen's fixed-size Householder machinery is expensive to compile in every translation unit.
template <int N, int B>
bool CyclicBorderedSolver<N, B>::factorize(const std::vector<Block>& blocks, const Block& closing,
                                        const Border& border) {
  n_ = int(blocks.size());
  if (n_ < 1) return false;
  nd_ = int(blocks[0].rows());
  const int d = nd(), w = 2 * d + B;
  if (border.cols() != (n_ + 1) * d + B) return false;
  steps_.resize(std::size_t(n_));
  // Running rows: acc0 x_0 + accj x_j + accp p (j = 1 initially, from block 0).
  Eigen::Matrix<double, N, N> acc0 = blocks[0].template leftCols<N>(d);
  Eigen::Matrix<double, N, N> accj = blocks[0].template middleCols<N>(d, d);
  Eigen::Matrix<double, N, B> accp = blocks[0].template rightCols<B>();
  Eigen::Matrix<double, B, N> b0 = border.template leftCols<N>(d);
  Eigen::Matrix<double, B, N> bj = border.template middleCols<N>(d, d);
  Eigen::Matrix<double, B, B> bp = border.template rightCols<B>();
  Eigen::Matrix<double, N2, N> piv(2 * d, d);
  Eigen::Matrix<double, N2, W> rest(2 * d, w);  // columns x_0, x_(j+1), p
  const Eigen::Matrix<double, N, N> zero = Eigen::Matrix<double, N, N>::Zero(d, d);
  for (int j = 1; j < n_; ++j) {
    Step& s = steps_[std::size_t(j)];
    piv.template topRows<N>(d) = accj;
    piv.template bottomRows<N>(d) = blocks[std::size_t(j)].template leftCols<N>(d);
    rest.template topRows<N>(d) << acc0, zero, accp;
    rest.template bottomRows<N>(d) << zero, blocks[std::size_t(j)].template middleCols<N>(d, d),
        blocks[std::size_t(j)].template rightCols<B>();
    s.qr.compute(piv);
    rest.applyOnTheLeft(s.qr.householderQ().transpose());
    s.r = s.qr.matrixQR().template topRows<N>(d).template triangularView<Eigen::Upper>();
    for (int c = 0; c < d; ++c)
      if (!(std::abs(s.r(c, c)) > 0) || !std::isfinite(s.r(c, c))) return false;
    s.s = rest.template topRows<N>(d);
    acc0 = rest.template bottomRows<N>(d).template leftCols<N>(d);
    accj = rest.template bottomRows<N>(d).template middleCols<N>(d, d);
    accp = rest.template bottomRows<N>(d).template rightCols<B>();
    // Border: substitute x_j = R^-1 (t - S [x_0; x_(j+1); p]).
    s.g = s.r.template triangularView<Eigen::Upper>().template solve<Eigen::OnTheRight>(bj);
    b0 -= s.g * s.s.template leftCols<N>(d);
    bj = border.template middleCols<N>((j + 1) * d, d) - s.g * s.s.template middleCols<N>(d, d);
    bp -= s.g * s.s.template rightCols<B>();
  }
  // Dense system in (x_0, x_n, p).
  Eigen::Matrix<double, W, W> last(w, w);
  last.template topRows<N>(d) << acc0, accj, accp;
  last.template middleRows<N>(d, d) = closing;
  last.template bottomRows<B>() << b0, bj, bp;
  if (!last.allFinite()) return false;
  lu_.compute(last);
  return lu_.isInvertible();
}

template <int N, int B>
typename CyclicBorderedSolver<N, B>::Vec CyclicBorderedSolver<N, B>::solve(const Vec& rhs) const {
  const int d = nd(), w = 2 * d + B;
  std::vector<Eigen::Matrix<double, N, 1>> top{std::size_t(n_)};
  Eigen::Matrix<double, N, 1> acc = rhs.template segment<N>(0, d);
  Eigen::Matrix<double, B, 1> rb = rhs.template tail<B>();
  Eigen::Matrix<double, N2, 1> st(2 * d);
  for (int j = 1; j < n_; ++j) {
    const Step& s = steps_[std::size_t(j)];
    st << acc, rhs.template segment<N>(j * d, d);
    st.applyOnTheLeft(s.qr.householderQ().transpose());
    top[std::size_t(j)] = st.template segment<N>(0, d);
    acc = st.template segment<N>(d, d);
    rb -= s.g * top[std::size_t(j)];
  }
  Eigen::Matrix<double, W, 1> lr(w);
  lr << acc, rhs.template segment<N>(n_ * d, d), rb;
  const Eigen::Matrix<double, W, 1> z = lu_.solve(lr);
  Vec x((n_ + 1) * d + B);
  x.template segment<N>(0, d) = z.template segment<N>(0, d);
  x.template segment<N>(n_ * d, d) = z.template segment<N>(d, d);
  x.template tail<B>() = z.template tail<B>();
  Eigen::Matrix<double, W, 1> known(w);
  for (int j = n_ - 1; j >= 1; --j) {
    const Step& s = steps_[std::size_t(j)];
    known << x.template segment<N>(0, d), x.template segment<N>((j + 1) * d, d), x.template tail<B>();
    x.template segment<N>(j * d, d) =
        s.r.template triangularView<Eigen::Upper>().solve(top[std::size_t(j)] - s.s * known);
  }
  return x;
}

// Instantiated once, in src/bifurcation/cyclic_solver.cpp, for the state dimensions in use.
extern template class CyclicBorderedSolver<2, 2>;
extern template class CyclicBorderedSolver<3, 2>;
extern template class CyclicBorderedSolver<Eigen::Dynamic, 2>;

}  // namespace stickslip
