// Basin stability and attractor maps, their records and keys (the oracles: test_basin.cpp's file
// comment): each bad enum and count refused as chunks are decoded, checkpoint folders, the run's
// key, equilibria that are not the model's, a noisy cycle, a field that is NaN at the start.
// One executable with test_basin.cpp (tests/CMakeLists.txt).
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
