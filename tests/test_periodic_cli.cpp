// `stickslip cycles` run as a user runs it (the built binary, STICKSLIP_CLI): bad input exits with
// status 2 and writes nothing; a run from S2 writes the branch CSV and the special_points JSON whose
// values agree with the library (bifurcation/cycles.hpp).
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "stickslip/bifurcation/cycles.hpp"

namespace fs = std::filesystem;
using namespace stickslip;

namespace {

using testing_cli::CliRun;
using testing_cli::fresh_dir;
using testing_cli::run;

}  // namespace

TEST(CliCycles, BadInputExitsTwoAndWritesNothing) {
  for (const char* args : {"cycles --from-hopf 86.76 --to 50 --ntst 1",
                           "cycles --from-hopf 86.76 --to 50 --ncol 9",
                           "cycles --from-hopf 86.76 --to 50 --ds 0",
                           "cycles --from-hopf 86.76 --to 50 --param nosuch",
                           "cycles --from-hopf 20 --to 10"}) {  // no Hopf point on [10, 30]
    testing_cli::expect_bad_input(args);
  }
}

TEST(CliCycles, EndCloseToTheHopfPointIsNotOvershot) {
  // With ds = 1e-2 the first cycle lies at sigma2 = 86.808, already past an end of 86.8: the branch
  // must still stop exactly there (not run on to the canard explosion and end in step_too_small).
  const fs::path d = fresh_dir("near_end");
  const CliRun r = run("cycles --from-hopf 86.76 --to 86.8 --ntst 20 --json --quiet --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
  std::ifstream csv(d / "cycles.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#') last = line, ++rows;
  EXPECT_EQ(rows, 2);  // header + the one point at the end
  EXPECT_EQ(std::stod(last.substr(0, last.find(','))), 86.8);
}

// The crossings of v_r = 0 are segment ends, the only collocation past grazing: the summary's
// options say so, and the retired --no-segments is refused as an unknown option (status 2).
TEST(CliCycles, PastGrazingTheCrossingsAreSegmentEnds) {
  const fs::path d = fresh_dir("segments");
  const CliRun r = run("cycles --from-hopf 86.76 --to 80 --ntst 100 --json --quiet --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
  EXPECT_EQ(j["options"]["segments"], true);
  EXPECT_EQ(j["last_point"]["crossings"], 2);
  fs::remove_all(d);
  const CliRun off = run("cycles --from-hopf 86.76 --to 80 --ntst 100 --quiet --no-segments --out " + d.string());
  EXPECT_EQ(off.status, 2);
  EXPECT_NE(off.err.find("--no-segments"), std::string::npos) << off.err;
  EXPECT_FALSE(fs::exists(d / "cycles.csv"));
}

TEST(CliCycles, BranchFromS2AgreesWithLibrary) {
  const fs::path d = fresh_dir("s2");
  const CliRun r = run("cycles --from-hopf 86.76 --to 80 --ntst 60 --json --quiet --out " + d.string());
  ASSERT_EQ(r.status, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
  // The library with the same options.
  CycleOptions opt;
  opt.ntst = 60;
  opt.param_end = 80;
  const CycleRun lib = cycles(Parameters(), "sigma2", 86.76, opt);
  ASSERT_EQ(j["special_points"].size(), lib.branch.special.size());
  bool fold = false, grazing = false;
  for (std::size_t i = 0; i < lib.branch.special.size(); ++i) {
    const auto& sp = j["special_points"][i];
    EXPECT_EQ(sp["type"], to_string(lib.branch.special[i].type));
    EXPECT_EQ(sp["param"], "sigma2");
    EXPECT_DOUBLE_EQ(sp["value"].get<double>(), lib.branch.special[i].point.param);
    EXPECT_DOUBLE_EQ(sp["period"].get<double>(), lib.branch.special[i].point.period);
    EXPECT_DOUBLE_EQ(sp["amplitude"].get<double>(), cycle_amplitude(lib.branch.special[i].point));
    fold = fold || sp["type"] == "fold";
    grazing = grazing || sp["type"] == "grazing";
  }
  EXPECT_TRUE(fold);
  EXPECT_TRUE(grazing);
  // The CSV: header with units, last row at sigma2 = 80, stable.
  std::ifstream csv(d / "cycles.csv");
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("sigma2 [N*s/m],period [s],amplitude [m],min_vr [m/s],", 0), 0u) << header;
  while (std::getline(csv, line)) last = line;
  std::stringstream ss(last);
  std::string cell;
  std::getline(ss, cell, ',');
  EXPECT_DOUBLE_EQ(std::stod(cell), 80.0);
  EXPECT_TRUE(fs::exists(d / "summary.json"));
  fs::remove_all(d);
}
