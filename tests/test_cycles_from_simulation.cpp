// Cycle branches started from the cycle a simulation reaches (cycles_from_simulation,
// `stickslip cycles --from-simulation`), checked against independent results:
// - the period of the stable stick-slip cycle of the paper's belt at sigma2 = 50 from the
//   event-located dop853 simulation at rtol 1e-12 (docs/periodic.md, "Grazing and the non-smooth
//   field": T = 2.754838088669713);
// - the branch from the Hopf point at S2 (sigma2 = 86.76, the paper's Sec. 4.2), which reaches the
//   same cycles from the other end;
// and the bad starts (an equilibrium, two starts at once) refused by name. (A cycle with stuck
// contacts is a hybrid branch: tests/test_hybrid_cycles.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "input_error.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {
namespace {

// The stable stick-slip cycle at sigma2 = 50, v_b = 1.75e-3 (the default parameters otherwise):
// the event-located simulation's period (docs/periodic.md, dop853 at rtol 1e-12).
constexpr double kPeriodAt50 = 2.754838088669713;

CycleOptions options(double to) {
  CycleOptions o;
  o.ntst = 200;
  o.param_end = to;
  return o;
}

SimulationStart paper_start(const Parameters& p) {
  SimulationStart s;
  s.initial = paper_initial_state(p);  // x0 = 0.01 m, y0 = v_b, z0 = 1.1e-5 m (Figs. 5-7)
  return s;
}

TEST(CyclesFromSimulation, TheFirstCycleAtSigma2Of50HasTheEventLocatedPeriod) {
  const Parameters p = Model().defaults().with("sigma2", 50.0);
  const CycleRun r = cycles_from_simulation(p, "sigma2", paper_start(p), options(45.0));
  ASSERT_EQ(r.start, CycleStart::simulation);
  ASSERT_FALSE(r.branch.points.empty()) << r.branch.message;
  const CyclePoint& first = r.branch.points.front();
  EXPECT_EQ(first.param, 50.0);  // the branch starts at the simulation's parameter
  // The collocation at N = 200 (docs/periodic.md's table: 4e-12 off) against the simulation.
  EXPECT_NEAR(first.period, kPeriodAt50, 1e-9);
  // The simulation's own period (return map, rtol 1e-10) to its cycle tolerance.
  EXPECT_NEAR(r.simulated_period, kPeriodAt50, 1e-6 * kPeriodAt50);
  EXPECT_TRUE(first.stable);  // the simulation found it: an attractor
  EXPECT_GT(first.crossings, 0);  // a stick-slip cycle: v_r = 0 crossed, segment ends there
  EXPECT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  EXPECT_EQ(r.branch.points.back().param, 45.0);
  EXPECT_EQ(r.section_state.size(), 3);
  EXPECT_GT(r.section_time, 0.0);
}

TEST(CyclesFromSimulation, TheBranchUpwardsMeetsTheBranchFromTheHopfPoint) {
  // From the simulated cycle at 50 up to 60, and from the Hopf point at S2 down to 60: the same
  // cycle at 60 (both branches end exactly there).
  const Parameters p = Model().defaults().with("sigma2", 50.0);
  const CycleRun up = cycles_from_simulation(p, "sigma2", paper_start(p), options(60.0));
  const CycleRun down = cycles(Model().defaults(), "sigma2", 86.76, options(60.0));
  ASSERT_EQ(up.branch.status, CycleStatus::reached_end) << up.branch.message;
  ASSERT_EQ(down.branch.status, CycleStatus::reached_end) << down.branch.message;
  const CyclePoint& a = up.branch.points.back();
  const CyclePoint& b = down.branch.points.back();
  ASSERT_EQ(a.param, 60.0);
  ASSERT_EQ(b.param, 60.0);
  EXPECT_NEAR(a.period, b.period, 1e-8 * b.period);
  EXPECT_NEAR(cycle_amplitude(a), cycle_amplitude(b), 1e-8 * cycle_amplitude(b));
  EXPECT_EQ(a.stable, b.stable);
}

TEST(CyclesFromSimulation, AnEquilibriumReachedIsRefusedNamingTheStart) {
  // sigma2 = 120: above the Hopf point and the fold of cycles (86.9), the sliding equilibrium is
  // the only attractor; the simulation from the paper's initial state settles on it.
  const Parameters p = Model().defaults().with("sigma2", 120.0);
  const std::string e = testing_input::error_of(
      [&] { cycles_from_simulation(p, "sigma2", paper_start(p), options(110.0)); });
  EXPECT_EQ(e.rfind("--from-simulation: the simulation from the initial state reached an equilibrium", 0), 0u)
      << e;
}

TEST(CyclesFromSimulationCli, StartsFromTheSimulationAndWritesWhereTheBranchStarted) {
  const auto r = testing_cli::run(
      "cycles --from-simulation --set sigma2=50 --to 49 --ntst 100 --no-error-estimate --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["start"]["kind"], "simulation");
  EXPECT_TRUE(j["hopf"].is_null());
  EXPECT_NEAR(j["start"]["period"].get<double>(), kPeriodAt50, 1e-6 * kPeriodAt50);
  EXPECT_EQ(j["start"]["initial_state"].size(), 3u);
  EXPECT_EQ(j["last_point"]["value"].get<double>(), 49.0);
  EXPECT_EQ(j["status"], "reached_end");
}

TEST(CyclesFromSimulationCli, TwoStartsOrNoneOrAnInitialStateWithoutTheSimulationAreBadInput) {
  testing_cli::expect_bad_input("cycles --from-simulation --from-hopf 86.76 --to 86");
  testing_cli::expect_bad_input("cycles --to 86");
  testing_cli::expect_bad_input("cycles --from-hopf 86.76 --to 86 --x0 0.02");
  testing_cli::expect_bad_input("cycles --from-simulation --to 86 --t-end 0");
  testing_cli::expect_bad_input("cycles --from-simulation --to 86 --initial w=1");
  const auto r = testing_cli::run("cycles --from-simulation --from-hopf 86.76 --to 86 --quiet");
  EXPECT_EQ(r.err,
            "stickslip: error: --from-hopf 86.76 and --from-simulation are two starts of a branch: "
            "give one\n");
  const auto none = testing_cli::run("cycles --to 86 --quiet");
  EXPECT_EQ(none.err,
            "stickslip: error: --from-hopf is required (or --from-simulation): where the branch "
            "starts\n");
}

}  // namespace
}  // namespace stickslip
