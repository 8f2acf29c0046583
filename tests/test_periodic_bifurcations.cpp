// Period doubling and torus (Neimark-Sacker) detection of the cycle continuation
// (bifurcation/periodic.hpp) on 4-dimensional systems built so that their Floquet multipliers are
// known in closed form and cross the unit circle at a known parameter value.
//
// Both systems carry the circle cycle of (x, y)' = (x - y - x r^2, x + y - y r^2), r^2 = x^2 + y^2:
// x = cos t, y = sin t, period T = 2 pi, radial multiplier exp(-2 T) (linearisation 1 - 3 r^2 = -2),
// trivial multiplier 1. A second plane w = (w1, w2) is attached with w = 0 on the cycle, so the
// cycle is the same for every value of the parameter a, and the two remaining multipliers are those
// of the linear system w' = M(x, y, a) w along the cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "stickslip/bifurcation/periodic.hpp"

namespace stickslip {
namespace {

constexpr double pi = std::numbers::pi;

template <class T>
std::array<T, 2> circle_cycle(const T& x, const T& y) {
  const T r2 = x * x + y * y;
  return {x - y - x * r2, x + y - y * r2};
}

// Torus: w' = [[a, -omega2], [omega2, a]] w, multipliers exp(a T) exp(+-i omega2 T): a complex
// pair crossing the unit circle at a = 0 with angle omega2 T = 0.6 pi (not a strong resonance).
struct TorusSystem {
  static constexpr double omega2 = 0.3;
  template <class T>
  std::array<T, 4> operator()(const std::array<T, 4>& u, const T& a) const {
    const auto c = circle_cycle(u[0], u[1]);
    return {c[0], c[1], a * u[2] - omega2 * u[3], omega2 * u[2] + a * u[3]};
  }
};

// Period doubling: in a frame that turns by half the cycle's angle theta, w = R(theta / 2) v,
// v' = diag(a, b) v. Then w' = [J / 2 + R(theta/2) diag(a, b) R(theta/2)^T] w with
// J = [[0, -1], [1, 0]] and R(th/2) diag(a, b) R(th/2)^T = (a + b)/2 I + (a - b)/2 [[cos th, sin th],
// [sin th, -cos th]], where cos th = x, sin th = y on the cycle: a polynomial field. After one
// period R(pi) = -I, so the multipliers are -exp(a T) and -exp(b T): with b = -1 a single real
// multiplier crosses -1 at a = 0 (the Moebius-band twist of a period-doubling bifurcation).
struct PeriodDoublingSystem {
  static constexpr double b = -1.0;
  template <class T>
  std::array<T, 4> operator()(const std::array<T, 4>& u, const T& a) const {
    const auto c = circle_cycle(u[0], u[1]);
    const T s = 0.5 * (a + b), d = 0.5 * (a - b);
    const T w1 = u[2], w2 = u[3];
    return {c[0], c[1], s * w1 + d * (u[0] * w1 + u[1] * w2) - 0.5 * w2,
            s * w2 + d * (u[1] * w1 - u[0] * w2) + 0.5 * w1};
  }
};

PeriodicOrbit circle_orbit(double a) {
  PeriodicOrbit o;
  o.mesh = uniform_mesh(40);
  o.ncol = 4;
  o.nodes = Eigen::MatrixXd::Zero(4, 40 * 4 + 1);
  for (int g = 0; g <= 160; ++g) {
    o.nodes(0, g) = std::cos(2 * pi * g / 160.0);
    o.nodes(1, g) = std::sin(2 * pi * g / 160.0);
  }
  o.period = 2 * pi;
  o.param = a;
  return o;
}

CycleOptions options() {
  CycleOptions opt;
  opt.ntst = 40;
  opt.continuation.first_step = 0.05;
  opt.continuation.max_step = 0.1;
  opt.param_end = 0.4;
  return opt;
}

// The two multipliers other than the trivial one and the radial exp(-4 pi) = 3.5e-6.
std::vector<std::complex<double>> w_multipliers(const CyclePoint& p) {
  std::vector<std::complex<double>> out;
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial && std::abs(p.multipliers[i]) > 1e-4) out.push_back(p.multipliers[i]);
  return out;
}

// The branch has exactly one special point, of the given type, refined to a = 0 (where the
// multipliers of the w-plane cross the unit circle).
void expect_one_refined_special_point_at_zero(const CycleBranch& br, CycleEvent type) {
  ASSERT_EQ(br.special.size(), 1u);
  const CycleSpecialPoint& sp = br.special.front();
  EXPECT_EQ(sp.type, type);
  EXPECT_TRUE(sp.refined);
  EXPECT_NEAR(sp.point.param, 0.0, 1e-7);
}

TEST(PeriodicBifurcations, TorusAtKnownParameterWithKnownMultipliers) {
  const CycleBranch br = continue_cycles<4>(TorusSystem{}, circle_orbit(-0.4), +1.0, options());
  ASSERT_EQ(br.status, CycleStatus::reached_end) << br.message;
  ASSERT_GE(br.points.size(), 6u);
  for (const CyclePoint& p : br.points) {
    EXPECT_NEAR(p.period, 2 * pi, 1e-9);
    const auto w = w_multipliers(p);
    ASSERT_EQ(w.size(), 2u) << "a = " << p.param;
    const std::complex<double> exact =
        std::exp(2 * pi * std::complex<double>(p.param, TorusSystem::omega2));
    for (const auto& m : w) {
      EXPECT_NEAR(std::abs(m), std::abs(exact), 1e-8 * std::abs(exact)) << "a = " << p.param;
      EXPECT_NEAR(std::abs(std::arg(m)), std::arg(exact), 1e-8) << "a = " << p.param;
    }
    EXPECT_EQ(p.stable, p.param < 0) << "a = " << p.param;
  }
  expect_one_refined_special_point_at_zero(br, CycleEvent::torus);
}

TEST(PeriodicBifurcations, PeriodDoublingAtKnownParameterWithKnownMultipliers) {
  const CycleBranch br =
      continue_cycles<4>(PeriodDoublingSystem{}, circle_orbit(-0.4), +1.0, options());
  ASSERT_EQ(br.status, CycleStatus::reached_end) << br.message;
  ASSERT_GE(br.points.size(), 6u);
  for (const CyclePoint& p : br.points) {
    EXPECT_NEAR(p.period, 2 * pi, 1e-9);
    auto w = w_multipliers(p);
    ASSERT_EQ(w.size(), 2u) << "a = " << p.param;
    std::sort(w.begin(), w.end(), [](auto u, auto v) { return std::abs(u) > std::abs(v); });
    // -exp(a T) and -exp(b T), b = -1 (with a > b on this branch).
    const double big = -std::exp(2 * pi * p.param), small = -std::exp(2 * pi * PeriodDoublingSystem::b);
    EXPECT_NEAR(w[0].real(), big, 1e-8 * std::abs(big)) << "a = " << p.param;
    EXPECT_NEAR(w[1].real(), small, 1e-8 * std::abs(small)) << "a = " << p.param;
    EXPECT_NEAR(w[0].imag(), 0.0, 1e-12);
    EXPECT_EQ(p.stable, p.param < 0) << "a = " << p.param;
  }
  expect_one_refined_special_point_at_zero(br, CycleEvent::period_doubling);
}

}  // namespace
}  // namespace stickslip
