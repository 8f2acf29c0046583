// Coulomb friction that sticks (models/coulomb.hpp) and the integrator's contact modes
// (integrate/contact_modes.hpp), against closed forms derived here.
//
// The block on the belt with a constant kinetic level (v_s = 0), m x'' = F - k x, v_r = v_b - y:
//
// Stick (y = v_b): the required force is F_req = k x (dv_r/dt = -(F - k x)/m = 0); x rises at v_b
// until k x = F_S, where slip starts in the direction sgn(F_req) = +1 (v_r > 0, the block falls
// behind the belt).
//
// Undamped slip (sigma2 = 0): m x'' = F_C - k x, harmonic about x_c = F_C / k with w = sqrt(k/m).
// With xi = x - x_c, xi(0) = xi0 = (F_S - F_C)/k, xi'(0) = v_b: xi = (A/w) sin(w t + phi), y =
// A cos(w t + phi), A = sqrt(xi0^2 w^2 + v_b^2), phi = atan2(w xi0, v_b). Slip ends where y = v_b
// again with y < v_b before: w t + phi = 2 pi - phi, so
//   t_slip = (2 pi - 2 phi) / w,   xi(t_slip) = -(A/w) sin(phi) = -xi0,   x_stick = (2 F_C - F_S)/k
// and the arrival sticks (|F_req| = |2 F_C - F_S| <= F_S for 0 < F_C <= F_S). The stick phase
// takes x from x_stick back to F_S/k at v_b:
//   t_stick = 2 (F_S - F_C) / (k v_b),   T = t_stick + t_slip.
//
// Viscously damped slip (sigma2 > 0, F = F_C + sigma2 v_r): m x'' + sigma2 x' + k x = F_C + sigma2
// v_b, about x_e = (F_C + sigma2 v_b)/k; eta = x - x_e obeys m eta'' + sigma2 eta' + k eta = 0,
// eta(0) = eta0 = (F_S - F_C - sigma2 v_b)/k, eta'(0) = v_b. With a = sigma2/(2m), w_d = sqrt(k/m
// - a^2): eta = e^(-a t) (eta0 cos w_d t + D sin w_d t), D = (v_b + a eta0)/w_d, and
//   y(t) = eta'(t) = e^(-a t) (v_b cos w_d t - E sin w_d t),   E = (w^2 eta0 + a v_b)/w_d.
// Slip ends at the first root t_slip > 0 of y(t) = v_b (found below by a scan for the sign change
// and Boost's TOMS 748, independently of the library), x_stick = x_e + eta(t_slip), and
//   T = t_slip + (F_S/k - x_stick)/v_b.
//
// The period is what simulate measures between returns to the section x = x_e upward (in the
// stick phase here).
#include <gtest/gtest.h>

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "input_error.hpp"
#include "stacked_blocks.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/integrate/lcp.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/model/registry.hpp"

using namespace stickslip;
using testing_input::error_of;

namespace {

Model belt_coulomb() { return make_model("belt", {{"friction", "coulomb"}}); }

Parameters constant_kinetic(double sigma2) {
  return belt_coulomb().defaults().with("vs", 0.0).with("sigma2", sigma2);
}

struct Cycle {
  double t_slip, t_stick, x_stick;
  double period() const { return t_slip + t_stick; }
};

// The undamped cycle (file comment).
Cycle undamped(double m, double k, double fc, double fs, double vb) {
  const double w = std::sqrt(k / m), xi0 = (fs - fc) / k;
  const double phi = std::atan2(w * xi0, vb);
  return {(2 * std::numbers::pi - 2 * phi) / w, 2 * (fs - fc) / (k * vb), (2 * fc - fs) / k};
}

// The viscously damped cycle (file comment): the slip duration is the first root of y(t) = v_b.
Cycle damped(double m, double k, double fc, double fs, double sigma2, double vb) {
  const double w2 = k / m, a = sigma2 / (2 * m), wd = std::sqrt(w2 - a * a);
  const double xe = (fc + sigma2 * vb) / k, eta0 = fs / k - xe;
  const double d = (vb + a * eta0) / wd, e = (w2 * eta0 + a * vb) / wd;
  auto excess = [&](double t) { return std::exp(-a * t) * (vb * std::cos(wd * t) - e * std::sin(wd * t)) - vb; };
  // y - v_b starts at 0 and falls (y'(0) = -(2 a v_b + w^2 eta0) < 0); the root is where it
  // comes back, within one damped period.
  const double period_d = 2 * std::numbers::pi / wd;
  double lo = 1e-6 * period_d, hi = lo;
  EXPECT_LT(excess(lo), 0.0);
  while (excess(hi) < 0) {
    lo = hi;
    hi += 1e-3 * period_d;
  }
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(excess, lo, hi,
                                                   boost::math::tools::eps_tolerance<double>(52), iters);
  const double ts = 0.5 * (r.first + r.second);
  const double eta = std::exp(-a * ts) * (eta0 * std::cos(wd * ts) + d * std::sin(wd * ts));
  const double xs = xe + eta;
  return {ts, (fs / k - xs) / vb, xs};
}

SimulationResult run(const Parameters& p, double rtol, double t_end = 40.0) {
  IntegrateOptions o;
  o.rtol = rtol;
  AttractorOptions a;
  a.cycle_tol = 1e-9;
  return simulate(p, paper_initial_state(p), 0.0, t_end, o, a);
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST(CoulombCycle, UndampedPeriodIsTheClosedForm) {
  const Parameters p = constant_kinetic(0.0);
  const Cycle c = undamped(p["m"], p["k"], p["Fc"], p["Fs"], p["vb"]);
  const SimulationResult tight = run(p, 1e-10);
  ASSERT_EQ(tight.attractor, AttractorKind::cycle) << tight.message;
  EXPECT_LT(rel(tight.cycle.period, c.period()), 1e-10) << tight.cycle.period << " vs " << c.period();
  // The lowest point of the cycle is the bottom of the harmonic slip, x_c - A / w.
  const double w = std::sqrt(p["k"] / p["m"]), xi0 = (p["Fs"] - p["Fc"]) / p["k"];
  const double amplitude = std::hypot(w * xi0, p["vb"]) / w;
  EXPECT_NEAR(tight.cycle.x_min(), p["Fc"] / p["k"] - amplitude, 1e-12);
  EXPECT_NEAR(tight.cycle.stick_fraction, c.t_stick / c.period(), 1e-10);
  EXPECT_EQ(tight.cycle.switchings, 2);  // stick -> slip+, slip+ -> stick
  // At the default tolerance: the default tolerance's accuracy.
  const SimulationResult def = run(p, 1e-8);
  ASSERT_EQ(def.attractor, AttractorKind::cycle) << def.message;
  EXPECT_LT(rel(def.cycle.period, c.period()), 1e-8);
}

TEST(CoulombCycle, DampedPeriodIsTheTranscendentalRoot) {
  for (double sigma2 : {0.5, 2.0, 8.0}) {
    const Parameters p = constant_kinetic(sigma2);
    const Cycle c = damped(p["m"], p["k"], p["Fc"], p["Fs"], sigma2, p["vb"]);
    const SimulationResult tight = run(p, 1e-10);
    ASSERT_EQ(tight.attractor, AttractorKind::cycle) << tight.message;
    EXPECT_LT(rel(tight.cycle.period, c.period()), 1e-10) << "sigma2 " << sigma2;
    // The slip and stick phases one by one (the stick phase's length is (Fs/k - x_stick)/v_b).
    IntegrateOptions o;
    o.rtol = 1e-10;
    const IntegrationResult r = integrate(p, paper_initial_state(p), 0.0, 20.0, o);
    ASSERT_GE(r.transitions.size(), 3u);
    EXPECT_EQ(r.transitions[0].to, ContactMode::slip_positive);
    EXPECT_NEAR(r.transitions[1].t - r.transitions[0].t, c.t_slip, 1e-10 * c.t_slip);
    EXPECT_NEAR(r.transitions[2].t - r.transitions[1].t, c.t_stick, 1e-10 * c.t_stick);
    EXPECT_NEAR(tight.cycle.stick_fraction, c.t_stick / c.period(), 1e-10);
    const SimulationResult def = run(p, 1e-8);
    ASSERT_EQ(def.attractor, AttractorKind::cycle) << def.message;
    EXPECT_LT(rel(def.cycle.period, c.period()), 1e-8) << "sigma2 " << sigma2;
  }
}

TEST(ContactModes, TransitionsAreLoggedAtTheClosedFormTimes) {
  // From the paper's initial state (x0 = 0.01, y0 = v_b: at rest on the belt, F_req = k x0 = 1 N
  // < Fs) the block sticks until k x = Fs, at t1 = (Fs/k - x0)/v_b, slips for t_slip, and so on.
  const Parameters p = constant_kinetic(0.0);
  const Cycle c = undamped(p["m"], p["k"], p["Fc"], p["Fs"], p["vb"]);
  IntegrateOptions o;
  o.rtol = 1e-10;
  const IntegrationResult r = integrate(p, paper_initial_state(p), 0.0, 20.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.transitions.size(), 6u);
  const double t1 = (p["Fs"] / p["k"] - 0.01) / p["vb"];
  for (std::size_t i = 0; i < 6; ++i) {
    const ModeTransition& m = r.transitions[i];
    const std::size_t cycle = i / 2;
    const double expected = t1 + double(cycle) * c.period() + (i % 2 == 1 ? c.t_slip : 0.0);
    EXPECT_EQ(m.contact, 0);
    EXPECT_EQ(m.from, i % 2 == 0 ? ContactMode::stick : ContactMode::slip_positive) << i;
    EXPECT_EQ(m.to, i % 2 == 0 ? ContactMode::slip_positive : ContactMode::stick) << i;
    EXPECT_NEAR(m.t, expected, 1e-10 * expected) << i;
  }
  EXPECT_EQ(r.stats.transitions, std::int64_t(r.transitions.size()));
  ASSERT_EQ(r.final_modes.size(), 1u);
}

TEST(ContactModes, StuckRelativeVelocityStaysAtRoundingLevel) {
  // A stuck contact's v_r is a linear invariant of its mode's field: along the stick phases of a
  // run of the chain (blocks stuck at the start, some released later) every stuck block's v_r
  // stays within a few ulp of v_b.
  const Model chain = make_model("belt_chain", {{"blocks", "3"}, {"friction", "coulomb"}});
  const Parameters p = chain.defaults().with("vs", 0.0);
  Eigen::VectorXd w0 = paper_initial_state(p);
  w0[2] = 0.002;  // block 2 starts displaced: the blocks break loose at different times
  IntegrateOptions o;
  o.output = OutputMode::every_step;
  const IntegrationResult r = integrate(p, w0, 0.0, 15.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.samples.contacts, 3);
  int stuck_samples = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k)
    for (int c = 0; c < 3; ++c)
      if (r.samples.modes_at(k)[c] == ContactMode::stick) {
        ++stuck_samples;
        EXPECT_LE(std::abs(p["vb"] - r.samples.component(k, 2 * c + 1)), 4e-16 * p["vb"]) << k << " " << c;
      }
  EXPECT_GT(stuck_samples, 20);
  EXPECT_GE(r.stats.transitions, 6);
}

TEST(ContactModes, SlipContinuesThroughZeroWhenTheRequiredForceExceedsTheBound) {
  // Slipping with v_r > 0 towards rest at x = -0.03 m: there F_req = k x = -3 N, beyond -Fs: the
  // slip goes on through v_r = 0 in the other direction (slip+ -> slip-), no stick.
  const Parameters p = constant_kinetic(0.0);
  Eigen::VectorXd w0(2);
  w0 << -0.03, p["vb"] - 0.1;
  IntegrateOptions o;
  const IntegrationResult r = integrate(p, w0, 0.0, 0.2, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.transitions.size(), 1u);
  EXPECT_EQ(r.transitions[0].from, ContactMode::slip_positive);
  EXPECT_EQ(r.transitions[0].to, ContactMode::slip_negative);
  // Until then m y' = Fc - k x with x ~ -0.03: v_r falls from 0.1 at about (Fc + 3) / m = 4 m/s^2.
  EXPECT_NEAR(r.transitions[0].t, 0.1 / 4.0, 0.002);
}

TEST(ContactModes, StuckForceIsTheRequiredOne) {
  // In stick the friction force is the spring force k x (belt) and k x_i + kc (coupling) (chain);
  // sample_contacts gives it from the samples' modes.
  const Model chain = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}});
  const Parameters p = chain.defaults().with("vs", 0.0);
  Eigen::VectorXd w0 = paper_initial_state(p);
  w0[2] = 0.004;
  IntegrateOptions o;
  o.output = OutputMode::every_step;
  const IntegrationResult r = integrate(p, w0, 0.0, 3.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::MatrixXd vr, force;
  p.model().impl().sample_contacts(p, r.samples, vr, force);
  const double k = p["k"], kc = p["kc"];
  int checked = 0;
  for (std::size_t s = 0; s < r.samples.size(); ++s) {
    const double x1 = r.samples.component(s, 0), x2 = r.samples.component(s, 2);
    const double spring[2] = {k * x1 + kc * (x1 - x2), k * x2 + kc * (x2 - x1)};
    for (int c = 0; c < 2; ++c) {
      const ContactMode mode = r.samples.modes_at(s)[c];
      if (mode != ContactMode::stick) {
        // Slipping: the kinetic force of the mode's direction (a sample that ends a slip step
        // on its event has v_r = 0 to rounding).
        const double v = vr(Eigen::Index(s), c);
        EXPECT_NEAR(force(Eigen::Index(s), c), static_cast<int>(mode) * p["Fc"] + p["sigma2"] * v, 1e-14);
        continue;
      }
      EXPECT_NEAR(force(Eigen::Index(s), c), spring[c], 1e-13);
      EXPECT_LE(std::abs(force(Eigen::Index(s), c)), p["Fs"] * (1 + 1e-12));
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(CoulombModel, HopfPointIsWhereTheStribeckSlopeCancelsTheDamping) {
  // The slip field at the sliding equilibrium (v_r = v_b): m y' = -(g'(v_b) + sigma2) y - k x +
  // ..., so the damping vanishes at sigma2 = -g'(v_b) = (Fs - Fc)/vs exp(-v_b/vs) (delta = 1),
  // with eigenvalues +-i sqrt(k/m) there.
  const Parameters p = belt_coulomb().defaults();
  const double expected = (p["Fs"] - p["Fc"]) / p["vs"] * std::exp(-p["vb"] / p["vs"]);
  const HopfScan scan = hopf_points(p, {"sigma2", 0.0, 200.0, 401, Spacing::linear});
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_NEAR(scan.points[0].value, expected, 1e-10 * expected);
  EXPECT_NEAR(scan.points[0].omega, std::sqrt(p["k"] / p["m"]), 1e-9);
  const LinearAnalysis a = analyze(p.with("sigma2", expected + 1.0));
  EXPECT_TRUE(a.stable);
  EXPECT_NEAR(a.equilibrium[0],
              (p["Fc"] + (p["Fs"] - p["Fc"]) * std::exp(-p["vb"] / p["vs"]) + (expected + 1.0) * p["vb"]) / p["k"],
              1e-15);
}

TEST(CoulombModel, BadParametersAreRefusedNamingThem) {
  const Model m = belt_coulomb();
  const Parameters p = m.defaults();
  EXPECT_NE(error_of([&] { (void)p.with("Fs", -1.0); }).find("Fs"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)p.with("Fc", -1.0); }).find("Fc"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)p.with("Fc", 0.0); }).find("Fc"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)p.with("vs", -1e-3); }).find("vs"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)p.with("delta", 0.0); }).find("delta"), std::string::npos);
  // A static level below the kinetic one (docs/decisions.md).
  EXPECT_NE(error_of([&] { (void)p.with("Fs", 0.5); }).find("Fs >= Fc"), std::string::npos);
  EXPECT_EQ(error_of([&] { (void)p.with("vs", 0.0); }), "");
}

// ---- several contacts: the LCP -------------------------------------------------------------

namespace {

// Friction at rest, checked by its own conditions (integrate/lcp.hpp): F within the bounds, a =
// q - A F, a_i > 0 only at F_i = b_i, a_i < 0 only at F_i = -b_i.
void expect_friction_at_rest(const Eigen::MatrixXd& a, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& b, const BoxFriction& r) {
  ASSERT_TRUE(r.solved);
  const Eigen::VectorXd acc = q - a * r.force;
  const double tol = 1e-10 * (q.cwiseAbs().maxCoeff() + a.cwiseAbs().maxCoeff() * b.maxCoeff());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    EXPECT_NEAR(r.accel[i], acc[i], tol);
    EXPECT_LE(std::abs(r.force[i]), b[i] * (1 + 1e-12));
    if (acc[i] > tol) {
      EXPECT_NEAR(r.force[i], b[i], tol);
    }
    if (acc[i] < -tol) {
      EXPECT_NEAR(r.force[i], -b[i], tol);
    }
    if (std::abs(r.force[i]) < b[i] * (1 - 1e-9)) {
      EXPECT_NEAR(acc[i], 0.0, tol);
    }
  }
}

}  // namespace

TEST(Lcp, FrictionAtRestSatisfiesItsConditionsForRandomPositiveDefiniteCouplings) {
  std::srand(12345);
  auto uniform = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  int slipping = 0, stuck = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 4;
    Eigen::MatrixXd l(n, n), a;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) l(i, j) = uniform();
    a = l * l.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd q(n), b(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 3 * uniform();
      b[i] = 0.2 + std::abs(uniform());
    }
    const BoxFriction r = solve_box_friction(a, q, b);
    expect_friction_at_rest(a, q, b, r);
    for (int i = 0; i < n; ++i) (std::abs(r.force[i]) < b[i] * (1 - 1e-9) ? stuck : slipping)++;
  }
  EXPECT_GT(slipping, 50);  // both outcomes are exercised
  EXPECT_GT(stuck, 50);
}

namespace {

// The consistent mode pairs of the stacked blocks at rest with both contacts at v_r = 0,
// enumerated here (every pair of stick / slip+ / slip-, the stuck ones' forces from W F = -q).
std::vector<std::array<ContactMode, 2>> consistent_pairs(const Parameters& p, double x1, double x2) {
  const double m1 = p["m1"], m2 = p["m2"];
  Eigen::Matrix2d w;
  w << -1 / m1, 1 / m1, 1 / m1, -(1 / m1 + 1 / m2);
  const double bound[2] = {p["Fs1"], p["Fs2"]}, kin[2] = {p["Fc1"], p["Fc2"]};
  std::vector<std::array<ContactMode, 2>> out;
  const ContactMode all[3] = {ContactMode::stick, ContactMode::slip_positive, ContactMode::slip_negative};
  for (ContactMode m0 : all)
    for (ContactMode m1m : all) {
      const ContactMode m[2] = {m0, m1m};
      // dv_r/dt = q + W F with F of the slipping ones fixed; q = grad v_r . f(F = 0).
      const double y1dot0 = -p["k1"] * x1 / m1, y2dot0 = -p["k2"] * x2 / m2;
      Eigen::Vector2d q(-y1dot0, y1dot0 - y2dot0), force = Eigen::Vector2d::Zero();
      for (int c = 0; c < 2; ++c)
        if (m[c] != ContactMode::stick) force[c] = static_cast<int>(m[c]) * kin[c];
      std::vector<int> stuck;
      for (int c = 0; c < 2; ++c)
        if (m[c] == ContactMode::stick) stuck.push_back(c);
      Eigen::Vector2d rhs = q + w * force;
      if (stuck.size() == 1) {
        const int s = stuck[0];
        force[s] = -rhs[s] / w(s, s);
      } else if (stuck.size() == 2) {
        force = w.lu().solve(-q);
      }
      const Eigen::Vector2d acc = q + w * force;
      bool ok = true;
      for (int c = 0; c < 2; ++c) {
        if (m[c] == ContactMode::stick)
          ok = ok && std::abs(force[c]) <= bound[c];
        else
          ok = ok && static_cast<int>(m[c]) * acc[c] > 0;
      }
      if (ok) out.push_back({m0, m1m});
    }
  return out;
}

}  // namespace

TEST(ContactModes, CoupledContactsAtRestChooseAConsistentModePair) {
  // Both blocks at rest on the belt (y1 = y2 = v_b) with springs stretched: which contacts hold is
  // decided jointly (Lemke). The choice must be one of the consistent pairs enumerated above, and
  // stick wherever static friction can hold.
  const Model m = make_model<testing_models::StackedBlocks<true>>();
  const Parameters p = m.defaults();
  struct Case {
    double x1, x2;
    ContactMode expect0, expect1;
  };
  // F2 = k2 x2, F1 = k1 x1 + k2 x2 when both hold (Fs1 = 1.5, Fs2 = 0.5, k1 = 100, k2 = 50):
  const Case cases[] = {
      {0.005, 0.004, ContactMode::stick, ContactMode::stick},                // F = (0.7, 0.2)
      {0.002, 0.02, ContactMode::stick, ContactMode::slip_positive},         // F2 = 1 > 0.5
      {0.02, 0.001, ContactMode::slip_positive, ContactMode::stick},         // F1 = 2.05 > 1.5
      {-0.02, -0.001, ContactMode::slip_negative, ContactMode::stick},
  };
  for (const Case& c : cases) {
    Eigen::VectorXd w0(4);
    w0 << c.x1, p["vb"], c.x2, p["vb"];
    IntegrateOptions o;
    const IntegrationResult r = integrate(p, w0, 0.0, 1e-3, o);
    ASSERT_TRUE(r.ok()) << r.message;
    // The modes of the first step are the chosen ones at t = 0: no transition before t = 1e-3
    // in these cases, so they are the final ones.
    ASSERT_EQ(r.final_modes.size(), 2u);
    const auto pairs = consistent_pairs(p, c.x1, c.x2);
    ASSERT_FALSE(pairs.empty());
    EXPECT_EQ(r.final_modes[0], c.expect0) << c.x1 << " " << c.x2;
    EXPECT_EQ(r.final_modes[1], c.expect1) << c.x1 << " " << c.x2;
    bool listed = false;
    for (const auto& pr : pairs) listed = listed || (pr[0] == r.final_modes[0] && pr[1] == r.final_modes[1]);
    EXPECT_TRUE(listed) << c.x1 << " " << c.x2;
  }
}

TEST(ContactModes, StateDependentForceDirectionsGiveTheSameTrajectory) {
  // The same model with its force directions declared constant (W once per mode set) and not (W
  // by AD at every evaluation): the same transitions, the same end state to rounding.
  const Model fixed = make_model<testing_models::StackedBlocks<true>>();
  const Model ad = make_model<testing_models::StackedBlocks<false>>();
  Eigen::VectorXd w0(4);
  w0 << 0.005, 0.01, 0.004, 0.01;
  IntegrateOptions o;
  o.rtol = 1e-10;
  const IntegrationResult a = integrate(fixed.defaults(), w0, 0.0, 10.0, o);
  const IntegrationResult b = integrate(ad.defaults(), w0, 0.0, 10.0, o);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  ASSERT_EQ(a.transitions.size(), b.transitions.size());
  EXPECT_GE(a.transitions.size(), 4u);
  for (std::size_t i = 0; i < a.transitions.size(); ++i) {
    EXPECT_EQ(a.transitions[i].contact, b.transitions[i].contact);
    EXPECT_EQ(a.transitions[i].to, b.transitions[i].to);
    EXPECT_NEAR(a.transitions[i].t, b.transitions[i].t, 1e-12 * (1 + a.transitions[i].t));
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.w[i], b.w[i], 1e-12);
}

TEST(ContactModes, NoConsistentModeIsAStatusWithTheTimeAndTheContacts) {
  // Block 1's friction turned around (sign -1): its force drives its own relative
  // acceleration, so at rest neither stick nor slip is consistent.
  const Model m = make_model<testing_models::StackedBlocks<true>>(-1);
  Eigen::VectorXd w0(4);
  w0 << 0.02, 0.01, 0.0, 0.01;
  const IntegrationResult r = integrate(m.defaults(), w0, 0.0, 1.0, IntegrateOptions{});
  EXPECT_EQ(r.status, IntegrationStatus::mode_conflict);
  EXPECT_NE(r.message.find("t = 0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("v_r_1"), std::string::npos) << r.message;
}

TEST(ContactModes, EventsWithinTheZenoWindowStopTheRunWithStatusZeno) {
  // The detector: zeno_events mode events of one contact within zeno_window. On the cycle the
  // events are t_slip and t_stick apart; a window longer than both catches the third one.
  const Parameters p = constant_kinetic(0.0);
  IntegrateOptions o;
  o.zeno_events = 3;
  o.zeno_window = 7.0;
  const IntegrationResult r = integrate(p, paper_initial_state(p), 0.0, 40.0, o);
  EXPECT_EQ(r.status, IntegrationStatus::zeno);
  EXPECT_NE(r.message.find("contact 1 (v_r)"), std::string::npos) << r.message;
  const Cycle c = undamped(p["m"], p["k"], p["Fc"], p["Fs"], p["vb"]);
  const double t1 = (p["Fs"] / p["k"] - 0.01) / p["vb"];
  EXPECT_NEAR(r.t, t1 + c.period(), 1e-6);
  // The default window (1e-9 of the run) lets the same cycle run to the end.
  EXPECT_TRUE(integrate(p, paper_initial_state(p), 0.0, 40.0, IntegrateOptions{}).ok());
}
