// Stability chart (bifurcation/chart.hpp): region map and traced boundaries, against eigenvalue
// signs (Eigen), the closed form of docs/model.md Eq. 12, a bisection per grid line (the paper's
// Newton-Raphson zero-point curve v_b,ZP(sigma2), Fig. 4) and the paper's points S1-S3 (Sec. 4.2).
#include <gtest/gtest.h>

#include "closed_form.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/linear/analysis.hpp"

using namespace stickslip;

using namespace stickslip::testing_oracle;

namespace {
// Scale of Delta_2 = l1 l2 - l0 (its largest term), for "Delta_2 ~ 0" checks.
double delta2_scale(double sigma2, double vb) {
  const ClosedForm c = closed_form(sigma2, vb);
  return std::max(std::abs(c.l1 * c.l2), std::abs(c.l0));
}
// Label of chart.hpp from the closed form: 0 stable, else 1 + index of the first failing
// condition in the order l0 > 0, l1 > 0, l2 > 0, Delta_2 > 0 (polynomial.hpp).
int expected_label(const ClosedForm& c) {
  if (!(c.l0 > 0)) return 1;
  if (!(c.l1 > 0)) return 2;
  if (!(c.l2 > 0)) return 3;
  if (!(c.delta2() > 0)) return 4;
  return 0;
}
const ParamRange paper_x{"sigma2", 0, 200, 81, Spacing::linear};
const ParamRange paper_y{"vb", 1e-3, 3e-3, 61, Spacing::linear};
}  // namespace

TEST(RegionMap, LabelsMatchEigenvalueSigns) {
  const Parameters base;
  const std::vector<std::int8_t> labels = region_map(base, paper_x, paper_y, 2);
  ASSERT_EQ(labels.size(), paper_x.n * paper_y.n);
  int stable = 0, unstable = 0, delta_fails = 0;
  for (std::size_t j = 0; j < paper_y.n; ++j)
    for (std::size_t i = 0; i < paper_x.n; ++i) {
      const Parameters p = base.with("sigma2", paper_x.at(i)).with("vb", paper_y.at(j));
      const LinearAnalysis a = analyze(p);
      Eigen::EigenSolver<Eigen::Matrix3d> es(a.jacobian);
      const double max_re = es.eigenvalues().real().maxCoeff();
      const int label = labels[j * paper_x.n + i];
      if (std::abs(max_re) > 1e-9 * es.eigenvalues().cwiseAbs().maxCoeff()) {
        EXPECT_EQ(label == 0, max_re < 0) << "cell " << i << "," << j;
      }
      // The first failing condition from the closed form (order l0, l1, l2, Delta_2; in this
      // window l1 < 0 for small sigma2 at small vb, Eq. 12).
      const ClosedForm cf = closed_form(paper_x.at(i), paper_y.at(j));
      const int want = expected_label(cf);
      if (std::abs(cf.l1) > 1e-9 * 100 && std::abs(cf.delta2()) > 1e-9 * std::abs(cf.l1 * cf.l2)) {
        EXPECT_EQ(label, want) << "cell " << i << "," << j << ": " << label_name(label);
      }
      (label == 0 ? stable : unstable)++;
      if (label == 4) ++delta_fails;
    }
  EXPECT_GT(delta_fails, 10);  // cells where only Delta_2 > 0 fails
  EXPECT_GT(stable, 100);
  EXPECT_GT(unstable, 100);
  // Threads do not change the result.
  EXPECT_EQ(region_map(base, paper_x, paper_y, 1), labels);
  EXPECT_EQ(region_map(base, paper_x, paper_y, 3), labels);
}

TEST(RegionMap, LabelsNameTheFirstFailingCondition) {
  // At vb = 2e-4 and small sigma2, l2 < 0 (closed form: l2 = sigma2 + A with A ~ -4.18), so
  // "l2 > 0" (condition index 2) fails before Delta_2 (index 3); l1 < 0 there too (index 1),
  // which comes first in the order l0, l1, l2, Delta_2.
  const ParamRange x{"sigma2", 0, 500, 501, Spacing::linear};
  const ParamRange y{"vb", 2e-4, 2.1e-4, 2, Spacing::linear};
  const auto labels = region_map(Parameters(), x, y, 1);
  for (std::size_t i = 0; i < x.n; ++i) {
    const ClosedForm c = closed_form(x.at(i), 2e-4);
    const int want = expected_label(c);
    if (std::abs(c.l1) < 1e-9 * 1e3 || std::abs(c.l2) < 1e-9 || std::abs(c.delta2()) < 1e-6) continue;
    EXPECT_EQ(labels[i], want) << "sigma2 = " << x.at(i);
  }
  EXPECT_EQ(label_name(2), "unstable: l1 > 0 fails");
}

TEST(Chart, PaperWindowBoundaryIsTheZeroPointCurve) {
  const StabilityChart chart = stability_chart(Parameters(), paper_x, paper_y);
  ASSERT_EQ(chart.boundaries.size(), 1u);
  const BoundaryBranch& b = chart.boundaries[0];
  EXPECT_EQ(b.kind, BoundaryKind::hopf);
  EXPECT_EQ(to_string(b.ends), "edge");
  ASSERT_GT(b.points.size(), 20u);
  for (const auto& pt : b.points) {
    const double s = pt[0], vb = pt[1];
    // Delta_2 ~ 0 relative to its scale
    EXPECT_LT(std::abs(closed_form(s, vb).delta2()) / delta2_scale(s, vb), 1e-9)
        << "(" << s << ", " << vb << ")";
    // A root solve per grid line (fixed sigma2): v_b,ZP(sigma2), paper Fig. 4.
    if (s > 0 && s < 200 && vb > 1e-3 && vb < 3e-3) {
      const double zp = bisect([s](double v) { return closed_form(s, v).delta2(); }, 1e-3, 3e-3);
      EXPECT_NEAR(vb, zp, 1e-9 * zp) << "sigma2 = " << s;
    }
  }
  // "More damping pulls the boundary speed down" (paper Sec. 4.2): v_b,ZP decreasing in sigma2.
  std::vector<std::array<double, 2>> pts = b.points;
  std::sort(pts.begin(), pts.end());
  for (std::size_t k = 1; k < pts.size(); ++k) EXPECT_LT(pts[k][1], pts[k - 1][1]);
  // Through S2 = (86.76, 1.75e-3): interpolate the curve at sigma2 = 86.76.
  const auto it = std::lower_bound(pts.begin(), pts.end(), std::array<double, 2>{86.76, 0});
  ASSERT_TRUE(it != pts.begin() && it != pts.end());
  const auto& p1 = *(it - 1);
  const auto& p2 = *it;
  const double vb_at = p1[1] + (p2[1] - p1[1]) * (86.76 - p1[0]) / (p2[0] - p1[0]);
  EXPECT_NEAR(vb_at, 1.75e-3, 2e-6);  // paper: 4 digits of sigma2 -> ~1e-6 in vb
  // S1 (100, 1.75e-3) stable, S3 (50, 1.75e-3) unstable (paper Sec. 4.2). Zone I above the
  // curve is stable, zone II below is unstable (Fig. 4).
  const ParamRange sx{"sigma2", 50, 100, 2, Spacing::linear};
  const ParamRange sy{"vb", 1.75e-3, 1.76e-3, 2, Spacing::linear};
  const auto l = region_map(Parameters(), sx, sy, 1);
  EXPECT_NE(l[0], 0);  // S3
  EXPECT_EQ(l[1], 0);  // S1
  EXPECT_EQ(chart.label(80, 60), 0);  // sigma2 = 200, vb = 3e-3: zone I
  EXPECT_NE(chart.label(0, 0), 0);    // sigma2 = 0, vb = 1e-3: zone II
}

TEST(Chart, FoldOfTheBoundaryIsFollowed) {
  // Closed form (docs/model.md Eq. 12): the Hopf root sigma2_ZP(vb) rises from ~346 at vb = 1e-5 to a
  // maximum ~446 near vb = 5.5e-5 and falls to ~403 at vb = 2e-4, so in the (sigma2, vb) plane the
  // boundary turns back in x. A Newton solve per vertical grid line sees two roots on some lines
  // and none on others; continuation must follow the curve through the turn.
  const ParamRange x{"sigma2", 300, 500, 101, Spacing::linear};
  const ParamRange y{"vb", 1e-5, 2e-4, 101, Spacing::logarithmic};
  const StabilityChart chart = stability_chart(Parameters(), x, y);
  ASSERT_EQ(chart.boundaries.size(), 1u);
  const auto& pts = chart.boundaries[0].points;
  ASSERT_GT(pts.size(), 20u);
  // Ends on the bottom and top edges (vb = 1e-5 and 2e-4), one branch through the fold.
  const double vb_lo = std::min(pts.front()[1], pts.back()[1]);
  const double vb_hi = std::max(pts.front()[1], pts.back()[1]);
  EXPECT_NEAR(vb_lo, 1e-5, 1e-12);
  EXPECT_NEAR(vb_hi, 2e-4, 1e-12);
  // x rises then falls: the maximum is interior and matches the closed form's maximum of
  // sigma2_ZP(vb) (golden-section search on the root of the quadratic in sigma2).
  auto s_zp = [](double vb) {
    return bisect([vb](double s) { return closed_form(s, vb).delta2(); }, 100, 1000);
  };
  double a = 2e-5, c = 1.5e-4;
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 100; ++it) {
    const double x1 = c - phi * (c - a), x2 = a + phi * (c - a);
    if (s_zp(x1) > s_zp(x2)) c = x2; else a = x1;
  }
  const double s_max = s_zp(0.5 * (a + c));
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (pts[k][0] > pts[kmax][0]) kmax = k;
  EXPECT_GT(kmax, 2u);
  EXPECT_LT(kmax, pts.size() - 3);
  EXPECT_NEAR(pts[kmax][0], s_max, 1e-3 * s_max);  // sampled curve: within its step
  EXPECT_LE(pts[kmax][0], s_max * (1 + 1e-9));
  for (const auto& pt : pts)
    EXPECT_LT(std::abs(closed_form(pt[0], pt[1]).delta2()) / delta2_scale(pt[0], pt[1]), 1e-9);
  // Monotone in vb along the branch (the fold is in x only).
  const int dir = pts.back()[1] > pts.front()[1] ? 1 : -1;
  for (std::size_t k = 1; k < pts.size(); ++k) EXPECT_GT(dir * (pts[k][1] - pts[k - 1][1]), 0);
}

TEST(Chart, BadInputThrows) {
  const Parameters base;
  ParamRange same = paper_y;
  same.param = "sigma2";
  EXPECT_THROW(stability_chart(base, paper_x, same), InputError);  // equal axes
  ParamRange inv = paper_x;
  std::swap(inv.from, inv.to);
  EXPECT_THROW(region_map(base, inv, paper_y), InputError);
  ParamRange vb0 = paper_y;
  vb0.from = 0;
  EXPECT_THROW(region_map(base, paper_x, vb0), InputError);
  ParamRange logx = paper_x;
  logx.spacing = Spacing::logarithmic;  // from = 0
  EXPECT_THROW(region_map(base, logx, paper_y), InputError);
}

namespace {
// A window of the belt model (delta = 1) whose Hopf boundary Delta_2 = 0 is one smooth curve
// across it, at parameters other than the paper's.
struct BoundaryWindow {
  const char* name;
  std::vector<std::pair<const char*, double>> set;
  ParamRange x, y;
};
class ChartAcrossWindows : public ::testing::TestWithParam<BoundaryWindow> {};
}  // namespace

TEST_P(ChartAcrossWindows, TheHopfBoundaryIsOneBranchFromEdgeToEdge) {
  const BoundaryWindow& w = GetParam();
  Parameters p;
  for (const auto& [name, value] : w.set) p = p.with(name, value);
  const StabilityChart chart = stability_chart(p, w.x, w.y);
  // One curve, traced across the whole window: not a branch per seed that stops where Newton's
  // update reaches the rounding noise of Delta_2 (l1 cancels along this boundary, so that noise
  // is far above the corrector's 1e-14 in window units).
  ASSERT_EQ(chart.boundaries.size(), 1u) << w.name;
  const BoundaryBranch& b = chart.boundaries[0];
  EXPECT_EQ(b.kind, BoundaryKind::hopf);
  EXPECT_EQ(to_string(b.ends), "edge") << w.name;
  // Every point on the closed form's curve to 1e-9 of the window: the closed form's own root
  // along the window axis in which Delta_2 changes faster, by bisection (Delta_2 itself is a poor
  // measure here: computed from the Jacobian it carries rounding noise of ~1e-8 of its terms,
  // where sigma1 j33 and j23 nearly cancel).
  const std::vector<double> v = p.values();
  const ParameterSet& set = p.set();
  const std::size_t ix = set.index(w.x.param), iy = set.index(w.y.param);
  const double wx = w.x.to - w.x.from, wy = w.y.to - w.y.from;
  for (const auto& pt : b.points) {
    auto delta = [&](double x, double y) {
      std::vector<double> q = v;
      q[ix] = x;
      q[iy] = y;
      return closed_form(q).delta2();
    };
    const double h = 1e-6;
    const double dx = (delta(pt[0] + h * wx, pt[1]) - delta(pt[0] - h * wx, pt[1])) / (2 * h);
    const double dy = (delta(pt[0], pt[1] + h * wy) - delta(pt[0], pt[1] - h * wy)) / (2 * h);
    const bool along_x = std::abs(dx) > std::abs(dy);
    auto along = [&](double u) {
      return along_x ? delta(pt[0] + u * wx, pt[1]) : delta(pt[0], pt[1] + u * wy);
    };
    ASSERT_NE(std::signbit(along(-h)), std::signbit(along(h)))
        << w.name << ": no zero of the closed form within 1e-6 of (" << pt[0] << ", " << pt[1] << ")";
    EXPECT_LT(std::abs(bisect(along, -h, h)), 1e-9) << w.name << " (" << pt[0] << ", " << pt[1] << ")";
  }
  // Both ends on the window's edge.
  auto on_edge = [&](const std::array<double, 2>& pt) {
    const double ux = (pt[0] - w.x.from) / (w.x.to - w.x.from), uy = (pt[1] - w.y.from) / (w.y.to - w.y.from);
    return std::min({std::abs(ux), std::abs(ux - 1), std::abs(uy), std::abs(uy - 1)}) < 1e-9;
  };
  EXPECT_TRUE(on_edge(b.points.front())) << w.name;
  EXPECT_TRUE(on_edge(b.points.back())) << w.name;
}

INSTANTIATE_TEST_SUITE_P(
    Boundaries, ChartAcrossWindows,
    ::testing::Values(
        // Light block on a soft spring, slow Stribeck decay: the boundary runs across the window
        // as a long smooth curve (closed form: sigma2 from 0.15 at vb ~ 1 to 0.05 at vb ~ 1.45).
        BoundaryWindow{"soft_spring",
                       {{"m", 1}, {"k", 1}, {"Fc", 0.5}, {"Fs", 1}, {"vs", 0.5}, {"delta", 1}},
                       {"vb", 0.8, 2.2, 41, Spacing::linear},
                       {"sigma2", 0.05, 0.15, 31, Spacing::linear}},
        // A heavier block on a stiff spring and stiff bristles.
        BoundaryWindow{"stiff",
                       {{"m", 2}, {"k", 500}, {"sigma0", 1e6}, {"sigma1", 1000}, {"Fc", 1}, {"Fs", 2},
                        {"vs", 1e-2}, {"delta", 1}},
                       {"sigma2", 2, 40, 41, Spacing::linear},
                       {"vb", 0.012, 0.03, 31, Spacing::linear}},
        // The paper's block at a lower Stribeck speed.
        BoundaryWindow{"low_stribeck_speed",
                       {{"vs", 5e-4}, {"delta", 1}},
                       {"sigma2", 10, 150, 41, Spacing::linear},
                       {"vb", 5e-4, 1.2e-3, 31, Spacing::linear}}),
    [](const ::testing::TestParamInfo<BoundaryWindow>& window) { return std::string(window.param.name); });
