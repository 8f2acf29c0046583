// Forced oscillators (model files with [model.forcing], docs/model_files.md "Time"): the
// stroboscopic classification of their simulation (integrate/forced.hpp) and their periodic
// responses by collocation with the forcing's period (docs/periodic.md "Forced responses"),
// checked against closed forms:
// - the damped linear oscillator m x'' + c x' + k x = F0 cos(eta t): steady response
//   x = A cos(eta t - phi), A = F0 / sqrt((k - m eta^2)^2 + (c eta)^2), phi = atan2(c eta, k -
//   m eta^2) (Den Hartog, Mechanical Vibrations, 4th ed., Sec. 2.5), and Floquet multipliers
//   exp(lambda_i T), lambda_i the eigenvalues of its constant matrix, T = 2 pi / eta;
// - the forced Duffing oscillator's frequency response with its two folds (the jumps), located on
//   the branch: one multiplier 1 there, and simulations on either side of each fold;
// and the bad inputs refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "input_error.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hybrid_cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/forced.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip {
namespace {

constexpr double kPi = std::numbers::pi;

// The InputError of f contains every one of `parts`.
template <class F>
void expect_input_error(F&& f, std::initializer_list<const char*> parts) {
  const std::string msg = testing_input::error_of(std::forward<F>(f));
  ASSERT_FALSE(msg.empty()) << "no InputError";
  for (const char* part : parts) EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

const char* const kLinear = R"(
[model]
name = "forced_linear"
states = ["x", "v"]
[model.parameters]
m = 1.0
k = 1.0
c = 0.1
F0 = 1.0
eta = 0.9
[model.equations]
x = "v"
v = "(F0*cos(eta*t) - c*v - k*x)/m"
[model.forcing]
period = "2*pi/eta"
)";

struct LinearResponse {
  double amplitude, phase;
};
// The closed form of the file comment.
LinearResponse linear_response(double m, double k, double c, double f0, double eta) {
  const double re = k - m * eta * eta, im = c * eta;
  return {f0 / std::hypot(re, im), std::atan2(im, re)};
}

// kLinear with another period expression.
std::string with_period(const std::string& period) {
  std::string text = kLinear;
  const std::size_t at = text.find("2*pi/eta\"");
  return text.substr(0, at) + period + text.substr(at + 8);
}

Model linear_model() { return models::model_from_string(kLinear, "<linear>"); }

TEST(ForcedModelFile, TheTimeIsTheLastStateAndThePeriodComesFromTheParameters) {
  const Model m = linear_model();
  ASSERT_TRUE(m.info().forced());
  EXPECT_EQ(m.info().dim(), 3);
  EXPECT_EQ(m.info().states.back().name, "t");
  EXPECT_EQ(m.info().forcing->time_state, 2);
  const Parameters p = m.defaults();
  EXPECT_DOUBLE_EQ(forcing_period(p), 2 * kPi / 0.9);
  // dT/deta = -2 pi / eta^2 by the program's dual numbers.
  double d = 0;
  m.info().forcing->period(p.data(), p.index("eta"), &d);
  EXPECT_NEAR(d, -2 * kPi / (0.9 * 0.9), 1e-14);
  // The field: dt/dt = 1, and the force at t = 1.
  Eigen::VectorXd w(3);
  w << 0.2, -0.1, 1.0;
  const Eigen::VectorXd f = m.impl().rhs(p, w);
  EXPECT_DOUBLE_EQ(f[2], 1.0);
  EXPECT_NEAR(f[1], std::cos(0.9) - 0.1 * -0.1 - 0.2, 1e-15);
}

TEST(ForcedModelFile, AForcedModelHasNoEquilibriumAndSaysWhy) {
  const Parameters p = linear_model().defaults();
  Eigen::VectorXd w;
  std::string why;
  EXPECT_FALSE(p.model().impl().equilibrium(p, w, why));
  EXPECT_NE(why.find("is forced"), std::string::npos) << why;
  EXPECT_NE(why.find("2*pi/eta"), std::string::npos) << why;
}

TEST(ForcedModelFile, TheTimeWithoutForcingAndBadPeriodsAreRefusedAtTheirPosition) {
  const std::string no_forcing = R"([model]
name = "a"
states = ["x"]
[model.parameters]
eta = 1.0
[model.equations]
x = "cos(eta*t) - x"
)";
  expect_input_error([&] { models::model_from_string(no_forcing, "f.toml"); },
                     {"f.toml:7:", "uses the time 't'", "[model.forcing]"});
  const std::string negative = with_period("-1");
  expect_input_error([&] { models::model_from_string(negative, "g.toml"); },
                     {"g.toml:", "[model.forcing] period", "is -1", "allowed: a finite number > 0"});
  std::string in_guess = kLinear;
  in_guess += "[model.equilibrium]\nx = \"t\"\n";
  expect_input_error([&] { models::model_from_string(in_guess, "h.toml"); },
                     {"h.toml:", "[model.equilibrium] x may use parameters only, not the time 't'"});
  const std::string t_state = R"([model]
name = "b"
states = ["x", "t"]
[model.parameters]
eta = 1.0
[model.equations]
x = "-x"
t = "1"
[model.forcing]
period = "1"
)";
  expect_input_error([&] { models::model_from_string(t_state, "i.toml"); },
                     {"i.toml:3:", "'t' is the time of a forced model", "name the state otherwise"});
  // Outside the defaults: a period that is not positive at the parameters asked for.
  const Parameters p = linear_model().defaults().with("eta", 0.9);
  const std::string zero_f = with_period("2*pi/eta - 1");
  const Parameters q = models::model_from_string(zero_f, "j.toml").defaults().with("eta", 2 * kPi);
  expect_input_error([&] { forcing_period(q); }, {"forcing period 2*pi/eta - 1 = 0", "eta = 6.28"});
  EXPECT_GT(forcing_period(p), 0);
}

TEST(ForcedSimulation, TheLinearOscillatorSettlesOnTheClosedFormResponse) {
  const Parameters p = linear_model().defaults();
  IntegrateOptions io;
  io.rtol = 1e-11;
  AttractorOptions ao;
  ao.cycle_tol = 1e-8;
  const SimulationResult r = simulate(p, Eigen::Vector3d(0, 0, 0), 0.0, 2000.0, io, ao);
  ASSERT_EQ(r.attractor, AttractorKind::cycle) << r.message;
  EXPECT_EQ(r.cycle.multiplicity, 1);
  EXPECT_DOUBLE_EQ(r.cycle.period, 2 * kPi / 0.9);
  const LinearResponse exact = linear_response(1, 1, 0.1, 1, 0.9);
  EXPECT_NEAR(r.cycle.amplitude, exact.amplitude, 1e-7 * exact.amplitude);
  // The strobe state at t = j T: x = A cos(phi), v = A eta sin(phi).
  EXPECT_NEAR(r.cycle.section_state[0], exact.amplitude * std::cos(exact.phase), 1e-7);
  EXPECT_NEAR(r.cycle.section_state[1], exact.amplitude * 0.9 * std::sin(exact.phase), 1e-7);
  // Decided at a strobe time.
  const double periods = r.cycle.section_time / r.cycle.period;
  EXPECT_NEAR(periods, std::round(periods), 1e-9);
}

TEST(ForcedCycles, TheLinearFrequencyResponseHasTheClosedFormAmplitudePhaseAndMultipliers) {
  const Parameters p = linear_model().defaults().with("eta", 0.8);
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.ntst = 60;
  o.param_end = 1.25;
  o.keep_orbits = true;
  o.continuation.max_step = 0.05;
  const CycleRun r = cycles_from_simulation(p, "eta", s, o);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  ASSERT_GE(r.branch.points.size(), 10u);
  double worst_a = 0, worst_phi = 0, worst_m = 0;
  for (std::size_t i = 0; i < r.branch.points.size(); ++i) {
    const CyclePoint& pt = r.branch.points[i];
    const PeriodicOrbit& o1 = r.branch.orbits[i];
    const double eta = pt.param;
    EXPECT_NEAR(pt.period, 2 * kPi / eta, 1e-12);
    const LinearResponse exact = linear_response(1, 1, 0.1, 1, eta);
    worst_a = std::max(worst_a, std::abs(cycle_amplitude(pt) - exact.amplitude) / exact.amplitude);
    // x(0) = A cos(phi), v(0) = A eta sin(phi): the phase from the start of the orbit (t = 0).
    EXPECT_NEAR(o1.nodes(2, 0), 0.0, 1e-15);  // t(0) = 0, to Newton's tolerance
    const double phi = std::atan2(o1.nodes(1, 0) / eta, o1.nodes(0, 0));
    worst_phi = std::max(worst_phi, std::abs(phi - exact.phase));
    // No trivial multiplier: the two of exp(lambda T), lambda = -c/2 +- i sqrt(k - c^2/4).
    ASSERT_EQ(pt.multipliers.size(), 2u);
    EXPECT_EQ(pt.trivial, -1);
    const std::complex<double> lambda(-0.05, std::sqrt(1 - 0.0025));
    const std::complex<double> m1 = std::exp(lambda * pt.period);
    for (const auto& m : pt.multipliers)
      worst_m = std::max(worst_m, std::min(std::abs(m - m1), std::abs(m - std::conj(m1))));
    EXPECT_TRUE(pt.stable);
  }
  // docs/periodic.md "Forced responses": amplitude and phase to 1e-9 along the sweep.
  EXPECT_LT(worst_a, 1e-9);
  EXPECT_LT(worst_phi, 1e-9);
  EXPECT_LT(worst_m, 1e-9);
  // Through the resonance: the amplitude peaks at eta = sqrt(k/m - c^2/(2 m^2)).
  double best = 0, at = 0;
  for (const CyclePoint& pt : r.branch.points)
    if (cycle_amplitude(pt) > best) best = cycle_amplitude(pt), at = pt.param;
  EXPECT_NEAR(at, std::sqrt(1 - 0.005), 0.05);
}

// Den Hartog's exact amplitude of the non-stop response (configs/models/den_hartog.toml's comment;
// Den Hartog, Trans. ASME 53 (1931) APM-53-9): X / (P / k) = sqrt(1 / (1 - r^2)^2 - (F / P)^2 U^2),
// U = sin(pi / r) / (r (1 + cos(pi / r))), r = eta / omega_n.
double den_hartog_amplitude(double m, double k, double f, double p, double eta) {
  const double r = eta / std::sqrt(k / m);
  const double u = std::sin(kPi / r) / (r * (1 + std::cos(kPi / r)));
  return p / k * std::sqrt(1 / ((1 - r * r) * (1 - r * r)) - (f / p) * (f / p) * u * u);
}

TEST(ForcedCycles, DenHartogsCoulombOscillatorHasHisExactNonStopAmplitude) {
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  const Parameters p = m.defaults();  // m = k = 1, F = 0.3, P = 1, eta = 0.6
  // The simulation (in contact modes: the friction sticks if the spring and the force allow) settles
  // on the non-stop response: two reversals per period, no stick.
  IntegrateOptions io;
  io.rtol = 1e-11;
  AttractorOptions ao;
  ao.cycle_tol = 1e-8;
  const SimulationResult sim = simulate(p, Eigen::Vector3d(0, 0, 0), 0.0, 3000.0, io, ao);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle) << sim.message;
  EXPECT_EQ(sim.cycle.multiplicity, 1);
  EXPECT_EQ(sim.cycle.switchings, 2);
  EXPECT_NEAR(sim.cycle.amplitude, den_hartog_amplitude(1, 1, 0.3, 1, 0.6), 1e-7);
  // The frequency response from 0.6 to 0.85 (each reversal a segment end with its saltation).
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.param_end = 0.85;
  o.continuation.max_step = 0.1;
  const CycleRun r = cycles_from_simulation(p, "eta", s, o);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  ASSERT_GE(r.branch.points.size(), 5u);
  double worst = 0;
  for (const CyclePoint& pt : r.branch.points) {
    const double exact = den_hartog_amplitude(1, 1, 0.3, 1, pt.param);
    worst = std::max(worst, std::abs(cycle_amplitude(pt) - exact) / exact);
    EXPECT_EQ(pt.crossings, 2);
    EXPECT_TRUE(pt.stable);
  }
  EXPECT_LT(worst, 1e-9);  // measured: 1.2e-14 at eta = 0.6
}

// Den Hartog's oscillator with a static level Fs = 0.4 above the kinetic F = 0.3: the shipped
// file with the parameter Fs and static_bound = "Fs".
Model den_hartog_with_static_level() {
  std::ifstream in(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string bound = "static_bound = \"F\"", param = "P = {value = 1.0";
  const auto b = t.find(bound), q = t.find(param);
  EXPECT_NE(b, std::string::npos);
  EXPECT_NE(q, std::string::npos);
  t.replace(b, bound.size(), "static_bound = \"Fs\"");
  t.insert(t.find(param), "Fs = {value = 0.4, min = 0.0, min_open = true, description = \"static level\"}\n");
  return models::model_from_string(t, "den_hartog with Fs");
}

// That oscillator's numbers (m = k = 1, P = 1 by default): r = eta, the kinetic level F, the
// static level Fs, U = tan(pi / (2 r)) / r, and the crossing-sliding point in P (the next test):
// P* = (1 - r^2) sqrt(Fs^2 / r^4 + F^2 U^2) = 0.7347192.
constexpr double kEta = 0.6, kKinetic = 0.3, kStatic = 0.4;
double den_hartog_u() { return std::tan(kPi / (2 * kEta)) / kEta; }
double den_hartog_p_star() {
  const double r = kEta, u = den_hartog_u();
  return (1 - r * r) * std::sqrt(kStatic * kStatic / (r * r * r * r) + kKinetic * kKinetic * u * u);
}

// Its branch in P from the response a simulation from rest at P = p0 reaches, to P = end.
CycleRun den_hartog_branch_in_p(double p0, double end) {
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.param_end = end;
  o.continuation.max_step = 0.1;
  return cycles_from_simulation(den_hartog_with_static_level().defaults().with("P", p0), "P", s, o);
}

// Does the mass stick in the last 20 forcing periods of a simulation from the state w0 at its
// time w0(2)?
bool sticks_in_steady_state(const Parameters& p, const Eigen::Vector3d& w0, double period) {
  IntegrateOptions io;
  io.rtol = 1e-11;
  const SimulationResult sim = simulate(p, w0, w0(2), w0(2) + 3000.0, io, AttractorOptions{});
  for (const ModeTransition& m : sim.integration.transitions)
    if (m.to == ContactMode::stick && m.t > sim.integration.t - 20 * period) return true;
  return false;
}

TEST(ForcedCycles, DenHartogsResponseSticksAtItsReversalsBelowTheClosedFormForcing) {
  // The non-stop response (two reversals per period) of x'' + x + F sgn(x') = P cos(eta t)
  // (m = k = 1) has Den Hartog's amplitude X(P) whatever the static level. Over the half period
  // from the reversal at x = -X (time t0) the solution gives P cos(eta t0) = -(1 - r^2) X, so the
  // force that would hold the mass there is |k x - P cos(eta t0)| = r^2 X (docs/periodic.md,
  // "Crossing-sliding"): it stops at its reversals once r^2 X(P) < Fs, the crossing-sliding point
  //   P* = (1 - r^2) sqrt(Fs^2 / r^4 + F^2 U^2),  U = tan(pi / (2 r)) / r.
  const double r = kEta, f = kKinetic, fs = kStatic, u = den_hartog_u(), p_star = den_hartog_p_star();
  const Parameters p = den_hartog_with_static_level().defaults();  // P = 1, eta = 0.6
  const CycleRun run = den_hartog_branch_in_p(1.0, 0.72);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  ASSERT_FALSE(run.branch.special.empty());
  const CycleSpecialPoint& sp = run.branch.special.front();
  EXPECT_EQ(sp.type, CycleEvent::crossing_sliding);
  EXPECT_TRUE(sp.refined);
  EXPECT_NEAR(sp.point.param, p_star, 1e-10 * p_star);  // measured: 6e-14 relative (ntst 100-400)
  EXPECT_NEAR(sp.point.reversal_margin, 0.0, 1e-10);
  for (const CyclePoint& pt : run.branch.points) {
    if (!pt.segments.empty()) continue;  // the stick-slip responses past it (the next test)
    EXPECT_GE(pt.param, p_star * (1 - 1e-10));  // no slipping one past it: there the mass sticks
    const double exact = den_hartog_amplitude(1, 1, f, pt.param, r);
    EXPECT_NEAR(cycle_amplitude(pt), exact, 1e-8 * exact) << "P = " << pt.param;
    // The reversal test is (r^2 X - Fs) / Fs.
    EXPECT_NEAR(pt.reversal_margin, (r * r * exact - fs) / fs, 1e-8) << "P = " << pt.param;
  }
  // The simulation in contact modes (no collocation) agrees: started on the non-stop response at
  // its reversal (x = -X, v = 0, sin(r t0) = F U (1 - r^2) / P, cos(r t0) = -(1 - r^2) X / P),
  // a little above P* it never stops, a little below it sticks there.
  const double period = 2 * kPi / r;
  for (const double scale : {1.002, 0.998}) {
    const double pp = scale * p_star, x = den_hartog_amplitude(1, 1, f, pp, r);
    const double t0 = std::atan2(f * u * (1 - r * r) / pp, -(1 - r * r) * x / pp) / r;
    EXPECT_EQ(sticks_in_steady_state(p.with("P", pp), Eigen::Vector3d(-x, 0, t0), period), scale < 1)
        << "P = " << pp;
  }
}

// The simulated steady response (contact modes, event-located) at p from rest: its cycle.
CycleMeasures simulated_response(const Parameters& p) {
  IntegrateOptions io;
  io.rtol = 1e-12;
  AttractorOptions ao;
  ao.cycle_tol = 1e-9;
  const SimulationResult sim = simulate(p, Eigen::Vector3d(0, 0, 0), 0.0, 6000.0, io, ao);
  EXPECT_EQ(sim.attractor, AttractorKind::cycle) << sim.message;
  return sim.cycle;
}

TEST(ForcedCycles, BelowTheCrossingSlidingPointTheResponseStopsAtOneReversalAsTheSimulation) {
  // The branch of the previous test on past P*: a stop is born at one reversal (the orbit's
  // symmetry x -> -x is broken: the simulation reaches the same response), segments slip+,
  // stick, slip-, and the hybrid collocation follows it with the period fixed at 2 pi / eta.
  const double r = kEta, p_star = den_hartog_p_star();
  const Parameters p = den_hartog_with_static_level().defaults();
  const CycleRun run = den_hartog_branch_in_p(1.0, 0.7);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  EXPECT_NEAR(run.branch.points.back().param, 0.7, 1e-12);
  int stops = 0;
  for (const CyclePoint& pt : run.branch.points) {
    EXPECT_NEAR(pt.period, 2 * kPi / r, 1e-12);
    if (pt.param > p_star) continue;
    ++stops;
    ASSERT_EQ(pt.segments.size(), 3u) << "P = " << pt.param;
    EXPECT_EQ(pt.segments[1].modes[0], ContactMode::stick);
    EXPECT_TRUE(pt.stable) << "P = " << pt.param;
    EXPECT_EQ(pt.trivial, -1);  // a forced response: no trivial multiplier
    EXPECT_GE(pt.zero_multipliers, 1);
  }
  EXPECT_GE(stops, 3);
  // At the end: the extremes of x against the simulation's.
  const CycleMeasures c = simulated_response(p.with("P", 0.7));
  const CyclePoint& end = run.branch.points.back();
  EXPECT_NEAR(end.max(0), c.x_max(), 1e-8);
  EXPECT_NEAR(end.min(0), c.x_min(), 1e-8);
}

TEST(ForcedCycles, TheTwoStopResponseLosesItsStopsAtTheClosedFormPointAndSlipsOnAsDenHartogs) {
  // From the simulated response at P = 0.6 (a stop at each reversal, symmetric) upwards: the stops
  // shrink and vanish together at P* (located from the sticking side as the vanishing of a stop,
  // crossing_sliding), and the branch goes on as the non-stop response with Den Hartog's
  // amplitude up to P = 1.
  const double r = kEta, f = kKinetic, p_star = den_hartog_p_star();
  const Parameters p = den_hartog_with_static_level().defaults().with("P", 0.6);
  const CycleRun run = den_hartog_branch_in_p(0.6, 1.0);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const auto sp = std::find_if(run.branch.special.begin(), run.branch.special.end(),
                               [](const CycleSpecialPoint& q) { return q.type == CycleEvent::crossing_sliding; });
  ASSERT_NE(sp, run.branch.special.end());
  EXPECT_NEAR(sp->point.param, p_star, 1e-10 * p_star);  // measured: 1e-13
  const CyclePoint& first = run.branch.points.front();
  ASSERT_EQ(first.segments.size(), 4u);
  EXPECT_TRUE(first.stable);
  const CycleMeasures c = simulated_response(p);
  EXPECT_NEAR(first.max(0), c.x_max(), 1e-8);
  EXPECT_NEAR(first.min(0), c.x_min(), 1e-8);
  // Two stops of one duration (the response's symmetry x -> -x half a period later).
  std::vector<double> stops;
  for (const CycleSegment& g : first.segments)
    if (g.modes[0] == ContactMode::stick) stops.push_back(g.duration);
  ASSERT_EQ(stops.size(), 2u);
  EXPECT_NEAR(stops[0], stops[1], 1e-11);
  int slipping = 0;
  for (const CyclePoint& pt : run.branch.points) {
    if (!pt.segments.empty()) continue;
    ++slipping;
    EXPECT_GT(pt.param, p_star * (1 - 1e-10));
    const double exact = den_hartog_amplitude(1, 1, f, pt.param, r);
    EXPECT_NEAR(cycle_amplitude(pt), exact, 1e-8 * exact) << "P = " << pt.param;
  }
  EXPECT_GE(slipping, 5);
}

TEST(ForcedCycles, TheSymmetricTwoStopResponsesHaveABranchPointWhereTheAsymmetricOnesTurn) {
  // Up from P = 0.6 the symmetric two-stop responses lose their stability where the asymmetric
  // two-stop responses (the next test's branch down from P = 1, between the mirror images of the
  // one-stop response) cross them: there those turn (a fold in P) and a multiplier of the
  // symmetric ones passes +1 without a fold, a branch point. Two computations of one point: a
  // branch point on one branch, a fold on the other. The hybrid system is singular at a branch
  // point, so the locator's trials next to it do not converge: the point is the best trial of a
  // bracket (unrefined; 3.4e-5 off at the CLI's default steps, 3e-8 at these).
  const CycleRun up = den_hartog_branch_in_p(0.6, 1.0);
  const CycleRun down = den_hartog_branch_in_p(1.0, 0.3);
  std::vector<const CycleSpecialPoint*> bp, folds;
  for (const CycleSpecialPoint& q : up.branch.special)
    if (q.type == CycleEvent::branch_point) bp.push_back(&q);
  for (const CycleSpecialPoint& q : down.branch.special)
    if (q.type == CycleEvent::fold) folds.push_back(&q);
  ASSERT_EQ(bp.size(), 1u);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(bp[0]->point.param, folds[0]->point.param, 1e-4);
  EXPECT_NEAR(bp[0]->point.period, folds[0]->point.period, 1e-12);
  // Stable below it, unstable above (up to P*, where the stops vanish; the located point there
  // has the multipliers of the non-stop responses beyond it, its new sequence).
  for (const CyclePoint& pt : up.branch.points) {
    const bool stops_vanished = std::any_of(pt.segments.begin(), pt.segments.end(), [&](const CycleSegment& g) {
      return g.duration <= vanished_fraction * pt.period;
    });
    if (pt.segments.empty() || stops_vanished) continue;
    if (pt.param < bp[0]->point.param - 1e-6) {
      EXPECT_TRUE(pt.stable) << "P = " << pt.param;
    } else if (pt.param > bp[0]->point.param + 1e-6) {
      EXPECT_FALSE(pt.stable) << "P = " << pt.param;
    }
  }
}

TEST(ForcedCycles, TheBranchDownToItsMirrorImageEndsWhereItWouldRetraceItself) {
  // Down from P = 1 without an end in reach: non-stop to P*, the one-stop response to where a
  // stop is born at its other reversal too (crossing-sliding at P = 0.68900917), the two-stop
  // responses that join it to its mirror image (a stop at the other reversal; a fold between),
  // and that mirror image back up to P*, where its stop vanishes: past it the non-stop responses
  // it came down: the branch ends there, closed.
  const double r = kEta, p_star = den_hartog_p_star();
  const Parameters p = den_hartog_with_static_level().defaults();
  const CycleRun run = den_hartog_branch_in_p(1.0, 0.3);
  ASSERT_EQ(run.branch.status, CycleStatus::closed) << run.branch.message;
  std::vector<double> at;
  for (const CycleSpecialPoint& sp : run.branch.special)
    if (sp.type == CycleEvent::crossing_sliding) at.push_back(sp.point.param);
  ASSERT_EQ(at.size(), 4u);
  EXPECT_NEAR(at[0], p_star, 1e-10 * p_star);
  EXPECT_NEAR(at[1], at[2], 1e-10);  // the mirror images, the same P
  EXPECT_NEAR(at[1], 0.68900917, 1e-7);
  EXPECT_NEAR(at[3], p_star, 1e-10 * p_star);
  EXPECT_NEAR(run.branch.points.back().param, p_star, 1e-10 * p_star);
  // Each stop of the one-stop response is at one reversal: the simulation at P = 0.7 stops once
  // per period (two mode changes into stick in two periods).
  IntegrateOptions io;
  io.rtol = 1e-11;
  const SimulationResult sim = simulate(p.with("P", 0.7), Eigen::Vector3d(0, 0, 0), 0.0, 3000.0, io, AttractorOptions{});
  int sticks = 0;
  for (const ModeTransition& m : sim.integration.transitions)
    if (m.to == ContactMode::stick && m.t > sim.integration.t - 2 * (2 * kPi / r)) ++sticks;
  EXPECT_EQ(sticks, 2);
}

TEST(ForcedCycles, WithStaticEqualToKineticTheStopsStartAtTheClosedFormFriction) {
  // The shipped file (static level = kinetic = F) along F: the non-stop response stops at its
  // reversals once r^2 X(F) < F, at F* = P / ((1 - r^2) sqrt(1 / r^4 + U^2)) = 0.5315125 (the
  // relation above with Fs = F). There the net force after a reversal, r^2 X - F, is 0: the mass
  // leaves it tangentially, which the smooth collocation resolves less well (it stops 3e-3 early);
  // the simulation just past that reaches the non-stop response, continued as a hybrid orbit with
  // its reversals as events, which locates F*; from there the response stops at both reversals.
  const double r = 0.6;
  const double u = std::tan(kPi / (2 * r)) / r;
  const double f_star = 1 / ((1 - r * r) * std::sqrt(1 / (r * r * r * r) + u * u));
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.param_end = 0.7;
  const CycleRun run = cycles_from_simulation(m.defaults(), "F", s, o);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  ASSERT_EQ(run.branch.special.size(), 1u);
  EXPECT_EQ(run.branch.special[0].type, CycleEvent::crossing_sliding);
  EXPECT_NEAR(run.branch.special[0].point.param, f_star, 1e-10 * f_star);  // measured: 7e-14
  for (const CyclePoint& pt : run.branch.points) {
    const bool stops = std::any_of(pt.segments.begin(), pt.segments.end(), [](const CycleSegment& g) {
      return g.modes[0] == ContactMode::stick;
    });
    if (stops) {
      EXPECT_GT(pt.param, f_star * (1 - 1e-10));
    } else {
      EXPECT_LT(pt.param, f_star * (1 + 1e-10));
    }
  }
  // At F = 0.7: two stops per period, the simulation's extremes.
  const CyclePoint& end = run.branch.points.back();
  EXPECT_EQ(end.segments.size(), 4u);
  const CycleMeasures c = simulated_response(m.defaults().with("F", 0.7));
  EXPECT_NEAR(end.max(0), c.x_max(), 1e-8);  // measured: 4e-13
  EXPECT_NEAR(end.min(0), c.x_min(), 1e-8);
}

// The shipped file (static level = kinetic = F, m = k = P = 1) at the low forcing frequency eta =
// 0.2, where a stop can hold through the forcing's peak: its branch in F from the response a
// simulation from rest reaches at F = 0.3, to `end`.
CycleRun den_hartog_low_frequency_branch(double end) {
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.param_end = end;
  return cycles_from_simulation(m.defaults().with("eta", 0.2).with("F", 0.3), "F", s, o);
}

// The stops of the last forcing period of a simulation from rest at eta = 0.2 and friction F.
int den_hartog_low_frequency_stops(double f) {
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  IntegrateOptions io;
  io.rtol = 1e-11;
  const double t_end = 3000, period = 2 * kPi / 0.2;
  const SimulationResult sim = simulate(m.defaults().with("eta", 0.2).with("F", f), Eigen::Vector3d(0, 0, 0), 0.0,
                                        t_end, io, AttractorOptions{});
  int stops = 0;
  for (const ModeTransition& t : sim.integration.transitions)
    if (t.to == ContactMode::stick && t.t > sim.integration.t - 1.5 * period && t.t <= sim.integration.t - 0.5 * period)
      ++stops;  // one period away from the run's end (where it may stop on a transition)
  return stops;
}

// The one special point of a branch that reached its end, of type `type` and refined.
std::optional<CycleSpecialPoint> the_special_point(const CycleRun& run, CycleEvent type) {
  EXPECT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  EXPECT_EQ(run.branch.special.size(), 1u);
  if (run.branch.special.size() != 1) return std::nullopt;
  EXPECT_EQ(run.branch.special[0].type, type);
  EXPECT_TRUE(run.branch.special[0].refined);
  return run.branch.special[0];
}

TEST(ForcedSimulation, AStuckBlockIsNeverHeldBeyondItsBoundInsideALongStep) {
  // Stuck at x0, the mass needs the force P cos(eta t) - k x0 to stay; a stop through the
  // forcing's peak where that exceeds F must break away there, even when the integrator's step
  // (long: nothing moves while stuck) spans the peak with the force inside the bound at both of
  // its ends. Every stuck sample of a run at eta = 0.2, F = 0.4262 within the bound.
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  const double f = 0.4262, eta = 0.2;
  IntegrateOptions io;
  io.rtol = 1e-11;
  io.output = OutputMode::uniform;
  io.output_step = 0.01;
  const SimulationResult sim = simulate(m.defaults().with("eta", eta).with("F", f), Eigen::Vector3d(0, 0, 0), 0.0,
                                        1000.0, io, AttractorOptions{});
  const SampleTable& s = sim.integration.samples;
  ASSERT_EQ(s.contacts, 1);
  double worst = 0;
  int stuck = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.modes[i] != ContactMode::stick) continue;
    ++stuck;
    const double x = s.w[i * std::size_t(s.dim)];
    worst = std::max(worst, std::abs(std::cos(eta * s.t[i]) - x) - f);
  }
  EXPECT_GT(stuck, 1000);
  EXPECT_LT(worst, 1e-9 * f);  // before: 4.2e-4 (held through the peak at x0 = 0.5734)
}

TEST(ForcedCycles, AStopSplitsWhereItsHoldingForceTouchesTheBoundAtTheForcingsPeak) {
  // Up in F from the response with four stops (stick, slip, a short stop, slip, then the mirror
  // image): the slip between the long stop and the short one shrinks like the square root of
  // the distance to F* and vanishes there; beyond, the two stops are one, through the forcing's
  // peak. An adding-sliding point (a slip excursion born inside a stick phase, read downwards).
  // At F* the excursion has length 0 at the peak of P cos(eta t), where the force that holds
  // the mass at its stop x0 is P - k x0 = F: so x0 = (P - F*) / k, the orbit's largest x.
  const CycleRun run = den_hartog_low_frequency_branch(0.5);
  const auto sp = the_special_point(run, CycleEvent::adding_sliding);
  ASSERT_TRUE(sp);
  const double f_star = sp->point.param;
  EXPECT_NEAR(f_star, 0.4267440146, 1e-9);  // measured: 0.42674401464 (ntst 200)
  EXPECT_NEAR(sp->point.max(0), 1.0 - f_star, 1e-10);  // measured: 2.3e-12
  // Four stops a period below, two above, in the simulation (contact modes, every breakaway
  // found inside its step): 0.12 s of slip at F* (1 - 1e-4).
  EXPECT_EQ(den_hartog_low_frequency_stops(f_star * (1 - 1e-4)), 4);
  EXPECT_EQ(den_hartog_low_frequency_stops(f_star * (1 + 1e-4)), 2);
  for (const CyclePoint& pt : run.branch.points) {
    if (pt.param < f_star * (1 - 1e-12)) {
      EXPECT_EQ(pt.segments.size(), 8u) << "F = " << pt.param;
    } else if (pt.param > f_star * (1 + 1e-12)) {
      EXPECT_EQ(pt.segments.size(), 4u) << "F = " << pt.param;
    }
    EXPECT_TRUE(pt.stable) << "F = " << pt.param;
  }
}

TEST(ForcedCycles, AStopBornAtAGrazeWithStaticEqualToKineticIsNoFold) {
  // Down in F from the same response: the short stop (between two slips one way) shrinks like the
  // square root of the distance and vanishes at a grazing-sliding point F_g; the algebraic system
  // of the stop's side turns there (its duration goes on through 0), which is the change, not a
  // fold of the responses: the branch goes on down with two stops a period.
  const CycleRun run = den_hartog_low_frequency_branch(0.2);
  const auto sp = the_special_point(run, CycleEvent::grazing_sliding);
  ASSERT_TRUE(sp);
  const double f_g = sp->point.param;
  EXPECT_NEAR(f_g, 0.29798044882, 1e-9);  // measured: 0.297980448819
  // The simulation: four stops a period above, two below (1e-4 above F_g a stop lasts 0.016 s of
  // the 31 s period, inside one step: the slip's v_r dips to 0 there, found inside the step).
  EXPECT_EQ(den_hartog_low_frequency_stops(f_g * (1 + 1e-4)), 4);
  EXPECT_EQ(den_hartog_low_frequency_stops(f_g * (1 - 1e-4)), 2);
  // The short stop at the start (F = 0.3) lasts as long as the simulation's: 0.1351 s.
  const Model m = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/den_hartog.toml");
  IntegrateOptions io;
  io.rtol = 1e-12;
  const SimulationResult sim = simulate(m.defaults().with("eta", 0.2).with("F", 0.3), Eigen::Vector3d(0, 0, 0), 0.0,
                                        3000.0, io, AttractorOptions{});
  const auto& tr = sim.integration.transitions;
  double shortest = 1e9;
  for (std::size_t i = 0; i + 1 < tr.size(); ++i)
    if (tr[i].to == ContactMode::stick && tr[i].t > sim.integration.t - 2 * kPi / 0.2)
      shortest = std::min(shortest, tr[i + 1].t - tr[i].t);
  double branch_shortest = 1e9;
  for (const CycleSegment& g : run.branch.points.front().segments)
    if (g.modes[0] == ContactMode::stick) branch_shortest = std::min(branch_shortest, g.duration);
  EXPECT_NEAR(branch_shortest, shortest, 1e-9);  // measured: 3e-12 (0.13509290839 s)
  EXPECT_NEAR(run.branch.points.back().param, 0.2, 1e-12);
  EXPECT_EQ(run.branch.points.back().segments.size(), 4u);
}

TEST(ForcedCycles, TheBuiltInHarmonicForcingOnAFixedGroundIsDenHartogsOscillator) {
  // belt with friction=coulomb and forcing=harmonic at vb = 0: a constant kinetic level Fc = Fs
  // (vs = 0), no viscous term, m = k = 1 as the file's.
  const Model m = make_model("belt", {{"friction", "coulomb"}, {"forcing", "harmonic"}});
  ASSERT_TRUE(m.info().forced());
  const Parameters p = m.defaults()
                           .with("k", 1.0)
                           .with("vb", 0.0)
                           .with("sigma2", 0.0)
                           .with("Fc", 0.3)
                           .with("Fs", 0.3)
                           .with("vs", 0.0)
                           .with("F0", 1.0)
                           .with("eta", 0.6);
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  s.t_end = 3000;
  CycleOptions o;
  o.param_end = 0.7;
  o.continuation.max_step = 0.1;
  const CycleRun r = cycles_from_simulation(p, "eta", s, o);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  for (const CyclePoint& pt : r.branch.points) {
    const double exact = den_hartog_amplitude(1, 1, 0.3, 1, pt.param);
    EXPECT_NEAR(cycle_amplitude(pt), exact, 1e-9 * exact) << "eta = " << pt.param;
  }
}

TEST(ForcedCycles, TheBuiltInForcedLuGreBeltIsTheShippedModelFile) {
  // The same oscillator two ways: belt with forcing=harmonic and configs/models/
  // forced_belt_lugre.toml (vb = 0.1, F0 = 0.02, eta = 10): the same periodic response.
  const Model file = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/forced_belt_lugre.toml");
  const Model builtin = make_model("belt", {{"forcing", "harmonic"}});
  const Parameters pb = builtin.defaults().with("vb", 0.1).with("F0", 0.02).with("eta", 10.0);
  SimulationStart s;
  s.t_end = 200;
  CycleOptions o;
  o.param_end = 10.5;
  s.initial = file.impl().initial_state(file.defaults());
  const CycleRun a = cycles_from_simulation(file.defaults(), "eta", s, o);
  const CycleRun b = cycles_from_simulation(pb, "eta", s, o);
  ASSERT_EQ(a.branch.status, CycleStatus::reached_end) << a.branch.message;
  ASSERT_EQ(b.branch.status, CycleStatus::reached_end) << b.branch.message;
  const CyclePoint &fa = a.branch.points.front(), &fb = b.branch.points.front();
  EXPECT_EQ(fa.param, 10.0);
  EXPECT_NEAR(cycle_amplitude(fa), cycle_amplitude(fb), 1e-10 * cycle_amplitude(fb));
  EXPECT_NEAR(a.branch.points.back().max(0), b.branch.points.back().max(0), 1e-12);
  EXPECT_TRUE(fb.stable);
  // Near resonance with damping ratio 0.02: amplitude about F0 / (sigma2 eta) = 5e-3 m.
  EXPECT_NEAR(cycle_amplitude(fb), 0.02 / (0.4 * 10.0), 2e-4);
}

// Hill's determinant of the damped Mathieu equation x'' + c x' + (delta + eps cos t) x = 0 over
// the 4 pi-periodic functions x = sum_k a_k cos((k + 1/2) t) + b_k sin((k + 1/2) t), k < K: zero
// where such a solution exists, the period-doubling boundary of the first tongue (Nayfeh & Mook,
// Sec. 5.2.3; the damping couples each cosine with its sine).
double hill_determinant(double delta, double eps, double c, int K = 30) {
  const int n = 2 * K;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < K; ++k) {
    const double w = k + 0.5;
    const int a = k, b = K + k;
    h(a, a) += delta - w * w;
    h(a, b) += c * w;
    h(b, b) += delta - w * w;
    h(b, a) -= c * w;
    // eps cos t cos(w t) = eps/2 [cos((w+1) t) + cos((w-1) t)], the same for sin; w - 1 = -1/2
    // folds back onto 1/2 with sin(-t/2) = -sin(t/2).
    for (const double wp : {w + 1, w - 1}) {
      const int j = static_cast<int>(std::lround(std::abs(wp) - 0.5));
      if (j >= K) continue;
      h(j, a) += eps / 2;
      h(K + j, b) += (wp > 0 ? 1.0 : -1.0) * eps / 2;
    }
  }
  return h.determinant();
}
// The zero of f in [lo, hi] by bisection (a sign change there).
template <class F>
double bisect(F&& f, double lo, double hi) {
  const double flo = f(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < 0) == (flo < 0))
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}
// The delta in [lo, hi] where Hill's determinant vanishes.
double hill_boundary(double eps, double c, double lo, double hi) {
  return bisect([&](double d) { return hill_determinant(d, eps, c); }, lo, hi);
}

Model mathieu() {
  return models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/damped_mathieu.toml");
}

TEST(ForcedCycles, TheMathieuTongueIsEnteredAndLeftByPeriodDoublingsAtHillsBoundaries) {
  const Parameters p = mathieu().defaults().with("delta", 0.0);  // eps = 0.3, c = 0.05
  SimulationStart s;
  s.initial = Eigen::Vector3d(0, 0, 0);
  CycleOptions o;
  o.param_end = 0.6;
  const CycleRun r = cycles_from_simulation(p, "delta", s, o);
  ASSERT_EQ(r.branch.status, CycleStatus::reached_end) << r.branch.message;
  std::vector<double> pd;
  for (const CycleSpecialPoint& sp : r.branch.special)
    if (sp.type == CycleEvent::period_doubling) pd.push_back(sp.point.param);
  ASSERT_EQ(pd.size(), 2u);
  // Hill's boundaries near the undamped 1/4 -+ eps/2 - eps^2/8 = 0.089, 0.389.
  const double lo = hill_boundary(0.3, 0.05, 0.05, 0.15), hi = hill_boundary(0.3, 0.05, 0.33, 0.45);
  EXPECT_NEAR(pd[0], lo, 1e-10 * lo);  // measured: 4e-15 relative
  EXPECT_NEAR(pd[1], hi, 1e-10 * hi);  // measured: 2e-14
  // Inside the tongue the response x = 0 is unstable, with a multiplier below -1.
  for (const CyclePoint& pt : r.branch.points)
    if (pt.param > lo + 1e-3 && pt.param < hi - 1e-3) {
      EXPECT_FALSE(pt.stable);
      EXPECT_LT(std::min(pt.multipliers.front().real(), pt.multipliers.back().real()), -1.0);
    }
}

TEST(ForcedCycleCurve, ThePeriodDoublingCurveIsTheMathieuTonguesBoundary) {
  // From the period doubling at (delta, eps) = (0.0917, 0.3) along the tongue's left boundary,
  // against Hill's determinant at the marked eps.
  CycleCurveOptions o;
  o.type = CycleCurveType::period_doubling;
  o.x_min = -0.2;
  o.x_max = 0.3;
  o.y_min = 0.15;
  o.y_max = 0.5;
  o.y_marks = {0.2, 0.3, 0.45};
  const CycleCurve c = cycle_curve(mathieu().defaults(), "delta", "eps", 0.09, 0.3, o);
  ASSERT_GE(c.points.size(), 5u);
  int marked = 0;
  for (const CycleCurvePoint& pt : c.points)
    for (double y : o.y_marks)
      if (pt.y == y) {
        ++marked;
        // Bracketed about the undamped boundary 1/4 - eps/2 - eps^2/8.
        const double hill = hill_boundary(y, 0.05, 0.25 - 0.5 * y - 0.08, 0.25 - 0.5 * y + 0.04);
        EXPECT_NEAR(pt.x, hill, 1e-9) << "eps = " << y;
        EXPECT_NEAR(pt.amplitude, 0.0, 1e-12);  // the response x = 0
      }
  EXPECT_EQ(marked, 3);
}

// Hill's determinant of the undamped Mathieu equation over the solutions x = exp(i nu t) sum_n
// c_n exp(i n t), |n| <= N, of Floquet exponent nu (multipliers exp(+-2 pi i nu)): (delta - (nu +
// n)^2) c_n + eps/2 (c_(n-1) + c_(n+1)) = 0, a real symmetric determinant.
double hill_exponent_determinant(double delta, double eps, double nu, int N = 40) {
  const int n = 2 * N + 1;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    const double w = nu + (k - N);
    h(k, k) = delta - w * w;
    if (k + 1 < n) h(k, k + 1) = h(k + 1, k) = eps / 2;
  }
  return h.determinant();
}
double hill_exponent_delta(double eps, double nu, double lo, double hi) {
  return bisect([&](double d) { return hill_exponent_determinant(d, eps, nu); }, lo, hi);
}

TEST(ForcedCycleCurve, TheTorusCurveOfTheMathieuResponseIsZeroDampingWithItsStrongResonances) {
  // Outside the tongues the response x = 0 has a complex pair of multipliers, |m|^2 = det M =
  // exp(-c T) (Liouville): they cross the unit circle exactly at c = 0, for every delta, a torus
  // (Neimark-Sacker) curve c = 0 (in the tongue the real pair has m1 m2 = 1 there too, a neutral
  // saddle: the same test function, the curve goes on). Along it the pair's angle 2 pi nu passes
  // 2 pi / 3 and 2 pi / 4: the 1:3 and 1:4 resonances, where the undamped equation has a solution
  // of Floquet exponent nu = 2/3 and 3/4 (Hill's determinant above).
  CycleCurveOptions o;
  o.type = CycleCurveType::torus;
  o.x_min = -0.1;
  o.x_max = 0.1;
  o.y_min = 0.3;
  o.y_max = 0.7;
  const CycleCurve c = cycle_curve(mathieu().defaults().with("delta", 0.5), "c", "delta", 0.0, 0.5, o);
  ASSERT_GE(c.points.size(), 20u);
  for (const CycleCurvePoint& pt : c.points) EXPECT_NEAR(pt.x, 0.0, 1e-9) << "delta = " << pt.y;
  EXPECT_LE(c.points.front().y, 0.3 + 1e-12);
  EXPECT_GE(c.points.back().y, 0.7 - 1e-12);
  const double third = hill_exponent_delta(0.3, 2.0 / 3.0, 0.45, 0.52);  // 0.491177
  const double quarter = hill_exponent_delta(0.3, 0.75, 0.56, 0.62);     // 0.593930
  int found = 0;
  for (const CycleCurveSpecial& sp : c.special) {
    // Located by the Illinois method in y on the pair's angle, each iterate a point of the curve
    // (cycle_curve.cpp; measured: 3.4e-12 and 1.7e-11; the chord between two curve points, as
    // before, gave 6.6e-8 and 1.1e-5).
    if (sp.type == "resonance_1_3") {
      EXPECT_NEAR(sp.y, third, 1e-9);
      ++found;
    }
    if (sp.type == "resonance_1_4") {
      EXPECT_NEAR(sp.y, quarter, 1e-9);
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
}

TEST(ForcedCycles, AForcedModelHasNoHopfStart) {
  const Parameters p = linear_model().defaults();
  CycleOptions o;
  o.param_end = 1.0;
  expect_input_error([&] { cycles(p, "eta", 0.9, o); }, {"--from-hopf", "is forced", "--from-simulation"});
}

}  // namespace
}  // namespace stickslip
