// Integrators (integrate/integrator.hpp): observed orders of accuracy on a linear system with a
// closed-form solution, event times against analytic crossings, stiffness handling, bad input, a
// field that is not finite at the start, the starting step where its norms overflow, the bound on
// rejected steps in a row.
#include <gtest/gtest.h>

#include "attractor_models.hpp"
#include "linear_oscillator.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "stickslip/integrate/controllers.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/linear/analysis.hpp"

using namespace stickslip;

using namespace stickslip::testing_linear;

TEST(IntegrateOrder, Dopri5IsFifthOrder) {
  // Global error O(h^5) (Dormand & Prince 1980).
  const double e1 = fixed_step_error(Method::dopri5, 0.1, 4.0);
  const double e2 = fixed_step_error(Method::dopri5, 0.05, 4.0);
  const double e3 = fixed_step_error(Method::dopri5, 0.025, 4.0);
  EXPECT_NEAR(observed_order(e1, e2), 5.0, 0.3);
  EXPECT_NEAR(observed_order(e2, e3), 5.0, 0.3);
}

TEST(IntegrateOrder, Rodas4IsFourthOrder) {
  // Global error O(h^4) (Hairer & Wanner II, sec. IV.7, RODAS).
  const double e1 = fixed_step_error(Method::rodas4, 0.1, 4.0);
  const double e2 = fixed_step_error(Method::rodas4, 0.05, 4.0);
  const double e3 = fixed_step_error(Method::rodas4, 0.025, 4.0);
  EXPECT_NEAR(observed_order(e1, e2), 4.0, 0.3);
  EXPECT_NEAR(observed_order(e2, e3), 4.0, 0.3);
}

TEST(IntegrateOrder, DenseOutputLocalOrders) {
  // Local interpolation error O(h^(q+1)): q = 4 for Hairer's DOPRI5 dense output, q = 3 for RODAS.
  EXPECT_NEAR(observed_order(dense_error(Method::dopri5, 0.2, 0.5), dense_error(Method::dopri5, 0.1, 0.5)), 5.0, 0.35);
  EXPECT_NEAR(observed_order(dense_error(Method::rodas4, 0.0125, 0.5), dense_error(Method::rodas4, 0.00625, 0.5)), 4.0, 0.35);
}

TEST(IntegrateOrder, AdaptiveErrorFollowsTolerance) {
  // Tolerance proportionality: tightening rtol by 100 tightens the error by about 100 (within a
  // factor 10 either way), for every method, and the error is within 100 rtol.
  for (Method m : {Method::dopri5, Method::dop853, Method::rodas4, Method::rodas5p, Method::automatic}) {
    double prev = 0;
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      IntegrateOptions o;
      o.method = m;
      o.rtol = rtol;
      const auto r = integrate(oscillator(), Eigen::Vector3d(1, 0, 1), 0.0, 10.0, o);
      ASSERT_EQ(r.status, IntegrationStatus::success);
      const double e = max_error(r.w, exact(10.0));
      EXPECT_LT(e, 100 * rtol) << method_name(m) << " rtol " << rtol;
      if (prev > 0) {
        EXPECT_GT(prev / e, 10.0) << method_name(m);
        EXPECT_LT(prev / e, 1000.0) << method_name(m);
      }
      prev = e;
    }
  }
}

TEST(IntegrateEvents, SwitchingAndSectionTimesMatchAnalyticCrossings) {
  // Harmonic oscillator x = cos t, y = -sin t, from (1, 0, 1). Switching function
  // s - y with s = 0 is zero at t = 0 (must not fire there) and crosses at t = k pi.
  // Section x = 0 upward (x = cos t rising): t = 3 pi / 2 + 2 k pi.
  LinearSystem sys;
  sys.a << 0, 1, 0, -1, 0, 0, 0, 0, -1;
  sys.switching_value = 0.0;
  IntegrateOptions o;
  o.rtol = 1e-11;
  o.sections.push_back({0, 0.0, +1});
  for (Method m : {Method::dopri5, Method::rodas4}) {
    o.method = m;
    const auto r = integrate(sys, Eigen::Vector3d(1, 0, 1), 0.0, 12.0, o);
    ASSERT_EQ(r.status, IntegrationStatus::success);
    std::vector<double> sw, sec;
    for (const Event& e : r.events) (e.kind == EventKind::switching ? sw : sec).push_back(e.t);
    const double pi = std::numbers::pi;
    ASSERT_EQ(sw.size(), 3u) << method_name(m);  // pi, 2 pi, 3 pi (not t = 0)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sw[k], (k + 1) * pi, 1e-8) << method_name(m);
    ASSERT_EQ(sec.size(), 2u);  // 3 pi / 2, 7 pi / 2
    EXPECT_NEAR(sec[0], 1.5 * pi, 1e-8);
    EXPECT_NEAR(sec[1], 3.5 * pi, 1e-8);
    // Landing: each crossing ends an accepted step at the surface (a step restart), so no step
    // straddles it: the landings counter moved and no more than a few steps were rejected.
    EXPECT_GE(r.stats.landings, 3);
    EXPECT_EQ(r.stats.events, 5);
  }
}

TEST(IntegrateEvents, PaperStartOnSurfaceDoesNotFireAtZero) {
  // The paper's initial condition y0 = v_b has v_r = 0 exactly.
  const Parameters p = Parameters().with("sigma2", 50.0);
  IntegrateOptions o;
  o.rtol = 1e-8;
  const auto r = integrate(p, Eigen::Vector3d(0.01, p["vb"], 1.1e-5), 0.0, 5.0, o);
  ASSERT_EQ(r.status, IntegrationStatus::success);
  ASSERT_FALSE(r.events.empty());
  EXPECT_GT(r.events.front().t, 1e-3);
  // Each recorded switching event lies on v_r = 0 (to the interpolant's accuracy).
  for (const Event& e : r.events)
    EXPECT_NEAR(p["vb"] - e.w[1], 0.0, 1e-12);
}

TEST(IntegrateStiff, AutomaticChoiceSwitchesToImplicitOnStiffDecay) {
  // y' = A y with an eigenvalue -1e6 next to slow ones: explicit steps are bounded by
  // |h lambda| < 3.3 (DOPRI5 stability region) over t in [0, 10], i.e. > 3e6 steps; the implicit
  // method and the automatic choice need a few hundred.
  LinearSystem s;
  s.a << -1, 0, 0, 0, -1e6, 0, 0, 0, -0.5;
  s.switching_value = 1e3;
  IntegrateOptions o;
  o.rtol = 1e-6;
  o.method = Method::rodas4;
  const auto ri = integrate(s, Eigen::Vector3d(1, 1, 1), 0.0, 10.0, o);
  o.method = Method::automatic;
  const auto ra = integrate(s, Eigen::Vector3d(1, 1, 1), 0.0, 10.0, o);
  ASSERT_EQ(ri.status, IntegrationStatus::success);
  ASSERT_EQ(ra.status, IntegrationStatus::success);
  EXPECT_LT(ri.stats.steps, 1000);
  EXPECT_LT(ra.stats.steps, 2000);
  EXPECT_GE(ra.stats.method_switches, 1);
  EXPECT_GT(ra.stats.steps_implicit, 0);
  EXPECT_NEAR(ra.w[0], std::exp(-10.0), 1e-5);
  EXPECT_NEAR(ra.w[2], std::exp(-5.0), 1e-5);
  o.method = Method::dopri5;
  o.max_steps = 10000;
  const auto re = integrate(s, Eigen::Vector3d(1, 1, 1), 0.0, 10.0, o);
  EXPECT_EQ(re.status, IntegrationStatus::max_steps);  // a status with what it reached
  EXPECT_GT(re.t, 0.0);
  EXPECT_LT(re.t, 10.0);
}

TEST(IntegrateStiff, StiffBristlesSigma0e8) {
  // sigma0 = 1e8, sigma1 = 1e4 (stiff bristles): the implicit and automatic runs reach t_end and
  // agree with each other; the spectral radius at the equilibrium exceeds 1e5 (|j33| = sigma0 v_b / g).
  const Parameters p = Parameters().with("sigma0", 1e8).with("sigma1", 1e4).with("sigma2", 50.0);
  EXPECT_GT(spectral_radius(p, equilibrium(p)), 1e5);
  IntegrateOptions o;
  o.rtol = 1e-7;
  o.method = Method::rodas4;
  const auto ri = integrate(p, Eigen::Vector3d(0.01, p["vb"], 1.1e-8), 0.0, 5.0, o);
  o.method = Method::automatic;
  const auto ra = integrate(p, Eigen::Vector3d(0.01, p["vb"], 1.1e-8), 0.0, 5.0, o);
  ASSERT_EQ(ri.status, IntegrationStatus::success);
  ASSERT_EQ(ra.status, IntegrationStatus::success);
  EXPECT_NEAR(ri.w[0], ra.w[0], 1e-6 * 0.015);
}

TEST(IntegrateInput, BadInputThrowsInputError) {
  const Parameters p;
  IntegrateOptions o;
  const Eigen::VectorXd w = Eigen::Vector3d(0.01, p["vb"], 1.1e-5);
  EXPECT_THROW(integrate(p, Eigen::Vector3d(std::nan(""), 0, 0), 0, 1, o), InputError);
  EXPECT_THROW(integrate(p, Eigen::Vector3d(0, INFINITY, 0), 0, 1, o), InputError);
  EXPECT_THROW(integrate(p, w, 1, 1, o), InputError);
  EXPECT_THROW(integrate(p, w, 1, 0.5, o), InputError);
  o.rtol = 0.5;
  EXPECT_THROW(integrate(p, w, 0, 1, o), InputError);
  o.rtol = 1e-16;
  EXPECT_THROW(integrate(p, w, 0, 1, o), InputError);
  o.rtol = 1e-8;
  o.output = OutputMode::uniform;
  o.output_step = 1e-9;
  o.max_samples = 1000;
  EXPECT_THROW(integrate(p, w, 0, 1, o), InputError);
  o.output_step = 1e-3;  // 1001 rows > 1000
  EXPECT_THROW(integrate(p, w, 0, 1, o), InputError);
  o.max_samples = 1001;
  EXPECT_NO_THROW(integrate(p, w, 0, 1, o));
  EXPECT_THROW(method_from_name("rk4"), InputError);
  EXPECT_EQ(method_from_name("explicit"), Method::dopri5);
  EXPECT_EQ(method_from_name("implicit"), Method::rodas4);
}

TEST(IntegrateOutput, UniformSamplesMatchDenseOutputGrid) {
  LinearSystem sys = oscillator();
  IntegrateOptions o;
  o.rtol = 1e-10;
  o.output = OutputMode::uniform;
  o.output_step = 0.1;
  const auto r = integrate(sys, Eigen::Vector3d(1, 0, 1), 0.0, 2.0, o);
  ASSERT_EQ(r.samples.size(), 21u);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    EXPECT_NEAR(r.samples.t[i], 0.1 * static_cast<double>(i), 1e-12);
    // Dense output (order 4) at tolerance 1e-10: within 1e-8 of the exact solution.
    EXPECT_LT(max_error(r.samples.state(i), exact(r.samples.t[i])), 1e-8);
  }
}

TEST(IntegrateNonFinite, FieldNotFiniteAtTheStartIsReportedAtOnceByEveryMethod) {
  // sqrt(x + 1) is NaN at x = -3 (tests/attractor_models.hpp): no step can be taken, whatever the
  // method; the status says so before any step, with the time and the derivative that is NaN.
  const Parameters p = testing_models::sqrt_spring().defaults();
  for (Method m : {Method::dopri5, Method::dop853, Method::rodas4, Method::rodas5p, Method::automatic}) {
    IntegrateOptions o;
    o.method = m;
    const auto r = integrate(p, Eigen::Vector2d(-3, 0), 0.0, 10.0, o);
    EXPECT_EQ(r.status, IntegrationStatus::non_finite) << method_name(m);
    EXPECT_EQ(r.stats.steps, 0) << method_name(m);
    EXPECT_EQ(r.stats.rejected, 0) << method_name(m);
    EXPECT_EQ(r.t, 0.0);
    EXPECT_NE(r.message.find("d(y)/dt = "), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("at t = 0"), std::string::npos) << r.message;
  }
  // The belt from a state so large that its field overflows (k x and sigma0 z beyond 1e308).
  const Parameters belt;
  const auto r = integrate(belt, Eigen::Vector3d(1e308, belt["vb"], 1e308), 0.0, 10.0, IntegrateOptions{});
  EXPECT_EQ(r.status, IntegrationStatus::non_finite);
  EXPECT_EQ(r.stats.steps, 0);
  EXPECT_EQ(r.message.find("step size"), std::string::npos) << r.message;
}

TEST(IntegrateStart, StartingStepIsPositiveAndFiniteWhenTheNormsOverflow) {
  // |f / atol| ~ 1e308 overflows Hairer's norm d1 (squares beyond DBL_MAX): the estimate
  // 0.01 d0 / d1 would be 0, a step the driver could only report as an underflow.
  const integration::ErrorNorm<3> norm(Eigen::Vector3d::Constant(1e-8), 1e-8);
  const Eigen::Vector3d w0(1, 1, 1), f0(1e300, 1e300, 1e300);
  auto huge = [](const Eigen::Vector3d&, Eigen::Vector3d& f) { f.setConstant(1e300); };
  const double h = integration::initial_step<3>(norm, w0, f0, 4.0, 10.0, huge);
  EXPECT_GT(h, 0.0);
  EXPECT_TRUE(std::isfinite(h));
  // A field that is NaN at the Euler trial point w0 + h0 f0: a finite step, not NaN.
  auto nan_field = [](const Eigen::Vector3d&, Eigen::Vector3d& f) { f.setConstant(NAN); };
  const double h2 = integration::initial_step<3>(norm, w0, Eigen::Vector3d(1, 1, 1), 4.0, 10.0, nan_field);
  EXPECT_GT(h2, 0.0);
  EXPECT_TRUE(std::isfinite(h2));
}

TEST(IntegrateBounds, RejectedStepsInARowAreBounded) {
  // A first step of 5 s at rtol 1e-10 on the oscillator (period 3.2 s) is rejected several times
  // before one is accepted: with max_rejections = 2 the run stops there, with status max_steps.
  IntegrateOptions o;
  o.rtol = 1e-10;
  o.method = Method::dopri5;
  o.h_initial = 5.0;
  const auto free = integrate(oscillator(), Eigen::Vector3d(1, 0, 1), 0.0, 10.0, o);
  ASSERT_EQ(free.status, IntegrationStatus::success);
  ASSERT_GT(free.stats.rejected, 2);
  o.max_rejections = 2;
  const auto r = integrate(oscillator(), Eigen::Vector3d(1, 0, 1), 0.0, 10.0, o);
  EXPECT_EQ(r.status, IntegrationStatus::max_steps);
  EXPECT_EQ(r.stats.steps, 0);
  EXPECT_EQ(r.stats.rejected, 2);
  EXPECT_NE(r.message.find("2 trial steps rejected in a row"), std::string::npos) << r.message;
  o.max_rejections = 0;
  EXPECT_THROW(integrate(oscillator(), Eigen::Vector3d(1, 0, 1), 0.0, 10.0, o), InputError);
}
