// The continuation engine (bifurcation/continuation.hpp) on curves whose zero sets are known in
// closed form: a circle (closed), a line across the window (two edge ends, exact end points), a
// parabola that folds back in u0 (followed through the turn), a field that is NaN beyond a line
// (step size collapse), a seed with no gradient, the chord locator against an exact zero, the
// zeros of a test function located during the march, natural continuation of a known solution
// branch, and the PALC of a problem in vectors (palc.hpp) with its tests' zeros located.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include <cmath>

#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/bifurcation/palc.hpp"

namespace stickslip {
namespace {

struct Circle final : PlaneCurveProblem {
  double cx = 0.5, cy = 0.5, r = 0.3;
  Eval eval(const WindowPoint& u) const override {
    const double dx = u[0] - cx, dy = u[1] - cy;
    return {dx * dx + dy * dy - r * r, {2 * dx, 2 * dy}};
  }
};

// u1 = 0.2 + 0.5 u0: enters at u0 = 0 (u1 = 0.2) and leaves at u0 = 1 (u1 = 0.7).
struct Line final : PlaneCurveProblem {
  Eval eval(const WindowPoint& u) const override { return {u[1] - 0.2 - 0.5 * u[0], {-0.5, 1.0}}; }
};

// u0 = 0.8 - 3 (u1 - 0.5)^2: a fold in u0 at u1 = 0.5 (the curve turns back in u0).
struct Parabola final : PlaneCurveProblem {
  Eval eval(const WindowPoint& u) const override {
    const double d = u[1] - 0.5;
    return {u[0] - 0.8 + 3 * d * d, {1.0, 6 * d}};
  }
};

// The line u1 = 0.5, NaN for u0 > 0.6: the march to the right must stop with a step collapse.
struct BrokenLine final : PlaneCurveProblem {
  Eval eval(const WindowPoint& u) const override {
    if (u[0] > 0.6) return {std::nan(""), {std::nan(""), std::nan("")}};
    return {u[1] - 0.5, {0.0, 1.0}};
  }
};

TEST(Continuation, CircleClosesOnItselfWithEveryPointOnIt) {
  const Circle c;
  const ContinuationParams cp;
  const PlaneCurve pc = continue_plane_curve(c, {0.8, 0.5}, cp);
  EXPECT_TRUE(pc.closed);
  EXPECT_EQ(pc.ends, (CurveEnds{CurveEnd::closed, CurveEnd::closed}));
  EXPECT_EQ(to_string(pc.ends), "closed");
  // Closed form: (u0 - 0.5)^2 + (u1 - 0.5)^2 = 0.09 at every point (Newton tolerance 1e-14).
  for (const auto& p : pc.points) EXPECT_NEAR(std::hypot(p[0] - 0.5, p[1] - 0.5), 0.3, 1e-13);
  // The closing point is the start itself; the steps cover the circumference 2 pi r at a step
  // of at most max_step (after the ramp from first_step), so at least 2 pi 0.3 / 0.01 = 188.5.
  EXPECT_EQ(pc.points.front(), pc.points.back());
  EXPECT_GE(pc.points.size(), 189u);
  EXPECT_LE(pc.points.size(), 220u);
  EXPECT_EQ(pc.stats.steps + 1, pc.points.size());
  EXPECT_EQ(pc.stats.rejected, 0u);  // a radius of 30 steps turns 1.9 degrees per step
  EXPECT_GT(pc.stats.newton_iterations, pc.stats.steps);  // at least one update per step
  EXPECT_GE(pc.stats.evaluations, pc.stats.newton_iterations);
}

TEST(Continuation, LineEndsOnBothEdgesExactly) {
  const Line l;
  ContinuationParams cp;
  const PlaneCurve pc = continue_plane_curve(l, {0.5, 0.45}, cp);
  EXPECT_FALSE(pc.closed);
  EXPECT_EQ(to_string(pc.ends), "edge");
  ASSERT_GE(pc.points.size(), 3u);
  // Ends on the edges u0 = 0 and u0 = 1, at the line's values there (0.2 and 0.7).
  const auto a = pc.points.front(), b = pc.points.back();
  EXPECT_DOUBLE_EQ(std::min(a[0], b[0]), 0.0);
  EXPECT_DOUBLE_EQ(std::max(a[0], b[0]), 1.0);
  const auto& lo = a[0] < b[0] ? a : b;
  const auto& hi = a[0] < b[0] ? b : a;
  EXPECT_NEAR(lo[1], 0.2, 1e-15);
  EXPECT_NEAR(hi[1], 0.7, 1e-15);
  // Monotone along the line, no point twice.
  for (std::size_t k = 1; k < pc.points.size(); ++k)
    EXPECT_GT(std::abs(pc.points[k][0] - pc.points[k - 1][0]), 0.0);
  EXPECT_EQ(pc.stats.steps + 1, pc.points.size());
}

TEST(Continuation, FollowsTheCurveThroughAFold) {
  const Parabola p;
  const PlaneCurve pc = continue_plane_curve(p, {0.8 - 3 * 0.04, 0.3}, ContinuationParams{});
  EXPECT_EQ(to_string(pc.ends), "edge");
  // Both branches of the parabola are traced: u1 from below 0.5 to above it, through the fold at
  // u0 = 0.8, where u0 turns back. The ends are on the edges u1 = 0 and u1 = 1, where
  // u0 = 0.8 - 3 0.25 = 0.05.
  double max_u0 = 0;
  for (const auto& q : pc.points) {
    EXPECT_NEAR(q[0], 0.8 - 3 * (q[1] - 0.5) * (q[1] - 0.5), 1e-13);
    max_u0 = std::max(max_u0, q[0]);
  }
  EXPECT_NEAR(max_u0, 0.8, 1e-4);  // the fold is passed within one step
  const auto a = pc.points.front(), b = pc.points.back();
  EXPECT_DOUBLE_EQ(std::min(a[1], b[1]), 0.0);
  EXPECT_DOUBLE_EQ(std::max(a[1], b[1]), 1.0);
  EXPECT_NEAR(a[0], 0.05, 1e-14);
  EXPECT_NEAR(b[0], 0.05, 1e-14);
}

TEST(Continuation, NaNBeyondALineIsAStepCollapseOnThatSideOnly) {
  const BrokenLine l;
  ContinuationParams cp;
  cp.min_step = 1e-6;
  const PlaneCurve pc = continue_plane_curve(l, {0.3, 0.5}, cp);
  // dir = +1 marches along (-g_y, g_x) = (-1, 0): to the left edge; backward to the right, into NaN.
  EXPECT_EQ(pc.ends.forward, CurveEnd::edge);
  EXPECT_EQ(pc.ends.backward, CurveEnd::step_collapse);
  EXPECT_EQ(to_string(pc.ends), "step size collapse/edge");
  EXPECT_GT(pc.stats.rejected, 0u);
  // The last point before the NaN region is within a step of u0 = 0.6.
  EXPECT_LE(pc.points.front()[0], 0.6);
  EXPECT_GT(pc.points.front()[0], 0.6 - 0.0101);
}

TEST(Continuation, ASeedWithoutAGradientIsABadSeed) {
  const Circle c;
  const PlaneCurve pc = continue_plane_curve(c, {0.5, 0.5}, ContinuationParams{});  // the centre
  EXPECT_TRUE(pc.points.empty());
  EXPECT_EQ(to_string(pc.ends), "bad seed");
  WindowPoint u{0.5, 0.5};
  ContinuationStats st;
  EXPECT_FALSE(correct_seed(c, u, NewtonParams{}, st));
  WindowPoint v{0.85, 0.52};  // near the circle: onto it along the gradient
  EXPECT_TRUE(correct_seed(c, v, NewtonParams{}, st));
  EXPECT_NEAR(std::hypot(v[0] - 0.5, v[1] - 0.5), 0.3, 1e-15);
}

TEST(Continuation, LocatorFindsTheZeroOfATestFunctionOnTheCurve) {
  const Circle c;
  // Two points of the circle on either side of u0 = 0.5 (top half): the test u0 - 0.5 vanishes at
  // the top, (0.5, 0.8), exactly.
  const double a = 0.1;
  const WindowPoint ua{0.5 - 0.3 * std::sin(a), 0.5 + 0.3 * std::cos(a)};
  const WindowPoint ub{0.5 + 0.3 * std::sin(2 * a), 0.5 + 0.3 * std::cos(2 * a)};
  auto test = [](const WindowPoint& u) { return u[0] - 0.5; };
  WindowPoint at{};
  ContinuationStats st;
  ASSERT_TRUE(locate_on_chord(c, ua, ub, test(ua), test(ub), test, 1e-12, NewtonParams{}, at, st));
  EXPECT_NEAR(at[0], 0.5, 1e-12);
  EXPECT_NEAR(at[1], 0.8, 1e-12);
  EXPECT_GT(st.evaluations, 0u);  // the trials' correctors count
  // NaN inside the bracket is numerical trouble: false, nothing thrown.
  auto bad = [](const WindowPoint&) { return std::nan(""); };
  EXPECT_FALSE(locate_on_chord(c, ua, ub, -1.0, 1.0, bad, 1e-12, NewtonParams{}, at, st));
}

// The engine's locator on a function with a known zero: s^3 - 2 on [1, 2] has its zero at 2^(1/3).
// Illinois converges superlinearly (order ~1.44): the bracket reaches 1e-13 well within 40 trials.
TEST(Continuation, IllinoisLocatorConvergesToTheZeroAndStopsOnAFailedTrial) {
  auto f = [](double s) { return s * s * s - 2.0; };
  double last = 0;
  auto trial = [&](double s) -> std::optional<double> {
    last = s;
    return f(s);
  };
  LocatorParams lp;
  lp.max_iterations = 40;
  lp.width_tol = 1e-13;
  lp.residual_tol = 0;  // the bracket or an exact zero decides
  const Located at = locate_zero(trial, 1.0, 2.0, f(1.0), f(2.0), lp);
  EXPECT_TRUE(at.refined);
  EXPECT_LT(at.trials, 12);  // 8 here; plain regula falsi needs 33 to reach 1e-13 of the zero
  EXPECT_NEAR(last, std::cbrt(2.0), 1e-13);
  // A trial whose corrector fails ends the location, unrefined.
  int calls = 0;
  auto failing = [&](double s) -> std::optional<double> {
    if (++calls == 3) return std::nullopt;
    return f(s);
  };
  const Located stopped = locate_zero(failing, 1.0, 2.0, f(1.0), f(2.0), lp);
  EXPECT_FALSE(stopped.refined);
  EXPECT_EQ(stopped.trials, 2);
}

// Sign changes counted against the last value above the noise floor: values at rounding level
// neither start nor end a bracket, and a change across them is not adjacent.
TEST(Continuation, TestFunctionWatchSkipsTheNoiseFloor) {
  TestFunctionWatch w(1e-10);
  EXPECT_FALSE(w.update(1.0, 0));
  EXPECT_FALSE(w.update(0.5, 1));
  const auto c1 = w.update(-0.5, 2);  // adjacent: between points 1 and 2
  ASSERT_TRUE(c1);
  EXPECT_TRUE(c1->adjacent);
  EXPECT_EQ(c1->since, 1u);
  EXPECT_FALSE(w.update(1e-12, 3));   // noise: skipped
  EXPECT_FALSE(w.update(std::nan(""), 4));
  const auto c2 = w.update(0.25, 5);  // the change since point 2, across the skipped ones
  ASSERT_TRUE(c2);
  EXPECT_FALSE(c2->adjacent);
  EXPECT_EQ(c2->since, 2u);
}

// The step rule of the cycle branches: grow after an easy correction, shrink after a hard one,
// within [min_step, max_step]; without grow_by_iterations (plane curves) always grow.
TEST(Continuation, StepRuleGrowsAndShrinksByTheCorrectorsIterations) {
  ContinuationParams p;
  p.max_step = 1.0;
  p.min_step = 0.1;
  p.growth = 2.0;
  p.grow_by_iterations = true;
  p.newton.max_iterations = 8;
  EXPECT_DOUBLE_EQ(p.accepted(0.3, 4), 0.6);   // 2 * 4 <= 8: grow
  EXPECT_DOUBLE_EQ(p.accepted(0.8, 2), 1.0);   // capped at max_step
  EXPECT_DOUBLE_EQ(p.accepted(0.3, 5), 0.3);   // in between: keep
  EXPECT_DOUBLE_EQ(p.accepted(0.3, 6), 0.21);  // 4 * 6 >= 3 * 8: shrink by 0.7
  EXPECT_DOUBLE_EQ(p.accepted(0.12, 7), 0.1);  // not below min_step
  EXPECT_DOUBLE_EQ(p.rejected(0.3), 0.15);
  p.grow_by_iterations = false;
  EXPECT_DOUBLE_EQ(p.accepted(0.3, 100), 0.6);
}

// The zeros of a test function located during the march (PlaneCurveTest), in the order of the
// listed curve whichever direction of the march found them. The line u1 = 0.2 + 0.5 u0 with the
// test (u0 - 0.3) (u0 - 0.8): the forward march (to u0 = 0) passes 0.3, the backward one (to
// u0 = 1) 0.8; exact zeros (0.3, 0.35) and (0.8, 0.6), the second listed first.
TEST(Continuation, ZerosOfATestFunctionAreLocatedDuringTheMarchInTheCurvesOrder) {
  struct Quadratic final : PlaneCurveTest {
    int calls = 0;
    double value(const WindowPoint& u) override {
      ++calls;
      return (u[0] - 0.3) * (u[0] - 0.8);
    }
  } test;
  const Line l;
  const PlaneCurve pc = continue_plane_curve(l, {0.5, 0.45}, ContinuationParams{}, &test);
  ASSERT_EQ(pc.tests.size(), pc.points.size());
  for (std::size_t k = 0; k < pc.points.size(); ++k)
    EXPECT_EQ(pc.tests[k], (pc.points[k][0] - 0.3) * (pc.points[k][0] - 0.8)) << k;
  ASSERT_EQ(pc.zeros.size(), 2u);
  const double want[2][2] = {{0.8, 0.6}, {0.3, 0.35}};
  for (std::size_t i = 0; i < 2; ++i) {
    const PlaneCurveZero& z = pc.zeros[i];
    EXPECT_NEAR(z.u[0], want[i][0], 1e-12) << i;
    EXPECT_NEAR(z.u[1], want[i][1], 1e-12) << i;
    // Between the listed points of its segment.
    ASSERT_LT(z.segment + 1, pc.points.size());
    const double a = pc.points[z.segment][0], b = pc.points[z.segment + 1][0];
    EXPECT_LE(std::min(a, b), z.u[0]) << i;
    EXPECT_GE(std::max(a, b), z.u[0]) << i;
  }
  // Without a test: the same curve, no tests, no zeros.
  const PlaneCurve bare = continue_plane_curve(l, {0.5, 0.45}, ContinuationParams{});
  EXPECT_EQ(bare.points, pc.points);
  EXPECT_TRUE(bare.tests.empty());
  EXPECT_TRUE(bare.zeros.empty());
  // The closed circle (marched one way): the test u0 - 0.5 vanishes at its top and bottom.
  struct Vertical final : PlaneCurveTest {
    double value(const WindowPoint& u) override { return u[0] - 0.5; }
  } v;
  const PlaneCurve circle = continue_plane_curve(Circle{}, {0.8, 0.5}, ContinuationParams{}, &v);
  ASSERT_TRUE(circle.closed);
  ASSERT_EQ(circle.zeros.size(), 2u);
  EXPECT_NEAR(circle.zeros[0].u[0], 0.5, 1e-12);
  EXPECT_NEAR(std::abs(circle.zeros[0].u[1] - 0.5), 0.3, 1e-12);
  EXPECT_NEAR(circle.zeros[1].u[1], 1.0 - circle.zeros[0].u[1], 1e-12);
  EXPECT_LT(circle.zeros[0].segment, circle.zeros[1].segment);
}

// Natural continuation (secant predictor, fixed-parameter corrector) of the branch x = sqrt(p)
// from p = 1 to 4, with a corrector that converges only from within 0.05 of the branch: the
// march halves the step where the secant misses and grows it (by 2) where it hits, ends exactly
// at p = 4 on x = 2, runs finalise before every trial and restore after every failure.
TEST(Continuation, NaturalContinuationFollowsAKnownBranchToItsTarget) {
  struct Sqrt {
    int corrections = 0, finalised = 0, restored = 0;
    double cap = INFINITY;  // the corrector fails beyond this parameter
    bool correct(Eigen::VectorXd& y, double p) {
      ++corrections;
      if (p > cap || !(std::abs(y(0) - std::sqrt(p)) < 0.05)) return false;
      y(0) = std::sqrt(p);
      return true;
    }
    bool finalise(Eigen::VectorXd&) {
      ++finalised;
      return false;
    }
    void restore(const Eigen::VectorXd&) { ++restored; }
  } branch;
  ContinuationParams cp;
  cp.first_step = 1.5;
  cp.max_step = INFINITY;
  cp.min_step = 1e-6;
  cp.growth = 2;
  cp.min_cos = -INFINITY;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.0);
  ContinuationStats st;
  ASSERT_TRUE(natural_continuation(branch, x, 1.0, 4.0, cp, st));
  EXPECT_EQ(x(0), 2.0);
  EXPECT_GT(st.rejected, 0u);  // the first prediction (no secant: x itself) misses by 0.58
  EXPECT_EQ(branch.corrections, branch.finalised);
  EXPECT_EQ(std::size_t(branch.restored), st.rejected);
  EXPECT_EQ(std::size_t(branch.corrections), st.steps + st.rejected);
  // A corrector that fails beyond p = 2: the march collapses, x stays on the branch below 2.
  Sqrt capped;
  capped.cap = 2.0;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 1.0);
  ContinuationStats st2;
  EXPECT_FALSE(natural_continuation(capped, y, 1.0, 4.0, cp, st2));
  EXPECT_LE(y(0) * y(0), 2.0 + 1e-12);
  EXPECT_GT(y(0) * y(0), 2.0 - 1e-5);  // within a smallest step of the cap
}

// The unit circle x^2 + y^2 = 1 as a PALC problem (palc.hpp) in Eigen vectors: the corrector is
// Newton on (x^2 + y^2 - 1, <v - x, t> - h), the tests are x and y (their zeros the points
// (0, +-1) and (+-1, 0), where the tangent is along an axis), the march ends after max_steps.
struct CirclePalc {
  using Vector = Eigen::VectorXd;
  using Point = Eigen::Vector2d;
  using End = int;
  struct Event {
    std::size_t test, segment;
    Point at;
    bool refined;
  };
  std::vector<Point> points;
  std::vector<Event> events;
  int finalised = 0;

  bool correct(const Vector& x, const Vector& t, double h, bool, Vector& y, Vector& ty, int& its) {
    for (its = 1; its <= 20; ++its) {
      Eigen::Matrix2d j;
      j << 2 * y(0), 2 * y(1), t(0), t(1);
      const Eigen::Vector2d r(y.squaredNorm() - 1, t.dot(y - x) - h);
      const Eigen::Vector2d d = j.partialPivLu().solve(r);
      y -= d;
      if (d.norm() < 1e-14) {
        ty = Eigen::Vector2d(-y(1), y(0));  // the circle's tangent, counter-clockwise
        if (ty.dot(t) < 0) ty = -ty;
        return true;
      }
    }
    return false;
  }
  bool retry(Vector&, Vector&, int&) { return false; }
  double norm(const Vector& t) const { return t.norm(); }
  double cosine(const Vector& a, const Vector& b) const { return a.dot(b); }
  Point point(const Vector& y, const Vector&, double, int) const { return {y(0), y(1)}; }
  std::array<double, 2> tests(const Point& p) const { return {p(0), p(1)}; }
  std::array<double, 2> noise() const { return {0, 0}; }
  bool detect() const { return true; }
  LocatorParams locator(double h) const {
    LocatorParams lp;
    lp.width_tol = 1e-12 * h;
    return lp;
  }
  bool watch_before_finalise(const Vector&) const { return false; }
  void finalise(Vector&, Vector&, Vector&, Vector&) { ++finalised; }
  Point measured(const Vector& y, const Vector& ty, double h, int its) const {
    return point(y, ty, h, its);
  }
  std::optional<int> boundary(const Vector&, const Vector&, const Vector&, double, bool) const {
    return std::nullopt;
  }
  void record(const Point& p, const Vector&) { points.push_back(p); }
  const Point& recorded(std::size_t q) const { return points[q]; }
  std::optional<int> accepted(Vector&, Vector&, const Point&) const { return std::nullopt; }
  void event(std::size_t e, const Point& best, const Vector&, std::size_t segment, bool refined) {
    events.push_back({e, segment, best, refined});
  }
  int collapsed(const Vector&, bool) const { return 1; }
  int out_of_steps(const Vector&) const { return 2; }
};

TEST(Continuation, PalcLocatesTheZerosOfItsTestsAroundACircle) {
  CirclePalc circle;
  ContinuationParams cp;
  cp.first_step = 0.05;
  cp.max_step = 0.2;
  cp.min_cos = 0.9;
  cp.max_steps = 30;  // an arclength of 5.44, between 3 pi / 2 and 2 pi
  ContinuationStats stats;
  const int end = palc_continuation(circle, Eigen::VectorXd(Eigen::Vector2d(1, 0)),
                                    Eigen::VectorXd(Eigen::Vector2d(0, 3)), cp, stats);
  EXPECT_EQ(end, 2);
  ASSERT_EQ(circle.points.size(), 30u);
  EXPECT_EQ(circle.finalised, 30);
  for (const auto& p : circle.points) EXPECT_NEAR(p.norm(), 1.0, 1e-13);
  // Counter-clockwise from (1, 0): x vanishes at (0, 1), y at (-1, 0), x again at (0, -1).
  ASSERT_EQ(circle.events.size(), 3u);
  const std::array<std::pair<std::size_t, Eigen::Vector2d>, 3> expected{
      {{0, {0, 1}}, {1, {-1, 0}}, {0, {0, -1}}}};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& ev = circle.events[k];
    EXPECT_EQ(ev.test, expected[k].first) << k;
    EXPECT_TRUE(ev.refined) << k;
    EXPECT_NEAR((ev.at - expected[k].second).norm(), 0.0, 1e-9) << k;
    // Between the two recorded points that bracket it.
    const double f0 = circle.tests(circle.points[ev.segment])[ev.test];
    const double f1 = circle.tests(circle.points[ev.segment + 1])[ev.test];
    EXPECT_LT(f0 * f1, 0) << k;
  }
}

}  // namespace
}  // namespace stickslip
