// Coulomb friction as the limit of stiff LuGre bristles: with sigma0 -> inf (sigma1 = sqrt(sigma0),
// the paper's scaling) the LuGre contact's presliding displacement z ~ g / sigma0 vanishes and its
// steady curve is the Coulomb-Stribeck law's kinetic curve g(v) + sigma2 v (models/lugre.hpp,
// models/coulomb.hpp): the stick-slip cycle of the belt with friction=lugre tends to the one with
// friction=coulomb and the same Fc, Fs, vs, delta, sigma2, vb.
#include <gtest/gtest.h>

#include <cmath>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/registry.hpp"

using namespace stickslip;

namespace {

SimulationResult cycle_of(const Parameters& p, const Eigen::VectorXd& w0) {
  IntegrateOptions o;
  o.rtol = 1e-8;
  AttractorOptions a;
  a.transient = 40.0;
  return simulate(p, w0, 0.0, 150.0, o, a);
}

}  // namespace

TEST(CoulombLimit, StiffLuGrePeriodApproachesTheCoulombPeriod) {
  // S3 (sigma2 = 50, v_b = 1.75e-3: the sliding equilibrium is unstable for both laws).
  const Parameters pc = make_model("belt", {{"friction", "coulomb"}}).defaults().with("sigma2", 50.0);
  const SimulationResult c = cycle_of(pc, paper_initial_state(pc));
  ASSERT_EQ(c.attractor, AttractorKind::cycle) << c.message;
  double last_error = INFINITY;
  for (double sigma0 : {1e4, 1e5, 1e6}) {
    const Parameters pl = Parameters().with("sigma2", 50.0).with("sigma0", sigma0).with("sigma1", std::sqrt(sigma0));
    Eigen::VectorXd w0 = paper_initial_state(pl);
    w0[2] = 1.1 / sigma0;  // the paper's initial bristle force, 1.1 N
    const SimulationResult l = cycle_of(pl, w0);
    ASSERT_EQ(l.attractor, AttractorKind::cycle) << sigma0 << ": " << l.message;
    const double error = std::abs(l.cycle.period - c.cycle.period) / c.cycle.period;
    const double amp_error = std::abs(l.cycle.amplitude - c.cycle.amplitude) / c.cycle.amplitude;
    EXPECT_LT(error, 0.7 * last_error) << "sigma0 = " << sigma0;  // each decade closer
    EXPECT_LT(amp_error, 2 * error + 1e-3) << "sigma0 = " << sigma0;
    last_error = error;
  }
  EXPECT_LT(last_error, 0.05);  // sigma0 = 1e6: within 5 % of the Coulomb period (2.9 %)
}
