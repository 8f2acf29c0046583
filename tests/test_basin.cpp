// Basin stability and attractor maps (integrate/basin.hpp, sweep/chunks.hpp).
//
// Oracles:
//   - sigma2 = 100 (above the fold of cycles, 86.905): the sliding equilibrium is the only
//     attractor near it, fraction 1 and standard error 0; sigma2 = 50 (the paper's S3): the
//     stick-slip cycle only, with simulate's period (2.7548 s, tests/test_attractor.cpp);
//   - the bistable case sigma2 = 86.85 (between the subcritical Hopf point 86.7572 and the fold):
//     the unstable cycle of `cycles` at that sigma2 bounds the equilibrium's basin. Starts on the
//     ray x = x_e + s (x_max - x_e), y = 0, z = z_e (the cycle passes its x_max at y = 0, where
//     z relaxes to z_e in g / (sigma0 v_b) = 9 ms of its 0.7 s period) end on the equilibrium for
//     s < 1 and on the stick-slip cycle for s > 1; with s uniform on [0.3, 1.7] the equilibrium's
//     fraction is 1/2, within 4 binomial standard errors;
//   - the same bytes for 1 and 2 threads and after a checkpoint resume;
//   - bad input refused by the plans before any chunk (the chart's rules for a map's grid), and
//     chunk bytes refused as they are decoded (each bad enum and count, by hand-set values);
//   - a map cell classified as equilibrium is linearly stable there (the chart's label);
//   - two coexisting stable cycles (a model file in polar form: r' = r g(r^2), g(s) = -c (s - 1)
//     (s - 4) (s - 9) / 36, stable cycles r = 1 and r = 3, the unstable one r = 2 between them):
//     told apart with their amplitudes, the basin boundary at r0 = 2, the labels the same along
//     a study of c (which changes the rates, not the cycles);
//   - two equilibria that are not the model's (Lorenz C+-, closed form) are two attractors with
//     their states, with fractions 1/2 by the symmetry of the box;
//   - one stick-slip cycle, however noisy its returns; samples whose field is NaN at the start end
//     undecided with status non_finite, and the run ends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <string>

#include "attractor_models.hpp"
#include "input_error.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/basin.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/models/file_model.hpp"
#include "stickslip/sweep/chunks.hpp"

#include "basin_cases.hpp"


using namespace stickslip;
using namespace stickslip::basin_tests;
using testing_input::error_of;

TEST(Basin, StableEquilibriumAloneHasFractionOne) {
  const Parameters p = Parameters().with("sigma2", 100.0);
  BasinOptions o = box_around_equilibrium(100.0, 40);
  // z at its steady value: the box is in (x, y).
  const BasinResult r = basin_stability(p, o);
  ASSERT_EQ(r.points.size(), 1u);
  const BasinPoint& pt = r.points[0];
  EXPECT_EQ(pt.undecided_count, 0u);
  ASSERT_EQ(pt.attractors.size(), 1u);
  EXPECT_EQ(pt.attractors[0].kind, AttractorKind::equilibrium);
  EXPECT_EQ(pt.attractors[0].label, 0);
  EXPECT_EQ(pt.attractors[0].fraction, 1.0);
  EXPECT_EQ(pt.attractors[0].standard_error, 0.0);
  // Near a Hopf point the linear rule decides (returns decay at the predicted rate).
  std::size_t linear = 0;
  for (const auto& s : pt.results) linear += s.linear ? 1 : 0;
  EXPECT_GT(linear, 0u);
}

TEST(Basin, StickSlipCycleAloneAtS3) {
  const Parameters p = Parameters().with("sigma2", 50.0);
  BasinOptions o = box_around_equilibrium(50.0, 16);
  const BasinResult r = basin_stability(p, o);
  const BasinPoint& pt = r.points[0];
  EXPECT_EQ(pt.undecided_count, 0u);
  ASSERT_EQ(pt.attractors.size(), 1u);
  EXPECT_EQ(pt.attractors[0].kind, AttractorKind::cycle);
  EXPECT_EQ(pt.attractors[0].label, 1);
  EXPECT_EQ(pt.attractors[0].fraction, 1.0);
  // simulate's S3 period (docs/periodic.md: 2.754838088669713 s, event-located, rtol 1e-12).
  EXPECT_NEAR(pt.attractors[0].period, 2.754838, 1e-4);
  for (const auto& s : pt.results) EXPECT_EQ(s.label, 1);
}

TEST(Basin, UnstableCycleBoundsTheEquilibriumsBasin) {
  const double s2 = 86.85;
  CycleOptions co;
  co.ntst = 100;
  co.param_end = s2;
  const CycleRun cr = cycles(Parameters(), "sigma2", 86.76, co);
  ASSERT_FALSE(cr.branch.points.empty());
  const CyclePoint& uc = cr.branch.points.back();
  ASSERT_NEAR(uc.param, s2, 1e-9);
  ASSERT_FALSE(uc.stable);  // the subcritical branch before its fold
  const Parameters p = Parameters().with("sigma2", s2);
  const Eigen::VectorXd we = analyze(p).equilibrium;
  const double reach = uc.max(0) - we[0];
  ASSERT_GT(reach, 0);
  auto ray = [&](double s) {
    Eigen::VectorXd w = we;
    w[0] += s * reach;
    w[1] = 0;
    return w;
  };
  // Well inside and well outside: exact answers.
  BasinOptions o;
  o.initial_states = {ray(0.5), ray(0.8), ray(1.25), ray(1.6)};
  o.t_end = 1000;
  o.threads = 2;
  o.chunk = 1;
  const BasinResult r = basin_stability(p, o);
  ASSERT_EQ(r.points[0].results.size(), 4u);
  EXPECT_EQ(r.points[0].results[0].kind, AttractorKind::equilibrium);
  EXPECT_EQ(r.points[0].results[1].kind, AttractorKind::equilibrium);
  EXPECT_EQ(r.points[0].results[2].kind, AttractorKind::cycle);
  EXPECT_EQ(r.points[0].results[3].kind, AttractorKind::cycle);
  // The stick-slip cycle, not the unstable one: its amplitude is 100x larger.
  EXPECT_GT(r.points[0].results[3].amplitude, 10 * 0.5 * (uc.max(0) - uc.min(0)));

  // s uniform on [0.3, 1.7] (a deterministic sequence: the golden ratio's multiples mod 1): the
  // equilibrium's fraction is 1/2 within 4 standard errors, and the reported error is binomial.
  BasinOptions u = o;
  u.initial_states.clear();
  const std::size_t N = 120;
  for (std::size_t i = 0; i < N; ++i) {
    const double f = std::fmod(0.5 + double(i) * 0.6180339887498949, 1.0);
    u.initial_states.push_back(ray(0.3 + 1.4 * f));
  }
  u.chunk = 8;
  const BasinResult ru = basin_stability(p, u);
  const BasinPoint& pt = ru.points[0];
  EXPECT_LE(pt.undecided_count, 2u);
  double feq = 0, se = 0;
  for (const auto& a : pt.attractors)
    if (a.kind == AttractorKind::equilibrium) {
      feq = a.fraction;
      se = a.standard_error;
      EXPECT_DOUBLE_EQ(se, std::sqrt(feq * (1 - feq) / double(N)));
    }
  EXPECT_NEAR(feq, 0.5, 4 * std::sqrt(0.25 / double(N)));
  // Every sample with s < 0.9 on the equilibrium, every one with s > 1.1 on the cycle.
  for (std::size_t i = 0; i < N; ++i) {
    const double s = 0.3 + 1.4 * std::fmod(0.5 + double(i) * 0.6180339887498949, 1.0);
    if (s < 0.9) {
      EXPECT_EQ(pt.results[i].kind, AttractorKind::equilibrium) << s;
    }
    if (s > 1.1) {
      EXPECT_EQ(pt.results[i].kind, AttractorKind::cycle) << s;
    }
  }
}

TEST(Basin, SameBytesForAnyThreadCountAndAfterResume) {
  const Parameters p = Parameters().with("sigma2", 86.85);
  BasinOptions o = box_around_equilibrium(86.85, 24);
  o.chunk = 4;
  o.threads = 1;
  const BasinPlan plan(p, o);
  ChunkRunOptions one;
  one.threads = 1;
  const auto a = run_chunks(plan.chunks(), [&](std::size_t c) { return plan.compute_chunk(c); }, one);
  ChunkRunOptions two;
  two.threads = 2;
  const auto b = run_chunks(plan.chunks(), [&](std::size_t c) { return plan.compute_chunk(c); }, two);
  EXPECT_EQ(a, b);
  // A checkpoint run, "killed" (two chunk files removed), resumed: the same bytes, and only the
  // missing chunks are computed.
  const auto dir = std::filesystem::temp_directory_path() / "stickslip_basin_checkpoint";
  std::filesystem::remove_all(dir);
  ChunkRunOptions cp = two;
  cp.checkpoint = dir;
  cp.key = plan.key();
  (void)run_chunks(plan.chunks(), [&](std::size_t c) { return plan.compute_chunk(c); }, cp);
  std::filesystem::remove(dir / "chunk-00000001.bin");
  std::filesystem::remove(dir / "chunk-00000004.bin");
  cp.resume = true;
  std::vector<std::size_t> computed;
  std::mutex m;
  const auto c = run_chunks(plan.chunks(), [&](std::size_t k) {
    {
      std::lock_guard l(m);
      computed.push_back(k);
    }
    return plan.compute_chunk(k);
  }, cp);
  EXPECT_EQ(c, a);
  std::sort(computed.begin(), computed.end());
  EXPECT_EQ(computed, (std::vector<std::size_t>{1, 4}));
  // Without --resume a folder with chunks is refused; another run's chunks too.
  cp.resume = false;
  EXPECT_NE(error_of([&] { Checkpoint(dir, plan.key(), false, plan.chunks()); }).find("pass --resume"),
            std::string::npos);
  EXPECT_NE(error_of([&] { Checkpoint(dir, plan.key() + "x", true, plan.chunks()); }).find("another run"),
            std::string::npos);
  std::filesystem::remove_all(dir);
  // The assembled result equals the one-call API's.
  const BasinResult r1 = plan.assemble(a), r2 = basin_stability(p, o);
  ASSERT_EQ(r1.points[0].results.size(), r2.points[0].results.size());
  for (std::size_t i = 0; i < r1.points[0].results.size(); ++i) {
    EXPECT_EQ(r1.points[0].results[i].kind, r2.points[0].results[i].kind);
    EXPECT_EQ(r1.points[0].results[i].label, r2.points[0].results[i].label);
  }
}

TEST(Basin, LabelsFollowTheAttractorsAlongAStudy) {
  // sigma2 from 86 (only the stick-slip cycle: below the Hopf point) to 87.5 (only the
  // equilibrium: above the fold): the cycle keeps label 1, the equilibrium label 0.
  const Parameters p;
  BasinOptions o = box_around_equilibrium(86.8, 12);
  o.param = "sigma2";
  o.from = 86.0;
  o.to = 87.5;
  o.n = 4;
  const BasinResult r = basin_stability(p, o);
  ASSERT_EQ(r.points.size(), 4u);
  for (const BasinPoint& pt : r.points)
    for (const BasinAttractor& a : pt.attractors)
      EXPECT_EQ(a.label, a.kind == AttractorKind::equilibrium ? 0 : 1) << pt.param_value;
  EXPECT_EQ(r.points.front().attractors.back().kind, AttractorKind::cycle);
  EXPECT_EQ(r.points.back().attractors.front().kind, AttractorKind::equilibrium);
}

TEST(Basin, BadOptionsAreClearErrors) {
  const Parameters p;
  BasinOptions o;
  o.boxes = {{"q", 0, 1}};
  EXPECT_EQ(error_of([&] { BasinPlan(p, o); }),
            "--box q: model belt has no state 'q' (its states: x, y, z)");
  o.boxes = {{"y", 1, 0}};
  EXPECT_EQ(error_of([&] { BasinPlan(p, o); }),
            "--box y:1:0: the interval is empty or not finite (allowed: finite LO <= HI)");
  o.boxes = {};
  EXPECT_EQ(error_of([&] { BasinPlan(p, o); }),
            "basin stability needs a box for at least one state (--box NAME:LO:HI; states: x, y, z)");
  o.boxes = {{"y", 0, 1}};
  o.param = "sigma2";
  o.from = -1;
  o.to = 1;
  EXPECT_NE(error_of([&] { BasinPlan(p, o); }).find("sigma2"), std::string::npos);
}

TEST(AttractorMap, EquilibriumCellsAreLinearlyStable) {
  MapOptions o;
  o.x = {"sigma2", 60, 110, 6, Spacing::linear};
  o.y = {"vb", 1e-3, 3e-3, 3, Spacing::linear};
  o.threads = 2;
  o.t_end = 300;
  const MapResult r = attractor_map(Parameters(), o);
  ASSERT_EQ(r.cells.size(), 18u);
  int eq = 0, cyc = 0;
  for (std::size_t j = 0; j < r.ny; ++j)
    for (std::size_t i = 0; i < r.nx; ++i) {
      const MapCell& c = r.cells[j * r.nx + i];
      const Parameters pc = Parameters().with("sigma2", o.x.at(i)).with("vb", o.y.at(j));
      const bool stable = analyze(pc).stable;
      EXPECT_EQ(c.linear_label == 0, stable);
      if (c.result.kind == AttractorKind::equilibrium) {
        ++eq;
        EXPECT_TRUE(stable) << o.x.at(i) << " " << o.y.at(j);
      } else if (c.result.kind == AttractorKind::cycle) {
        ++cyc;
      }
      // A linearly unstable equilibrium is never the attractor: those cells are cycles.
      if (!stable) {
        EXPECT_EQ(c.result.kind, AttractorKind::cycle) << o.x.at(i) << " " << o.y.at(j);
      }
    }
  EXPECT_GT(eq, 0);
  EXPECT_GT(cyc, 0);
  // --continue: the same grid from each row's previous attractor gives the same kinds away from
  // the bistable band (no cell of this grid lies in it).
  o.continue_from_neighbour = true;
  const MapResult rc = attractor_map(Parameters(), o);
  for (std::size_t k = 0; k < r.cells.size(); ++k) EXPECT_EQ(rc.cells[k].result.kind, r.cells[k].result.kind) << k;
}

TEST(Basin, CoexistingCyclesAreToldApartAndKeepTheirLabels) {
  const Model m = models::model_from_string(R"toml([model]
name = "two_cycles"
states = ["x", "y"]
[model.parameters]
c = {value = 1.0, min = 0.0, min_open = true}
[model.definitions]
s = "x^2 + y^2"
g = "-c*(s - 1)*(s - 4)*(s - 9)/36"
[model.equations]
x = "x*g - y"
y = "y*g + x"
[model.equilibrium]
x = "0"
y = "0"
)toml", "two_cycles.toml");
  BasinOptions o;
  o.samples = 60;
  o.seed = 5;
  o.boxes = {{"x", 0.5, 3.5}};  // y = 0: the start's radius is x0
  o.t_end = 400;
  o.param = "c";
  o.from = 1.0;
  o.to = 2.0;
  o.n = 2;
  o.threads = 2;
  const BasinResult r = basin_stability(m.defaults(), o);
  ASSERT_EQ(r.points.size(), 2u);
  for (const BasinPoint& pt : r.points) {
    EXPECT_EQ(pt.undecided_count, 0u) << pt.param_value;
    ASSERT_EQ(pt.attractors.size(), 2u) << pt.param_value;
    // Ordered by amplitude: r = 1 is label 1, r = 3 label 2, at both values of c.
    EXPECT_EQ(pt.attractors[0].label, 1);
    EXPECT_EQ(pt.attractors[1].label, 2);
    // x' is no state here: the extremes of x are at the zeros of the dense output's derivative;
    // 1e-6: the transient left when the returns agree to cycle_tol = 1e-6.
    EXPECT_NEAR(pt.attractors[0].amplitude, 1.0, 1e-6);
    EXPECT_NEAR(pt.attractors[1].amplitude, 3.0, 1e-6);
    EXPECT_NEAR(pt.attractors[0].period, 2 * std::acos(-1.0), 1e-5);
    // The boundary r0 = 2: half of [0.5, 3.5] on each side, within 4 standard errors.
    EXPECT_NEAR(pt.attractors[0].fraction, 0.5, 4 * std::sqrt(0.25 / 60));
    for (std::size_t i = 0; i < pt.results.size(); ++i) {
      const double x0 = r.initial_states[i][0];
      if (std::abs(x0 - 2) > 0.05) {
        EXPECT_EQ(pt.results[i].label, x0 < 2 ? 1 : 2) << x0;
      }
    }
  }
}

// ---- bad input before any chunk, and chunks checked as they are decoded -------------------------

TEST(Basin, StudyIsCheckedAtEveryValueWithTheOtherParameters) {
  BasinOptions o = box_around_equilibrium(86.85, 8);
  o.param = "Fs";  // 1.5, 1.0, 0.5: each in Fs's own range, the last below Fc = 1
  o.from = 1.5;
  o.to = 0.5;
  o.n = 3;
  EXPECT_EQ(error_of([&] { BasinPlan(Parameters(), o); }),
            "--param Fs = 0.5: parameter Fs = 0.5 is out of range (allowed: Fs >= Fc = 1 N)");
  o.param = "sigma2";
  o.from = 50;
  o.to = 60;
  o.n = 2;
  o.samples = max_basin_samples;
  EXPECT_EQ(error_of([&] { BasinPlan(Parameters(), o); }),
            "100000000 samples at each of 2 values are 200000000 in all (allowed: samples * n <= 100000000)");
}

TEST(AttractorMap, GridIsCheckedAsTheChartsBeforeAnyRow) {
  MapOptions o;
  o.x = {"sigma2", 60, 110, 3, Spacing::linear};
  o.y = {"vb", 1e-3, 3e-3, 3, Spacing::linear};
  auto error_with = [&](auto change) {
    MapOptions c = o;
    change(c);
    return error_of([&] { MapPlan(Parameters(), c); });
  };
  EXPECT_EQ(error_with([](MapOptions& c) { c.x.n = 1; }),
            "--nx 1 is out of range (allowed: an integer from 2 to 100000)");
  EXPECT_EQ(error_with([](MapOptions& c) { c.y.n = 100'001; }),
            "--ny 100001 is out of range (allowed: an integer from 2 to 100000)");
  EXPECT_EQ(error_with([](MapOptions& c) { c.x.n = c.y.n = 100'000; }),
            "--nx 100000 --ny 100000: grid out of range (allowed: nx, ny >= 2 and nx * ny <= 100000000)");
  EXPECT_EQ(error_with([](MapOptions& c) { c.x.from = c.x.to = 2; }),
            "--x-range for sigma2: 2:2 is empty or inverted (allowed: A < B)");
  EXPECT_EQ(error_with([](MapOptions& c) {
              c.y.spacing = Spacing::logarithmic;
              c.y.from = 0;
            }),
            "--y-range for vb: 0:0.003 with logarithmic spacing (allowed: 0 < A < B)");
  EXPECT_EQ(error_with([](MapOptions& c) { c.y.param = "sigma2"; }),
            "--x and --y name the same parameter (sigma2)");
  // Each axis valid with the other parameter at its default, one corner not (Fs >= Fc).
  EXPECT_EQ(error_with([](MapOptions& c) {
              c.x = {"Fs", 1.2, 1.5, 3, Spacing::linear};
              c.y = {"Fc", 0.5, 1.4, 3, Spacing::linear};
            }),
            "map corner (Fs=1.2, Fc=1.4): parameter Fs = 1.2 is out of range (allowed: Fs >= Fc = 1.4 N)");
  // What passes is what the region map of assemble() takes: no error after the rows.
  const MapPlan plan(Parameters(), o);
  EXPECT_EQ(region_map(Parameters(), plan.options().x, plan.options().y, 1).size(), 9u);
}

