// Oracle tests of the collocation of stick-slip cycles (cycles past grazing, whose orbit crosses
// the kink v_r = 0 of each contact): the Floquet multipliers against an independent monodromy
// matrix, the fold and grazing points of S2 against a finer mesh and AUTO-07p, and the order of
// accuracy 2m of the period and amplitude under mesh doubling, for the belt's S3 cycle (one
// contact) and for a chain of two blocks (two contacts). Public API only (cycles, solve_cycle_at,
// the mesh tools of collocation.hpp, integrate and simulate), so that the tests hold across a
// rewrite of the collocation internals.
// Label "heavy" (tests/CMakeLists.txt): two branches from S2 to sigma2 = 50 (N = 200, shared by
// several tests, and N = 400) and a dozen fixed-parameter solves up to N = 1600: 4 s in Release,
// minutes in the sanitized build (like test_cycle_convergence.cpp), which skips it (tools/ci.sh).
#include <gtest/gtest.h>

#include "cycle_segments_support.hpp"

namespace stickslip {
namespace {

using namespace cycle_tests;

// error 4.2e-10); differences (Richardson, delta = 1e-5 and 2e-5): 3.2e-10 and -3.2e-11.
TEST(SegmentedCycle, MultipliersMatchTheSimulationsMonodromy) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const CyclePoint& end = run.branch.points.back();
  ASSERT_EQ(end.param, 50.0);
  ASSERT_TRUE(end.stable);
  const Parameters p = Parameters().with("sigma2", 50.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  const Eigen::VectorXd w = sim.cycle.section_state;
  const double period = sim.cycle.period;
  EXPECT_NEAR(period, s3_period, 1e-12);  // the event-located period above
  // The start is on the cycle: one period returns to it (scaled by the physical scales).
  {
    IntegrateOptions io;
    io.method = Method::dop853;
    io.rtol = 1e-12;
    const IntegrationResult r = integrate(p, w, 0.0, period, io);
    const Eigen::VectorXd s = physical_scales(p);
    EXPECT_LT(((r.w - w).array() / s.array()).abs().maxCoeff(), 1e-9);
  }
  // Central differences: truncation error c delta^2 (measured: the nontrivial eigenvalue is
  // -2.0e-5, -2.2e-7, -2.2e-9 at delta = 1e-3, 1e-4, 1e-5: quadratic), the integration's
  // tolerance-level noise divided by delta. delta = 1e-5 and 2e-5 (of each component's physical
  // scale: x, y, z differ by two orders) and Richardson's combination (4 M(delta) - M(2 delta)) / 3
  // removes the delta^2 term (the two sizes' values agree with c delta^2 to 6e-11).
  const Eigen::MatrixXd m1 = monodromy_by_differences(p, w, period, 1e-5);
  const Eigen::MatrixXd m2 = monodromy_by_differences(p, w, period, 2e-5);
  const Eigen::MatrixXd mr = (4 * m1 - m2) / 3;
  const auto fd1 = nontrivial(m1), fd2 = nontrivial(m2), fd = nontrivial(mr);
  const auto colloc = nontrivial(end);
  ASSERT_EQ(colloc.size(), 2u);
  ASSERT_EQ(fd.size(), 2u);
  std::printf("collocation: trivial error %.3g, nontrivial %.6g%+.3gi, %.6g%+.3gi\n",
              end.trivial_error, colloc[0].real(), colloc[0].imag(), colloc[1].real(),
              colloc[1].imag());
  std::printf("differences: trivial distance %.3g (delta 1e-5) %.3g (2e-5) %.3g (Richardson)\n",
              trivial_distance(m1), trivial_distance(m2), trivial_distance(mr));
  for (std::size_t i = 0; i < 2; ++i)
    std::printf("  multiplier %zu: %.6g (1e-5), %.6g (2e-5), %.6g (Richardson)\n", i,
                fd1[i].real(), fd2[i].real(), fd[i].real());
  const double div1 = divergence_integral(p, w, period, 1 << 17);
  const double div2 = divergence_integral(p, w, period, 1 << 18);
  const double log_det = std::log(std::abs(colloc[0])) + std::log(std::abs(colloc[1]));
  std::printf("Liouville: integral of div f %.12g (2^17 samples) %.12g (2^18); collocation log|m1 m2| %.12g\n",
              div1, div2, log_det);
  // Resolution of the differences (measured, Richardson over delta = 1e-5 .. 1.6e-4 and rtol
  // 1e-12 .. 1e-14): the trivial eigenvalue within 7e-10 of 1, the nontrivial ones scattered
  // within 1.4e-9 of 0 (mean 1e-10). So the oracle resolves the multipliers to 1e-9 absolute; a
  // relative comparison means nothing for multipliers this small (the stick phase contracts
  // the state onto the belt's motion; the bristle mode decays like exp(-sigma0 |v_r| t / g)).
  EXPECT_LT(trivial_distance(mr), 1e-9);
  EXPECT_LT(trivial_distance(m1), 1e-9);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(colloc[i].real(), fd[i].real(), 1e-9) << "multiplier " << i;
    EXPECT_NEAR(colloc[i].imag(), fd[i].imag(), 1e-9) << "multiplier " << i;
  }
  // The collocation's own indicator: its trivial multiplier is as close to 1 as the differences'
  // (its deflated nontrivial multiplier inherits that error).
  EXPECT_LT(end.trivial_error, 1e-9);
  // Liouville (det M = exp of the integral of div f) for the product of the two nontrivial
  // multipliers, far below what the differences resolve: e^-667.11 (the trapezoidal sums on 2^17
  // and 2^18 samples agree to 1e-4). Measured: the collocation's product is e^-306.6, presumably
  // because Gauss collocation is A-stable but not L-stable (|R(-inf)| = 1) and h |lambda| >> 1 for
  // the bristle mode on part of the cycle: that multiplier is "small, if inaccurate"
  // (periodic.hpp). Only "far inside the unit circle" is checked for it here.
  EXPECT_NEAR(div1, div2, 1e-3);
  EXPECT_LT(div2, std::log(1e-200));
  EXPECT_LT(log_det, std::log(1e-100));
}

// The fold of cycles at the top of the canard explosion and the grazing point of S2's branch:
// the same on N = 200 and N = 400 (the parameter of the vertical stretch is determined to ~1e-11,
// docs/periodic.md), and the fold is AUTO-07p's.
TEST(SegmentedCycle, FoldAndGrazingOfS2AgreeUnderMeshDoubling) {
  std::map<CycleEvent, std::vector<double>> at200, at400;
  for (int ntst : {200, 400}) {
    const CycleRun& run = s2_branch(ntst);
    EXPECT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
    auto& found = ntst == 200 ? at200 : at400;
    for (const auto& sp : run.branch.special) {
      found[sp.type].push_back(sp.point.param);
      std::printf("N = %d: %s at sigma2 = %.15g (refined %d)\n", ntst, to_string(sp.type),
                  sp.point.param, int(sp.refined));
    }
  }
  for (CycleEvent e : {CycleEvent::fold, CycleEvent::grazing}) {
    ASSERT_FALSE(at200[e].empty()) << to_string(e);
    ASSERT_FALSE(at400[e].empty()) << to_string(e);
    for (double v : at200[e]) EXPECT_NEAR(v, at200[e].front(), 1e-10) << to_string(e);
    for (double v : at400[e]) EXPECT_NEAR(v, at200[e].front(), 1e-10) << to_string(e);
  }
  // tools/auto07p/auto_cycles_reference.txt: AUTO-07p's 72 LP labels (NTST 200, NCOL 4), all
  // printed as 86.905037821 (9 decimals: rounding 5e-10), plus as much again for AUTO's own
  // location.
  for (double v : at200[CycleEvent::fold]) EXPECT_NEAR(v, 86.905037821, 1e-9);
  for (double v : at400[CycleEvent::fold]) EXPECT_NEAR(v, 86.905037821, 1e-9);
  // The grazing point lies in the canard explosion too (docs/periodic.md: 86.9050378), where
  // sigma2 stays within 1e-11 along the branch: AUTO prints every label there (BP 7, 11, 12, min
  // v_r 3.4e-5 .. 2.3e-5 m/s, on the way to sticking) at the same 86.905037821.
  for (double v : at200[CycleEvent::grazing]) EXPECT_NEAR(v, 86.905037821, 1e-9);
}

// S3 (sigma2 = 50: crossings of v_r = 0 at two points of the cycle) on N, 2N, 4N intervals, every
// interval split in two (the mesh points on the crossings follow them), with degree m = 2 and 3:
// the errors of the period (against the event-located simulation) and of the amplitude (against
// the simulation's) drop like h^(2m).
TEST(SegmentedCycle, PeriodAndAmplitudeConvergeAtOrderTwoMOnTheS3Cycle) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 50.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  // The simulation at rtol 1e-12: 2e-14 in T (test_cycle_convergence.cpp), ~1e-16 m in amplitude.
  EXPECT_NEAR(sim.cycle.period, s3_period, 1e-12);
  const FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  // m = 2 on N = 100, 200, 400 and m = 3 on N = 200, 400: in the asymptotic range (the stretch
  // with v_r < 0, 0.4 % of the period, has too few intervals below; on the mesh adapted to the
  // branch's last orbit, m = 3 from N = 100 has order 5.3 for its first doubling) and above the
  // oracle's floor (the simulation's period to 2e-14: m = 3 at N = 800 is 5e-14 off, order 6.5).
  for (int m : {2, 3}) {
    const std::size_t levels = m == 2 ? 3 : 2;
    const OrderStudy st = mesh_doubling(f, run.branch.last, m == 2 ? 100 : 200, m, int(levels));
    ASSERT_EQ(st.period.size(), levels);
    std::vector<double> et, ea;
    for (std::size_t i = 0; i < levels; ++i) {
      EXPECT_EQ(st.crossings[i], 2) << "N = " << st.ntst[i];
      et.push_back(std::abs(st.period[i] - s3_period));
      ea.push_back(std::abs(st.amplitude[i] - sim.cycle.amplitude));
      std::printf("m = %d, N = %d: period error %.3e, amplitude error %.3e\n", m, st.ntst[i],
                  et.back(), ea.back());
    }
    for (std::size_t i = 0; i + 1 < levels; ++i) {
      std::printf("m = %d, N = %d -> %d: order %.2f (period), %.2f (amplitude)\n", m, st.ntst[i],
                  st.ntst[i + 1], observed_order(et[i], et[i + 1]),
                  observed_order(ea[i], ea[i + 1]));
      EXPECT_NEAR(observed_order(et[i], et[i + 1]), 2 * m, 0.5) << "period, m = " << m;
      // The amplitude's extrema lie between mesh points, where the polynomial has order m + 1
      // only; their values come from a Gauss step from the mesh point before each (measure,
      // collocation_problem.hpp), which keeps 2m (measured 4.00, 3.98 for m = 2 and 5.95 for
      // m = 3; the polynomial's own values gave 5.6, 5.6 and 5.3, 6.9 on another mesh).
      EXPECT_NEAR(observed_order(ea[i], ea[i + 1]), 2 * m, 0.5) << "amplitude, m = " << m;
    }
  }
}

// solve_cycle_at from an orbit far from the target parameter: the S3 cycle (sigma2 = 50, the end of
// the segmented branch) solved at sigma2 = 65, where the stick phase is shorter. Newton from the
// sigma2 = 50 orbit does not converge at 65 directly; the solve walks there in the parameter
// (cycle_driver.hpp, walk_to), anchoring the crossings on the way. Oracle: the event-located
// simulation's period at 65.
TEST(SegmentedCycle, SolveAtAFarParameterWalksThere) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 65.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  const CycleSolve s = solve_cycle_at<3>(f.field, run.branch.last, 65.0, f.options(200));
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.orbit.param, 65.0);
  EXPECT_EQ(s.point.crossings, 2);
  EXPECT_LT(s.point.kink_offset, 1e-12);
  EXPECT_TRUE(s.point.stable);
  // N = 200, m = 4, segmented: ~1e-12 relative in T at 50 (bench/README.md); 1e-10 here.
  EXPECT_NEAR(s.point.period / sim.cycle.period, 1.0, 1e-10);
}

// The segmented solution (the crossings' times as Newton unknowns with event conditions) against
// the aligned one (mesh points moved onto the crossings by re-solving): at a fixed parameter both
// are the discrete solution with the crossings on mesh points, so on the same meshes their periods
// agree to the Newton tolerance, and both converge at order 2m (the errors: docs/periodic.md).
}  // namespace
}  // namespace stickslip
