// Golden values: the paper's model through the model layer's generic path gives the numbers the
// tool gave before it (the belt oscillator welded into the code, commit 1f94ad7), to all their
// digits. Source of every value: `stickslip <command> --json` of that commit (the command is
// given with each block). The arithmetic of the default model is unchanged, so the values are
// expected bit for bit; the tolerances (1e-14 relative, or a few ulp) only allow for another
// compiler's rounding of the same operations.
#include <gtest/gtest.h>

#include <cmath>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/integrate/attractor.hpp"

using namespace stickslip;

namespace {
void expect_golden(double got, double want, double rel = 1e-14) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << "golden " << want;
}
}  // namespace

TEST(Golden, HopfPointAndFirstLyapunovCoefficient) {
  // stickslip hopf --param sigma2 --from 0 --to 200
  const HopfScan s = hopf_points(Parameters(), {"sigma2", 0, 200, 2001, Spacing::linear});
  ASSERT_EQ(s.points.size(), 1u);
  const HopfPoint& h = s.points[0];
  expect_golden(h.value, 86.75722581230696);
  expect_golden(h.omega, 8.894356150127926);
  expect_golden(h.transversality, 32849.24982992086);
  expect_golden(h.first_lyapunov, 376450.52802133287, 1e-13);
  EXPECT_EQ(h.criticality, Criticality::subcritical);
}

TEST(Golden, StickSlipCycleAtS3) {
  // stickslip simulate --set sigma2=50 --t-end 100
  const Parameters p = Parameters().with("sigma2", 50.0);
  IntegrateOptions io;
  io.output = OutputMode::every_step;
  AttractorOptions ao;
  ao.stop_when_converged = false;
  const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 100.0, io, ao);
  ASSERT_EQ(r.attractor, AttractorKind::cycle);
  expect_golden(r.integration.w[0], 0.011571578423882522);
  expect_golden(r.integration.w[1], -0.00042331560462798034);
  expect_golden(r.integration.w[2], 1.0549512977010738e-05);
  expect_golden(r.cycle.period, 2.754838087458988);
  expect_golden(r.cycle.amplitude, 0.0015095469589765957);
  expect_golden(r.cycle.min_vr, -4.846051695973409e-05, 1e-12);
  expect_golden(r.cycle.stick_fraction, 0.3877000150999879, 1e-12);
  EXPECT_EQ(r.integration.stats.steps, 9064);
  EXPECT_EQ(r.integration.stats.f_evals, 143204);
  EXPECT_EQ(r.integration.stats.landings, 222);
  EXPECT_EQ(r.integration.stats.rejected, 326);
}

TEST(Golden, EquilibriumAtS1) {
  // stickslip simulate --set sigma2=100 --t-end 50
  const Parameters p = Parameters().with("sigma2", 100.0);
  IntegrateOptions io;
  AttractorOptions ao;
  ao.stop_when_converged = false;
  const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 50.0, io, ao);
  EXPECT_EQ(r.attractor, AttractorKind::equilibrium);
  expect_golden(r.integration.w[0], 0.012618869717252235);
  expect_golden(r.integration.w[2], 1.0868869717252142e-05);
}

TEST(Golden, FoldOfCyclesAndGrazing) {
  // stickslip cycles --param sigma2 --from-hopf 86.76 --to 50
  CycleOptions opt;
  opt.ntst = 200;
  opt.param_end = 50;
  const CycleRun r = cycles(Parameters(), "sigma2", 86.76, opt);
  EXPECT_EQ(r.branch.status, CycleStatus::reached_end);
  // 138 with the crossings of v_r = 0 as segment ends (docs/decisions.md: 151 and 152 points with
  // the mesh modes they replaced, the same fold and grazing, both before the first crossing).
  EXPECT_EQ(r.branch.points.size(), 138u);
  bool fold = false, grazing = false;
  for (const CycleSpecialPoint& sp : r.branch.special) {
    if (sp.type == CycleEvent::fold) {
      fold = true;
      expect_golden(sp.point.param, 86.90503782068066);
      expect_golden(sp.point.period, 3.9456362380326793, 1e-12);
    }
    if (sp.type == CycleEvent::grazing) {
      grazing = true;
      expect_golden(sp.point.param, 86.90503782068002);
      // 3.862452317891699 while max y (the grazing test reads min v_r = v_b - max y) came from
      // the polynomial between mesh points; from the Gauss step that keeps order 2m the test's
      // zero moved by ~1e-14 in sigma2, where dT / dsigma2 ~ 1e5 (the canard's top).
      expect_golden(sp.point.period, 3.8624523165815132, 1e-12);
    }
  }
  EXPECT_TRUE(fold);
  EXPECT_TRUE(grazing);
}

TEST(Golden, BautinPoint) {
  // stickslip hopf-curve --x sigma2 --y vb --seed-x 86.757 --seed-y 1.75e-3
  const HopfCurve c = hopf_curve(Parameters(), {"sigma2", 0, 200, 2, Spacing::linear},
                                 {"vb", 1e-3, 3e-3, 2, Spacing::linear}, {86.757, 1.75e-3});
  ASSERT_EQ(c.bautin.size(), 1u);
  expect_golden(c.bautin[0].param[0], 100.69890580389895, 1e-13);
  expect_golden(c.bautin[0].param[1], 0.0016006173065346843, 1e-13);
  expect_golden(c.bautin[0].omega, 8.532479318285315, 1e-13);
}
