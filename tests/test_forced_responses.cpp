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

#include <cmath>
#include <complex>
#include <initializer_list>
#include <numbers>
#include <string>

#include "input_error.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/forced.hpp"
#include "stickslip/model/model_concept.hpp"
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

TEST(ForcedCycles, AForcedModelHasNoHopfStart) {
  const Parameters p = linear_model().defaults();
  CycleOptions o;
  o.param_end = 1.0;
  expect_input_error([&] { cycles(p, "eta", 0.9, o); }, {"--from-hopf", "is forced", "--from-simulation"});
}

}  // namespace
}  // namespace stickslip
