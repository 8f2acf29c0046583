// Attractors by simulation (integrate/attractor.hpp, integrate/sweep.hpp): S1 converges to the
// analytic equilibrium; S3 reaches a cycle whose period and amplitude agree between methods and
// tolerances; hysteresis of a sweep through the Hopf point is consistent with linear analysis; a
// cycle is reported at its period, not a multiple; every state's extremes against a closed form
// (a circle); an equilibrium other than the model's (Lorenz C+-, closed form) is found and reached.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "attractor_models.hpp"

#include "stickslip/integrate/sweep.hpp"
#include "stickslip/linear/analysis.hpp"

using namespace stickslip;

namespace {
// The paper's points at v_b = 1.75e-3 (docs/model.md): S1 sigma2 = 100 (stable), S3 sigma2 = 50 (unstable).
Parameters s1() { return Parameters().with("sigma2", 100.0); }
Parameters s3() { return Parameters().with("sigma2", 50.0); }

SimulationResult run(const Parameters& p, Method m, double rtol, double t_end, bool stop) {
  IntegrateOptions o;
  o.method = m;
  o.rtol = rtol;
  AttractorOptions a;
  a.cycle_tol = std::max(100 * rtol, 1e-9);
  a.equilibrium_tol = 1e-6;
  a.stop_when_converged = stop;
  return simulate(p, paper_initial_state(p), 0.0, t_end, o, a);
}
}  // namespace

TEST(Attractor, S1ConvergesToAnalyticEquilibrium) {
  // Oracle: the closed form of docs/model.md Eq. 4, 5 (stickslip::equilibrium) and the Routh-Hurwitz
  // verdict of analyze() (stable at S1, paper Fig. 5).
  const Parameters p = s1();
  const LinearAnalysis lin = analyze(p);
  ASSERT_TRUE(lin.stable);
  const Eigen::VectorXd we = equilibrium(p);
  const Eigen::VectorXd sc = physical_scales(p);
  for (Method m : {Method::automatic, Method::dopri5, Method::rodas4}) {
    const SimulationResult r = run(p, m, 1e-10, 100.0, false);
    ASSERT_EQ(r.integration.status, IntegrationStatus::success) << method_name(m);
    EXPECT_EQ(r.attractor, AttractorKind::equilibrium) << method_name(m);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(r.integration.w[i], we[i], 1e-8 * sc[i]) << method_name(m) << " component " << i;
      EXPECT_NEAR(r.equilibrium[i], lin.equilibrium[i], 1e-15 * sc[i] + 1e-15 * std::abs(we[i]));
    }
  }
}

TEST(Attractor, S3CycleAgreesBetweenMethodsAndTolerances) {
  // S3 is unstable (analyze) and ends on a stick-slip cycle (paper Fig. 7). Period and amplitude
  // from the explicit and the implicit method, and from rtol 1e-8 and 1e-10, agree to the accuracy
  // the looser tolerance promises (global error ~ rtol times a moderate factor: 200 rtol here).
  const Parameters p = s3();
  ASSERT_FALSE(analyze(p).stable);
  const SimulationResult e8 = run(p, Method::dopri5, 1e-8, 60.0, true);
  const SimulationResult i8 = run(p, Method::rodas4, 1e-8, 60.0, true);
  const SimulationResult e10 = run(p, Method::dopri5, 1e-10, 60.0, true);
  const SimulationResult i10 = run(p, Method::rodas4, 1e-10, 60.0, true);
  for (const auto* r : {&e8, &i8, &e10, &i10}) {
    ASSERT_EQ(r->attractor, AttractorKind::cycle) << r->message;
    EXPECT_EQ(r->cycle.multiplicity, 1);
    EXPECT_EQ(r->cycle.switchings, 2);  // one stick phase per period: v_r dips below 0 once
    EXPECT_GT(r->cycle.stick_fraction, 0.05);
    EXPECT_LT(r->cycle.min_vr, 0.0);
    // Amplitude is half peak-to-peak of x.
    EXPECT_DOUBLE_EQ(r->cycle.amplitude, 0.5 * (r->cycle.x_max() - r->cycle.x_min()));
  }
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  EXPECT_LT(rel(e10.cycle.period, i10.cycle.period), 200 * 1e-10);
  EXPECT_LT(rel(e10.cycle.amplitude, i10.cycle.amplitude), 200 * 1e-10);
  EXPECT_LT(rel(e8.cycle.period, e10.cycle.period), 200 * 1e-8);
  EXPECT_LT(rel(i8.cycle.period, i10.cycle.period), 200 * 1e-8);
  EXPECT_LT(rel(e8.cycle.amplitude, e10.cycle.amplitude), 200 * 1e-8);
  EXPECT_LT(rel(i8.cycle.amplitude, i10.cycle.amplitude), 200 * 1e-8);
  // The cycle's x range contains the equilibrium displacement (the orbit surrounds it).
  EXPECT_LT(e10.cycle.x_min(), e10.equilibrium[0]);
  EXPECT_GT(e10.cycle.x_max(), e10.equilibrium[0]);
  // Period: the returns to x = x_e agree with an independent count: the time between the last two
  // upward section events of a full run.
  const SimulationResult full = run(p, Method::dopri5, 1e-10, 60.0, false);
  std::vector<double> ret;
  for (const Event& ev : full.integration.events)
    if (ev.kind == EventKind::section) ret.push_back(ev.t);
  ASSERT_GE(ret.size(), 3u);
  EXPECT_LT(rel(ret.back() - ret[ret.size() - 2], e10.cycle.period), 1e-7);
}

TEST(Attractor, StickThresholdChangesStickFraction) {
  const Parameters p = s3();
  IntegrateOptions o;
  AttractorOptions a;
  a.stick_threshold = 1e-4 * p["vb"];
  const auto narrow = simulate(p, paper_initial_state(p), 0, 60, o, a);
  a.stick_threshold = 1e-1 * p["vb"];
  const auto wide = simulate(p, paper_initial_state(p), 0, 60, o, a);
  ASSERT_EQ(narrow.attractor, AttractorKind::cycle);
  ASSERT_EQ(wide.attractor, AttractorKind::cycle);
  EXPECT_LT(narrow.cycle.stick_fraction, wide.cycle.stick_fraction);
}

TEST(Attractor, BadOptionsThrow) {
  const Parameters p;
  IntegrateOptions o;
  AttractorOptions a;
  a.cycle_tol = 0;
  EXPECT_THROW(simulate(p, paper_initial_state(p), 0, 1, o, a), InputError);
  a = {};
  a.stick_threshold = -1;
  EXPECT_THROW(simulate(p, paper_initial_state(p), 0, 1, o, a), InputError);
}

TEST(Sweep, HysteresisOnlyWhereBothAttractorsExist) {
  // Sweep sigma2 up and down through the Hopf point sigma2 = 86.76 (paper, v_b = 1.75e-3).
  // Up and down may disagree only where both attractors exist: the equilibrium found by one
  // sweep must be linearly stable (analyze), and the other sweep's cycle converged. Where the
  // equilibrium is unstable both sweeps must find a cycle; both ends agree with the linear
  // analysis (cycle at 80, unstable; equilibrium at 95, stable).
  SweepOptions so;
  so.from = 80;
  so.to = 95;
  so.n = 16;
  so.direction = SweepDirection::both;
  so.duration = 200;
  so.integrate.rtol = 1e-8;
  const SweepResult res = sweep(Parameters(), so);
  ASSERT_EQ(res.up.size(), 16u);
  ASSERT_EQ(res.down.size(), 16u);
  for (std::size_t j = 0; j < 16; ++j) {
    const SweepPoint& u = res.up[j];
    const SweepPoint& d = res.down[15 - j];
    ASSERT_DOUBLE_EQ(u.value, d.value);
    EXPECT_FALSE(u.failed);
    EXPECT_FALSE(d.failed);
    const bool stable = analyze(Parameters().with("sigma2", u.value)).stable;
    for (const SweepPoint* s : {&u, &d}) {
      EXPECT_NE(s->attractor, AttractorKind::undecided) << s->value << " " << s->message;
      if (s->attractor == AttractorKind::equilibrium) {
        EXPECT_TRUE(stable) << s->value;
      }
    }
    if (!stable) {
      EXPECT_EQ(u.attractor, AttractorKind::cycle) << u.value;
      EXPECT_EQ(d.attractor, AttractorKind::cycle) << d.value;
    }
    if (u.attractor == AttractorKind::cycle && d.attractor == AttractorKind::cycle) {
      EXPECT_NEAR(u.cycle.amplitude, d.cycle.amplitude, 1e-6 * u.cycle.amplitude) << u.value;
    }
  }
  EXPECT_FALSE(analyze(Parameters().with("sigma2", 80.0)).stable);
  EXPECT_TRUE(analyze(Parameters().with("sigma2", 95.0)).stable);
  EXPECT_EQ(res.up.front().attractor, AttractorKind::cycle);
  EXPECT_EQ(res.down.back().attractor, AttractorKind::cycle);
  EXPECT_EQ(res.up.back().attractor, AttractorKind::equilibrium);
  EXPECT_EQ(res.down.front().attractor, AttractorKind::equilibrium);
}

TEST(Sweep, BadInputThrows) {
  SweepOptions so;
  so.n = 1;
  EXPECT_THROW(sweep(Parameters(), so), InputError);
  so.n = 10;
  so.from = -1;  // sigma2 >= 0
  EXPECT_THROW(sweep(Parameters(), so), InputError);
  EXPECT_THROW(direction_from_name("sideways"), InputError);
}

TEST(Sweep, FailedPointIsRecordedAndSweepGoesOn) {
  SweepOptions so;
  so.from = 80;
  so.to = 95;
  so.n = 4;
  so.integrate.max_steps = 100;  // far too few for 200 s
  const SweepResult res = sweep(Parameters(), so);
  ASSERT_EQ(res.up.size(), 4u);
  for (const SweepPoint& pt : res.up) {
    EXPECT_TRUE(pt.failed);
    EXPECT_EQ(pt.status, IntegrationStatus::max_steps);
    EXPECT_GT(pt.t_end, 0.0);   // what it reached
    EXPECT_LT(pt.t_end, 200.0);
    EXPECT_EQ(pt.attractor, AttractorKind::undecided);
  }
}

TEST(Attractor, StartAtUnstableEquilibriumIsNotReportedAsEquilibrium) {
  // S3's equilibrium is unstable (analyze): starting on it, the trajectory stays close for a while
  // but it is not an attractor.
  const Parameters p = s3();
  ASSERT_FALSE(analyze(p).stable);
  IntegrateOptions o;
  const SimulationResult r = simulate(p, equilibrium(p), 0.0, 5.0, o, {});
  EXPECT_NE(r.attractor, AttractorKind::equilibrium);
}

TEST(Sweep, HysteresisWindowJustAboveHopfIsConsistent) {
  // A fine grid just above the Hopf point (86.76): a sweep up from the stick-slip cycle and a sweep
  // down from the equilibrium. Wherever they disagree, one found the equilibrium, which must be
  // linearly stable (analyze), and the other a converged cycle (section returns agree to
  // cycle_tol): both attractors exist there. Points where they agree must agree in kind and, for
  // cycles, in amplitude.
  SweepOptions so;
  so.from = 86.80;
  so.to = 86.95;
  so.n = 16;
  so.direction = SweepDirection::both;
  so.duration = 150;
  so.integrate.rtol = 1e-8;
  const SweepResult res = sweep(Parameters(), so);
  int disagreements = 0;
  for (std::size_t j = 0; j < so.n; ++j) {
    const SweepPoint& u = res.up[j];
    const SweepPoint& d = res.down[so.n - 1 - j];
    const bool stable = analyze(Parameters().with("sigma2", u.value)).stable;
    EXPECT_TRUE(stable) << u.value;  // above the Hopf point (paper: 86.76)
    if (u.attractor != d.attractor) {
      ++disagreements;
      for (const SweepPoint* s : {&u, &d}) {
        EXPECT_NE(s->attractor, AttractorKind::undecided) << s->value;
        if (s->attractor == AttractorKind::cycle) {
          EXPECT_LT(s->cycle.return_gap, so.attractor.cycle_tol) << s->value;
        }
      }
    } else if (u.attractor == AttractorKind::cycle) {
      EXPECT_NEAR(u.cycle.amplitude, d.cycle.amplitude, 1e-6 * u.cycle.amplitude) << u.value;
    }
  }
  RecordProperty("disagreements", disagreements);
  // Guard that the checks above were exercised (11 of 16 points disagree at the time of writing).
  EXPECT_GT(disagreements, 0) << "no hysteresis in the window: the disagreement checks did not run";
}

TEST(Attractor, CycleIsReportedAtItsPeriodNotAMultiple) {
  // The stick-slip cycle at sigma2 = 86.85 from a start whose section returns alternate at the
  // integrator's noise floor (4e-9 between successive returns, 7e-13 between every other one):
  // one return per period, so multiplicity 1 and the period the time between two returns.
  const Parameters p = Parameters().with("sigma2", 86.85);
  const Eigen::VectorXd w0 = Eigen::Vector3d(0.011178790559555616, -0.00038505390454143405, 1.1e-5);
  const SimulationResult r = simulate(p, w0, 0.0, 200.0, IntegrateOptions{}, AttractorOptions{});
  ASSERT_EQ(r.attractor, AttractorKind::cycle) << r.message;
  EXPECT_EQ(r.cycle.multiplicity, 1);
  EXPECT_EQ(r.cycle.switchings, 2);  // one stick phase per period
  EXPECT_LT(r.cycle.return_gap, AttractorOptions{}.cycle_tol);
  AttractorOptions keep_going;
  keep_going.stop_when_converged = false;
  const SimulationResult full = simulate(p, w0, 0.0, 40.0, IntegrateOptions{}, keep_going);
  std::vector<double> ret;
  for (const Event& ev : full.integration.events)
    if (ev.kind == EventKind::section) ret.push_back(ev.t);
  ASSERT_GE(ret.size(), 6u);
  for (std::size_t k = 3; k < ret.size(); ++k)
    EXPECT_NEAR(ret[k] - ret[k - 1], r.cycle.period, 1e-6 * r.cycle.period) << k;
  // The same for a transient whose returns approach the forced response along a rotation
  // (x'' + c x' + x = cos w t at w = 2.5: successive return differences are not geometric, and
  // the test at lag 1 failed on its drift while lag 2 passed): period 2 pi / w, to the decay
  // left at the decision.
  const Parameters fo = testing_models::forced_oscillator().defaults().with("w", 2.5);
  const SimulationResult rf = simulate(fo, paper_initial_state(fo), 0.0, 400.0, IntegrateOptions{}, AttractorOptions{});
  ASSERT_EQ(rf.attractor, AttractorKind::cycle) << rf.message;
  EXPECT_EQ(rf.cycle.multiplicity, 1);
  EXPECT_NEAR(rf.cycle.period, 2 * std::numbers::pi / 2.5, 1e-5);
}

TEST(Attractor, ExtremesOfEveryStateAreAtTheZerosOfItsDerivative) {
  // The forced oscillator's circle state (u, v) = (cos w t, sin w t) has extremes exactly -1 and
  // +1 (tests/attractor_models.hpp); u and v have no rate state, so their extremes come from the
  // zeros of the dense output's derivative. At w = 1.1 an extremum of v falls within 1e-2 s of a
  // step's end. x (rate y) has the forced response's amplitude F / sqrt((1 - w^2)^2 + (c w)^2),
  // to the transient left when the returns agree to 1e-6.
  const Parameters p = testing_models::forced_oscillator().defaults();
  const double w = p["w"], c = p["c"];
  const double amp = p["F"] / std::sqrt((1 - w * w) * (1 - w * w) + (c * w) * (c * w));
  for (double rtol : {1e-10, 1e-8}) {
    IntegrateOptions o;
    o.rtol = rtol;
    const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 400.0, o, AttractorOptions{});
    ASSERT_EQ(r.attractor, AttractorKind::cycle) << r.message;
    const double tol = rtol == 1e-10 ? 1e-9 : rtol;  // the integrator's accuracy on the unit circle
    for (int i : {2, 3}) {
      EXPECT_NEAR(r.cycle.state_min[i], -1.0, tol) << "state " << i << " rtol " << rtol;
      EXPECT_NEAR(r.cycle.state_max[i], 1.0, tol) << "state " << i << " rtol " << rtol;
    }
    EXPECT_NEAR(r.cycle.x_max(), amp, 1e-5 * amp);
    EXPECT_NEAR(r.cycle.x_min(), -amp, 1e-5 * amp);
    EXPECT_NEAR(r.cycle.period, 2 * std::numbers::pi / w, 1e-5);
  }
}

TEST(Attractor, SettlesOnAnEquilibriumOtherThanTheModels) {
  // The Lorenz system at r = 20 (tests/attractor_models.hpp): the file's equilibrium is the
  // origin, a saddle; from (1, 1, 1) the trajectory settles on C- = (-sqrt(b (r - 1)),
  // -sqrt(b (r - 1)), r - 1), from (-1, -1, 1) on C+ by the symmetry (x, y, z) -> (-x, -y, z).
  const Parameters p = testing_models::lorenz().defaults();
  const double q = std::sqrt(p["b"] * (p["r"] - 1));
  for (double s : {1.0, -1.0}) {
    const SimulationResult r =
        simulate(p, Eigen::Vector3d(s, s, 1), 0.0, 300.0, IntegrateOptions{}, AttractorOptions{});
    ASSERT_EQ(r.attractor, AttractorKind::equilibrium) << r.message;
    ASSERT_EQ(r.equilibrium_reached.size(), 3);
    EXPECT_NEAR(r.equilibrium_reached[0], -s * q, 1e-12 * q);
    EXPECT_NEAR(r.equilibrium_reached[1], -s * q, 1e-12 * q);
    EXPECT_NEAR(r.equilibrium_reached[2], p["r"] - 1, 1e-12 * p["r"]);
    EXPECT_NEAR(r.integration.w[0], -s * q, 1e-5);  // within equilibrium_tol (scales 1)
    // The model's equilibrium (the origin, unstable) and the one found, stable.
    ASSERT_EQ(r.equilibria.size(), 2u);
    EXPECT_TRUE(r.equilibria[0].from_model);
    EXPECT_FALSE(r.equilibria[0].stable);
    EXPECT_NEAR(r.equilibria[0].state.norm(), 0.0, 1e-14);
    EXPECT_FALSE(r.equilibria[1].from_model);
    EXPECT_TRUE(r.equilibria[1].stable);
    EXPECT_EQ(r.equilibrium, Eigen::VectorXd(r.equilibria[0].state));  // SimulationResult::equilibrium: the model's
  }
}
