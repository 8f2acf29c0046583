// The simulate and sweep commands run as a user runs them (the built binary, STICKSLIP_CLI):
// bad input exits with status 2 and writes nothing; a golden run agrees with the library and with
// the analytic equilibrium.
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
#include <vector>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"

namespace fs = std::filesystem;
using namespace stickslip;

namespace {

using testing_cli::CliRun;
using testing_cli::fresh_dir;
using testing_cli::run;

}  // namespace

TEST(CliSimulate, BadInputExitsTwoAndWritesNothing) {
  const char* bad[] = {
      "simulate --x0 nan",
      "simulate --z0 inf",
      "simulate --t-end 0",
      "simulate --t-end -5",
      "simulate --rtol 0.5",
      "simulate --rtol 1e-20",
      "simulate --method rk4",
      "simulate --t-end 100 --output-step 1e-6",      // 1e8 rows > --max-rows 1e6
      "simulate --t-end 1 --output-step 0.001 --max-rows 10",
      "simulate --output-step -1",
      "simulate --set sigma2=-1",
      "sweep --n 1",
      "sweep --direction sideways",
      "sweep --param nope",
      "sweep --from 10 --to 10",
      "sweep --rtol 1",
      "sweep --t-end 0",
      "sweep --threads 0",
      "sweep --from -10 --to 10",  // sigma2 >= 0
      "sweep --max-steps 0",
      "simulate --max-steps 0",
      "simulate --section w:0:1",
      "simulate --section x:abc:1",
      "simulate --section x:0.01:2",
      "simulate --section x:0.01",
  };
  for (const char* args : bad) {
    testing_cli::expect_bad_input(args);
  }
}

TEST(CliSimulate, RowLimitCanBeRaised) {
  const fs::path d = fresh_dir("rows");
  const CliRun r = run("simulate --t-end 1 --output-step 0.001 --max-rows 1001 --quiet --out " + d.string());
  EXPECT_EQ(r.status, 0);
  std::ifstream f(d / "timeseries.csv");
  std::string line;
  int rows = -1;  // header
  std::string header;
  std::getline(f, header);
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows + 1, 1001);
  EXPECT_EQ(header, "t [s],x [m],y [m/s],z [m],v_r [m/s],friction_force [N],stick");
  fs::remove_all(d);
}

TEST(CliSimulate, GoldenS1AndS3) {
  // S1 (sigma2 = 100): the final state is the analytic equilibrium (docs/model.md Eq. 4, 5).
  const CliRun r1 = run("simulate --set sigma2=100 --t-end 100 --rtol 1e-10 --json --quiet");
  ASSERT_EQ(r1.status, 0);
  const auto j1 = nlohmann::json::parse(r1.out);
  EXPECT_EQ(j1["attractor"], "equilibrium");
  const Parameters p1 = Parameters().with("sigma2", 100.0);
  const Eigen::VectorXd we = equilibrium(p1);
  const Eigen::VectorXd sc = physical_scales(p1);
  EXPECT_DOUBLE_EQ(j1["final_state"]["t"].get<double>(), 100.0);
  EXPECT_NEAR(j1["final_state"]["x"].get<double>(), we[0], 1e-8 * sc[0]);
  EXPECT_NEAR(j1["final_state"]["y"].get<double>(), we[1], 1e-8 * sc[1]);
  EXPECT_NEAR(j1["final_state"]["z"].get<double>(), we[2], 1e-8 * sc[2]);
  for (const char* key : {"steps", "rejected", "f_evals", "jacobian_evals", "events"})
    EXPECT_TRUE(j1["stats"].contains(key)) << key;

  // S3 (sigma2 = 50): a cycle; the command reports what the library computes.
  const CliRun r3 = run("simulate --set sigma2=50 --t-end 60 --json --quiet");
  ASSERT_EQ(r3.status, 0);
  const auto j3 = nlohmann::json::parse(r3.out);
  ASSERT_EQ(j3["attractor"], "cycle");
  const Parameters p3 = Parameters().with("sigma2", 50.0);
  IntegrateOptions o;
  const SimulationResult lib = simulate(p3, paper_initial_state(p3), 0.0, 60.0, o, {});
  ASSERT_EQ(lib.attractor, AttractorKind::cycle);
  EXPECT_DOUBLE_EQ(j3["cycle"]["period"].get<double>(), lib.cycle.period);
  EXPECT_DOUBLE_EQ(j3["cycle"]["amplitude"].get<double>(), lib.cycle.amplitude);
  EXPECT_DOUBLE_EQ(j3["cycle"]["min_vr"].get<double>(), lib.cycle.min_vr);
  EXPECT_DOUBLE_EQ(j3["cycle"]["stick_fraction"].get<double>(), lib.cycle.stick_fraction);
}

TEST(CliSweep, WritesOneRowPerPointAndDirection) {
  const fs::path d = fresh_dir("sweep");
  const CliRun r = run("sweep --param sigma2 --from 80 --to 95 --n 4 --direction both --t-end 100 "
                    "--quiet --json --out " + d.string());
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"].size(), 8u);
  EXPECT_EQ(j["failed"], 0);
  std::ifstream f(d / "sweep.csv");
  std::string line;
  int rows = -1;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 8);
  EXPECT_TRUE(fs::exists(d / "summary.json"));
  fs::remove_all(d);
}

TEST(CliSweep, FailedPointsAreRecordedAndTheSweepGoesOn) {
  // 50 steps cannot reach the attractor: every point fails with max_steps; exit status 0.
  const CliRun r = run("sweep --from 80 --to 95 --n 3 --max-steps 50 --quiet --json");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 3u);
  EXPECT_EQ(j["failed"], 3);
  for (const auto& pt : j["points"]) {
    EXPECT_EQ(pt["status"], "max_steps");
    EXPECT_EQ(pt["failed"], true);
  }
}

TEST(CliSimulate, UserSectionEvents) {
  // Section y = 0 downward on S3: once per period (the mass turns back once per stick-slip cycle),
  // so the time between the last two such events equals the cycle period from the x = x_e returns.
  const fs::path d = fresh_dir("sect");
  const CliRun r = run("simulate --set sigma2=50 --t-end 40 --section y:0:-1 --quiet --json --out " + d.string());
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["attractor"], "cycle");
  std::ifstream f(d / "events.csv");
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "t [s],kind,section,direction,x [m],y [m/s],z [m]");
  std::vector<double> times;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string tt, kind;
    std::getline(ss, tt, ',');
    std::getline(ss, kind, ',');
    if (kind == "2") times.push_back(std::stod(tt));
  }
  ASSERT_GE(times.size(), 3u);
  EXPECT_NEAR(times.back() - times[times.size() - 2], j["cycle"]["period"].get<double>(), 1e-6);
  fs::remove_all(d);
}
