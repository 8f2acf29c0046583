// The cycle branch of the paper's model against AUTO-07p's answer file
// (tools/auto07p/auto_cycles_reference.txt, written by tools/auto07p/run.auto: AUTO-07p on the same
// vector field, NTST = 200, NCOL = 4, EPSL = EPSU = 1e-8), through the tolerance comparer of
// tests/answers/compare.hpp.
//
// AUTO's rows are in the order of its branch: user points (UZ) at sigma2 = 86.85 and 86.9 on the
// small cycles, the fold of the canard explosion (BP/LP rows, all at one sigma2), then UZ at 86.9,
// 86.85, 80, 70, 60, 50 on the large stick-slip cycles. Ours: the branch from the Hopf point to
// sigma2 = 50; for each UZ row, the first branch point past the previous match whose segment
// brackets the row's sigma2 is solved at exactly that value (solve_cycle_at).
//
// AUTO's amplitude and min v_r are read at its mesh nodes (0.5 (max x - min x), v_b - max y over
// the nodes), ours at the extrema of the collocation polynomials; the tolerances below allow for
// that and for AUTO's own accuracy across the kink of |v_r| (7 digits in the period,
// docs/periodic.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "answers/compare.hpp"
#include "belt_s2_branch.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

#ifndef STICKSLIP_SOURCE_DIR
#error "STICKSLIP_SOURCE_DIR must be defined (tests/CMakeLists.txt)"
#endif

namespace stickslip {
namespace {

using BeltLuGre = models::Belt<models::LuGre>;  // the default model's type

// The comparer itself: each kind of difference is found and named by its JSON pointer.
TEST(Answers, ComparerFindsEveryKindOfDifference) {
  const nlohmann::json want = {{"a", 1.0}, {"b", {1, 2, 3}}, {"s", "edge"}, {"t", {{"x", 0.5}}},
                               {"created_utc", "then"}};
  nlohmann::json got = want;
  got["created_utc"] = "now";
  EXPECT_TRUE(answers::compare_json(got, want, {1e-9, 0}, {"created_utc"}).empty());
  EXPECT_EQ(answers::compare_json(got, want, {1e-9, 0}).size(), 1u);  // the date, not ignored
  got["a"] = 1.0 + 5e-10;  // within 1e-9 relative
  EXPECT_TRUE(answers::compare_json(got, want, {1e-9, 0}, {"created_utc"}).empty());
  got["a"] = 1.0 + 2e-9;
  got["b"] = {1, 2};
  got["s"] = "closed";
  got["t"]["x"] = nullptr;
  got["extra"] = 1;
  const auto d = answers::compare_json(got, want, {1e-9, 0}, {"created_utc"});
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].rfind("/a: got 1.000000002, want 1", 0), 0u) << d[0];
  EXPECT_EQ(d[1], "/b: got 2 elements, want 3");
  EXPECT_EQ(d[2], "/s: got \"closed\", want \"edge\"");
  EXPECT_EQ(d[3], "/t/x: got null (null), want 0.5 (number)");
  EXPECT_EQ(d[4], "/extra: not in the answer (got 1)");
  // An absolute tolerance for values that cancel to rounding.
  EXPECT_TRUE(answers::numbers_agree(1e-17, -1e-17, {1e-9, 1e-15}));
  EXPECT_FALSE(answers::numbers_agree(1e-17, -1e-17, {1e-9, 0}));
}

TEST(Answers, CycleBranchAgreesWithAuto07p) {
  const answers::Table auto07p =
      answers::read_table(std::string(STICKSLIP_SOURCE_DIR) + "/tools/auto07p/auto_cycles_reference.txt");
  const std::size_t c_type = auto07p.column("type"), c_mu = auto07p.column("sigma2"),
                    c_period = auto07p.column("period"), c_amp = auto07p.column("amplitude_x_m"),
                    c_vr = auto07p.column("min_vr_mps");
  CycleOptions opt;
  opt.ntst = 200;
  opt.param_end = 50;
  opt.keep_orbits = true;
  const CycleRun r = testing_belt::branch_from_s2(opt);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;

  // The fold of cycles: AUTO's BP rows carry it to its 9 printed digits (86.905037821).
  double fold = NAN;
  for (const auto& sp : r.branch.special)
    if (sp.type == CycleEvent::fold) fold = sp.point.param;
  const testing_belt::Sigma2Field belt;
  const BeltLuGre& model = belt.model;
  const Parameters& base = belt.base;
  const std::size_t which = belt.which;
  const auto& field = belt.field;

  std::size_t from = 0, uz = 0;
  for (const auto& row : auto07p.rows) {
    const double mu = std::stod(row[c_mu]);
    if (row[c_type] == "BP") {
      EXPECT_TRUE(answers::numbers_agree(fold, mu, {1e-10, 0})) << "fold " << fold << " vs AUTO " << mu;
      continue;
    }
    ASSERT_EQ(row[c_type], "UZ");
    ++uz;
    std::size_t k = from;
    while (k + 1 < r.branch.points.size() &&
           (r.branch.points[k].param - mu) * (r.branch.points[k + 1].param - mu) > 0)
      ++k;
    std::size_t guess = k;
    if (k + 1 < r.branch.points.size()) {
      guess = std::abs(r.branch.points[k].param - mu) < std::abs(r.branch.points[k + 1].param - mu)
                  ? k
                  : k + 1;
    } else {
      // AUTO's last user point stops at 49.999999376 (its UZSTOP to EPSL), just short of our end
      // point, which is exactly at param_end = 50.
      ASSERT_NEAR(r.branch.points.back().param, mu, 1e-7 * std::abs(mu))
          << "no branch segment brackets sigma2 = " << mu;
      guess = r.branch.points.size() - 1;
    }
    const CycleSolve s = solve_cycle_at<3>(field, r.branch.orbits[guess], mu, opt);
    ASSERT_TRUE(s.converged) << "sigma2 = " << mu;
    from = k + 1;
    const double min_vr = generic::min_relative_velocity(model, base.data(), which, s.orbit, s.point);
    const nlohmann::json got = {{"period", s.point.period},
                                {"amplitude_x_m", cycle_amplitude(s.point)},
                                {"min_vr_mps", min_vr}};
    const nlohmann::json want = {{"period", std::stod(row[c_period])},
                                 {"amplitude_x_m", std::stod(row[c_amp])},
                                 {"min_vr_mps", std::stod(row[c_vr])}};
    // Period: AUTO's 7 digits past grazing (measured: within 2e-7 relative at every point).
    // Amplitude: AUTO's is read at its mesh nodes, which miss the extrema by up to x'' (dt)^2 / 8
    // (always below ours: measured 2.8e-6 to 1.0e-5 relative), so 3e-5. min v_r: v_b - max y at
    // the nodes, where y peaks sharply at the end of the slip phase; measured within 5.4e-8 m/s
    // (at sigma2 = 50, where ours, -4.84613e-5, is the simulation's -4.84605e-5 to 1e-9 m/s:
    // test_golden.cpp), so 1e-7 m/s absolute.
    for (const auto& [key, tol] : {std::pair{"period", answers::Tolerance{2e-7, 0}},
                                   std::pair{"amplitude_x_m", answers::Tolerance{3e-5, 0}},
                                   std::pair{"min_vr_mps", answers::Tolerance{0, 1e-7}}}) {
      const auto diffs = answers::compare_json(got.at(key), want.at(key), tol);
      EXPECT_TRUE(diffs.empty()) << "sigma2 = " << mu << " " << key << diffs.front();
      if (std::getenv("STICKSLIP_ANSWERS_VERBOSE"))  // the measured differences, for the comments
        std::printf("sigma2 %.9g %s: ours %.12g AUTO %.12g\n", mu, key, got.at(key).get<double>(),
                    want.at(key).get<double>());
    }
  }
  EXPECT_EQ(uz, 8u);  // every user point of the answer file was compared
}

}  // namespace
}  // namespace stickslip
