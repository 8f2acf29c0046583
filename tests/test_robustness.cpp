// Numerical robustness: extreme but valid inputs and bad sizes, each with the behaviour it must
// have (a status, a true answer or an input error, never a crawl, garbage or a false verdict).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "input_error.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/model/registry.hpp"

using namespace stickslip;
using testing_input::error_of;

TEST(Robustness, AutoFindsStiffnessTheSolutionDoesNotExcite) {
  // z starts exactly at its quasi-steady value, so the stiff bristle mode (eigenvalue -3.3e8) is
  // never excited and Hairer's stage test never fires: without the spectral-radius check
  // (integrate_impl.hpp) dop853 crawls at h ~ 2e-8 to max_steps (195 s, t = 0.97) while rodas5p
  // finishes in 0.03 s. The values are one such case, to every digit.
  const Parameters p = Parameters()
                           .with("m", 197.4155309203709)
                           .with("k", 1.2126278151760528)
                           .with("sigma0", 10554464.3871939)
                           .with("sigma1", 350.31068624272126)
                           .with("sigma2", 344.67949013253906)
                           .with("Fc", 0.007652233146819923)
                           .with("Fs", 0.07110054107013934)
                           .with("vs", 1.1596975691017263e-05)
                           .with("vb", 0.23823454521451967)
                           .with("delta", 2.0428494036984297);
  const Eigen::Vector3d w0(67.72927988148426, -2.382345452145197e-05, 7.250233518343806e-10);
  IntegrateOptions io;
  io.max_steps = 100000;
  const IntegrationResult r = integrate(p, w0, 0.0, 10.0, io);
  EXPECT_EQ(r.status, IntegrationStatus::success);
  EXPECT_GE(r.stats.method_switches, 1);
  EXPECT_LT(r.stats.steps, 2000);
  // The answer: rodas5p alone, at the same tolerance.
  io.method = Method::rodas5p;
  const IntegrationResult ref = integrate(p, w0, 0.0, 10.0, io);
  const Eigen::VectorXd s = physical_scales(p);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(r.w[i] - ref.w[i]) / s[i], 1e-6) << i;
}

TEST(Robustness, NegativeBeltSpeedHasTheMirrorEquilibrium) {
  // For vb < 0 the sliding equilibrium is the mirror image of the vb > 0 one,
  // x_e(-vb) = -x_e(vb), z_e(-vb) = -z_e(vb) (docs/model.md), and a simulation that converges to
  // it reports the equilibrium.
  const Parameters pos = Parameters().with("sigma2", 100.0);
  const Parameters neg = pos.with("vb", -pos["vb"]);
  const Eigen::VectorXd ep = equilibrium(pos), en = equilibrium(neg);
  for (int i : {0, 2}) EXPECT_DOUBLE_EQ(en[i], -ep[i]);
  EXPECT_EQ(analyze(neg).stable, analyze(pos).stable);
  const Eigen::VectorXd w0 = paper_initial_state(neg);
  IntegrateOptions io;
  const SimulationResult r = simulate(neg, -w0, 0.0, 200.0, io, {});
  EXPECT_EQ(r.attractor, AttractorKind::equilibrium) << r.message;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.equilibrium[i], en[i]);
  // Hopf points mirror too: the same sigma2 for vb and -vb.
  const ParamRange range{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan hp = hopf_points(Parameters(), range), hn = hopf_points(Parameters().with("vb", -1.75e-3), range);
  ASSERT_EQ(hp.points.size(), 1u);
  ASSERT_EQ(hn.points.size(), 1u);
  EXPECT_NEAR(hn.points[0].value, hp.points[0].value, 1e-10 * hp.points[0].value);
  // vb = 0: a continuum of equilibria, refused with the reason.
  const std::string e = error_of([] { equilibrium(Parameters().with("vb", 0.0)); });
  EXPECT_NE(e.find("parameter vb = 0 has no isolated sliding equilibrium (allowed: vb != 0 m/s"),
            std::string::npos) << e;
}

TEST(Robustness, EigenvaluesOfBadMatricesAreNaNNeverGarbage) {
  // A failed or non-finite decomposition (EigenSolver's info() not Success) gives NaN
  // eigenvalues, which eigenvalues_ok reports, never uninitialised values.
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(3, 3);
  a(0, 1) = std::numeric_limits<double>::infinity();
  const auto ev = eigenvalues(a);
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_FALSE(eigenvalues_ok(ev));
  for (const auto& e : ev) EXPECT_TRUE(std::isnan(e.real()));
  EXPECT_TRUE(eigenvalues_ok(eigenvalues(Eigen::MatrixXd::Identity(3, 3))));
}

TEST(Robustness, OverflowGivesAStatusNotAVerdict) {
  // analyze --set vb=1e308: x = -inf and NaN coefficients must give a status, not a verdict.
  const LinearAnalysis a = analyze(Parameters().with("vb", 1e308));
  EXPECT_EQ(a.status, AnalysisStatus::not_finite);
  EXPECT_EQ(a.verdict, "none");
  EXPECT_FALSE(a.message.empty());
  const LinearAnalysis b = analyze(Parameters().with("sigma0", 1e300).with("sigma2", 1e300));
  EXPECT_NE(b.status, AnalysisStatus::ok);
}

TEST(Robustness, HopfScanOverExtremeMassFindsNoFalseZeros) {
  // hopf --param m --from 1e-300 --to 1e300 --log: the coefficients ~ 1/m make every product in
  // Delta_2 underflow to 0 exactly, and (to / from) overflows, which would make every sample
  // m = inf and report 1,999 rejected zeros there. A run of exact zeros is unresolved (failed
  // samples), and each zero reported is a true zero of Delta_2: for a cubic
  // Delta_2 = -(l1 + l2)(l1 + l3)(l2 + l3) (Vieta), so two eigenvalues sum to 0 there (a
  // crossing, or a neutral saddle rejected with Liu's reason).
  const HopfScan s = hopf_points(
      Parameters(), ParamRange{"m", 1e-300, 1e300, 2000, Spacing::logarithmic});
  EXPECT_LE(s.rejected.size(), 2u);
  for (const HopfPoint& h : s.rejected) {
    ASSERT_TRUE(std::isfinite(h.value));
    ASSERT_EQ(h.eigenvalues.size(), 3u);
    double min_sum = INFINITY, size = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      size = std::max(size, std::abs(h.eigenvalues[i]));
      for (std::size_t j = i + 1; j < 3; ++j)
        min_sum = std::min(min_sum, std::abs(h.eigenvalues[i] + h.eigenvalues[j]));
    }
    EXPECT_LE(min_sum, 1e-8 * size) << "m = " << h.value;
    EXPECT_FALSE(h.liu.reason.empty());
  }
  for (const HopfPoint& h : s.points) {
    ASSERT_TRUE(std::isfinite(h.value));
    double min_re = INFINITY;
    for (const auto& e : h.eigenvalues) min_re = std::min(min_re, std::abs(e.real()));
    EXPECT_LE(min_re, 1e-6 * h.omega);
  }
}

TEST(Robustness, BalancedHurwitzDeterminantKeepsTheSignAndTheZeros) {
  // hopf_determinant on the quartic p(l) = (l^2 + 2 d s l + s^2 (1 + d^2)) (l^2 + 3 s l + 2 s^2),
  // roots s (-d +- i), -s, -2 s. Delta_3 = a1 a2 a3 - a1^2 a4 - a3^2 is 0 for the pair on the
  // axis (d = 0) and has the sign of its damping d otherwise (Hurwitz; Kuznetsov 2004, Sec. 3.1).
  // Delta_3 grows as s^6 while the coefficients grow as s^4 at most: for s = 1e60 the direct
  // products overflow (1e360) and for s = 1e-60 they underflow to 0, where the balanced
  // polynomial keeps the sign and the zero.
  for (double s : {1.0, 1e-60, 1e60}) {
    for (double d : {-1e-3, 0.0, 1e-3}) {
      const double b1 = 2 * d * s, b0 = s * s * (1 + d * d), c1 = 3 * s, c0 = 2 * s * s;
      const Eigen::Matrix<double, 5, 1> coeff(1.0, b1 + c1, b0 + b1 * c1 + c0, b0 * c1 + b1 * c0,
                                              b0 * c0);
      const double delta = generic::hopf_determinant(coeff);
      if (d == 0) {
        // Rounding of the balanced coefficients (size ~ 1..10) times terms of size ~ 100.
        EXPECT_LE(std::abs(delta), 1e-12) << "s = " << s;
      } else {
        EXPECT_EQ(std::signbit(delta), d < 0) << "s = " << s << ", damping " << d;
        EXPECT_NE(delta, 0.0);
      }
    }
  }
  EXPECT_TRUE(std::isnan(generic::hopf_determinant(Eigen::Vector4d(1.0, INFINITY, 1.0, 1.0))));
}

TEST(Robustness, SizesAndEndsOutsideTheirBoundsAreInputErrors) {
  // Counts, sizes and ends on the library's side (the CLI refuses them earlier, with the
  // option's name): every entry point checks its own bounds.
  const Parameters p;
  EXPECT_NE(error_of([&] {
              region_map(p, ParamRange{"sigma2", 0, 200, 20000, Spacing::linear},
                         ParamRange{"vb", 1e-3, 3e-3, 20000, Spacing::linear});
            }).find("too many cells"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              track_eigenvalues(p, ParamRange{"sigma2", 0, 200, 100'000'000, Spacing::linear});
            }).find("out of range (allowed: 2 .. 10000000)"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              // A chain of 10 blocks has 30 eigenvalues per sample: 2.7e8 in all.
              track_eigenvalues(make_model("belt_chain", {{"blocks", "10"}}).defaults(),
                                ParamRange{"sigma2", 0, 200, 9'000'000, Spacing::linear});
            }).find("samples * dim <= 100000000"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              hopf_points(p, ParamRange{"sigma2", 0, 200, std::size_t(-1), Spacing::linear});
            }).find("number of points 18446744073709551615 is out of range"),
            std::string::npos);
  CycleOptions o;
  o.param_end = -5;  // cycles --to -5 continued to sigma2 = -5 and called those cycles stable
  EXPECT_EQ(error_of([&] { cycles(p, "sigma2", 86.76, o); }),
            "the end of the cycle branch (--to): parameter sigma2 = -5 is out of range (allowed: "
            "sigma2 >= 0 N*s/m)");
  CycleOptions inf_steps;
  // The step halving loop never reached the smallest step.
  inf_steps.continuation.first_step = inf_steps.continuation.max_step = INFINITY;
  EXPECT_EQ(error_of([&] { cycles(p, "sigma2", 86.76, inf_steps); }),
            "continuation.first_step inf is out of range (allowed: a finite number)");
}
