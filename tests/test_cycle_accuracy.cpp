// The accuracy of the cycle branches past grazing (docs/periodic.md): mesh points on the crossings
// of v_r = 0 (collocation.hpp), and per-point error estimates that bound the true error.
//
// Oracles: closed forms for the mesh tools (crossings of sin(2 pi t) = 1/2, a piecewise-linear mesh
// map). The branches to sigma2 = 50 against the simulation: tests/test_cycle_convergence.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/floquet.hpp"
#include "stickslip/bifurcation/periodic.hpp"
#include "stickslip/core/autodiff.hpp"

#include <cstdio>
#include <type_traits>

namespace stickslip {
namespace {

constexpr double pi = std::numbers::pi;

// Node values of u(t) = sin(2 pi t) on `mesh` (degree m): the nodes t_j + i h_j / m.
Eigen::MatrixXd sine_nodes(const std::vector<double>& mesh, int m) {
  const int ntst = int(mesh.size()) - 1;
  Eigen::MatrixXd nodes(1, ntst * m + 1);
  for (int j = 0; j < ntst; ++j)
    for (int i = 0; i <= m; ++i)
      nodes(0, j * m + i) = std::sin(2 * pi * (mesh[j] + (mesh[j + 1] - mesh[j]) * i / m));
  return nodes;
}

TEST(Collocation, SwitchingCrossingsOfASine) {
  // sin(2 pi t) = 1/2 at t = 1/12 and 5/12 (exactly); the degree-4 interpolant on 40 intervals
  // is within (2 pi h)^5 / 5! ~ 1e-6 of the sine, so the crossings are to ~1e-7.
  const std::vector<double> mesh = uniform_mesh(40);
  const Eigen::MatrixXd nodes = sine_nodes(mesh, 4);
  const std::vector<double> c = switching_crossings(
      mesh, nodes, 4, [](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
        g.resize(1);
        g(0) = w(0) - 0.5;
      });
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0], 1.0 / 12, 1e-7);
  EXPECT_NEAR(c[1], 5.0 / 12, 1e-7);
  // A tangency (max of the sine = 1) is no crossing.
  const std::vector<double> none = switching_crossings(
      mesh, nodes, 4, [](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
        g.resize(1);
        g(0) = w(0) - 1.5;
      });
  EXPECT_TRUE(none.empty());
}

TEST(Collocation, SnapMeshMapsAnchorsOntoCrossingsMonotonically) {
  const std::vector<double> mesh = uniform_mesh(10);
  double moved = 0;
  std::vector<int> anchors;
  const std::vector<double> a = snap_mesh(mesh, {0.33, 0.71}, &moved, &anchors);
  ASSERT_EQ(anchors, (std::vector<int>{3, 7}));
  EXPECT_EQ(a[3], 0.33);
  EXPECT_EQ(a[7], 0.71);
  EXPECT_EQ(a[0], 0.0);
  EXPECT_EQ(a[10], 1.0);
  EXPECT_NEAR(moved, 0.03, 1e-15);
  // The piecewise-linear map: [0, 0.3] -> [0, 0.33] scales t_1 = 0.1 to 0.11.
  EXPECT_NEAR(a[1], 0.11, 1e-15);
  EXPECT_NEAR(a[5], 0.33 + (0.5 - 0.3) / 0.4 * (0.71 - 0.33), 1e-15);
  for (int j = 0; j < 10; ++j) EXPECT_LT(a[j], a[j + 1]);
  // The crossings moved on by more than half an interval (0.049 each; the next points are 0.425
  // and 0.8067, nearer): the same anchors follow them.
  const std::vector<double> b = snap_mesh(a, {0.379, 0.759}, &moved, &anchors);
  EXPECT_EQ(anchors, (std::vector<int>{3, 7}));
  EXPECT_EQ(b[3], 0.379);
  EXPECT_EQ(b[7], 0.759);
  // A crossing that wrapped around t = 0 is not followed by its old anchor (it would drag the
  // mesh across the period): the nearest free points are used instead.
  const std::vector<double> c = snap_mesh(b, {0.05, 0.39}, &moved, &anchors);
  EXPECT_EQ(anchors.size(), 2u);
  EXPECT_EQ(c[std::size_t(anchors[0])], 0.05);
  EXPECT_EQ(c[std::size_t(anchors[1])], 0.39);
  EXPECT_LT(moved, 0.1);
}

TEST(Collocation, AdaptedMeshHasTheCrossingsAsMeshPoints) {
  const std::vector<double> mesh = uniform_mesh(50);
  const Eigen::MatrixXd nodes = sine_nodes(mesh, 4);
  // A short piece (a stick phase) between two crossings keeps at least 3 intervals.
  const std::vector<double> kinks{0.2, 0.2037};
  const std::vector<double> a = adapted_mesh(mesh, nodes, 4, 60, 0.05, kinks);
  ASSERT_EQ(a.size(), 61u);
  int inside = 0;
  bool on0 = false, on1 = false;
  for (std::size_t j = 0; j + 1 < a.size(); ++j) {
    EXPECT_LT(a[j], a[j + 1]);
    if (a[j] >= 0.2 && a[j + 1] <= 0.2037) ++inside;
    on0 = on0 || a[j] == 0.2;
    on1 = on1 || a[j] == 0.2037;
  }
  EXPECT_TRUE(on0 && on1);
  EXPECT_GE(inside, 3);
  // Without crossings: the plain adaptation.
  EXPECT_EQ(adapted_mesh(mesh, nodes, 4, 60, 0.05, {}), adapted_mesh(mesh, nodes, 4, 60, 0.05));
}

TEST(CycleAccuracy, NoEstimateWhenSwitchedOff) {
  CycleOptions opt;
  opt.ntst = 50;
  opt.param_end = 86.8;
  opt.error_estimate = false;
  const CycleRun r = cycles(Parameters(), "sigma2", 86.76, opt);
  ASSERT_FALSE(r.branch.points.empty());
  EXPECT_TRUE(std::isnan(r.branch.points.back().period_error));
  EXPECT_EQ(r.branch.estimate_iterations, 0);
  opt.error_estimate = true;
  const CycleRun e = cycles(Parameters(), "sigma2", 86.76, opt);
  // Small smooth cycles (no crossing yet): order 2m, the estimate is tiny and positive.
  const CyclePoint& q = e.branch.points.back();
  EXPECT_EQ(q.crossings, 0);
  EXPECT_GT(q.period_error, 0);
  EXPECT_LT(q.period_error, 1e-9 * q.period);
  // Same points with or without estimates (the estimate leaves the branch alone).
  EXPECT_EQ(e.branch.points.size(), r.branch.points.size());
  EXPECT_EQ(q.period, r.branch.points.back().period);
}

// Saltation matrices (floquet.hpp), closed forms: S f- = f+ (the flow direction is carried across),
// a perturbation inside the surface (grad_g . d = 0) passes unchanged, det S = (grad_g . f+) /
// (grad_g . f-), and S = I where the field is continuous.
TEST(Floquet, SaltationMatrixCarriesTheFieldAcrossTheSurface) {
  const Eigen::Vector3d fm(1, 2, 0.5), fp(3, -1, 0.5), g(0.2, 1, 0);
  const Eigen::MatrixXd s = saltation_matrix(fm, fp, g);
  EXPECT_LT((s * fm - fp).norm(), 1e-15);
  const Eigen::Vector3d inside(1, -0.2, 7);  // g . inside = 0
  EXPECT_LT((s * inside - inside).norm(), 1e-15);
  EXPECT_NEAR(s.determinant(), g.dot(fp) / g.dot(fm), 1e-15);
  EXPECT_LT((saltation_matrix(fm, fm, g) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

// The unit circle as the cycle of planar fields that are piecewise smooth across y = 0, in
// polar form r' = a r (1 - r^2), theta' = w. Guess: the exact circle from angle 0.3 (no crossing at
// t = 0) on a uniform mesh.
template <class F>
CycleSolve circle_cycle(const F& field, double period, double mu, int ntst) {
  PeriodicOrbit g;
  g.mesh = uniform_mesh(ntst);
  g.ncol = 4;
  g.period = period;
  g.param = mu;
  g.nodes.resize(2, ntst * 4 + 1);
  for (int k = 0; k <= ntst * 4; ++k) {
    // The angle at time fraction t of the exact solution (w = 1 above y = 0, field-dependent below):
    // the guess only needs to be close; uniform angle is close enough.
    const double th = 0.3 + 2 * pi * k / (ntst * 4.0);
    g.nodes.col(k) << std::cos(th), std::sin(th);
  }
  CycleOptions o;
  o.ntst = ntst;
  o.adapt_every = 0;
  o.error_estimate = false;
  o.continuation.newton.tolerance = 1e-12;
  o.switching = [](const Eigen::VectorXd& w, double, Eigen::VectorXd& out) {
    out.resize(1);
    out(0) = w(1);
  };
  return solve_cycle_at<2>(field, g, mu, o);
}

double nontrivial_multiplier(const CyclePoint& p) {
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial) return p.multipliers[i].real();
  return NAN;
}

// A continuous field whose Jacobian jumps on y = 0 (LuGre's kind of kink): the radial rate a is
// mu above and 0.4 below. Exact: T = 2 pi, nontrivial multiplier exp(-2 pi (mu + 0.4)) (the radial
// variation decays like exp(-2 a t), for pi time units on each side).
TEST(SegmentedCycle, CircleWithAJumpInTheRadialRateHasTheExactMultiplier) {
  const auto field = [](const auto& u, const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    const T a = value_of(u[1]) > 0 ? mu : T(0.4);
    const T q = a * (1.0 - u[0] * u[0] - u[1] * u[1]);
    return std::array<T, 2>{-u[1] + q * u[0], u[0] + q * u[1]};
  };
  const double exact = std::exp(-2 * pi * (0.1 + 0.4));
  const CycleSolve s = circle_cycle(field, 2 * pi, 0.1, 40);
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.point.crossings, 2);
  EXPECT_NEAR(s.point.period, 2 * pi, 1e-11);
  EXPECT_NEAR(nontrivial_multiplier(s.point), exact, 1e-9);
}

// A field that jumps on y = 0: the angular speed is 1 above and 2 below (a Filippov field with a
// transversal crossing, no sliding). Exact: T = pi + pi / 2, nontrivial multiplier exp(-3 pi)
// (radial rate 1 for all of T). The segments' polynomials never straddle the jump; the saltation
// matrices diag(1, 1/2) and diag(1, 2) (in (x, y) at (1, 0) and (-1, 0)) carry the flow
// direction across, so the computed trivial multiplier is 1.
TEST(SegmentedCycle, CircleWithAJumpInTheSpeedHasTheExactPeriodAndMultipliers) {
  const auto field = [](const auto& u, const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    const T w = value_of(u[1]) > 0 ? mu : T(2.0);
    const T q = 1.0 - u[0] * u[0] - u[1] * u[1];
    return std::array<T, 2>{-w * u[1] + q * u[0], w * u[0] + q * u[1]};
  };
  const CycleSolve s = circle_cycle(field, 1.5 * pi, 1.0, 40);
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.point.crossings, 2);
  EXPECT_NEAR(s.point.period, 1.5 * pi, 1e-11);
  EXPECT_NEAR(nontrivial_multiplier(s.point), std::exp(-3 * pi), 1e-10);
  EXPECT_LT(s.point.trivial_error, 1e-8);
  std::printf("speed jump: T - 1.5 pi = %.3e, multiplier - exp(-3 pi) = %.3e, trivial error %.3e\n",
              s.point.period - 1.5 * pi, nontrivial_multiplier(s.point) - std::exp(-3 * pi),
              s.point.trivial_error);
}

// A field that jumps on y = 0 with a speed that varies along the lower half: angular speed 1
// above, 2 + c x below (c = 0.5), radial rate 1 - r^2 on both sides. The orbit is the unit circle,
// T = pi + pi / sqrt(4 - c^2). Its nontrivial multiplier is exp(-2 T): the radial variation
// decays like exp(-2 t) on both sides, and a speed change does not change the return map. The
// two saltation matrices matter here, unlike in the tests above: in the plane the nontrivial
// multiplier is det M = exp(int div f dt) det S_A det S_B, where int div f dt = -2 T +
// ln((2 + c) / (2 - c)) (div f = -2 - y w'(x) on the orbit) and det S_A det S_B = (n.f+ / n.f-)
// at (1, 0) times that at (-1, 0) = (1 / (2 + c)) (2 - c): they cancel only together. Without
// the saltation matrices the multiplier would be exp(-2 T) (2 + c) / (2 - c), 1.67 times too large.
TEST(SegmentedCycle, SaltationMatricesGiveTheMultiplierOfAFieldWhoseSpeedVariesAcrossTheJump) {
  static constexpr double c = 0.5;  // (static: the field lambda reads it without a capture)
  const auto field = [](const auto& u, const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    const T w = value_of(u[1]) > 0 ? mu : 2.0 + c * u[0];
    const T q = 1.0 - u[0] * u[0] - u[1] * u[1];
    return std::array<T, 2>{-w * u[1] + q * u[0], w * u[0] + q * u[1]};
  };
  const double period = pi + pi / std::sqrt(4 - c * c);
  const CycleSolve s = circle_cycle(field, period, 1.0, 40);
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.point.crossings, 2);
  EXPECT_NEAR(s.point.period, period, 1e-11);
  EXPECT_NEAR(nontrivial_multiplier(s.point), std::exp(-2 * period), 1e-10);
  EXPECT_LT(s.point.trivial_error, 1e-8);
  std::printf("varying speed: T error %.3e, multiplier %.15g (exact %.15g), trivial error %.3e\n",
              s.point.period - period, nontrivial_multiplier(s.point), std::exp(-2 * period),
              s.point.trivial_error);
}

}  // namespace
}  // namespace stickslip
