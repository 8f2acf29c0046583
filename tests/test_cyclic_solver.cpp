// Tests of the bordered cyclic block-bidiagonal solver (bifurcation/cyclic_solver.hpp) against a
// dense LU of the same system assembled as one matrix (the oracle), on random systems and on a
// stiff "shooting" system whose monodromy matrix has entries of size 1e30, where elimination
// without orthogonal pivoting loses every digit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "stickslip/bifurcation/cyclic_solver.hpp"

namespace stickslip {
namespace {

constexpr int N = 3, B = 2;
using Solver = CyclicBorderedSolver<N, B>;

struct System {
  std::vector<Solver::Block> blocks;
  Solver::Block closing;
  Solver::Border border;
  Eigen::MatrixXd dense() const {
    const int n = int(blocks.size()), size = (n + 1) * N + B;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
    for (int j = 0; j < n; ++j) {
      m.block(j * N, j * N, N, 2 * N) = blocks[std::size_t(j)].leftCols(2 * N);
      m.block(j * N, size - B, N, B) = blocks[std::size_t(j)].rightCols(B);
    }
    m.block(n * N, 0, N, N) = closing.leftCols(N);
    m.block(n * N, n * N, N, N) = closing.middleCols(N, N);
    m.block(n * N, size - B, N, B) = closing.rightCols(B);
    m.bottomRows(B) = border;
    return m;
  }
};

// Periodic-BVP shape: closing rows x_0 - x_n, random blocks and borders.
System random_system(int n, std::mt19937& gen) {
  std::normal_distribution<double> g;
  System s;
  s.blocks.resize(std::size_t(n));
  for (auto& b : s.blocks) b = Solver::Block::NullaryExpr([&] { return g(gen); });
  s.closing.setZero();
  s.closing.leftCols(N).setIdentity();
  s.closing.middleCols(N, N) = -Eigen::Matrix3d::Identity();
  s.border = Solver::Border::NullaryExpr(B, (n + 1) * N + B, [&] { return g(gen); });
  return s;
}

TEST(CyclicSolver, MatchesDenseLuOnRandomSystems) {
  std::mt19937 gen(20261213);  // fixed seed: reproducible
  for (int n : {1, 2, 3, 7, 50, 150}) {
    const System s = random_system(n, gen);
    Solver solver;
    ASSERT_TRUE(solver.factorize(s.blocks, s.closing, s.border)) << n;
    const Eigen::MatrixXd m = s.dense();
    const Eigen::FullPivLU<Eigen::MatrixXd> oracle(m);
    const double cond = m.norm() * oracle.inverse().norm();
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd r = Eigen::VectorXd::Random(m.rows());
      const Eigen::VectorXd x = solver.solve(r);
      const Eigen::VectorXd xd = oracle.solve(r);
      // Backward error at rounding level, and the same solution as the oracle to the accuracy
      // its condition number allows.
      EXPECT_LT((m * x - r).norm() / (m.norm() * x.norm() + r.norm()), 1e-14) << n;
      EXPECT_LT((x - xd).norm() / xd.norm(), 1e-14 * cond) << n << " cond " << cond;
    }
  }
}

TEST(CyclicSolver, StableOnAStiffShootingSystem) {
  // x_(j+1) = G x_j with G = diag(4, 1, 1/4) rotated, written as blocks [-G I 0]: over n = 50
  // blocks the monodromy has entries of size 4^50 = 1.3e30. With x_0 - x_n = 0 and bordered by the
  // phase-like rows below, the system is well conditioned in the unknowns it solves for, and the
  // sequential QR must solve it to rounding level.
  const int n = 50;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d g = rot * Eigen::Vector3d(4, 1, 0.25).asDiagonal() * rot.transpose();
  System s;
  s.blocks.resize(n);
  for (auto& b : s.blocks) {
    b.setZero();
    b.leftCols(N) = -g;
    b.middleCols(N, N).setIdentity();
    b.col(2 * N) = Eigen::Vector3d(1, -1, 0.5);  // a "period" column
  }
  s.closing.setZero();
  s.closing.leftCols(N).setIdentity();
  s.closing.middleCols(N, N) = -Eigen::Matrix3d::Identity();
  s.border = Solver::Border::Zero(B, (n + 1) * N + B);
  for (int j = 0; j <= n; ++j) s.border.block(0, j * N, 1, N) = Eigen::RowVector3d(1, 0, 0) / (n + 1);
  s.border(0, (n + 1) * N) = 1;
  s.border(1, (n + 1) * N + 1) = 1;
  Solver solver;
  ASSERT_TRUE(solver.factorize(s.blocks, s.closing, s.border));
  const Eigen::MatrixXd m = s.dense();
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(m.rows(), -1, 1);
  const Eigen::VectorXd x = solver.solve(r);
  EXPECT_LT((m * x - r).norm() / (m.norm() * x.norm() + r.norm()), 1e-14);
}

TEST(CyclicSolver, SingularSystemIsReported) {
  std::mt19937 gen(7);
  System s = random_system(5, gen);
  s.border.row(1) = s.border.row(0);  // two equal rows
  Solver solver;
  EXPECT_FALSE(solver.factorize(s.blocks, s.closing, s.border));
  s = random_system(5, gen);
  s.blocks[2](1, 4) = std::nan("");
  EXPECT_FALSE(solver.factorize(s.blocks, s.closing, s.border));
}

}  // namespace
}  // namespace stickslip
