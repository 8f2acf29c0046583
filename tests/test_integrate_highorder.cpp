// DOP853 (integrate/integrator.hpp): observed orders of accuracy of the step and of the dense output
// on a linear system with a closed-form solution, agreement with dopri5 on the stick-slip cycle S3,
// landing on v_r = 0 and the automatic choice at tight tolerances.
#include <gtest/gtest.h>

#include "belt_near_equilibrium.hpp"
#include "linear_oscillator.hpp"

#include <cmath>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/linear/analysis.hpp"

using namespace stickslip;

using namespace stickslip::testing_linear;

TEST(IntegrateHighOrder, Dop853IsEighthOrder) {
  // Global error O(h^8) (Hairer, Norsett & Wanner I, sec. II.10). Step sizes chosen so that the
  // errors (~1e-6 .. 1e-11) stay far above rounding.
  const double e1 = fixed_step_error(Method::dop853, 0.4, 8.0);
  const double e2 = fixed_step_error(Method::dop853, 0.2, 8.0);
  const double e3 = fixed_step_error(Method::dop853, 0.1, 8.0);
  EXPECT_NEAR(observed_order(e1, e2), 8.0, 0.4);
  EXPECT_NEAR(observed_order(e2, e3), 8.0, 0.4);
}

TEST(IntegrateHighOrder, Dop853DenseOutputIsSeventhOrder) {
  // Dense output of order 7: local error O(h^8) inside the step (Hairer's dop853 dense output).
  for (double theta : {0.3, 0.5, 0.8}) {
    EXPECT_NEAR(observed_order(dense_error(Method::dop853, 0.4, theta), dense_error(Method::dop853, 0.2, theta)), 8.0, 0.4)
        << "theta = " << theta;
  }
  // The dense output ends at the step's end exactly (r0 + r1 = w1, up to rounding).
  IntegrateOptions o;
  o.method = Method::dop853;
  o.fixed_step = true;
  o.h_initial = 0.2;
  integrate(oscillator(), Eigen::Vector3d(1, 0, 1), 0.0, 0.2, o, [&](const StepView& v) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(v.dense.at_theta(1.0)[i], v.w1[i], 1e-15);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(v.dense.at_theta(0.0)[i], v.w0[i]);
    return true;
  });
}

TEST(IntegrateHighOrder, S3FinalStateAgreesWithDopri5Reference) {
  // S3 (sigma2 = 50, v_b = 1.75e-3, paper's initial state, t in [0, 100]): a stick-slip cycle with
  // ~ 2 switchings per period. Reference: dopri5 at rtol 1e-12 (a different method); dop853 at
  // rtol 1e-7 and 1e-8 must give x(100) to within a small multiple of rtol (relative): the global
  // error of this trajectory is ~ rtol for dopri5 too (bench/README.md). y and z at t = 100 lie in
  // a slip phase where a phase error is amplified by |dy/dt| (dopri5 at 1e-8 is 2e-6 off in
  // y / v_s too), so they are checked more loosely (1000 rtol of their physical scale).
  const Parameters p = Parameters().with("sigma2", 50.0);
  const Eigen::VectorXd w0 = paper_initial_state(p);
  IntegrateOptions ref_o;
  ref_o.method = Method::dopri5;
  ref_o.rtol = 1e-12;
  const auto ref = integrate(p, w0, 0.0, 100.0, ref_o);
  ASSERT_EQ(ref.status, IntegrationStatus::success);
  const Eigen::VectorXd sc = physical_scales(p);
  for (double rtol : {1e-7, 1e-8}) {
    IntegrateOptions o;
    o.method = Method::dop853;
    o.rtol = rtol;
    const auto r = integrate(p, w0, 0.0, 100.0, o);
    ASSERT_EQ(r.status, IntegrationStatus::success);
    EXPECT_LT(std::abs(r.w[0] - ref.w[0]) / std::abs(ref.w[0]), 5 * rtol) << "rtol " << rtol;
    for (int i = 1; i < 3; ++i)
      EXPECT_LT(std::abs(r.w[i] - ref.w[i]) / sc[i], 1000 * rtol) << "component " << i << " rtol " << rtol;
    EXPECT_GT(r.stats.landings, 0);  // it lands on v_r = 0 like dopri5
    EXPECT_EQ(r.stats.steps_explicit, r.stats.steps);
  }
}

TEST(IntegrateHighOrder, SwitchingEventsAgreeWithDopri5) {
  // The v_r = 0 switching times found on the dop853 dense output and on dopri5's agree (S3, first
  // 20 s), to the tolerance.
  const Parameters p = Parameters().with("sigma2", 50.0);
  const Eigen::VectorXd w0 = paper_initial_state(p);
  IntegrateOptions o;
  o.rtol = 1e-10;
  o.method = Method::dop853;
  const auto a = integrate(p, w0, 0.0, 20.0, o);
  o.method = Method::dopri5;
  const auto b = integrate(p, w0, 0.0, 20.0, o);
  ASSERT_EQ(a.events.size(), b.events.size());
  ASSERT_GT(a.events.size(), 4u);
  for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_NEAR(a.events[i].t, b.events[i].t, 1e-6);
}

TEST(IntegrateHighOrder, AutomaticStartsWithDop853AtEveryTolerance) {
  // The automatic choice starts explicit with DOP853 at loose and tight tolerances alike (it may
  // switch to rodas4 later while sticking); docs/decisions.md, "Auto: DOP853 at every tolerance".
  const Parameters p = Parameters().with("sigma2", 50.0);
  const Eigen::VectorXd w0 = paper_initial_state(p);
  for (double rtol : {1e-8, 1e-5, 1e-3}) {
    IntegrateOptions o;
    o.rtol = rtol;
    Method first = Method::automatic;
    integrate(p, w0, 0.0, 10.0, o, [&](const StepView& v) {
      if (first == Method::automatic) first = v.method;
      return true;
    });
    EXPECT_EQ(first, Method::dop853) << "rtol " << rtol;
  }
  EXPECT_EQ(method_from_name("dop853"), Method::dop853);
  EXPECT_EQ(method_from_name("rodas5p"), Method::rodas5p);
  EXPECT_EQ(method_name(Method::rodas5p), "rodas5p");
  EXPECT_EQ(method_name(Method::dop853), "dop853");
}

TEST(IntegrateHighOrder, Dop853ErrorOnTheStickSlipCycleFollowsTheTolerance) {
  // S3 (sigma2 = 50, 36 stick-slip cycles in 100 s) from the paper's state. With Hairer's blended
  // error estimate err5^2 / sqrt(err5^2 + 0.01 err3^2) the error in x(100) stalls at ~2e-9 for
  // rtol <= 1e-9 (docs/decisions.md, "DOP853's error estimate"); with the 5th-order estimate it
  // keeps falling. Oracle: dopri5 at rtol 1e-13 (another method; the benchmark's reference, which
  // agrees with rodas4 at 1e-12 to 1e-13).
  const Parameters p = Parameters().with("sigma2", 50.0);
  const Eigen::VectorXd w0 = paper_initial_state(p);
  IntegrateOptions o;
  o.record_switching = false;
  o.method = Method::dopri5;
  o.rtol = 1e-13;
  const double x_ref = integrate(p, w0, 0.0, 100.0, o).w[0];
  o.method = Method::dop853;
  double prev = 0.0;
  for (double rtol : {1e-8, 1e-10}) {
    o.rtol = rtol;
    const auto r = integrate(p, w0, 0.0, 100.0, o);
    ASSERT_EQ(r.status, IntegrationStatus::success);
    const double e = std::abs(r.w[0] - x_ref) / std::abs(x_ref);
    EXPECT_LT(e, rtol) << "rtol " << rtol;
    if (prev > 0) {
      EXPECT_GT(prev / e, 30.0) << "error 1e-8 -> 1e-10: " << prev << " -> " << e;
    }
    prev = e;
  }
}

TEST(IntegrateHighOrder, Rodas5pIsFifthOrderWithFourthOrderDenseOutput) {
  // Linear problem with a closed form (linear_oscillator.hpp). Rodas5P is of order 5 (Steinebach
  // 2023; the nonlinear test below sees 5); on a linear constant-coefficient problem only its
  // stability function R(z) counts, and it matches e^z one order further: observed 6.1 for h =
  // 0.2 .. 0.025. Dense output: local error O(h^5) (4th-order interpolant), observed 4.96.
  const double e1 = fixed_step_error(Method::rodas5p, 0.1, 4.0);
  const double e2 = fixed_step_error(Method::rodas5p, 0.05, 4.0);
  EXPECT_NEAR(observed_order(e1, e2), 6.0, 0.4);
  EXPECT_NEAR(observed_order(dense_error(Method::rodas5p, 0.1, 0.4), dense_error(Method::rodas5p, 0.05, 0.4)),
              5.0, 0.5);
}

TEST(IntegrateHighOrder, Rodas5pIsFifthOrderOnTheNonlinearBeltOscillator) {
  // The nonlinear field (the order conditions a linear problem does not see): S1 from a state
  // near the sliding equilibrium, v_r > 0 throughout (smooth), fixed steps h and h/2 against
  // dopri5 at rtol 1e-13 (belt_near_equilibrium.hpp).
  EXPECT_NEAR(observed_order(testing_belt::fixed_step_error_near_equilibrium(Method::rodas5p, 0.01, 0.2),
                             testing_belt::fixed_step_error_near_equilibrium(Method::rodas5p, 0.005, 0.2)),
              5.0, 0.5);
}
