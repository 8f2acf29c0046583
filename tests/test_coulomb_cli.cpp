// `stickslip` with friction=coulomb, as a user runs it: bad parameters (exit 2, one line naming
// the parameter, nothing written) and what simulate writes for contact modes (transitions.csv,
// the stick column from the modes, the stuck force k x, summary.json's final_modes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

using namespace stickslip::testing_cli;

namespace {

const std::string kCoulomb = "simulate --model-option friction=coulomb --t-end 10";

std::vector<std::vector<std::string>> csv(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(CoulombCli, BadParametersExitTwoWithOneLineNamingThem) {
  for (const auto& [set, name] : std::vector<std::pair<std::string, std::string>>{
           {"Fs=-1", "Fs"}, {"Fc=-1", "Fc"}, {"vs=-0.001", "vs"}, {"delta=0", "delta"}, {"Fs=0.5", "Fs"}}) {
    expect_bad_input(kCoulomb + " --set " + set);
    const CliRun r = run(kCoulomb + " --quiet --set " + set);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
  }
}

TEST(CoulombCli, SimulateWritesTheTransitionsAndTheModesStickColumn) {
  const auto d = fresh_dir("coulomb_sim");
  const CliRun r = run(kCoulomb + " --set vs=0 --set sigma2=0 --quiet --out '" + d.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  // From the paper's start (stuck, k x0 = 1 N < Fs): breakaway at (Fs/k - x0)/vb = 2.857 s, the
  // harmonic slip (0.321 s), stick again.
  const auto tr = csv(d / "transitions.csv");
  ASSERT_GE(tr.size(), 3u);
  EXPECT_EQ(tr[0], (std::vector<std::string>{"t [s]", "contact", "from", "to"}));
  EXPECT_NEAR(std::stod(tr[1][0]), 0.005 / 1.75e-3, 1e-9);
  EXPECT_EQ(tr[1][2], "0");
  EXPECT_EQ(tr[1][3], "1");
  EXPECT_EQ(tr[2][2], "1");
  EXPECT_EQ(tr[2][3], "0");
  const auto ts = csv(d / "timeseries.csv");
  ASSERT_EQ(ts[0], (std::vector<std::string>{"t [s]", "x [m]", "y [m/s]", "v_r [m/s]", "friction_force [N]", "stick"}));
  int stuck = 0;
  for (std::size_t k = 1; k < ts.size(); ++k) {
    if (ts[k][5] != "1") continue;
    ++stuck;
    EXPECT_EQ(std::stod(ts[k][3]), 0.0) << k;                               // v_r exactly 0
    EXPECT_NEAR(std::stod(ts[k][4]), 100 * std::stod(ts[k][1]), 1e-13) << k;  // F = k x
  }
  EXPECT_GT(stuck, 2);
  const std::string summary = slurp(d / "summary.json");
  EXPECT_NE(summary.find("\"final_modes\""), std::string::npos);
  std::filesystem::remove_all(d);
}
