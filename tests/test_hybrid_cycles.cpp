// Hybrid cycles (bifurcation/hybrid_cycles.hpp): stick-slip cycles of set-valued Coulomb friction
// as segment sequences (stick, slip), checked against independent results:
// - the closed-form stick-slip cycle of the Coulomb block with a constant kinetic level (vs = 0),
//   undamped and viscously damped, derived below, along branches in v_b started from a simulation;
// - the event-located simulation of the Stribeck belt (friction=coulomb) at sigma2 = 50 (the
//   integrator's own mode events at rtol 1e-12, an independent method);
// - the multipliers: 1 and an exact 0 for the belt block (a stick phase maps every nearby state
//   onto the same breakaway point);
// - the branch from the Hopf point through the grazing-sliding point: the pure-slip branch's
//   grazing (min v_r = 0) and the hybrid branch's approach to it meet in the parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hybrid_cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {
namespace {

Model belt_coulomb() { return make_model("belt", {{"friction", "coulomb"}}); }

// Slip of the block from the breakaway point x_s = Fs / k, y = v_b, with the constant kinetic force
// Fc + c (v_b - y) (v_r = v_b - y > 0): m x'' + c x' + k x = Fc + c v_b, i.e. xi = x - x*,
// x* = (Fc + c v_b) / k, xi'' + 2 zeta w xi' + w^2 xi = 0, xi(0) = x_s - x*, xi'(0) = v_b. The slip
// ends at the first t > 0 where y = xi' returns to v_b; the block then sticks (y = v_b) until
// k x = Fs again: T = t_slip + (x_s - x_e) / v_b. Undamped: t_slip = (pi + 2 atan2(v_b / w,
// x_s - x*)) / w and x_e = 2 x* - x_s in closed form; damped: t_slip by bisection on the closed-
// form xi'(t) (to rounding).
double coulomb_block_period(double m, double k, double c, double fc, double fs, double vb) {
  const double w = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  const double xs = fs / k, xstar = (fc + c * vb) / k, xi0 = xs - xstar;
  if (c == 0) {
    const double t_slip = (std::numbers::pi + 2 * std::atan2(vb / w, xi0)) / w;
    return t_slip + 2 * xi0 / vb;
  }
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const double b = (vb + zeta * w * xi0) / wd;
  auto xi = [&](double t) { return std::exp(-zeta * w * t) * (xi0 * std::cos(wd * t) + b * std::sin(wd * t)); };
  auto dxi = [&](double t) {
    return std::exp(-zeta * w * t) *
           ((-zeta * w * xi0 + b * wd) * std::cos(wd * t) + (-zeta * w * b - xi0 * wd) * std::sin(wd * t));
  };
  // y - v_b < 0 right after the start (the block falls behind the belt); the first return to 0.
  double lo = 0, hi = 0;
  const double span = 2 * std::numbers::pi / wd;
  for (int i = 1; i <= 100000; ++i) {
    const double t = span * i / 100000.0;
    if (dxi(t) - vb >= 0) {
      lo = span * (i - 1) / 100000.0;
      hi = t;
      break;
    }
  }
  EXPECT_GT(hi, 0.0);
  for (int it = 0; it < 200 && hi - lo > 0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (dxi(mid) - vb < 0 ? lo : hi) = mid;
  }
  const double t_slip = 0.5 * (lo + hi);
  const double xe = xstar + xi(t_slip);
  return t_slip + (xs - xe) / vb;
}

CycleOptions options(double to) {
  CycleOptions o;
  o.ntst = 200;
  o.param_end = to;
  return o;
}

SimulationStart start_at(double x0) {
  SimulationStart st;
  st.initial = Eigen::Vector2d(x0, 0.0);
  st.t_end = 400;
  return st;
}

void expect_closed_form_branch(double sigma2) {
  const Parameters p = belt_coulomb().defaults().with("vs", 0.0).with("sigma2", sigma2).with("vb", 0.01);
  const CycleRun run = cycles_from_simulation(p, "vb", start_at(0.02), options(0.03));
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  ASSERT_GE(run.branch.points.size(), 3u);
  EXPECT_DOUBLE_EQ(run.branch.points.back().param, 0.03);
  for (const CyclePoint& pt : run.branch.points) {
    const double exact = coulomb_block_period(p["m"], p["k"], sigma2, p["Fc"], p["Fs"], pt.param);
    EXPECT_NEAR(pt.period, exact, 1e-10) << "vb = " << pt.param;
    ASSERT_EQ(pt.segments.size(), 2u);
    // One segment stuck, one slipping forwards (v_r = v_b - y > 0).
    const bool first_stuck = pt.segments[0].modes[0] == ContactMode::stick;
    EXPECT_EQ(pt.segments[first_stuck ? 1 : 0].modes[0], ContactMode::slip_positive);
    EXPECT_NEAR(pt.segments[0].duration + pt.segments[1].duration, pt.period, 1e-14);
    // The stick segment's duration: (x_s - x_e) / v_b (undamped: 2 (Fs - Fc) / (k v_b)).
    if (sigma2 == 0) {
      EXPECT_NEAR(pt.segments[first_stuck ? 0 : 1].duration, 2 * (p["Fs"] - p["Fc"]) / (p["k"] * pt.param), 1e-10);
    }
    // Multipliers: the trivial 1 and the stick phase's exact 0.
    EXPECT_EQ(pt.zero_multipliers, 1);
    ASSERT_EQ(pt.multipliers.size(), 2u);
    EXPECT_NEAR(std::abs(pt.multipliers[0] - 1.0), 0.0, 1e-8);
    EXPECT_EQ(pt.multipliers[1], std::complex<double>(0.0, 0.0));
    EXPECT_TRUE(pt.stable);
  }
}

TEST(HybridSequence, AVanishingSegmentIsNamedByTheModesAroundIt) {
  // The sliding bifurcation a segment's duration 0 stands for, from its contact's modes before and
  // after it (di Bernardo, Kowalczyk and Nordmark's four, in friction terms): a stick phase
  // inside a slip, grazing-sliding; a stop at a reversal, crossing-sliding; a slip inside a stick
  // phase, adding-sliding; a slip from a reversal to a stop, switching-sliding; a change of two
  // contacts at once, a sequence change. Orbits of the belt block (one contact) and of a
  // two-block chain, segment 1 of length 0 between segments of 1 s.
  auto kind_of_vanished = [](const Model& m, std::vector<std::vector<ContactMode>> modes) {
    const Parameters p = m.defaults();
    const auto cf = p.model().impl().contact_field(p);
    HybridSetup su;
    su.field = cf.get();
    su.base = p.values();
    const Eigen::Index n = Eigen::Index(m.info().dim());
    su.state_scale = Eigen::VectorXd::Ones(n);
    HybridOrbit o;
    o.ncol = 4;
    for (std::size_t k = 0; k < modes.size(); ++k) {
      HybridSegment g;
      g.modes = modes[k];
      g.duration = k == 1 ? 0.0 : 1.0;
      g.mesh = {0.0, 0.5, 1.0};
      g.nodes = Eigen::MatrixXd::Zero(n, 2 * o.ncol + 1);
      o.segments.push_back(g);
    }
    const SequenceCheck c = check_sequence(su, o);
    for (std::size_t q = 0; q < c.duration_of.size(); ++q)
      if (c.duration_of[q] == 1) return c.kinds[q];
    ADD_FAILURE() << "no measure of segment 1's duration";
    return CycleEvent::fold;
  };
  constexpr ContactMode st = ContactMode::stick, up = ContactMode::slip_positive, dn = ContactMode::slip_negative;
  const Model one = belt_coulomb();
  EXPECT_EQ(kind_of_vanished(one, {{up}, {st}, {up}}), CycleEvent::grazing_sliding);
  EXPECT_EQ(kind_of_vanished(one, {{dn}, {st}, {up}}), CycleEvent::crossing_sliding);
  EXPECT_EQ(kind_of_vanished(one, {{st}, {up}, {st}}), CycleEvent::adding_sliding);
  EXPECT_EQ(kind_of_vanished(one, {{dn}, {up}, {st}}), CycleEvent::switching_sliding);
  const Model two = make_model("belt_chain", {{"friction", "coulomb"}, {"blocks", "2"}});
  // One block's stop inside its slip while the other stays stuck: grazing-sliding.
  EXPECT_EQ(kind_of_vanished(two, {{up, st}, {st, st}, {up, st}}), CycleEvent::grazing_sliding);
  // One block's slip inside its stick phase while the other slips: adding-sliding.
  EXPECT_EQ(kind_of_vanished(two, {{st, up}, {up, up}, {st, up}}), CycleEvent::adding_sliding);
  // Both blocks change at the ends of segment 1: two events merge.
  EXPECT_EQ(kind_of_vanished(two, {{up, up}, {st, st}, {up, up}}), CycleEvent::sequence_change);
}

TEST(HybridCycles, TheUndampedCoulombBlockMatchesItsClosedFormAlongABranchInVb) {
  expect_closed_form_branch(0.0);
}

TEST(HybridCycles, TheViscouslyDampedCoulombBlockMatchesItsClosedFormAlongABranchInVb) {
  expect_closed_form_branch(2.0);
}

TEST(HybridCycles, TheStribeckBeltFromItsHopfPointReachesTheSimulatedStickSlipCycle) {
  // The paper's Stribeck parameters with friction=coulomb (docs/models.md): the Hopf point at
  // sigma2 = (Fs - Fc) / vs exp(-vb / vs) = 500 exp(-1.75) = 86.887, subcritical; the unstable
  // pure-slip cycles graze v_r = 0 at sigma2 = 87.465 and go on as stick-slip cycles down to 50.
  const Parameters p = belt_coulomb().defaults();
  const CycleRun run = cycles(p, "sigma2", 86.9, options(50.0));
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  EXPECT_NEAR(run.hopf.value, 500 * std::exp(-1.75), 1e-9);
  const CyclePoint& last = run.branch.points.back();
  EXPECT_DOUBLE_EQ(last.param, 50.0);
  // The event-located simulation (the integrator's modes, rtol 1e-12): its period.
  IntegrateOptions io;
  io.rtol = 1e-12;
  AttractorOptions ao;
  ao.stop_when_converged = true;
  const SimulationResult sim =
      simulate(p.with("sigma2", 50.0), Eigen::Vector2d(0.02, 0.0), 0.0, 400.0, io, ao);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  EXPECT_NEAR(last.period, sim.cycle.period, 1e-10);
  EXPECT_NEAR(cycle_amplitude(last), sim.cycle.amplitude, 1e-9);
  EXPECT_EQ(last.segments.size(), 2u);
  EXPECT_EQ(last.zero_multipliers, 1);
  EXPECT_TRUE(last.stable);
  // One grazing-sliding point; the pure-slip points before it, the stick-slip points after it.
  std::size_t grazing = 0, after = 0;
  double at = 0;
  for (const CycleSpecialPoint& sp : run.branch.special)
    if (sp.type == CycleEvent::grazing_sliding) {
      ++grazing;
      at = sp.point.param;
      after = sp.after;
    }
  ASSERT_EQ(grazing, 1u);
  ASSERT_LT(after + 2, run.branch.points.size());
  for (std::size_t i = 0; i < run.branch.points.size(); ++i)
    EXPECT_EQ(run.branch.points[i].segments.empty(), i <= after + 1) << i;
  // Two locations of the grazing-sliding point: the pure-slip branch's last point, where min v_r
  // reaches 0 (the smooth collocation), and the special point, where the hybrid branch's stick
  // segment's duration reaches 0 (the hybrid collocation, coming back up the canard): the same
  // parameter to 1e-10 and the same orbit's period to 1e-8.
  const CyclePoint& smooth_grazing = run.branch.points[after + 1];
  EXPECT_NEAR(smooth_grazing.grazing_value, 0.0, 1e-12);
  EXPECT_NEAR(at, smooth_grazing.param, 1e-10);
  EXPECT_NEAR(at, 87.465013078708, 1e-10);
  double onset_period = 0;
  for (const CycleSpecialPoint& sp : run.branch.special)
    if (sp.type == CycleEvent::grazing_sliding) onset_period = sp.point.period;
  EXPECT_NEAR(onset_period, smooth_grazing.period, 1e-8);
  const CyclePoint& first_hybrid = run.branch.points[after + 2];
  EXPECT_NEAR(first_hybrid.param, at, 1e-10);
  auto stick_time = [](const CyclePoint& q) {
    double s = 0;
    for (const CycleSegment& g : q.segments)
      if (g.modes[0] == ContactMode::stick) s += g.duration;
    return s;
  };
  // The stick phase grows from the grazing point on (it is born there).
  EXPECT_LT(stick_time(first_hybrid), 0.5 * stick_time(last));
}

TEST(HybridCycles, TheBranchUpFromStickSlipLocatesTheGrazingSlidingPointFromTheHybridSide) {
  // The other direction: from the simulated stick-slip cycle at sigma2 = 50 upwards, the stick
  // phase shrinks to 0 at the grazing-sliding point, located along the march's chord (the branch
  // is vertical in sigma2 there: a canard), where the pure-slip branch from the Hopf point found
  // min v_r = 0 (the previous test): 87.465013078708 to 1e-10.
  // Past it the pure-slip cycles: the branch from the Hopf point, reversed, down to its start.
  const Parameters p = belt_coulomb().defaults().with("sigma2", 50.0);
  const CycleRun run = cycles_from_simulation(p, "sigma2", start_at(0.02), options(88.0));
  EXPECT_EQ(run.branch.status, CycleStatus::hopf_point) << run.branch.message;
  EXPECT_NE(run.branch.message.find("down to the Hopf point at sigma2 = 86.88697"), std::string::npos)
      << run.branch.message;
  ASSERT_GE(run.branch.special.size(), 1u);
  const CycleSpecialPoint& sp = run.branch.special.front();
  // Hybrid points up to the change, pure-slip points after it, ending with the smallest cycles.
  const CyclePoint& last = run.branch.points.back();
  EXPECT_TRUE(last.segments.empty());
  EXPECT_LT(cycle_amplitude(last), 2e-4);
  EXPECT_FALSE(run.branch.points[sp.after].segments.empty());
  EXPECT_EQ(sp.type, CycleEvent::grazing_sliding);
  EXPECT_NEAR(sp.point.param, 87.465013078708, 1e-10);
  ASSERT_EQ(sp.point.segments.size(), 2u);
  const double stick = sp.point.segments[0].modes[0] == ContactMode::stick ? sp.point.segments[0].duration
                                                                            : sp.point.segments[1].duration;
  EXPECT_LT(std::abs(stick), 1e-9 * sp.point.period);
  EXPECT_NE(run.branch.message.find("the duration of segment"), std::string::npos) << run.branch.message;
}

TEST(HybridCycles, AModelFileWithACoulombContactGivesTheBuiltInBranch) {
  // configs/models/belt_coulomb.toml: the same block written as a file with one contact table;
  // the interpreter's arithmetic is another implementation of the same equations.
  const Parameters f = make_model(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/belt_coulomb.toml").defaults();
  const Parameters b = belt_coulomb().defaults();
  const CycleRun rf = cycles(f, "sigma2", 86.9, options(50.0));
  const CycleRun rb = cycles(b, "sigma2", 86.9, options(50.0));
  ASSERT_EQ(rf.branch.status, CycleStatus::reached_end) << rf.branch.message;
  EXPECT_NEAR(rf.hopf.value, rb.hopf.value, 1e-9);
  EXPECT_NEAR(rf.branch.points.back().period, rb.branch.points.back().period, 1e-10);
  EXPECT_EQ(rf.branch.points.back().zero_multipliers, 1);
  ASSERT_FALSE(rf.branch.special.empty());
  EXPECT_EQ(rf.branch.special.front().type, CycleEvent::grazing_sliding);
  EXPECT_NEAR(rf.branch.special.front().point.param, rb.branch.special.front().point.param, 1e-9);
}

TEST(HybridCycles, AStuckCycleFromASimulationBecomesAHybridBranch) {
  // The default belt with friction=coulomb (sigma2 = 0.4): a stick-slip cycle with a stick phase,
  // continued in sigma2 from the simulation; the period equals the event-located simulation's.
  const Parameters p = belt_coulomb().defaults();
  const CycleRun run = cycles_from_simulation(p, "sigma2", start_at(0.02), options(0.3));
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  EXPECT_NEAR(run.branch.points.front().period, run.simulated_period, 1e-7);
  for (const CyclePoint& pt : run.branch.points) {
    ASSERT_EQ(pt.segments.size(), 2u);
    EXPECT_EQ(pt.zero_multipliers, 1);
  }
}

TEST(HybridCyclesCli, WritesTheSegmentsAndTheZeroMultipliers) {
  const auto r = testing_cli::run(
      "cycles --model-option friction=coulomb --from-simulation --x0 0.02 --param sigma2 --to 0.3 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
  const nlohmann::json& l = j["last_point"];
  ASSERT_EQ(l["segments"].size(), 2u);
  EXPECT_EQ(l["zero_multipliers"], 1);
  const double d0 = l["segments"][0]["duration"], d1 = l["segments"][1]["duration"];
  EXPECT_NEAR(d0 + d1, l["period"].get<double>(), 1e-12);
  const std::string m0 = l["segments"][0]["modes"][0], m1 = l["segments"][1]["modes"][0];
  EXPECT_TRUE((m0 == "stick" && m1 == "slip+") || (m0 == "slip+" && m1 == "stick")) << m0 << " " << m1;
}

TEST(HybridCyclesCli, TheFolderListsTheGrazingSlidingPointAndDrawsTheBranch) {
  // The branch from the Hopf point with --out: special_points.csv has the grazing-sliding point
  // (type code 4) at the JSON's value, segments.csv the segments, and the figure is drawn.
  const std::filesystem::path d = testing_cli::fresh_dir("hybrid_folder");
  const auto r = testing_cli::run("cycles --model-option friction=coulomb --from-hopf 86.9 --to 80 --json --quiet --out " +
                                  d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["special_points"].size(), 1u);
  EXPECT_EQ(j["special_points"][0]["type"], "grazing_sliding");
  std::ifstream sp(d / "special_points.csv");
  std::string header, row;
  std::getline(sp, header);
  std::getline(sp, row);
  EXPECT_EQ(header.rfind("type,sigma2 [N*s/m],period [s]", 0), 0u) << header;
  EXPECT_EQ(row.substr(0, 2), "4,") << row;
  EXPECT_NEAR(std::stod(row.substr(2)), j["special_points"][0]["value"].get<double>(), 1e-12);
  EXPECT_TRUE(std::filesystem::exists(d / "segments.csv"));
  EXPECT_TRUE(std::filesystem::exists(d / "cycle_branch.png"));
  std::filesystem::remove_all(d);
}

TEST(HybridCyclesCli, AForcedResponseThatStartsToStopListsItsCrossingSlidingPoint) {
  // Den Hartog's oscillator (the shipped file) along its friction level F: the non-stop response
  // stops at its reversals from F* = 1 / ((1 - r^2) sqrt(1 / r^4 + U^2)), U = tan(pi / (2 r)) / r,
  // r = 0.6 (docs/periodic.md, "Crossing-sliding"), then moves with two stops per period. The
  // special point (type code 6 in special_points.csv, "crossing_sliding" in the JSON), the
  // segments of the responses with stops, and the figure.
  const double r = 0.6, u = std::tan(std::numbers::pi / (2 * r)) / r;
  const double f_star = 1 / ((1 - r * r) * std::sqrt(1 / (r * r * r * r) + u * u));
  const std::filesystem::path d = testing_cli::fresh_dir("forced_crossing_sliding");
  const auto res = testing_cli::run("cycles --model " + std::string(STICKSLIP_SOURCE_DIR) +
                                    "/configs/models/den_hartog.toml --from-simulation --initial x=0 --initial v=0 "
                                    "--t-end 3000 --param F --to 0.7 --json --quiet --out " + d.string());
  ASSERT_EQ(res.status, 0) << res.err;
  const nlohmann::json j = nlohmann::json::parse(res.out);
  EXPECT_EQ(j["status"], "reached_end");
  ASSERT_EQ(j["special_points"].size(), 1u);
  EXPECT_EQ(j["special_points"][0]["type"], "crossing_sliding");
  EXPECT_NEAR(j["special_points"][0]["value"].get<double>(), f_star, 1e-10 * f_star);
  EXPECT_EQ(j["last_point"]["segments"].size(), 4u);
  std::ifstream sp(d / "special_points.csv");
  std::string header, row;
  std::getline(sp, header);
  std::getline(sp, row);
  EXPECT_EQ(row.substr(0, 2), "6,") << row;
  EXPECT_NEAR(std::stod(row.substr(2)), j["special_points"][0]["value"].get<double>(), 1e-12);
  EXPECT_TRUE(std::filesystem::exists(d / "segments.csv"));
  EXPECT_TRUE(std::filesystem::exists(d / "cycle_branch.png"));
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace stickslip
namespace stickslip {
namespace {
TEST(HybridCycles, ATwoBlockChainCycleOfEightSegmentsHasTheSimulatedPeriod) {
  // Two blocks coupled by kc = 200 N/m (friction=coulomb): one slips, then both, then the other
  // stops, both stick; then the same with the blocks' roles exchanged: eight segments per period.
  // The period from the simulation's mode changes at rtol 1e-12 (eight transitions apart, after
  // 3000 s; the nontrivial multiplier 0.008 has long converged it), an independent method.
  const Parameters p = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}}).defaults().with("kc", 200.0);
  // The model's initial state with x_1 = 0.02 (`--initial x_1=0.02`); from x = (0.02, 0, 0, 0) the
  // blocks reach a cycle of the non-isolated kind of the next test instead.
  Eigen::VectorXd w0 = p.model().impl().initial_state(p);
  w0[0] = 0.02;
  IntegrateOptions io;
  io.rtol = 1e-12;
  const IntegrationResult r = integrate(p, w0, 0.0, 3000.0, io, StepObserver{});
  ASSERT_GE(r.transitions.size(), 9u);
  const double simulated = r.transitions.back().t - r.transitions[r.transitions.size() - 9].t;
  SimulationStart st;
  st.initial = w0;
  st.t_end = 400;
  CycleOptions o = options(0.399);
  o.ntst = 400;  // short violent slips: 2.4e-8 at ntst 200, 8e-11 at 400 (docs/periodic.md)
  const CycleRun run = cycles_from_simulation(p, "sigma2", st, o);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const CyclePoint& first = run.branch.points.front();
  EXPECT_NEAR(first.period, simulated, 1e-9);
  EXPECT_EQ(first.segments.size(), 8u);
  EXPECT_EQ(first.zero_multipliers, 2);  // two stick entries per period remove two directions
  EXPECT_TRUE(first.stable);
  EXPECT_LT(std::abs(first.multipliers[1]), 0.05);
}

TEST(HybridCycles, ASequenceChangeInAChainEndsTheBranchThereWithWhatHappened) {
  // The chain of the previous test continued in kc downwards: the segments where one block slips
  // alone shrink (each block's slip starts and ends nearer the other's) and vanish together near
  // kc = 143.33, where the cycle meets the in-phase motion: both blocks stick and slip together,
  // the coupling spring unstretched, so each moves as the single block (k = 100, sigma2 = 0.4)
  // and the eight-segment period is twice that block's stick-slip period. On the same step the
  // branch, continued as a system of equations past the zero durations, folds and has a slip's
  // v_r change sign: neither is a special point (they lie past the change, no orbit there). A
  // simulation just past it reaches a cycle where both contacts change mode together, which the
  // hybrid segments do not represent: the branch ends with status sequence_change saying both.
  const Parameters p = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}}).defaults().with("kc", 200.0);
  SimulationStart st;
  st.initial = p.model().impl().initial_state(p);
  st.initial[0] = 0.02;
  st.t_end = 400;
  const CycleRun run = cycles_from_simulation(p, "kc", st, options(50.0));
  EXPECT_EQ(run.branch.status, CycleStatus::sequence_change) << run.branch.message;
  EXPECT_NE(run.branch.message.find("(the events at its ends merge) reaches 0"), std::string::npos) << run.branch.message;
  EXPECT_NE(run.branch.message.find("several contacts chang"), std::string::npos)
      << run.branch.message;
  ASSERT_EQ(run.branch.special.size(), 1u);
  const CycleSpecialPoint& change = run.branch.special.back();
  EXPECT_EQ(change.type, CycleEvent::sequence_change);
  // The eight-segment cycles approach kc* = 143.3308 (their short durations like sqrt(kc - kc*));
  // the in-phase motion, as eight segments four of which last 0, solves the same equations at
  // every kc, and the secant's trials may land on it: the located kc is good to 0.1 here.
  EXPECT_GT(change.point.param, 143.2);
  EXPECT_LT(change.point.param, 143.332);
  for (const CycleSegment& g : change.point.segments) {
    if (g.duration < 0.1) {
      EXPECT_LT(g.duration, 1e-4 * change.point.period);
    }
  }
  for (const CyclePoint& pt : run.branch.points) {
    EXPECT_EQ(pt.segments.size(), 8u);
    for (const CycleSegment& g : pt.segments) EXPECT_GT(g.duration, -1e-9 * pt.period) << "kc = " << pt.param;
  }
  // The single block's stick-slip cycle, simulated (contact modes, event-located).
  const Parameters one = make_model("belt", {{"friction", "coulomb"}}).defaults().with("k", 100.0).with("sigma2", 0.4);
  IntegrateOptions io;
  io.rtol = 1e-11;
  AttractorOptions ao;
  ao.stop_when_converged = true;
  const SimulationResult sim = simulate(one, one.model().impl().initial_state(one), 0.0, 2000.0, io, ao);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  EXPECT_NEAR(change.point.period, 2 * sim.cycle.period, 1e-8 * change.point.period);  // measured: 2e-10
}

TEST(HybridCycles, ANonIsolatedStickSlipCycleIsAStartFailureThatSaysSo) {
  // Two blocks on the belt (friction=coulomb, defaults): each slips while the other sticks, and
  // the simulations from x_2 = 0, 0.01, -0.01 reach cycles of the same period whose two slips
  // are shifted against each other by different times (3.39, 4.47, 4.45 s): a family of cycles,
  // whose hybrid system is singular. The branch says so instead of failing silently.
  const Parameters p = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}}).defaults();
  SimulationStart st;
  st.initial = Eigen::Vector4d(0.02, 0.0, 0.0, 0.0);
  st.t_end = 400;
  const CycleRun run = cycles_from_simulation(p, "sigma2", st, options(0.2));
  EXPECT_EQ(run.branch.status, CycleStatus::start_failed);
  EXPECT_NE(run.branch.message.find("not isolated"), std::string::npos) << run.branch.message;
}
}  // namespace
}  // namespace stickslip
