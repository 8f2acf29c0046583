// Hopf points (bifurcation/hopf.hpp) against the paper (Sec. 4.2: sigma2 = 86.76 at vb = 1.75e-3)
// and against an independent bisection on the closed form of docs/model.md Eq. 12 (Delta_2 = l1 l2 - l0,
// Eq. 13), which is typed here and shares no code with the library.
#include <gtest/gtest.h>

#include "closed_form.hpp"

#include <cmath>
#include <functional>

#include "stickslip/bifurcation/hopf.hpp"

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
  // vb = 0 at an end of the range: no isolated sliding equilibrium. (Behaviour changed by design:
  // vb < 0 now has the mirror equilibrium, so the old range [-1e-3, 1e-3], whose ends both have
  // one, is no longer rejected; the message names vb = 0 instead of v_r.)
  EXPECT_NE(msg(range("vb", -1e-3, 0)).find("vb = 0 has no isolated"), std::string::npos);
  EXPECT_FALSE(msg(range("vb", 0, 1e-3)).empty());
  // a range that makes a parameter invalid (sigma2 < 0), NaN, too few points
  EXPECT_NE(msg(range("sigma2", -5, 5)).find("sigma2"), std::string::npos);
  EXPECT_FALSE(msg(range("sigma2", std::nan(""), 5)).empty());
  EXPECT_FALSE(msg(range("sigma2", 0, 5, 1)).empty());
  // Fs below Fc at one end
  EXPECT_NE(msg(range("Fs", 0.5, 2)).find("Fs"), std::string::npos);
}
