// Tests of the collocation continuation of periodic orbits (bifurcation/periodic.hpp) on systems
// whose cycles are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"
#include "stickslip/bifurcation/periodic.hpp"

namespace stickslip {
namespace {

constexpr double pi = std::numbers::pi;

// Hopf normal form (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., Eq. (3.1)/(3.4)
// with sigma = -1): x' = mu x - y - x r^2, y' = x + mu y - y r^2. In polar coordinates
// r' = r (mu - r^2), theta' = 1: for mu > 0 the cycle r = sqrt(mu), period 2 pi, and the radial
// linearisation mu - 3 r^2 = -2 mu gives the nontrivial multiplier exp(-2 mu 2 pi) = exp(-4 pi mu).
struct HopfNormalForm {
  template <class T>
  std::array<T, 2> operator()(const std::array<T, 2>& u, const T& mu) const {
    const T r2 = u[0] * u[0] + u[1] * u[1];
    return {mu * u[0] - u[1] - u[0] * r2, u[0] + mu * u[1] - u[1] * r2};
  }
};

TEST(Periodic, TheBranchStopsAtAClosedEdgeOfTheParametersValidSetWithAPointOnIt) {
  // The normal form's cycles r = sqrt(mu) towards an end at mu = 1, but mu may not exceed 0.3:
  // the branch ends at the edge, with its last cycle there (radius sqrt(0.3)).
  const HopfNormalForm f;
  const HopfStart start = hopf_start<2>(f, Eigen::Vector2d::Zero(), 0.0);
  CycleOptions opt;
  opt.ntst = 20;
  opt.continuation.first_step = 0.05;
  opt.continuation.max_step = 0.1;
  opt.param_end = 1.0;
  opt.param_max = 0.3;
  const CycleBranch br = continue_cycles<2>(f, start, opt);
  ASSERT_EQ(br.status, CycleStatus::parameter_bound) << br.message;
  ASSERT_GT(br.points.size(), 2u);
  for (const CyclePoint& p : br.points) EXPECT_LE(p.param, 0.3);
  EXPECT_EQ(br.points.back().param, 0.3);
  EXPECT_NEAR(0.5 * (br.points.back().max(0) - br.points.back().min(0)), std::sqrt(0.3), 1e-8);
  // An open edge: no point on it, and none beyond.
  opt.param_max_open = true;
  const CycleBranch open = continue_cycles<2>(f, start, opt);
  ASSERT_EQ(open.status, CycleStatus::parameter_bound) << open.message;
  for (const CyclePoint& p : open.points) EXPECT_LT(p.param, 0.3);
}

TEST(Periodic, AHopfPointFarBelowItsParametersScaleStartsABranch) {
  // A random draw of the belt's parameters whose Stribeck slope at v_b is ~1e-90 (v_b / v_s = 20,
  // delta = 1.78): Delta_2 vanishes at sigma2 = 0 up to rounding, and the scan on [0, 200] reports
  // the Hopf point at sigma2 ~ 1.9e-14. cycles() must find it again from that value (its search
  // window was +-half the value itself, [0.95e-14, 2.8e-14], where Delta_2 is rounding noise),
  // and the branch must stay in sigma2 >= 0.
  Parameters p;
  for (const auto& [name, v] : std::vector<std::pair<const char*, double>>{
           {"m", 0.6668321059329109},    {"k", 29.204371357447652},   {"sigma0", 10963.617133871869},
           {"sigma1", 112.40390039992339}, {"Fc", 0.12650975618021576}, {"Fs", 0.2434967522258502},
           {"vs", 0.000290973032806651},  {"vb", 0.005864266884514545}, {"delta", 1.775696560719342}})
    p = p.with(name, v);
  const HopfScan scan = hopf_points(p, ParamRange{"sigma2", 0, 200, 2001, Spacing::linear});
  ASSERT_EQ(scan.points.size(), 1u);
  const double hopf = scan.points[0].value;
  ASSERT_LT(hopf, 1e-12);
  CycleOptions opt;
  opt.ntst = 20;
  opt.continuation.max_steps = 60;
  opt.error_estimate = false;
  opt.param_end = 10;
  const CycleRun run = cycles(p, "sigma2", hopf, opt);
  // Delta_2's slope here is 3.9e5 per unit of sigma2 against terms of 2e4: the two refinements
  // agree to the rounding of Delta_2 (~1e-17 in sigma2).
  EXPECT_NEAR(run.hopf.value, hopf, 1e-16);
  ASSERT_GE(run.branch.points.size(), 2u) << run.branch.message;
  for (const CyclePoint& pt : run.branch.points) EXPECT_GE(pt.param, -1e-9 * opt.param_end) << pt.param;
}

TEST(Collocation, GaussPointsAndWeights) {
  // Gauss-Legendre on [0, 1] for m = 2: (1 -+ 1/sqrt(3)) / 2, weights 1/2 (Abramowitz & Stegun 25.4.29).
  const CollocationTables t = collocation_tables(2);
  EXPECT_NEAR(t.gauss(0), 0.5 - 0.5 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(t.gauss(1), 0.5 + 0.5 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(t.gauss_weights(0), 0.5, 1e-15);
  // Closed Newton-Cotes, 5 points (Boole's rule): 7, 32, 12, 32, 7 over 90.
  const CollocationTables t4 = collocation_tables(4);
  EXPECT_NEAR(t4.node_weights(0), 7.0 / 90, 1e-14);
  EXPECT_NEAR(t4.node_weights(1), 32.0 / 90, 1e-14);
  EXPECT_NEAR(t4.node_weights(2), 12.0 / 90, 1e-14);
  EXPECT_THROW(collocation_tables(1), InputError);
}

TEST(Collocation, LagrangeDerivativesMatchFiniteDifferences) {
  const double tau = 0.3137, h = 1e-6;
  const Eigen::VectorXd d = lagrange_derivatives(4, tau);
  const Eigen::VectorXd fd = (lagrange_values(4, tau + h) - lagrange_values(4, tau - h)) / (2 * h);
  EXPECT_LT((d - fd).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(Periodic, HopfNormalFormRadiusPeriodMultipliers) {
  const HopfNormalForm f;
  const HopfStart start = hopf_start<2>(f, Eigen::Vector2d::Zero(), 0.0);
  EXPECT_NEAR(start.omega, 1.0, 1e-14);  // eigenvalues mu +- i at the origin
  CycleOptions opt;
  opt.ntst = 20;
  opt.continuation.first_step = 0.05;
  opt.continuation.max_step = 0.1;
  opt.param_end = 0.5;
  opt.keep_orbits = true;
  const CycleBranch br = continue_cycles<2>(f, start, opt);
  ASSERT_EQ(br.status, CycleStatus::reached_end) << br.message;
  ASSERT_GT(br.points.size(), 3u);
  for (std::size_t i = 0; i < br.points.size(); ++i) {
    const CyclePoint& p = br.points[i];
    ASSERT_GT(p.param, 0) << "the cycles exist for mu > 0 (supercritical)";
    EXPECT_NEAR(p.period, 2 * pi, 1e-9) << "mu = " << p.param;
    // Amplitude of x = radius sqrt(mu).
    EXPECT_NEAR(0.5 * (p.max(0) - p.min(0)), std::sqrt(p.param), 1e-8) << "mu = " << p.param;
    ASSERT_EQ(p.multipliers.size(), 2u);
    const double nontrivial = std::abs(p.multipliers[1 - p.trivial]);
    EXPECT_NEAR(nontrivial, std::exp(-4 * pi * p.param), 1e-8) << "mu = " << p.param;
    EXPECT_LT(p.trivial_error, 1e-8);
    EXPECT_TRUE(p.stable);
  }
  EXPECT_DOUBLE_EQ(br.points.back().param, 0.5);
  // The orbit itself lies on the circle r = sqrt(mu).
  const PeriodicOrbit& o = br.orbits.back();
  for (double t : {0.0, 0.123, 0.5, 0.77}) {
    const Eigen::VectorXd u = o.at(t);
    // Between mesh points the collocation error is O(h^(m+1)) (h = 1/20, m = 4), not O(h^2m).
    EXPECT_NEAR(u.norm(), std::sqrt(0.5), 1e-8);
  }
  EXPECT_TRUE(br.special.empty());
}


TEST(Periodic, ContinueFromAGivenOrbit) {
  // Start from the exact cycle of the Hopf normal form at mu = 0.25 (radius 0.5) with a wrong
  // period guess, continue downwards: the first correction fixes T = 2 pi, and the branch keeps
  // r = sqrt(mu).
  const HopfNormalForm f;
  PeriodicOrbit o;
  o.mesh = uniform_mesh(16);
  o.ncol = 4;
  o.nodes.resize(2, 16 * 4 + 1);
  for (int g = 0; g <= 64; ++g) {
    const double t = double(g) / 64;
    o.nodes(0, g) = 0.5 * std::cos(2 * pi * t);
    o.nodes(1, g) = 0.5 * std::sin(2 * pi * t);
  }
  o.period = 6.0;
  o.param = 0.25;
  CycleOptions opt;
  opt.continuation.first_step = 0.02;
  opt.continuation.max_step = 0.05;
  opt.param_end = 0.1;
  const CycleBranch br = continue_cycles<2>(f, o, -1.0, opt);
  ASSERT_EQ(br.status, CycleStatus::reached_end) << br.message;
  EXPECT_LT(br.points.front().param, 0.25);
  for (const auto& p : br.points) {
    EXPECT_NEAR(p.period, 2 * pi, 1e-9);
    EXPECT_NEAR(0.5 * (p.max(0) - p.min(0)), std::sqrt(p.param), 1e-8);
  }
}

// Bautin normal form with l1 > 0 and a stabilising quintic term: in polar coordinates
// r' = r (mu + 2 r^2 - r^4), theta' = 1 (Kuznetsov, Elements of Applied Bifurcation Theory,
// 3rd ed., Sec. 8.3.2, normal form (8.22) with beta_2 = 2, s = -1). Cycles: mu + 2 rho - rho^2 = 0
// with rho = r^2, i.e. rho = 1 -+ sqrt(1 + mu): the small (unstable) one is born at the
// subcritical Hopf point mu = 0, both merge at the fold of cycles mu = -1, rho = 1. Radial
// linearisation mu + 6 rho - 5 rho^2 = 4 rho (1 - rho) on a cycle: multiplier
// exp(2 pi 4 rho (1 - rho)).
struct BautinNormalForm {
  template <class T>
  std::array<T, 2> operator()(const std::array<T, 2>& u, const T& mu) const {
    const T r2 = u[0] * u[0] + u[1] * u[1];
    const T g = mu + 2.0 * r2 - r2 * r2;
    return {g * u[0] - u[1], u[0] + g * u[1]};
  }
};

TEST(Periodic, BautinFoldOfCyclesAtMinusOne) {
  const BautinNormalForm f;
  const HopfStart start = hopf_start<2>(f, Eigen::Vector2d::Zero(), 0.0);
  CycleOptions opt;
  opt.ntst = 40;
  opt.continuation.first_step = 0.02;
  opt.continuation.max_step = 0.1;
  opt.param_end = 0.5;
  const CycleBranch br = continue_cycles<2>(f, start, opt);
  ASSERT_EQ(br.status, CycleStatus::reached_end) << br.message;
  // Subcritical: the branch leaves mu = 0 towards mu < 0 with unstable cycles.
  EXPECT_LT(br.points.front().param, 0);
  EXPECT_FALSE(br.points.front().stable);
  int folds = 0;
  for (const auto& sp : br.special) {
    ASSERT_EQ(sp.type, CycleEvent::fold) << to_string(sp.type);
    ++folds;
    EXPECT_TRUE(sp.refined);
    EXPECT_NEAR(sp.point.param, -1.0, 1e-9);                         // mu = -1
    EXPECT_NEAR(0.5 * (sp.point.max(0) - sp.point.min(0)), 1.0, 1e-5);  // r = 1 (fold: sqrt error)
    EXPECT_NEAR(sp.point.period, 2 * pi, 1e-9);
  }
  EXPECT_EQ(folds, 1);
  for (const auto& p : br.points) {
    const double rho = 0.25 * (p.max(0) - p.min(0)) * (p.max(0) - p.min(0));
    EXPECT_NEAR(p.param, -2 * rho + rho * rho, 1e-8);  // the cycle equation
    // Compare exponents: the multiplier spans exp(+-66) on this branch.
    const double exponent = 8 * pi * rho * (1 - rho);
    EXPECT_NEAR(std::log(std::abs(p.multipliers[1 - p.trivial])), exponent,
                5e-6 * (1 + std::abs(exponent)));  // ~2e-6 at h = 1/40 for the stiffest mode
    EXPECT_EQ(p.stable, rho > 1) << "mu = " << p.param;
  }
  // Last point: the large cycle rho = 1 + sqrt(1.5) at mu = 0.5.
  const CyclePoint& last = br.points.back();
  EXPECT_NEAR(0.5 * (last.max(0) - last.min(0)), std::sqrt(1 + std::sqrt(1.5)), 1e-8);
}

// Rayleigh-van der Pol form x' = y, y' = (mu - x^2) y - x: a nondegenerate supercritical Hopf
// point at mu = 0 (omega = 1; the classical form mu (1 - x^2) has a centre at mu = 0). At mu = 1 it
// is the van der Pol oscillator x'' - (1 - x^2) x' + x = 0, whose period is 6.6632868593231301 (e.g. Grasman, Asymptotic Methods for Relaxation Oscillations, 1987,
// Table; also computed to 16 digits by many authors). On uniform meshes the Gauss collocation
// error of the period is O(h^(2m)) (de Boor & Swartz 1973): with m = 2 that is order 4.
struct VanDerPol {
  template <class T>
  std::array<T, 2> operator()(const std::array<T, 2>& u, const T& mu) const {
    return {u[1], (mu - u[0] * u[0]) * u[1] - u[0]};
  }
};

double vdp_period(int ntst, int ncol) {
  const VanDerPol f;
  CycleOptions opt;
  opt.ntst = ntst;
  opt.ncol = ncol;
  opt.adapt_every = 0;  // uniform mesh: a clean convergence order
  opt.continuation.first_step = 0.05;
  opt.continuation.max_step = 0.2;
  opt.param_end = 1.0;
  opt.detect = false;
  const CycleBranch br = continue_cycles<2>(f, hopf_start<2>(f, Eigen::Vector2d::Zero(), 0.0), opt);
  EXPECT_EQ(br.status, CycleStatus::reached_end);
  return br.points.back().period;
}

TEST(Periodic, VanDerPolPeriodConvergesAtOrderTwoM) {
  constexpr double exact = 6.6632868593231301;
  const double e1 = std::abs(vdp_period(20, 2) - exact);
  const double e2 = std::abs(vdp_period(40, 2) - exact);
  const double e3 = std::abs(vdp_period(80, 2) - exact);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GT(order12, 3.5) << e1 << " " << e2;
  EXPECT_GT(order23, 3.5) << e2 << " " << e3;
  EXPECT_LT(order23, 4.5) << e2 << " " << e3;
  // m = 4 (the default): order 8, 1.3e-9 at N = 40 and 5e-12 at N = 80 (observed).
  const double p40 = vdp_period(40, 4), p80 = vdp_period(80, 4);
  EXPECT_NEAR(p40, exact, 3e-9);
  EXPECT_NEAR(p80, exact, 3e-11);
  EXPECT_GT(std::log2(std::abs(p40 - exact) / std::abs(p80 - exact)), 7.0);
}

// The belt oscillator at S2 (sigma2 = 86.757..., v_b = 1.75e-3, the paper's Hopf study): the
// small cycles near the Hopf point have period -> 2 pi / omega (the Hopf theorem: T = 2 pi/omega
// + O(amplitude^2)), and the branch direction decides the criticality.
TEST(Periodic, BeltSmallCyclesNearS2) {
  CycleOptions opt;
  opt.ntst = 40;
  opt.continuation.first_step = 1e-4;
  opt.continuation.max_step = 1e-3;
  opt.continuation.max_steps = 4;
  opt.continuation.newton.tolerance = 1e-11;  // Newton's error well below the 1e-10 mesh-doubling check below
  const CycleRun r = cycles(Parameters(), "sigma2", 86.76, opt);
  ASSERT_GE(r.branch.points.size(), 2u) << r.branch.message;
  const double t_hopf = 2 * pi / r.hopf.omega;
  const CyclePoint& first = r.branch.points.front();
  const CyclePoint& second = r.branch.points[1];
  const double a1 = cycle_amplitude(first), a2 = cycle_amplitude(second);
  EXPECT_GT(a2, a1);
  // Period deviation ~ c A^2: small, and growing like the square of the amplitude.
  const double d1 = first.period - t_hopf, d2 = second.period - t_hopf;
  EXPECT_LT(std::abs(d1) / t_hopf, 1e-3);
  EXPECT_NEAR(d2 / d1, (a2 * a2) / (a1 * a1), 0.1 * (a2 * a2) / (a1 * a1));
  // The cycles exist on the side sigma2 > sigma2_H, where the equilibrium is stable, and they are
  // unstable: the Hopf bifurcation at S2 is subcritical (this branch, independent of l1).
  EXPECT_GT(first.param, r.hopf.value);
  EXPECT_FALSE(first.stable);
  // Period and amplitude do not change beyond tolerance when the mesh is doubled.
  CycleOptions fine = opt;
  fine.ntst = 80;
  // This close to the Hopf point the 80-interval problem is ill-conditioned: its Newton updates
  // stagnate at 3e-11 .. 2e-10 (rounding in f, measured), so 1e-11 is out of reach there; 1e-10
  // is Newton's default and the floor.
  fine.continuation.newton.tolerance = 1e-10;
  const models::Belt<models::LuGre> model;  // the default model's type
  const Parameters p;
  const generic::ParamField<models::Belt<models::LuGre>> field{
      &model, promote<double>(model, p.data()), p.index("sigma2")};
  const CycleSolve s = solve_cycle_at<3>(field, r.branch.last, r.branch.last.param, fine);
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(s.point.period / r.branch.points.back().period, 1.0, 1e-10);
  // The extrema lie between mesh points; their values come from a Gauss step from a mesh point
  // (order 2m, like the period). Measured 8.3e-8 apart: the coarse branch (N = 20) near the Hopf
  // point, where the cycle is small and the problem ill-conditioned (above).
  EXPECT_NEAR(cycle_amplitude(s.point) / cycle_amplitude(r.branch.points.back()), 1.0, 1e-6);
}

}  // namespace
}  // namespace stickslip
