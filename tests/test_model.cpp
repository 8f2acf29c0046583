// Parameters (model/parameters.hpp), the Stribeck curve and the sliding equilibrium
// (models/belt.hpp, models/lugre.hpp, linear/analysis.hpp) against docs/model.md.
#include <gtest/gtest.h>

#include "input_error.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/parameters.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"
#include "stickslip/models/stribeck.hpp"

using namespace stickslip;

namespace {
using testing_input::error_of;  // the message of the InputError f throws
using BeltLuGre = models::Belt<models::LuGre>;  // the default model's type

void expect_rejected(const std::string& which, double value, const std::string& value_text,
                     const std::string& allowed) {
  const std::string msg = error_of([&] { Parameters().with(which, value); });
  ASSERT_FALSE(msg.empty()) << which << " = " << value << " was accepted";
  EXPECT_NE(msg.find(which), std::string::npos) << msg;
  EXPECT_NE(msg.find(value_text), std::string::npos) << msg;
  EXPECT_NE(msg.find(allowed), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}
}  // namespace

TEST(Parameters, DefaultsAreTable1) {
  // docs/model.md Table 1 (sigma1 = sqrt(1e5), vb = 1.75e-3 of the Hopf study, delta = 1)
  const Parameters p;
  EXPECT_EQ(p["m"], 1.0);
  EXPECT_EQ(p["k"], 100.0);
  EXPECT_EQ(p["sigma0"], 1e5);
  EXPECT_NEAR(p["sigma1"], std::sqrt(1e5), 1e-12);
  EXPECT_EQ(p["sigma2"], 0.4);
  EXPECT_EQ(p["Fc"], 1.0);
  EXPECT_EQ(p["Fs"], 1.5);
  EXPECT_EQ(p["vs"], 1e-3);
  EXPECT_EQ(p["vb"], 1.75e-3);
  EXPECT_EQ(p["delta"], 1.0);
}

TEST(Parameters, EachBadValueThrowsNamingParameterValueAndRange) {
  // Allowed ranges: parameters.hpp file comment (m <= 0, Fs < Fc, vs <= 0, negative stiffness or
  // damping, NaN are bad input).
  expect_rejected("m", 0.0, "m = 0", "m > 0");
  expect_rejected("m", -2.0, "m = -2", "m > 0");
  expect_rejected("k", 0.0, "k = 0", "k > 0");
  expect_rejected("k", -1.0, "k = -1", "k > 0");
  expect_rejected("sigma0", -1.0, "sigma0 = -1", "sigma0 > 0");
  expect_rejected("sigma1", -0.5, "sigma1 = -0.5", "sigma1 >= 0");
  expect_rejected("sigma2", -0.25, "sigma2 = -0.25", "sigma2 >= 0");
  expect_rejected("Fs", 0.5, "Fs = 0.5", "Fs >= Fc");
  expect_rejected("vs", 0.0, "vs = 0", "vs > 0");
  expect_rejected("vs", -1e-3, "vs = -0.001", "vs > 0");
  expect_rejected("Fc", 0.0, "Fc = 0", "Fc > 0");
  expect_rejected("delta", 0.0, "delta = 0", "delta > 0");
  expect_rejected("sigma2", std::nan(""), "sigma2 = nan", "finite");
  expect_rejected("m", std::numeric_limits<double>::infinity(), "m = inf", "finite");
  expect_rejected("vb", -std::numeric_limits<double>::infinity(), "vb = -inf", "finite");
  // The boundaries themselves are allowed: sigma1 = sigma2 = 0, Fs = Fc.
  EXPECT_NO_THROW(Parameters().with("sigma2", 0.0).with("sigma1", 0.0));
  EXPECT_NO_THROW(Parameters().with("Fs", 1.0));
  // A negative belt speed is a valid parameter set (only the equilibrium needs vb > 0).
  EXPECT_NO_THROW(Parameters().with("vb", -1e-3));
  // The constructor from an array validates too.
  std::vector<double> v = Parameters().values();
  v[Parameters().index("m")] = -1;
  EXPECT_THROW((Parameters{Model(), v}), InputError);
  // A ParameterError knows which parameter.
  try {
    Parameters().with("Fs", 0.2);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.param, Parameters().index("Fs"));
  }
}

TEST(Parameters, WithReturnsAModifiedCopy) {
  const Parameters p;
  const Parameters q = p.with("sigma2", 86.76);
  EXPECT_EQ(q["sigma2"], 86.76);
  EXPECT_EQ(p["sigma2"], 0.4);  // immutable original
}

TEST(Parameters, NamesAndAliases) {
  // The ten names of docs/model.md's table, in its order.
  const char* names[] = {"m", "k", "sigma0", "sigma1", "sigma2", "Fc", "Fs", "vs", "vb", "delta"};
  const ParameterSet& set = Parameters().set();
  ASSERT_EQ(set.size(), std::size(names));
  for (std::size_t i = 0; i < set.size(); ++i) {
    EXPECT_EQ(set.index(names[i]), i) << names[i];
    EXPECT_EQ(set.info(i).name, names[i]);
  }
  // Aliases from STYLE.md's symbol table (v_belt, f_coulomb, stribeck_exponent)
  EXPECT_EQ(set.index("v_belt"), set.index("vb"));
  EXPECT_EQ(set.index("f_coulomb"), set.index("Fc"));
  EXPECT_EQ(set.index("f_static"), set.index("Fs"));
  EXPECT_EQ(set.index("stribeck_exponent"), set.index("delta"));
  EXPECT_EQ(set.index("mass"), set.index("m"));
  const std::string msg = error_of([&] { set.index("sigma3"); });
  EXPECT_NE(msg.find("sigma3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sigma2"), std::string::npos) << "lists valid names: " << msg;
  EXPECT_THROW(set.index(""), InputError);
  EXPECT_THROW(set.index("Sigma2"), InputError);  // names are case-sensitive
}

namespace {
/// g(v) of the parameters p (models/stribeck.hpp at the ratio |v / vs|).
double stribeck(const Parameters& p, double v) {
  return models::stribeck_of_ratio(p["Fc"], p["Fs"], p["delta"], std::abs(v / p["vs"]));
}
}  // namespace

TEST(Model, StribeckCurveDelta1And2) {
  // docs/model.md: g(v) = Fc + (Fs - Fc) exp(-|v/vs|^delta)
  for (double delta : {1.0, 2.0, 0.5, 1.7}) {
    const Parameters p = Parameters().with("delta", delta);
    for (double v : {0.0, 1e-4, 1e-3, 2.5e-3, -1.3e-3, 1e-2}) {
      const double want = 1.0 + 0.5 * std::exp(-std::pow(std::abs(v / 1e-3), delta));
      EXPECT_NEAR(stribeck(p, v), want, 1e-15) << "delta " << delta << " v " << v;
    }
  }
  // g(0) = Fs, g(inf) -> Fc (the physical meaning of the two forces)
  EXPECT_DOUBLE_EQ(stribeck(Parameters(), 0.0), 1.5);
  EXPECT_NEAR(stribeck(Parameters(), 1.0), 1.0, 1e-15);
}

// At delta = 1 the curve takes a shortcut (r^delta = r); with delta as a dual number it must still
// carry d g / d delta = -(Fs - Fc) exp(-r) r ln r (the derivative of docs/model.md's g in delta),
// checked against the closed form and a central difference of the double curve, and its value
// must keep the double curve's bits.
TEST(Model, StribeckCurveKeepsItsDeltaDerivativeAtDeltaOne) {
  using D = Dual<double, 1>;
  const double fc = 1.0, fs = 1.5;
  for (double r : {0.3, 1.0, 2.5}) {
    const D g = models::stribeck_of_ratio(D(fc), D(fs), D(1.0, {1.0}), D(r));
    const double closed = -(fs - fc) * std::exp(-r) * r * std::log(r);
    const double h = 1e-6;
    const double fd = (models::stribeck_of_ratio(fc, fs, 1.0 + h, r) -
                       models::stribeck_of_ratio(fc, fs, 1.0 - h, r)) / (2 * h);
    EXPECT_NEAR(g.der[0], closed, 1e-15) << "r " << r;
    EXPECT_NEAR(g.der[0], fd, 1e-9) << "r " << r;
    EXPECT_EQ(g.val, models::stribeck_of_ratio(fc, fs, 1.0, r)) << "r " << r;
  }
  // A derivative in r alone (delta constant) is the shortcut's: -(Fs - Fc) exp(-r).
  const D g = models::stribeck_of_ratio(D(fc), D(fs), D(1.0), D(0.7, {1.0}));
  EXPECT_NEAR(g.der[0], -(fs - fc) * std::exp(-0.7), 1e-15);
  // At r = 0 (sticking) d/d delta of r^delta is 0 (r ln r -> 0), not the NaN of 0 * log(0).
  const D g0 = models::stribeck_of_ratio(D(fc), D(fs), D(1.0, {1.0}), D(0.0));
  EXPECT_EQ(g0.der[0], 0.0);
}

TEST(Model, EquilibriumMatchesEq5AndIsAZeroOfTheField) {
  // docs/model.md Eq. 5: z_e = g(vb)/sigma0, x_e = (g(vb) + sigma2 vb)/k, y_e = 0
  for (double delta : {1.0, 2.0})
    for (double vb : {1e-4, 1.75e-3, 3e-3, 0.05})
      for (double sigma2 : {0.0, 0.4, 86.76}) {
        const Parameters p = Parameters()
                                 .with("vb", vb)
                                 .with("sigma2", sigma2)
                                 .with("delta", delta);
        const double g = 1.0 + 0.5 * std::exp(-std::pow(vb / 1e-3, delta));
        const Eigen::VectorXd w = equilibrium(p);
        ASSERT_EQ(w.size(), 3);
        EXPECT_NEAR(w[2], g / 1e5, 1e-15 * g / 1e5);
        EXPECT_NEAR(w[0], (g + sigma2 * vb) / 100.0, 1e-14 * (g + sigma2 * vb) / 100.0);
        EXPECT_EQ(w[1], 0.0);
        Eigen::Vector3d f;
        BeltLuGre().rhs(p.data(), w.data(), f.data());
        // f(w_e) = 0 relative to the scale of each component (vb for dz/dt, k x_e / m for dy/dt)
        EXPECT_NEAR(f[0], 0.0, 1e-300);
        EXPECT_NEAR(f[1], 0.0, 1e-14 * 100.0 * w[0]);
        EXPECT_NEAR(f[2], 0.0, 1e-14 * vb);
      }
}

TEST(Model, EquilibriumAtNonPositiveBeltSpeedThrowsAndSaysWhy) {
  // Behaviour changed by design (model layer): only vb = 0 has no isolated equilibrium (a
  // continuum of rest states); vb < 0 has the mirror image of the sliding equilibrium,
  // z_e = -g(|vb|)/sigma0, x_e = -(g(|vb|) + sigma2 |vb|)/k, y_e = 0 (models/belt.hpp).
  for (double vb : {0.0}) {
    const std::string msg = error_of([&] { equilibrium(Parameters().with("vb", vb)); });
    ASSERT_FALSE(msg.empty()) << "vb = " << vb;
    EXPECT_NE(msg.find("vb"), std::string::npos) << msg;
    EXPECT_NE(msg.find("continuum"), std::string::npos) << "says why (a continuum of rest states): " << msg;
    EXPECT_NE(msg.find(format_double(vb)), std::string::npos) << msg;
  }
  for (double vb : {-1e-3, -1.75e-3, -0.05}) {
    const Parameters p = Parameters().with("vb", vb);
    const double g = 1.0 + 0.5 * std::exp(-std::abs(vb) / 1e-3);
    const Eigen::VectorXd w = equilibrium(p);
    ASSERT_EQ(w.size(), 3);
    EXPECT_NEAR(w[2], -g / 1e5, 1e-15 * g / 1e5) << "vb = " << vb;
    EXPECT_NEAR(w[0], -(g + 0.4 * std::abs(vb)) / 100.0, 1e-14 * (g + 0.4 * std::abs(vb)) / 100.0);
    EXPECT_EQ(w[1], 0.0);
    Eigen::Vector3d f;
    BeltLuGre().rhs(p.data(), w.data(), f.data());
    EXPECT_NEAR(f[0], 0.0, 1e-300);
    EXPECT_NEAR(f[1], 0.0, 1e-14 * 100.0 * std::abs(w[0]));
    EXPECT_NEAR(f[2], 0.0, 1e-14 * std::abs(vb));
  }
}

TEST(Model, VectorFieldAtAnArbitraryStateMatchesMODELmd) {
  // docs/model.md System, typed here as the oracle at one state with v_r > 0 and one with v_r < 0.
  const Parameters p = Parameters().with("sigma2", 2.0);
  for (const Eigen::Vector3d& w : {Eigen::Vector3d{0.01, 1.75e-3 * 0.3, 1.2e-5},
                                  Eigen::Vector3d{-0.02, 4e-3, -7e-6}}) {
    const double vr = 1.75e-3 - w[1];
    const double g = 1.0 + 0.5 * std::exp(-std::abs(vr) / 1e-3);
    const double zdot = vr - 1e5 * std::abs(vr) * w[2] / g;
    const double F = 1e5 * w[2] + std::sqrt(1e5) * zdot + 2.0 * vr;
    Eigen::Vector3d f;
    BeltLuGre().rhs(p.data(), w.data(), f.data());
    EXPECT_DOUBLE_EQ(f[0], w[1]);
    EXPECT_NEAR(f[1], (F - 100.0 * w[0]) / 1.0, 1e-13 * std::abs(F));
    EXPECT_NEAR(f[2], zdot, 1e-15);
  }
}

TEST(Model, VectorFieldMatchesTheContactTerms) {
  // The belt's rhs (the stage form, models/belt.hpp) associates dy/dt = (F - k x)/m differently
  // from the LuGre law's rates and force (for latency; see its comment): both must agree to rounding, relative to the size of the terms that are added, at
  // sliding, sticking (v_r ~ 0 of either sign) and reversed states, for delta = 1 and 2 and for
  // stiff bristles.
  const Parameters base = Parameters().with("sigma2", 50.0);
  for (const Parameters& p : {base, base.with("delta", 2.0),
                              base.with("sigma0", 1e8).with("sigma1", 1e4)}) {
    const double vb = p["vb"];
    for (const double dy : {-3.0, -0.5, -1e-6, -1e-12, 0.0, 1e-12, 1e-6, 0.5, 2.0})
      for (const double z : {-2e-5, 1e-7, 1.1e-5}) {
        const Eigen::Vector3d w{0.0123, vb * (1.0 + dy), z * 1e5 / p["sigma0"]};
        // The contact terms: v_r, the bristle rate dz/dt (Eq. 1) and the friction force F (Eq. 3).
        double relative_velocity = 0, bristle_rate = 0, friction_force = 0;
        relative_velocity = BeltLuGre::relative_velocity(p.data(), w.data());
        BeltLuGre::Law::rates(p.data(), relative_velocity, w.data() + 2, &bristle_rate,
                              friction_force);
        double vr_contact = 0, force_contact = 0;
        BeltLuGre().contact(p.data(), w.data(), 0, vr_contact, force_contact);
        EXPECT_EQ(vr_contact, relative_velocity);
        EXPECT_EQ(force_contact, friction_force);
        Eigen::Vector3d f;
        BeltLuGre().rhs(p.data(), w.data(), f.data());
        const double size = (std::abs(p["sigma0"] * w[2]) + std::abs(p["k"] * w[0]) +
                             std::abs(p["sigma1"] * bristle_rate) +
                             std::abs(p["sigma2"] * relative_velocity)) / p["m"];
        EXPECT_EQ(f[0], w[1]);
        EXPECT_NEAR(f[1], (friction_force - p["k"] * w[0]) / p["m"], 8e-16 * size)
            << "dy " << dy << " z " << z;
        EXPECT_EQ(f[2], bristle_rate);
      }
  }
}
