// The cycle branch of the belt oscillator from the Hopf point at S2 (paper: sigma2 = 86.76,
// v_b = 1.75e-3) checked against direct simulation where the cycles are stable.
//
// Oracle: a classical RK4 integration of the same vector field (dt = 1e-5 s, i.e. dt |lambda| <=
// 0.05 for the stiffest bristle rate, RK4 error ~1e-10 per period), started on the computed
// cycle; period from the mean spacing of upward crossings of x = x_e, amplitude and min v_r from the
// extremes over the last periods. Independent of the collocation: different discretisation, no
// phase condition, no Newton.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "belt_s2_branch.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip {
namespace {

using BeltLuGre = models::Belt<models::LuGre>;  // the default model's type

struct Simulated {
  double period = 0, amplitude = 0, min_vr = 0;
};

Simulated simulate(const Parameters& p, const Eigen::Vector3d& start, double periods_guess) {
  const std::vector<double> pa = p.values();
  const double xe = equilibrium(p)[0];
  using State = std::array<double, 3>;
  State w{start(0), start(1), start(2)};
  const double dt = 1e-5, tend = 8 * periods_guess;
  const BeltLuGre model;
  auto f = [&](const State& u) {
    State du;
    model.rhs(pa.data(), u.data(), du.data());
    return du;
  };
  double t = 0, first = -1, last = -1, xmax = -1e9, xmin = 1e9, ymax = -1e9;
  int crossings = 0;
  while (t < tend) {
    const auto k1 = f(w);
    State a;
    for (int c = 0; c < 3; ++c) a[c] = w[c] + 0.5 * dt * k1[c];
    const auto k2 = f(a);
    for (int c = 0; c < 3; ++c) a[c] = w[c] + 0.5 * dt * k2[c];
    const auto k3 = f(a);
    for (int c = 0; c < 3; ++c) a[c] = w[c] + dt * k3[c];
    const auto k4 = f(a);
    State wn;
    for (int c = 0; c < 3; ++c) wn[c] = w[c] + dt / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    if (t > 2 * periods_guess) {
      if (w[0] < xe && wn[0] >= xe) {
        const double tc = t + dt * (xe - w[0]) / (wn[0] - w[0]);
        if (first < 0) first = tc;
        last = tc;
        ++crossings;
      }
      xmax = std::max(xmax, wn[0]);
      xmin = std::min(xmin, wn[0]);
      ymax = std::max(ymax, wn[1]);
    }
    w = wn;
    t += dt;
  }
  return {crossings > 1 ? (last - first) / (crossings - 1) : 0.0, 0.5 * (xmax - xmin),
          p["vb"] - ymax};
}

TEST(PeriodicBelt, StableStickSlipCyclesMatchSimulation) {
  CycleOptions opt;
  opt.ntst = 100;
  opt.param_end = 50;
  opt.keep_orbits = true;
  const CycleRun r = testing_belt::branch_from_s2(opt);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  const testing_belt::Sigma2Field belt;
  const BeltLuGre& model = belt.model;
  const Parameters& base = belt.base;
  const std::size_t which = belt.which;
  const auto& field = belt.field;
  // sigma2 = 86.85: inside the hysteresis interval (the equilibrium is stable there too);
  // sigma2 = 50: the paper's S3.
  for (double target : {86.85, 50.0}) {
    // The stable point nearest the target (the search starts from no point: the first point of
    // the branch, an unstable small cycle, may lie nearer 86.85 than every stable one).
    std::size_t best = r.branch.points.size();
    for (std::size_t i = 0; i < r.branch.points.size(); ++i)
      if (r.branch.points[i].stable &&
          (best == r.branch.points.size() ||
           std::abs(r.branch.points[i].param - target) < std::abs(r.branch.points[best].param - target)))
        best = i;
    ASSERT_LT(best, r.branch.points.size()) << "no stable point";
    ASSERT_TRUE(r.branch.points[best].stable);
    CycleOptions fine = opt;
    fine.ntst = 200;
    const CycleSolve s = solve_cycle_at<3>(field, r.branch.orbits[best], target, fine);
    ASSERT_TRUE(s.converged);
    EXPECT_TRUE(s.point.stable);
    const Simulated sim =
        simulate(Parameters().with("sigma2", target), s.orbit.at(0.0), s.point.period);
    // Collocation (N = 200, past grazing: ~1e-9 relative in T, docs/periodic.md) vs RK4.
    EXPECT_NEAR(sim.period / s.point.period, 1.0, 1e-7) << "sigma2 = " << target;
    EXPECT_NEAR(sim.amplitude / cycle_amplitude(s.point), 1.0, 1e-6) << "sigma2 = " << target;
    // min v_r sits at the kink of |v_r|: a few digits only (both methods).
    // min v_r = v_b - max y over the orbit (the library's measure of the branch points).
    const double min_vr =
        generic::min_relative_velocity(model, base.data(), which, s.orbit, s.point);
    EXPECT_NEAR(sim.min_vr, min_vr, 1e-3 * std::abs(min_vr) + 1e-8);
    EXPECT_LT(min_vr, 0);  // past grazing: the cycle sticks (v_r < 0 briefly)
  }
  // The hysteresis interval: the Hopf point is subcritical and the branch folds back at the
  // canard explosion; a fold and a grazing point are reported there.
  bool fold = false, grazing = false;
  for (const auto& sp : r.branch.special) {
    if (sp.type == CycleEvent::fold) fold = true;
    if (sp.type == CycleEvent::grazing) grazing = true;
    EXPECT_NEAR(sp.point.param, 86.905038, 1e-5) << to_string(sp.type);
  }
  EXPECT_TRUE(fold);
  EXPECT_TRUE(grazing);
}

}  // namespace
}  // namespace stickslip
