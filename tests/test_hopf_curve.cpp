// Hopf curves in two parameters with l1 along them and Bautin points (bifurcation/hopf_curve.hpp),
// on a system whose Hopf curve, l1 and Bautin points are known in closed form.
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"

namespace stickslip {
namespace {

// The Bautin normal form z' = (mu + i w) z + L z|z|^2 - z|z|^4 in real coordinates, with
//   mu = p1 - p2^2,   L = p1 + p2 - 2,   w = 1 + 0.1 p1,   equilibrium at the origin.
// Closed forms: the Hopf curve is p1 = p2^2 (a parabola that folds in p1 at p2 = 0, so a
// continuation in p1 alone could not pass it); along it l1 = 2 L / w (the normal form's
// l1 = 2a/omega, test_lyapunov.cpp); L = 0 on the curve where p2^2 + p2 - 2 = 0: the Bautin points
// are (p1, p2) = (1, 1) and (4, -2).
struct BautinForm {
  template <class T, class S>
  std::array<T, 2> operator()(const std::array<T, 2>& x, const std::array<S, 2>& p) const {
    const S mu = p[0] - p[1] * p[1];
    const S l = p[0] + p[1] - 2.0;
    const S w = 1.0 + 0.1 * p[0];
    const T r2 = x[0] * x[0] + x[1] * x[1];
    const T r4 = r2 * r2;
    return {mu * x[0] - w * x[1] + l * r2 * x[0] - r4 * x[0],
            w * x[0] + mu * x[1] + l * r2 * x[1] - r4 * x[1]};
  }
};
struct Origin {
  template <class S>
  std::array<S, 2> operator()(const std::array<S, 2>&) const {
    return {S(0.0), S(0.0)};
  }
};

TEST(HopfCurve, BautinNormalFormClosedForms) {
  const CurveAxis ax{-1.0, 6.0, false}, ay{-3.0, 2.5, false};
  const HopfCurve c = continue_hopf_curve<2>(BautinForm{}, Origin{}, ax, ay, {2.3, 1.5});
  ASSERT_GE(c.points.size(), 50u);
  EXPECT_EQ(c.ends, (CurveEnds{CurveEnd::edge, CurveEnd::edge}));
  EXPECT_EQ(to_string(c.ends), "edge");
  EXPECT_FALSE(c.closed);
  // Every point on the parabola, l1 and omega by the closed forms.
  double min_p1 = INFINITY;
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const auto [p1, p2] = c.points[k];
    min_p1 = std::min(min_p1, p1);
    EXPECT_NEAR(p1, p2 * p2, 1e-12) << k;
    EXPECT_NEAR(c.omega[k], 1 + 0.1 * p1, 1e-13) << k;
    const double l1 = 2 * (p1 + p2 - 2) / (1 + 0.1 * p1);
    EXPECT_NEAR(c.first_lyapunov[k], l1, 1e-12 * std::max(1.0, std::abs(l1))) << k;
  }
  // The fold at p2 = 0 was passed: the curve reaches both ends p1 = 6 (p2 = +-sqrt 6).
  EXPECT_NEAR(min_p1, 0.0, 1e-3);
  EXPECT_NEAR(c.points.front()[0], 6.0, 1e-12);
  EXPECT_NEAR(c.points.back()[0], 6.0, 1e-12);
  EXPECT_NEAR(std::abs(c.points.front()[1]), std::sqrt(6.0), 1e-12);
  // The two Bautin points, refined to ~1e-10 or better.
  ASSERT_EQ(c.bautin.size(), 2u);
  std::vector<std::array<double, 2>> found{c.bautin[0].param, c.bautin[1].param};
  std::sort(found.begin(), found.end());
  EXPECT_NEAR(found[0][0], 1.0, 1e-10);
  EXPECT_NEAR(found[0][1], 1.0, 1e-10);
  EXPECT_NEAR(found[1][0], 4.0, 1e-10);
  EXPECT_NEAR(found[1][1], -2.0, 1e-10);
  for (const auto& b : c.bautin) EXPECT_NEAR(b.omega, 1 + 0.1 * b.param[0], 1e-10);
  // Criticality changes across each Bautin point: subcritical where L > 0.
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const double l = c.points[k][0] + c.points[k][1] - 2;
    if (std::abs(l) > 1e-6) {
      EXPECT_EQ(c.criticality[k], l > 0 ? Criticality::subcritical : Criticality::supercritical);
    }
  }
}

TEST(HopfCurve, AnnotateGivenPoints) {
  // Points on the parabola given from outside (as a chart's boundary is): the same Bautin point.
  const CurveAxis ax{-1.0, 6.0, false}, ay{-3.0, 2.5, false};
  std::vector<std::array<double, 2>> pts;
  for (double p2 = 0.2; p2 <= 2.0; p2 += 0.1) pts.push_back({p2 * p2, p2});
  const HopfCurve c = annotate_hopf_curve<2>(BautinForm{}, Origin{}, ax, ay, pts);
  ASSERT_EQ(c.first_lyapunov.size(), pts.size());
  ASSERT_EQ(c.bautin.size(), 1u);
  EXPECT_NEAR(c.bautin[0].param[0], 1.0, 1e-10);
  EXPECT_NEAR(c.bautin[0].param[1], 1.0, 1e-10);
}

TEST(HopfCurve, BeltOscillatorThroughS2) {
  // The Hopf curve of the belt oscillator in (sigma2, v_b) through S2 (paper: sigma2 = 86.76 at
  // v_b = 1.75e-3, docs/model.md). Every point must be a zero of the one-parameter Hopf function and
  // its l1 must agree with the l1 of the Hopf scan at that v_b (two code paths).
  const Parameters base;
  const ParamRange x{"sigma2", 0.0, 200.0, 2, Spacing::linear};
  const ParamRange y{"vb", 1e-3, 3e-3, 2, Spacing::linear};
  const HopfScan s2 = hopf_points(base, ParamRange{"sigma2", 1.0, 200.0, 200});
  ASSERT_EQ(s2.points.size(), 1u);
  const HopfCurve c = hopf_curve(base, x, y, {s2.points[0].value, 1.75e-3});
  ASSERT_GE(c.points.size(), 10u);
  for (std::size_t k = 0; k < c.points.size(); k += 7) {
    const Parameters at = base.with("vb", c.points[k][1]);
    const double d = hopf_function(at, "sigma2", c.points[k][0]);
    const double dd = hopf_function(at, "sigma2", c.points[k][0] * (1 + 1e-6)) - d;
    EXPECT_LT(std::abs(d / dd) * 1e-6, 1e-9 * std::max(1.0, c.points[k][0])) << k;
    const HopfPoint h = evaluate_hopf_candidate(at, "sigma2", c.points[k][0]);
    EXPECT_NEAR(c.first_lyapunov[k], h.first_lyapunov, 1e-9 * std::abs(h.first_lyapunov)) << k;
  }
}

TEST(HopfCurve, BeltOscillatorBautinPointTwoWays) {
  // The Bautin point of the belt oscillator's Hopf curve in (sigma2, v_b) (default parameters),
  // found two ways: (a) our own continuation through S2, (b) the stability chart's traced boundary
  // (chart.cpp's tracer) annotated with l1. Both refine l1 = 0 on their own polyline; they must
  // agree to the refinement tolerance, in a linear and in a logarithmic window.
  const Parameters base;
  const ParamRange x{"sigma2", 0.0, 200.0, 41, Spacing::linear};
  const ParamRange y{"vb", 1e-3, 3e-3, 41, Spacing::linear};
  const HopfScan s2 = hopf_points(base, ParamRange{"sigma2", 1.0, 200.0, 200});
  ASSERT_EQ(s2.points.size(), 1u);
  const HopfCurve c = hopf_curve(base, x, y, {s2.points[0].value, 1.75e-3});
  ASSERT_EQ(c.bautin.size(), 1u);
  const auto gh = c.bautin[0];
  // On the curve, and l1 ~ 0 relative to its terms.
  const Parameters at = base.with("vb", gh.param[1]);
  EXPECT_LT(std::abs(gh.l1), 1e-12 * gh.l1_scale);
  const HopfPoint h = evaluate_hopf_candidate(at, "sigma2", gh.param[0]);
  EXPECT_TRUE(h.liu.hopf) << h.liu.reason;
  EXPECT_EQ(h.criticality, Criticality::degenerate);

  const StabilityChart chart = stability_chart(base, x, y);
  ASSERT_EQ(chart.special_points.size(), 1u);
  EXPECT_EQ(chart.special_points[0].type, ChartPointType::bautin);
  EXPECT_NEAR(chart.special_points[0].x, gh.param[0], 1e-9 * gh.param[0]);
  EXPECT_NEAR(chart.special_points[0].y, gh.param[1], 1e-9 * gh.param[1]);
  for (const auto& b : chart.boundaries)
    if (b.kind == BoundaryKind::hopf) {
      EXPECT_EQ(b.first_lyapunov.size(), b.points.size());
      EXPECT_EQ(b.criticality.size(), b.points.size());
    }
  const nlohmann::json j = to_json(chart, base.set());
  ASSERT_EQ(j["special_points"].size(), 1u);
  EXPECT_EQ(j["special_points"][0]["type"], "bautin");
  EXPECT_TRUE(j["boundaries"][chart.special_points[0].branch].contains("first_lyapunov"));

  // A logarithmic window over v_b in [1e-4, 1e-1] finds the same single Bautin point.
  const ParamRange xl{"sigma2", 0.0, 1000.0, 2, Spacing::linear};
  const ParamRange yl{"vb", 1e-4, 1e-1, 2, Spacing::logarithmic};
  const HopfCurve cl = hopf_curve(base, xl, yl, {s2.points[0].value, 1.75e-3});
  ASSERT_EQ(cl.bautin.size(), 1u);
  EXPECT_NEAR(cl.bautin[0].param[0], gh.param[0], 1e-9 * gh.param[0]);
  EXPECT_NEAR(cl.bautin[0].param[1], gh.param[1], 1e-9 * gh.param[1]);
}

std::string run_cli(const std::string& args) { return stickslip::testing_cli::run(args).out; }

TEST(HopfCurveCli, HopfCurveAndChartJson) {
  // The CLI's JSON carries what the library computes (docs/json.md keys).
  const nlohmann::json hc = nlohmann::json::parse(run_cli("hopf-curve --json"));
  ASSERT_EQ(hc["special_points"].size(), 1u);
  EXPECT_EQ(hc["special_points"][0]["type"], "bautin");
  const Parameters base;
  const HopfScan s2 = hopf_points(base, ParamRange{"sigma2", 1.0, 200.0, 200});
  const HopfCurve c = hopf_curve(base, ParamRange{"sigma2", 0.0, 200.0, 2},
                                      ParamRange{"vb", 1e-3, 3e-3, 2},
                                      {s2.points.at(0).value, 1.75e-3});
  ASSERT_EQ(c.bautin.size(), 1u);
  EXPECT_NEAR(hc["special_points"][0]["x"].get<double>(), c.bautin[0].param[0], 1e-8);
  EXPECT_EQ(hc["points"].size(), c.points.size());
  const nlohmann::json hp = nlohmann::json::parse(run_cli("hopf --from 1 --to 200 --json"));
  ASSERT_EQ(hp["hopf_points"].size(), 1u);
  EXPECT_EQ(hp["hopf_points"][0]["criticality"], to_string(s2.points[0].criticality));
  EXPECT_NEAR(hp["hopf_points"][0]["first_lyapunov"].get<double>(), s2.points[0].first_lyapunov,
              1e-9 * std::abs(s2.points[0].first_lyapunov));
  const nlohmann::json ch = nlohmann::json::parse(run_cli("chart --nx 41 --ny 41 --json"));
  ASSERT_EQ(ch["special_points"].size(), 1u);
  EXPECT_NEAR(ch["special_points"][0]["y"].get<double>(), c.bautin[0].param[1], 1e-12);
}

}  // namespace
}  // namespace stickslip
