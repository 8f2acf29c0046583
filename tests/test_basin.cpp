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

using namespace stickslip;
using testing_input::error_of;

namespace {

BasinOptions box_around_equilibrium(double sigma2, std::size_t samples) {
  const LinearAnalysis a = analyze(Parameters().with("sigma2", sigma2));
  BasinOptions o;
  o.samples = samples;
  o.seed = 7;
  // x within +-2e-4 m of the equilibrium (1.3 % of F_S / k), y within +-2e-4 m/s.
  o.boxes = {{"x", a.equilibrium[0] - 2e-4, a.equilibrium[0] + 2e-4}, {"y", -2e-4, 2e-4}};
  o.threads = 2;
  o.t_end = 300;
  return o;
}

}  // namespace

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

namespace {
// Field `field` (basin.cpp's layout: kind, period, amplitude, stick, min v_r, decided_at, t_used,
// steps, status, linear, reserved; a basin record then has the equilibrium reached, one double per
// state: 14 doubles for the belt, a map cell 11) of sample `sample` of a chunk set to `v`.
constexpr std::size_t basin_record = 14, map_record = 11;
std::string with_field(std::string bytes, std::size_t sample, std::size_t field, double v,
                       std::size_t record = basin_record) {
  std::memcpy(bytes.data() + (sample * record + field) * sizeof(double), &v, sizeof v);
  return bytes;
}
}  // namespace

TEST(Basin, ChunkDecodingRefusesEveryBadEnumAndCount) {
  BasinOptions o = box_around_equilibrium(100.0, 6);
  o.chunk = 4;  // chunks of 4 and 2 samples
  const BasinPlan plan(Parameters().with("sigma2", 100.0), o);
  std::vector<std::string> chunks = {plan.compute_chunk(0), plan.compute_chunk(1)};
  ASSERT_EQ(chunks[0].size(), 4 * 112u);
  ASSERT_EQ(chunks[1].size(), 2 * 112u);
  EXPECT_NO_THROW(plan.check_chunk(0, chunks[0]));
  EXPECT_NO_THROW(plan.check_chunk(1, chunks[1]));
  const std::vector<std::pair<std::string, std::string>> bad = {
      {with_field(chunks[1], 1, 0, 7), "sample 5: kind 7 (allowed: 0 equilibrium, 1 cycle, 2 undecided)"},
      {with_field(chunks[1], 0, 0, -1), "sample 4: kind -1 (allowed: 0 equilibrium, 1 cycle, 2 undecided)"},
      {with_field(chunks[1], 0, 8, 99), "sample 4: status 99 (allowed: 0 .. 4, an integration status)"},
      {with_field(chunks[1], 0, 8, std::nan("")), "sample 4: status nan (allowed: 0 .. 4, an integration status)"},
      {with_field(chunks[1], 1, 9, 2), "sample 5: linear-rule flag 2 (allowed: 0 or 1)"},
      {with_field(chunks[1], 1, 10, 1), "sample 5: reserved field 1 (allowed: 0)"},
      {with_field(chunks[1], 0, 7, 2.5), "sample 4: steps 2.5 (allowed: a count, 0 or more)"},
      {with_field(with_field(chunks[1], 0, 0, 1), 0, 1, 0),
       "sample 4: a cycle of period 0 and amplitude nan (allowed: a finite period > 0 and a finite amplitude)"},
      {chunks[1].substr(0, 112), "112 bytes (allowed: 224, 2 samples of 112 bytes)"},
      {chunks[1] + chunks[1], "448 bytes (allowed: 224, 2 samples of 112 bytes)"},
  };
  for (const auto& entry : bad) {
    const std::string& bytes = entry.first;  // (clang 14 does not capture structured bindings)
    const std::string& message = entry.second;
    EXPECT_EQ(error_of([&] { plan.check_chunk(1, bytes); }), message);
    // assemble() decodes the same way: a damaged value is an error, never counted.
    EXPECT_EQ(error_of([&] { (void)plan.assemble({chunks[0], bytes}); }), "basin: chunk 1: " + message);
  }
  EXPECT_EQ(error_of([&] { plan.check_chunk(2, chunks[1]); }),
            "not one of the plan's chunks (allowed: 0 .. 1)");
  // The same bytes moved to the other chunk: the count tells.
  EXPECT_EQ(error_of([&] { (void)plan.assemble({chunks[1], chunks[0]}); }),
            "basin: chunk 0: 224 bytes (allowed: 448, 4 samples of 112 bytes)");

  MapOptions mo;
  mo.x = {"sigma2", 60, 110, 2, Spacing::linear};
  mo.y = {"vb", 1e-3, 3e-3, 2, Spacing::linear};
  mo.t_end = 20;
  const MapPlan map(Parameters(), mo);
  const std::string row = map.compute_chunk(1);
  EXPECT_NO_THROW(map.check_chunk(1, row));
  EXPECT_EQ(error_of([&] { map.check_chunk(1, with_field(row, 1, 8, 5, map_record)); }),
            "cell 1: status 5 (allowed: 0 .. 4, an integration status)");
  EXPECT_EQ(error_of([&] { (void)map.assemble({map.compute_chunk(0), with_field(row, 0, 0, 3, map_record)}); }),
            "map: row 1: cell 0: kind 3 (allowed: 0 equilibrium, 1 cycle, 2 undecided)");
}

TEST(Checkpoint, ChunkFilesAreCheckedAndForeignFoldersRefused) {
  const Parameters p = Parameters().with("sigma2", 100.0);
  BasinOptions o = box_around_equilibrium(100.0, 8);
  o.chunk = 4;
  const BasinPlan plan(p, o);
  const ChunkCheck check = [&](std::size_t c, const std::string& b) { plan.check_chunk(c, b); };
  const auto dir = std::filesystem::temp_directory_path() / ("stickslip_checkpoint_rules_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string bytes0;
  {
    Checkpoint cp(dir, plan.key(), false, plan.chunks(), check);
    bytes0 = plan.compute_chunk(0);
    cp.store(0, bytes0);
    // A value the decoder refuses, stored with a valid header: only check_chunk can tell.
    cp.store(1, with_field(plan.compute_chunk(1), 2, 0, 7));
  }
  const std::string where = "--checkpoint " + dir.string() + ": ";
  EXPECT_EQ(error_of([&] { Checkpoint(dir, plan.key(), true, plan.chunks(), check); }),
            where + "chunk-00000001.bin holds a bad result: sample 6: kind 7 (allowed: 0 equilibrium, 1 cycle, 2 "
                    "undecided); remove that file to compute its chunk again");
  std::filesystem::remove(dir / "chunk-00000001.bin");
  {
    const Checkpoint cp(dir, plan.key(), true, plan.chunks(), check);
    EXPECT_EQ(cp.finished_count(), 1u);
    EXPECT_EQ(*cp.finished(0), bytes0);
  }
  // Another run's key: its run.key, and (a file copied from it) its chunks.
  EXPECT_NE(error_of([&] { Checkpoint(dir, plan.key() + "x", true, plan.chunks(), check); }).find("another run"),
            std::string::npos);
  // Chunks whose run.key is gone are not adopted; nothing is written over them.
  std::filesystem::remove(dir / "run.key");
  EXPECT_EQ(error_of([&] { Checkpoint(dir, plan.key(), true, plan.chunks(), check); }),
            "--checkpoint " + dir.string() +
                " holds chunk files but no run.key: their run cannot be told, so they are not taken (allowed: a new "
                "folder, an empty one, or the checkpoint folder of this run, with its run.key)");
  EXPECT_FALSE(std::filesystem::exists(dir / "run.key"));
  // Someone else's folder.
  std::filesystem::remove(dir / "chunk-00000000.bin");
  std::ofstream(dir / "notes.txt") << "mine\n";
  EXPECT_EQ(error_of([&] { Checkpoint(dir, plan.key(), false, plan.chunks(), check); }),
            "--checkpoint " + dir.string() +
                " is a folder that is not empty and holds no run.key (allowed: a new folder, an empty one, or the "
                "checkpoint folder of this run, with --resume)");
  EXPECT_FALSE(std::filesystem::exists(dir / "run.key"));
  std::filesystem::remove_all(dir);
}

TEST(Basin, KeyTellsTwoModelFilesOfOneNameApart) {
  // The same name, states and parameters; the second field turns the other way.
  auto file_model = [](const char* y_rate) {
    return models::model_from_string(fmt::format(R"toml([model]
name = "turn"
states = ["x", "y"]
[model.parameters]
c = {{value = 1.0}}
[model.equations]
x = "-c*x - y"
y = "{}"
[model.equilibrium]
x = "0"
y = "0"
)toml", y_rate), "turn.toml");
  };
  BasinOptions o;
  o.samples = 4;
  o.boxes = {{"x", 0.5, 1.5}};
  const std::string a = BasinPlan(file_model("x - c*y").defaults(), o).key();
  EXPECT_EQ(BasinPlan(file_model("x - c*y").defaults(), o).key(), a);
  EXPECT_NE(BasinPlan(file_model("-x - c*y").defaults(), o).key(), a);
}

TEST(Basin, EachEquilibriumIsItsOwnAttractorWithItsState) {
  // The Lorenz system at r = 20 (tests/attractor_models.hpp): samples in x, y in [-10, 10] at
  // z = 1 settle on C- or C+ (found by Newton from the trajectories; the file's equilibrium, the
  // origin, is a saddle): two attractors, each with its closed-form state, none undecided. The box
  // is symmetric under (x, y, z) -> (-x, -y, z), which maps one basin onto the other: each
  // fraction is 1/2 within 4 binomial standard errors.
  const Model lorenz = testing_models::lorenz();
  const Parameters p = lorenz.defaults();
  const double q = std::sqrt(p["b"] * (p["r"] - 1));
  BasinOptions o;
  o.samples = 64;
  o.seed = 3;
  o.boxes = {{"x", -10, 10}, {"y", -10, 10}};
  o.t_end = 500;
  o.threads = 2;
  const BasinPlan plan(p, o);
  const BasinResult r = run(plan);
  const BasinPoint& pt = r.points[0];
  EXPECT_EQ(pt.undecided_count, 0u);
  ASSERT_EQ(pt.attractors.size(), 2u);
  // Labels 1 and 2 (0 is the model's equilibrium, reached by none), in the order of the states.
  for (std::size_t a = 0; a < 2; ++a) {
    const BasinAttractor& at = pt.attractors[a];
    const double s = a == 0 ? -1.0 : 1.0;
    EXPECT_EQ(at.kind, AttractorKind::equilibrium);
    EXPECT_EQ(at.label, int(a) + 1);
    ASSERT_EQ(at.state.size(), 3);
    EXPECT_NEAR(at.state[0], s * q, 1e-12 * q);
    EXPECT_NEAR(at.state[1], s * q, 1e-12 * q);
    EXPECT_NEAR(at.state[2], p["r"] - 1, 1e-12 * p["r"]);
    EXPECT_NEAR(at.fraction, 0.5, 4 * std::sqrt(0.25 / 64));
  }
  EXPECT_EQ(pt.attractors[0].count + pt.attractors[1].count, 64u);
  for (const BasinSample& s : pt.results) {
    ASSERT_EQ(s.kind, AttractorKind::equilibrium);
    EXPECT_EQ(s.label, s.equilibrium[0] < 0 ? 1 : 2);
  }
  // The summary names each equilibrium's state.
  const nlohmann::json j = basin_json(r, plan);
  EXPECT_DOUBLE_EQ(j["points"][0]["attractors"][0]["state"]["x"].get<double>(), pt.attractors[0].state[0]);
  EXPECT_DOUBLE_EQ(j["points"][0]["attractors"][1]["state"]["z"].get<double>(), p["r"] - 1);
}

TEST(Basin, OneStickSlipCycleWhateverTheNoiseInItsReturns) {
  // At sigma2 = 86.85 both starts end on the stick-slip cycle; the first one's section returns
  // alternate at the noise floor (tests/test_integrate_attractor.cpp,
  // CycleIsReportedAtItsPeriodNotAMultiple). One cycle, label 1, both samples with its period.
  const Parameters p = Parameters().with("sigma2", 86.85);
  BasinOptions o;
  o.initial_states = {Eigen::Vector3d(0.011178790559555616, -0.00038505390454143405, 1.1e-5),
                      paper_initial_state(p)};
  o.t_end = 200;
  o.threads = 1;
  const BasinResult r = basin_stability(p, o);
  const BasinPoint& pt = r.points[0];
  ASSERT_EQ(pt.attractors.size(), 1u);
  EXPECT_EQ(pt.attractors[0].kind, AttractorKind::cycle);
  EXPECT_EQ(pt.attractors[0].label, 1);
  EXPECT_EQ(pt.attractors[0].count, 2u);
  EXPECT_NEAR(pt.results[0].period, pt.results[1].period, 1e-6 * pt.results[1].period);
}

TEST(Basin, SamplesWhereTheFieldIsNotFiniteEndAsUndecided) {
  // sqrt(x + 1) is NaN for x < -1 (tests/attractor_models.hpp): those samples stop at once with
  // status non_finite; the others reach the equilibrium x = (1 + sqrt 5) / 2, y = 0.
  const Parameters p = testing_models::sqrt_spring().defaults();
  BasinOptions o;
  o.samples = 24;
  o.boxes = {{"x", -3, 0}};
  o.t_end = 100;
  o.threads = 2;
  const BasinResult r = basin_stability(p, o);
  const BasinPoint& pt = r.points[0];
  std::size_t nan_starts = 0;
  for (std::size_t i = 0; i < pt.results.size(); ++i) {
    const BasinSample& s = pt.results[i];
    if (r.initial_states[i][0] < -1) {
      ++nan_starts;
      EXPECT_EQ(s.status, IntegrationStatus::non_finite);
      EXPECT_EQ(s.kind, AttractorKind::undecided);
      EXPECT_EQ(s.steps, 0.0);
    } else {
      EXPECT_EQ(s.kind, AttractorKind::equilibrium) << r.initial_states[i][0];
      EXPECT_EQ(s.label, 0);
    }
  }
  EXPECT_GT(nan_starts, 0u);
  EXPECT_EQ(pt.undecided_count, nan_starts);
  ASSERT_EQ(pt.attractors.size(), 1u);
  EXPECT_NEAR(pt.attractors[0].state[0], (1 + std::sqrt(5.0)) / 2, 1e-12);
  EXPECT_NEAR(pt.attractors[0].state[1], 0.0, 1e-12);
}
