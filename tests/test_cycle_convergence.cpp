// Cycle branches past grazing against the event-located simulation (docs/periodic.md): the
// period at sigma2 = 50 to 1e-10 at the default mesh, and error estimates that bound the true error
// and shrink with the mesh. The simulation lands on every crossing of v_r = 0, so its period does
// not lose order there; at rtol = 1e-12 it agrees with rtol = 1e-13 to 2e-14 in T.
// Label "heavy" (tests/CMakeLists.txt): four branches to sigma2 = 50, five minutes in the sanitized
// build, which skips them (tools/ci.sh); the mesh tools and the kink alignment run there through
// test_cycle_accuracy, test_periodic_belt and test_golden.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"

namespace stickslip {
namespace {

struct Reference {
  double period, amplitude, min_vr;
};

// The stick-slip cycle at sigma2 = 50 (the paper's S3) from the event-located simulation.
Reference simulated_s3() {
  const Parameters p = Parameters().with("sigma2", 50.0);
  IntegrateOptions io;
  io.method = Method::dop853;
  io.rtol = 1e-12;
  AttractorOptions ao;
  ao.stop_when_converged = false;
  const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 100.0, io, ao);
  EXPECT_EQ(r.attractor, AttractorKind::cycle);
  return {r.cycle.period, r.cycle.amplitude, r.cycle.min_vr};
}

CyclePoint branch_end(int ntst, double newton_tol = CycleOptions{}.continuation.newton.tolerance) {
  CycleOptions opt;
  opt.ntst = ntst;
  opt.param_end = 50;
  opt.continuation.newton.tolerance = newton_tol;
  const CycleRun r = cycles(Parameters(), "sigma2", 86.76, opt);
  EXPECT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  return r.branch.points.back();
}

TEST(CycleAccuracy, PeriodAtS3AgreesWithTheEventLocatedSimulation) {
  const Reference sim = simulated_s3();
  // 2.754838088669713: the period of the event-located simulation at rtol 1e-12 (docs/periodic.md,
  // "Grazing and the non-smooth field").
  EXPECT_NEAR(sim.period, 2.754838088669713, 1e-12);
  const CyclePoint p = branch_end(200);  // the CLI's default mesh
  EXPECT_EQ(p.param, 50.0);
  EXPECT_EQ(p.crossings, 2);  // v_r < 0 on one short stretch of the cycle
  EXPECT_LE(p.kink_offset, CycleOptions{}.kink_tol);
  // 1e-10 because the crossings are segment ends: a polynomial across a crossing loses the order
  // 2m (AUTO's adaptation alone, with no mesh point on the crossings, is 1.3e-7 off here:
  // docs/decisions.md).
  EXPECT_NEAR(p.period / sim.period, 1.0, 1e-10);
  EXPECT_NEAR(cycle_amplitude(p) / sim.amplitude, 1.0, 1e-10);
  // min v_r is an extremum inside the short stretch with v_r < 0 (8 intervals at N = 200), between
  // mesh points, where the polynomial converges like h^(m+1) only; its value comes from a Gauss
  // step from the mesh point before it (order 2m). Measured 2e-12 relative (1e-6 when it was
  // read from the polynomial).
  EXPECT_NEAR(p.grazing_value / sim.min_vr, 1.0, 1e-10);
}

TEST(CycleAccuracy, ErrorEstimatesBoundTheErrorAndShrinkWithTheMesh) {
  const Reference sim = simulated_s3();
  double previous = INFINITY;
  for (int ntst : {100, 200, 400}) {
    const CyclePoint p = branch_end(ntst, 1e-12);
    ASSERT_TRUE(std::isfinite(p.period_error)) << ntst;
    // The simulation's own errors (~1e-14 in T, ~1e-16 m in amplitude and min v_r at rtol 1e-12)
    // are below every estimate here. Newton to 1e-12: at the default 1e-10 (scaled; the last
    // iterations are chord steps, linear) the period at N = 400 is converged to only ~1e-11 s,
    // more than its discretisation error (measured with segments: error 1.6e-11 s, estimate
    // 1.5e-11 s; with 1e-12: 1.1e-13 s and 7.1e-13 s).
    EXPECT_GE(p.period_error, std::abs(p.period - sim.period)) << ntst;
    std::printf("N = %d: period error %.3e, estimate %.3e\n", ntst, std::abs(p.period - sim.period),
                p.period_error);
    EXPECT_GE(cycle_amplitude_error(p), std::abs(cycle_amplitude(p) - sim.amplitude)) << ntst;
    EXPECT_GE(p.grazing_error, std::abs(p.grazing_value - sim.min_vr)) << ntst;
    EXPECT_LT(p.period_error, previous) << ntst;
    previous = p.period_error;
  }
  // The finest estimate is small: the branch's period is known to better than 1e-10 relative.
  EXPECT_LT(previous, 1e-10 * sim.period);
}

}  // namespace
}  // namespace stickslip
