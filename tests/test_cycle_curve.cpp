// Curves of special points of cycles in two parameters (bifurcation/cycle_curve.hpp), checked
// against independent results on the paper's model (sigma2, vb):
// - the fold curve at vb = 1.65e-3 .. 1.8e-3 against the folds of the one-parameter branches in
//   sigma2 (periodic.hpp: pseudo-arclength continuation with the fold located as a sign change of
//   d sigma2 / ds), to 1e-8 relative (the number; measured: 1e-12);
// - its end at the Hopf curve's Bautin point (hopf_curve.hpp: the zero of the first Lyapunov
//   coefficient l1 along the Hopf curve, a computation on the equilibrium only), to 1e-5
//   relative (measured: 5e-8);
// - its cusp of cycles between vb = 1.595e-3, where the one-parameter branch has no fold, and
//   vb = 1.6e-3, where it has two (the small fold born at the Bautin point and the canard's);
// - the grazing curve against the one-parameter branches' grazing points (min v_r = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {
namespace {

Parameters paper() { return make_model("belt", {}).defaults(); }

CycleCurveOptions window(CycleCurveType type, double y_min, double y_max) {
  CycleCurveOptions o;
  o.type = type;
  o.x_min = 50;
  o.x_max = 150;
  o.y_min = y_min;
  o.y_max = y_max;
  o.cycle.ntst = 200;
  return o;
}

// The special points of `type` on the one-parameter branch in sigma2 at vb from the Hopf point
// near `near`, down to sigma2 = 70.
std::vector<double> branch_points(double vb, double near, CycleEvent type) {
  CycleOptions o;
  o.ntst = 200;
  o.param_end = 70;
  const CycleRun run = cycles(paper().with("vb", vb), "sigma2", near, o);
  std::vector<double> out;
  for (const CycleSpecialPoint& sp : run.branch.special)
    if (sp.type == type) out.push_back(sp.point.param);
  return out;
}

const CycleCurvePoint* at_y(const CycleCurve& c, double y) {
  for (const CycleCurvePoint& p : c.points)
    if (p.y == y) return &p;
  return nullptr;
}

double nearest(const std::vector<double>& v, double x) {
  double best = NAN;
  for (double a : v)
    if (!(std::abs(a - x) >= std::abs(best - x))) best = a;
  return best;
}

TEST(CycleCurve, TheFoldCurveCrossesTheOneParameterFoldsAndEndsAtTheBautinPoint) {
  CycleCurveOptions o = window(CycleCurveType::fold, 1.5e-3, 1.85e-3);
  o.y_marks = {1.65e-3, 1.7e-3, 1.75e-3, 1.8e-3};
  const CycleCurve c = cycle_curve(paper(), "sigma2", "vb", 86.905, 1.75e-3, o);
  EXPECT_EQ(c.end_forward, "edge");
  EXPECT_EQ(c.end_backward, "hopf");  // down to the cusp, then up the small fold to the Bautin point
  for (double vb : o.y_marks) {
    const CycleCurvePoint* p = at_y(c, vb);
    ASSERT_NE(p, nullptr) << "no curve point at the mark vb = " << vb;
    const double fold = nearest(branch_points(vb, p->x, CycleEvent::fold), p->x);
    EXPECT_NEAR(p->x, fold, 1e-8 * fold) << "vb = " << vb;
  }
  // The Hopf curve's own Bautin point (l1 = 0; the issue quotes (100.6989, 1.6006e-3)).
  const HopfCurve h = hopf_curve(paper(), {"sigma2", 50, 150, 2, Spacing::linear},
                                 {"vb", 1.5e-3, 1.85e-3, 2, Spacing::linear}, {86.7572258123068, 1.75e-3}, {});
  ASSERT_EQ(h.bautin.size(), 1u);
  const CycleCurveSpecial* bautin = nullptr;
  const CycleCurveSpecial* cusp = nullptr;
  for (const CycleCurveSpecial& s : c.special) {
    if (s.type == "bautin") bautin = &s;
    if (s.type == "cusp") cusp = &s;
  }
  ASSERT_NE(bautin, nullptr);
  EXPECT_NEAR(bautin->x, h.bautin[0].param[0], 1e-5 * h.bautin[0].param[0]);
  EXPECT_NEAR(bautin->y, h.bautin[0].param[1], 1e-5 * h.bautin[0].param[1]);
  // The cusp: where the two folds of the branches below the Bautin point merge. At vb = 1.6e-3
  // the one-parameter branch has both (100.76070 and 100.76082), at 1.595e-3 none.
  ASSERT_NE(cusp, nullptr);
  EXPECT_GT(cusp->y, 1.595e-3);
  EXPECT_LT(cusp->y, 1.6e-3);
  EXPECT_EQ(branch_points(1.6e-3, 100.76, CycleEvent::fold).size(), 2u);
  EXPECT_TRUE(branch_points(1.595e-3, 101.26, CycleEvent::fold).empty());
  // The fold's cycles above the cusp are the canard's, of about a fifth of a millimetre.
  EXPECT_NEAR(at_y(c, 1.75e-3)->amplitude, 2.5e-4, 0.5e-4);
}

TEST(CycleCurve, TheGrazingCurveCrossesTheOneParameterGrazingPoints) {
  CycleCurveOptions o = window(CycleCurveType::grazing, 1.64e-3, 1.76e-3);
  o.y_marks = {1.65e-3, 1.7e-3};
  const CycleCurve c = cycle_curve(paper(), "sigma2", "vb", 86.905, 1.75e-3, o);
  EXPECT_EQ(c.end_backward, "edge");
  EXPECT_EQ(c.end_forward, "edge");
  for (double vb : o.y_marks) {
    const CycleCurvePoint* p = at_y(c, vb);
    ASSERT_NE(p, nullptr);
    EXPECT_LT(std::abs(p->min_vr), 1e-14);
    const double g = nearest(branch_points(vb, p->x, CycleEvent::grazing), p->x);
    EXPECT_NEAR(p->x, g, 1e-8 * g) << "vb = " << vb;
  }
}

TEST(CycleCurve, AModelFileAndAChainInPhaseGiveTheBuiltInGrazingCurve) {
  // The paper's model as a model file (configs/models/belt_lugre.toml, the interpreter) and the
  // two-block chain (six states: the run-time-sized field), whose in-phase cycle leaves the
  // coupling spring unstretched and so is the single block's: the same grazing point at the mark.
  CycleCurveOptions o = window(CycleCurveType::grazing, 1.745e-3, 1.755e-3);
  o.max_step = 0.2;
  o.y_marks = {1.75e-3};
  const double builtin = at_y(cycle_curve(paper(), "sigma2", "vb", 86.905, 1.75e-3, o), 1.75e-3)->x;
  const Parameters file = make_model(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/belt_lugre.toml").defaults();
  const Parameters chain = make_model("belt_chain", {{"blocks", "2"}}).defaults();
  for (const Parameters& p : {file, chain}) {
    const CycleCurve c = cycle_curve(p, "sigma2", "vb", 86.905, 1.75e-3, o);
    ASSERT_NE(at_y(c, 1.75e-3), nullptr);
    EXPECT_NEAR(at_y(c, 1.75e-3)->x, builtin, 1e-9 * builtin) << p.model().info().name;
  }
}

TEST(CycleCurve, ASeedBranchWithoutThatSpecialPointIsAnInputErrorThatListsWhatItHas) {
  try {
    cycle_curve(paper(), "sigma2", "vb", 86.905, 1.75e-3, window(CycleCurveType::torus, 1.6e-3, 1.8e-3));
    FAIL() << "no torus point on the paper's branch";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("has no torus point"), std::string::npos) << m;
    EXPECT_NE(m.find("fold at"), std::string::npos) << m;
  }
}

TEST(CycleCurve, AModelWhoseContactsStickIsRefused) {
  EXPECT_THROW(cycle_curve(make_model("belt", {{"friction", "coulomb"}}).defaults(), "sigma2", "vb", 86.9, 1.75e-3,
                           window(CycleCurveType::fold, 1.6e-3, 1.8e-3)),
               InputError);
}

TEST(CycleCurveCli, WritesTheCurveTheSpecialPointsAndTheFigure) {
  const std::filesystem::path d = testing_cli::fresh_dir("cycle_curve");
  const auto r = testing_cli::run("cycle-curve --type grazing --y-range 1.745e-3:1.755e-3 --max-step 0.2 --y-mark 1.75e-3 --json --quiet --out " +
                                  d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 1u);
  const nlohmann::json& cv = j["curves"][0];
  EXPECT_EQ(cv["type"], "grazing");
  EXPECT_EQ(cv["end"], "edge/edge");
  ASSERT_GT(cv["points"].size(), 3u);
  for (const auto& p : cv["points"]) EXPECT_LT(std::abs(p["min_vr"].get<double>()), 1e-13);
  EXPECT_EQ(j["parameters"]["vb"], 1.75e-3);  // the resolved parameters in the metadata
  std::ifstream csv(d / "grazing_curve.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "sigma2 [N*s/m],vb [m/s],period [s],amplitude [m],min_vr [m/s],test,stable");
  EXPECT_TRUE(std::filesystem::exists(d / "grazing_curve.png"));
  std::filesystem::remove_all(d);
}

TEST(CycleCurveCli, BadInputIsAOneLineErrorWithExitStatusTwo) {
  for (const std::string args : {"cycle-curve --type bogus", "cycle-curve --seed-x 10", "cycle-curve --y-mark 5",
                                 "cycle-curve --x vb", "cycle-curve --model-option friction=coulomb"}) {
    const auto r = testing_cli::run(args + " --quiet");
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

TEST(ChartCyclesCli, TheChartDrawsTheFoldAndGrazingCurvesBesideItsHopfBoundary) {
  // chart --cycles in a window above the Bautin point: both curves cross it (edge to edge), seeded
  // at the chart's own subcritical Hopf boundary, and lie on its stable side, within 0.3 of it.
  const std::filesystem::path d = testing_cli::fresh_dir("chart_cycles");
  const auto r = testing_cli::run("chart --cycles --x-range 80:95 --y-range 1.74e-3:1.76e-3 --nx 21 --ny 21 --json --quiet --out " +
                                  d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* c : {"fold", "grazing"}) {
    const nlohmann::json& cv = j["cycle_curves"][c];
    ASSERT_FALSE(cv.is_null()) << c << ": " << j["cycle_curves"]["note"];
    EXPECT_EQ(cv["end"], "edge/edge") << c;
    EXPECT_TRUE(std::filesystem::exists(d / (std::string(c) + "_curve.csv")));
  }
  // The fold at vb = 1.75e-3 (interpolated on the curve's points) is 0.148 past the Hopf point
  // 86.7572 (docs/periodic.md's table: 86.90504).
  const nlohmann::json& pts = j["cycle_curves"]["fold"]["points"];
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const double y0 = pts[k]["y"], y1 = pts[k + 1]["y"];
    if ((y0 - 1.75e-3) * (y1 - 1.75e-3) > 0) continue;
    const double x = pts[k]["x"].get<double>() +
                     (1.75e-3 - y0) / (y1 - y0) * (pts[k + 1]["x"].get<double>() - pts[k]["x"].get<double>());
    EXPECT_NEAR(x, 86.905, 0.01);
  }
  EXPECT_TRUE(std::filesystem::exists(d / "stability_chart.png"));
  std::filesystem::remove_all(d);
  const auto bad = testing_cli::run("chart --map /nonexistent --quiet");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--map"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace stickslip
