// Hopf points (bifurcation/hopf.hpp) against the paper (Sec. 4.2: sigma2 = 86.76 at vb = 1.75e-3)
// and against an independent bisection on the closed form of docs/model.md Eq. 12 (Delta_2 = l1 l2 - l0,
// Eq. 13), which is typed here and shares no code with the library.
#include <gtest/gtest.h>

#include "closed_form.hpp"

#include <cmath>
#include <functional>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;

using namespace stickslip::testing_oracle;

namespace {
ParamRange range(const std::string& p, double a, double b, std::size_t n = 2001,
                 Spacing s = Spacing::linear) {
  return {p, a, b, n, s};
}
}  // namespace

TEST(Hopf, PaperHopfPointInSigma2AtVb175e3) {
  const Parameters base;  // Table 1, vb = 1.75e-3
  const HopfScan scan = hopf_points(base, range("sigma2", 0, 200));
  ASSERT_EQ(scan.points.size(), 1u);
  const HopfPoint& h = scan.points[0];
  // Paper Sec. 4.2 (S2): sigma2 = 86.76, given to 4 digits.
  EXPECT_NEAR(h.value, 86.76, 0.01);
  // Independent bisection on the Eq. 12 closed form, to 1e-10 relative.
  const double want = bisect([](double s) { return closed_form(s, 1.75e-3).delta2(); }, 80, 90);
  EXPECT_NEAR(h.value, want, 1e-10 * want);
  // For n = 3 at Delta_2 = 0 the polynomial factors as (lambda + l2)(lambda^2 + l1):
  // omega^2 = l1 = l0 / l2, and the third root is -l2.
  const ClosedForm cf = closed_form(want, 1.75e-3);
  EXPECT_NEAR(h.omega, std::sqrt(cf.l1), 1e-8 * std::sqrt(cf.l1));
  EXPECT_NEAR(h.omega, std::sqrt(cf.l0 / cf.l2), 1e-8 * std::sqrt(cf.l1));
  ASSERT_EQ(h.eigenvalues.size(), 3u);
  double real_root = 0;
  for (const auto& e : h.eigenvalues)
    if (e.imag() == 0) real_root = e.real();
  EXPECT_NEAR(real_root, -cf.l2, 1e-8 * cf.l2);
  // Transversality: dDelta_2/dsigma2 by central differences of the closed form.
  const double hs = 1e-4 * want;
  const double fd = (closed_form(want + hs, 1.75e-3).delta2() - closed_form(want - hs, 1.75e-3).delta2()) /
                    (2 * hs);
  EXPECT_NEAR(h.transversality, fd, 1e-6 * std::abs(fd));
  EXPECT_GT(h.transversality, 0);  // more damping stabilises (paper Fig. 3)
  EXPECT_TRUE(h.liu.hopf);
  EXPECT_TRUE(scan.rejected.empty());
}

TEST(Hopf, TwoSignChangesInVbLogRangeBothFound) {
  // At sigma2 = 100, Delta_2(vb) has two zeros on [1e-6, 1e-2]: the rising branch of the
  // boundary at small vb and the falling one near 1.6e-3 (closed form, docs/model.md Eq. 12; the
  // boundary sigma2_ZP(vb) has a maximum near vb = 5.5e-5). Log spacing is needed to resolve the
  // small root.
  const Parameters base = Parameters().with("sigma2", 100.0);
  const HopfScan scan =
      hopf_points(base, range("vb", 1e-6, 1e-2, 2001, Spacing::logarithmic));
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_TRUE(scan.rejected.empty());
  auto f = [](double vb) { return closed_form(100.0, vb).delta2(); };
  const double lo = bisect(f, 1e-6, 1e-5), hi = bisect(f, 1e-3, 2e-3);
  EXPECT_NEAR(scan.points[0].value, lo, 1e-10 * lo);
  EXPECT_NEAR(scan.points[1].value, hi, 1e-10 * hi);
  // Opposite transversality signs: unstable between the two (Delta_2 < 0 there).
  EXPECT_LT(scan.points[0].transversality, 0);
  EXPECT_GT(scan.points[1].transversality, 0);
  for (const auto& h : scan.points) {
    const ClosedForm cf = closed_form(100.0, h.value);
    EXPECT_NEAR(h.omega, std::sqrt(cf.l1), 1e-7 * std::sqrt(cf.l1));
  }
}

TEST(Hopf, ZeroWhereL2IsNegativeIsRejectedWithReason) {
  // At vb = 2e-4, Delta_2 is a quadratic in sigma2 (Eq. 12: l2 and l1 are affine in sigma2) with
  // two positive roots: ~3.93, where l2 < 0 (and l1 < 0), and ~402.6, a Hopf point. Liu's
  // conditions reject the first.
  const Parameters base = Parameters().with("vb", 2e-4);
  const HopfScan scan = hopf_points(base, range("sigma2", 0, 500));
  ASSERT_EQ(scan.points.size(), 1u);
  ASSERT_EQ(scan.rejected.size(), 1u);
  auto f = [](double s) { return closed_form(s, 2e-4).delta2(); };
  const double r1 = bisect(f, 1, 5), r2 = bisect(f, 300, 500);
  EXPECT_NEAR(scan.rejected[0].value, r1, 1e-10 * r1);
  EXPECT_NEAR(scan.points[0].value, r2, 1e-10 * r2);
  EXPECT_LT(closed_form(r1, 2e-4).l2, 0);  // the oracle agrees that l2 < 0 there
  const std::string& why = scan.rejected[0].liu.reason;
  EXPECT_NE(why.find("l2 > 0"), std::string::npos) << why;
  EXPECT_NE(why.find("Delta_1 > 0"), std::string::npos) << why;
  EXPECT_FALSE(scan.rejected[0].liu.hopf);
}

TEST(Hopf, HopfFunctionIsDelta2OfTheClosedForm) {
  const Parameters base;
  for (double s : {0.0, 10.0, 86.0, 150.0}) {
    const double want = closed_form(s, 1.75e-3).delta2();
    const ClosedForm cf = closed_form(s, 1.75e-3);
    EXPECT_NEAR(hopf_function(base, "sigma2", s), want, 1e-10 * (std::abs(cf.l1 * cf.l2) + cf.l0));
  }
}

TEST(Hopf, NoZeroInAStableRange) {
  const HopfScan scan = hopf_points(Parameters(), range("sigma2", 100, 200, 101));
  EXPECT_TRUE(scan.points.empty());
  EXPECT_TRUE(scan.rejected.empty());
  EXPECT_GE(scan.evaluations, 101u);
}

TEST(Hopf, BadRangesThrowInputError) {
  const Parameters base;
  auto msg = [&](const ParamRange& r) -> std::string {
    try {
      hopf_points(base, r);
    } catch (const InputError& e) {
      return e.what();
    }
    return {};
  };
  // empty, inverted
  EXPECT_NE(msg(range("sigma2", 5, 5)).find("sigma2"), std::string::npos);
  EXPECT_NE(msg(range("sigma2", 10, 5)).find("10"), std::string::npos);
  // log with from <= 0
  EXPECT_NE(msg(range("sigma2", 0, 5, 11, Spacing::logarithmic)).find("logarithmic"),
            std::string::npos);
  EXPECT_FALSE(msg(range("vb", -1e-3, 1e-3, 11, Spacing::logarithmic)).empty());
  // vb = 0 at an end of the range: no isolated sliding equilibrium, and the message names vb = 0.
  // (vb < 0 has the mirror equilibrium, so a range [-1e-3, 1e-3], whose ends both have one, is
  // not rejected.)
  EXPECT_NE(msg(range("vb", -1e-3, 0)).find("vb = 0 has no isolated"), std::string::npos);
  EXPECT_FALSE(msg(range("vb", 0, 1e-3)).empty());
  // a range that makes a parameter invalid (sigma2 < 0), NaN, too few points
  EXPECT_NE(msg(range("sigma2", -5, 5)).find("sigma2"), std::string::npos);
  EXPECT_FALSE(msg(range("sigma2", std::nan(""), 5)).empty());
  EXPECT_FALSE(msg(range("sigma2", 0, 5, 1)).empty());
  // Fs below Fc at one end
  EXPECT_NE(msg(range("Fs", 0.5, 2)).find("Fs"), std::string::npos);
}

namespace {
// x'' + (K + mu N) x = 0 with K = diag(k1, k2) and the circulatory N = [[0, 1], [-1, 0]]: undamped
// mode coupling (the follower-force model of flutter). The squared frequencies are the eigenvalues
// of K + mu N, (k1 + k2)/2 +- sqrt(((k2 - k1)/2)^2 - mu^2): real and positive for |mu| <
// (k2 - k1)/2, where both pairs stay on the imaginary axis, and complex beyond, where the pairs
// have met at omega^2 = (k1 + k2)/2 and left the axis as +-a +- i b (flutter).
const char* const mode_coupling = R"toml([model]
name = "mode_coupling"
states = ["x1", "x2", "v1", "v2"]
[model.parameters]
k1 = 1.0
k2 = 2.0
mu = 0.1
[model.equations]
x1 = "v1"
x2 = "v2"
v1 = "-(k1*x1 + mu*x2)"
v2 = "-(k2*x2 - mu*x1)"
[model.equilibrium]
x1 = "0"
x2 = "0"
v1 = "0"
v2 = "0"
)toml";

// The undamped oscillator x'' + k x - c x' = 0: Re lambda = c/2.
const char* const oscillator = R"toml([model]
name = "oscillator"
states = ["x", "v"]
[model.parameters]
k = 1.0
c = 0.0
[model.equations]
x = "v"
v = "-k*x + c*v"
[model.equilibrium]
x = "0"
v = "0"
)toml";
}  // namespace

TEST(HopfNeutral, UndampedModeCouplingIsOneNeutralIntervalEndingInACoalescence) {
  const Model m = models::model_from_string(mode_coupling, "mode_coupling.toml");
  const HopfScan scan = hopf_points(m.defaults(), range("mu", 0, 1, 2001));
  // Re lambda = 0 identically on [0, 0.5]: no Hopf point, and none beyond (the pairs leave the
  // axis by colliding, not by crossing it).
  EXPECT_TRUE(scan.points.empty()) << scan.points.size() << " points, first at " << scan.points[0].value;
  ASSERT_EQ(scan.neutral.size(), 1u);
  const NeutralInterval& ni = scan.neutral[0];
  EXPECT_EQ(ni.pairs, 2);
  EXPECT_EQ(ni.from, 0.0);
  EXPECT_EQ(ni.from_end, NeutralEnd::range_end);
  // The collision at mu = (k2 - k1)/2, omega = sqrt((k1 + k2)/2) (the comment above).
  EXPECT_EQ(ni.to_end, NeutralEnd::coalescence);
  EXPECT_NEAR(ni.to, 0.5, 1e-9);
  ASSERT_EQ(ni.omega_to.size(), 2u);
  EXPECT_NEAR(ni.omega_to[0], std::sqrt(1.5), 1e-8);
  EXPECT_NEAR(ni.omega_to[1], std::sqrt(1.5), 1e-8);
  // At mu = 0 the two frequencies are sqrt(k1) and sqrt(k2).
  ASSERT_EQ(ni.omega_from.size(), 2u);
  EXPECT_NEAR(std::min(ni.omega_from[0], ni.omega_from[1]), 1.0, 1e-12);
  EXPECT_NEAR(std::max(ni.omega_from[0], ni.omega_from[1]), std::sqrt(2.0), 1e-12);
}

TEST(HopfNeutral, CoalescenceInsideTheRangeIsLocatedFromBothSides) {
  // mu in [-1, 1]: the neutral interval is [-0.5, 0.5], a collision at each end.
  const Model m = models::model_from_string(mode_coupling, "mode_coupling.toml");
  const HopfScan scan = hopf_points(m.defaults(), range("mu", -1, 1, 1001));
  EXPECT_TRUE(scan.points.empty());
  ASSERT_EQ(scan.neutral.size(), 1u);
  EXPECT_EQ(scan.neutral[0].from_end, NeutralEnd::coalescence);
  EXPECT_EQ(scan.neutral[0].to_end, NeutralEnd::coalescence);
  EXPECT_NEAR(scan.neutral[0].from, -0.5, 1e-9);
  EXPECT_NEAR(scan.neutral[0].to, 0.5, 1e-9);
}

TEST(HopfNeutral, UndampedOscillatorInItsStiffnessIsNeutralUpToZeroFrequency) {
  // n = 2: Delta_1 = -c = 0 at every sample, so the eigenvalues decide. lambda = +-i sqrt(k) for
  // k > 0 (on the axis), +-sqrt(-k) for k < 0 (a real pair): the frequency reaches zero at k = 0.
  const Model m = models::model_from_string(oscillator, "oscillator.toml");
  const HopfScan scan = hopf_points(m.defaults(), range("k", -1, 1, 400));
  EXPECT_TRUE(scan.points.empty());
  ASSERT_EQ(scan.neutral.size(), 1u);
  EXPECT_EQ(scan.neutral[0].from_end, NeutralEnd::zero_frequency);
  EXPECT_NEAR(scan.neutral[0].from, 0.0, 1e-9);
  EXPECT_EQ(scan.neutral[0].to_end, NeutralEnd::range_end);
  EXPECT_EQ(scan.neutral[0].to, 1.0);
  EXPECT_NEAR(scan.neutral[0].omega_to[0], 1.0, 1e-12);
}

TEST(HopfNeutral, ATransversalCrossingOfTheUndampedOscillatorIsAHopfPointNotAnInterval) {
  // In c the pair crosses at c = 0 with d Re lambda / dc = 1/2: one Hopf point, omega = sqrt(k).
  const Model m = models::model_from_string(oscillator, "oscillator.toml");
  const HopfScan scan = hopf_points(m.defaults(), range("c", -1, 1, 2000));
  EXPECT_TRUE(scan.neutral.empty());
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_NEAR(scan.points[0].value, 0.0, 1e-12);
  EXPECT_NEAR(scan.points[0].omega, 1.0, 1e-12);
}
