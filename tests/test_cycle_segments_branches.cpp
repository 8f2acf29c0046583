// Collocation of stick-slip cycles, the branches (the oracles: test_cycle_segments.cpp's file
// comment): the order 2m up to the default degree, the branch past grazing and up to it, and the
// two-contact chain's order 2m.
// Label "heavy" with test_cycle_segments.cpp (one executable, tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include "cycle_segments_support.hpp"

namespace stickslip {
namespace {

using namespace cycle_tests;

// S3's period against the event-located simulation's under mesh doubling for m = 2 (N = 100, 200,
// 400), 3 (N = 200, 400: test_cycle_segments.cpp) and the default 4 (N = 50, 100, 200): order 2m,
// and within 1e-10 relative at the defaults (N = 200, m = 4).
TEST(SegmentedCycle, PeriodConvergesAtOrderTwoMUpToTheDefaultDegree) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 50.0);
  FieldOf<BeltLuGre> seg(BeltLuGre(), p, "sigma2");
  for (int m : {2, 3, 4}) {
    const int n0 = m == 4 ? 50 : m == 3 ? 200 : 100;
    const std::size_t levels = m == 3 ? 2 : 3;
    const OrderStudy a = mesh_doubling(seg, run.branch.last, n0, m, int(levels));
    ASSERT_EQ(a.period.size(), levels);
    std::vector<double> et;
    for (std::size_t i = 0; i < levels; ++i) {
      EXPECT_EQ(a.crossings[i], 2) << "N = " << a.ntst[i];
      et.push_back(std::abs(a.period[i] - s3_period));
      std::printf("segments m = %d, N = %d: period %.16g, error %.3e\n", m, a.ntst[i], a.period[i],
                  et.back());
    }
    for (std::size_t i = 0; i + 1 < levels; ++i)
      EXPECT_NEAR(observed_order(et[i], et[i + 1]), 2 * m, m == 4 ? 1.5 : 0.5) << "m = " << m;
    if (m == 4) {
      EXPECT_LT(et.back(), 1e-10 * s3_period);  // N = 200, m = 4: the defaults
    }
  }
}

// The branch from S2's Hopf point to sigma2 = 50: past the top of the canard explosion every point
// has its crossings as segment ends to rounding, Newton takes at most 5 iterations there, and the
// period at 50 is the simulation's to 1e-10 (the fold and the grazing point against N = 400 and
// AUTO-07p: test_cycle_segments.cpp).
TEST(SegmentedCycle, TheBranchPastGrazingIsSegmented) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  int segmented = 0;
  for (const CyclePoint& q : run.branch.points) {
    if (q.crossings == 0 || q.param > 86.9043) continue;  // (docs/periodic.md: the canard's top)
    EXPECT_EQ(q.crossings, 2) << q.param;
    EXPECT_LT(q.kink_offset, 1e-12) << q.param;
    EXPECT_LE(q.newton_iterations, 5) << q.param;
    ++segmented;
  }
  EXPECT_GE(segmented, 10);
  EXPECT_NEAR(run.branch.points.back().period / s3_period, 1.0, 1e-10);
}

// The S2 branch the other way round: from the stable stick-slip cycle at sigma2 = 50 up towards
// the canard explosion, where the stretch with v_r < 0 shrinks to a tangency (grazing) and the two
// crossings merge and vanish: the segmented steps fail there and are retried without anchors
// (cycle_driver.hpp, CycleProblem::retry). The grazing point is that of the branch from the Hopf
// point (s2_branch(200)) to 1e-10 in sigma2.
TEST(SegmentedCycle, TheBranchFromStickSlipUpToGrazingFindsIt) {
  const CycleRun& fwd = s2_branch(200);
  ASSERT_EQ(fwd.branch.status, CycleStatus::reached_end) << fwd.branch.message;
  const Parameters p;
  FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  CycleOptions o = f.options(200);
  o.adapt_every = CycleOptions{}.adapt_every;
  o.continuation.newton.tolerance = CycleOptions{}.continuation.newton.tolerance;
  o.param_scale = 0.1 * fwd.hopf.value;  // as cycles() sets it
  o.continuation.max_steps = 80;  // past the grazing (measured: after point 50 or so)
  const BeltLuGre* mp = &f.model;
  const auto pb = promote<double>(f.model, p.data());
  const std::size_t w = f.which;
  o.grazing = [mp, pb, w](const PeriodicOrbit& orb, const CyclePoint& pt) {
    return generic::min_relative_velocity(*mp, pb.data(), w, orb, pt);
  };
  const CycleBranch up = continue_cycles<3>(f.field, fwd.branch.last, +1.0, o);
  ASSERT_EQ(up.status, CycleStatus::max_steps) << up.message;
  double fwd_grazing = NAN;
  for (const auto& sp : fwd.branch.special)
    if (sp.type == CycleEvent::grazing) fwd_grazing = sp.point.param;
  const CycleSpecialPoint* grazing = nullptr;
  for (const auto& sp : up.special)
    if (sp.type == CycleEvent::grazing && grazing == nullptr) grazing = &sp;
  ASSERT_NE(grazing, nullptr);
  std::printf("up: grazing at %.12f (from the Hopf point: %.12f), after point %zu of %zu\n",
              grazing->point.param, fwd_grazing, grazing->after, up.points.size());
  EXPECT_TRUE(grazing->refined);
  EXPECT_NEAR(grazing->point.param, fwd_grazing, 1e-10);  // measured 7.7e-11
  // Stick-slip (two crossings, as segment ends) up to the grazing, smooth (none) after it.
  for (std::size_t i = 0; i <= grazing->after; ++i) {
    EXPECT_EQ(up.points[i].crossings, 2) << i;
    // Segment ends to rounding, except on the top of the canard explosion (T from 3.49 to 3.86 s,
    // docs/periodic.md: J0 is singular to rounding there; measured: 4 points, offsets 1e-4).
    if (up.points[i].period < 3.45) {
      EXPECT_LT(up.points[i].kink_offset, 1e-12) << i;
    }
  }
  ASSERT_LT(grazing->after + 1, up.points.size());
  EXPECT_EQ(up.points[grazing->after + 1].crossings, 0);
}

// belt_chain of two LuGre blocks. At the default coupling (kc = 20) the stable stick-slip cycle at
// sigma2 = 50 is the synchronous one (both blocks move as the single belt: their crossings of
// v_r = 0 coincide, a degenerate case); with kc = 5 at sigma2 = 20 the simulation from an
// anti-phase start settles on an asymmetric stable cycle on which each contact crosses v_r = 0
// at its own times (8 crossings). Oracle: Richardson-style differences |T_N - T_2N| on N, 2N,
// 4N, 8N (the event-located simulation's period drifts by 3e-7 between 300 s runs there: its
// section returns do not settle to the accuracy needed).
TEST(SegmentedCycle, TwoContactChainConvergesAtOrderTwoM) {
  const Model chain = make_model("belt_chain", {{"blocks", "2"}, {"friction", "lugre"}});
  std::vector<double> v = chain.parameter_set().defaults();
  const Parameters single;
  for (std::size_t i = 0; i < single.size(); ++i)
    if (const auto j = chain.parameter_set().find(single.name(i))) v[*j] = single[i];
  const Parameters p = chain.parameters(v).with("sigma2", 20.0).with("kc", 5.0);
  Eigen::VectorXd w0 = equilibrium(p);
  w0(0) += 2e-3;  // anti-phase start
  w0(3) -= 2e-3;
  const SimulationResult sim = simulated_cycle(p, w0, 300.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  EXPECT_EQ(sim.cycle.switchings, 8);
  const PeriodicOrbit guess =
      orbit_from_simulation(p, sim.cycle.section_state, sim.cycle.period, 200, 4);
  FieldOf<ChainLuGre> f(ChainLuGre(2), p, "sigma2");
  CycleOptions o = f.options(200);
  o.adapt_every = 3;  // the reference orbit on an adapted mesh
  const CycleSolve ref = solve_cycle_at<Eigen::Dynamic>(f.field, guess, 20.0, o);
  ASSERT_TRUE(ref.converged);
  EXPECT_TRUE(ref.point.stable);
  EXPECT_EQ(ref.point.crossings, 8);
  EXPECT_LT(ref.point.kink_offset, 1e-12);  // all 8 crossings are segment ends
  // Asymmetric: the blocks' states differ, and each contact sticks (v_r < 0 somewhere).
  const Eigen::VectorXd s = ref.orbit.at(0.0);
  EXPECT_GT(std::abs(s(0) - s(3)), 1e-6);
  EXPECT_LT(p["vb"] - ref.point.max(1), 0.0);
  EXPECT_LT(p["vb"] - ref.point.max(4), 0.0);
  // The simulation's period (2.8052208 s at 300 s; 2.8052211 s after 300 s more) agrees with the
  // collocation's (2.80522152 s) to its own drift.
  EXPECT_NEAR(sim.cycle.period, ref.point.period, 1e-6);
  // m = 2 from N = 200 (4 meshes, 2 orders; measured: differences 5.8e-7, 3.3e-8, 2.1e-9 in T,
  // orders 4.16, 3.96; 4.8e-10, 2.5e-11, 1.7e-12 in A, orders 4.24, 3.93). (m = 3 has no
  // asymptotic range here: from N = 400 its differences, 1.7e-11 and 5.5e-13, reach the floor.)
  for (const auto& [m, n0, levels] : {std::array{2, 200, 4}}) {
    const OrderStudy st = mesh_doubling(f, ref.orbit, n0, m, levels);
    ASSERT_EQ(int(st.period.size()), levels);
    std::vector<double> d, da;
    for (int i = 0; i < levels; ++i) {
      EXPECT_EQ(st.crossings[i], 8) << "N = " << st.ntst[i];
      std::printf("chain m = %d, N = %d: T = %.16g, A = %.16g\n", m, st.ntst[i], st.period[i],
                  st.amplitude[i]);
      if (i > 0) d.push_back(std::abs(st.period[i - 1] - st.period[i]));
      if (i > 0) da.push_back(std::abs(st.amplitude[i - 1] - st.amplitude[i]));
    }
    for (std::size_t i = 0; i + 1 < d.size(); ++i) {
      std::printf("chain m = %d: |T_N - T_2N| %.3e, %.3e: order %.2f; |A_N - A_2N| %.3e, %.3e: "
                  "order %.2f\n", m, d[i], d[i + 1], observed_order(d[i], d[i + 1]), da[i],
                  da[i + 1], observed_order(da[i], da[i + 1]));
      EXPECT_GT(d[i + 1], 1e-13);  // above rounding (T to ~1e-15; measured >= 1.5e-12)
      EXPECT_NEAR(observed_order(d[i], d[i + 1]), 2 * m, 0.5) << "m = " << m << ", i = " << i;
      EXPECT_GT(da[i + 1], 1e-17);  // above rounding (the amplitude is ~1e-3 m)
      EXPECT_NEAR(observed_order(da[i], da[i + 1]), 2 * m, 0.5) << "amplitude, m = " << m;
    }
  }
}

}  // namespace
}  // namespace stickslip
