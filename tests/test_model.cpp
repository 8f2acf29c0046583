// Parameters (model/parameters.hpp), the Stribeck curve and the sliding equilibrium
// (model/belt_oscillator.hpp, linear/equilibrium.hpp) against MODEL.md.
#include <gtest/gtest.h>

#include "input_error.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "stickslip/linear/equilibrium.hpp"
#include "stickslip/model/belt_oscillator.hpp"
#include "stickslip/model/parameters.hpp"

using namespace stickslip;

namespace {
using testing_input::error_of;  // the message of the InputError f throws
void expect_rejected(Param which, double value, const std::string& value_text,
                     const std::string& allowed) {
  const std::string msg = error_of([&] { Parameters().with(which, value); });
  ASSERT_FALSE(msg.empty()) << info(which).name << " = " << value << " was accepted";
  EXPECT_NE(msg.find(std::string(info(which).name)), std::string::npos) << msg;
  EXPECT_NE(msg.find(value_text), std::string::npos) << msg;
  EXPECT_NE(msg.find(allowed), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}
}  // namespace

TEST(Parameters, DefaultsAreTable1) {
  // MODEL.md Table 1 (sigma1 = sqrt(1e5), vb = 1.75e-3 of the Hopf study, delta = 1)
  const Parameters p;
  EXPECT_EQ(p[Param::m], 1.0);
  EXPECT_EQ(p[Param::k], 100.0);
  EXPECT_EQ(p[Param::sigma0], 1e5);
  EXPECT_NEAR(p[Param::sigma1], std::sqrt(1e5), 1e-12);
  EXPECT_EQ(p[Param::sigma2], 0.4);
  EXPECT_EQ(p[Param::Fc], 1.0);
  EXPECT_EQ(p[Param::Fs], 1.5);
  EXPECT_EQ(p[Param::vs], 1e-3);
  EXPECT_EQ(p[Param::vb], 1.75e-3);
  EXPECT_EQ(p[Param::delta], 1.0);
}

TEST(Parameters, EachBadValueThrowsNamingParameterValueAndRange) {
  // Allowed ranges: parameters.hpp file comment (issue 2: m <= 0, Fs < Fc, vs <= 0, negative
  // stiffness or damping, NaN are bad input).
  expect_rejected(Param::m, 0.0, "m = 0", "m > 0");
  expect_rejected(Param::m, -2.0, "m = -2", "m > 0");
  expect_rejected(Param::k, 0.0, "k = 0", "k > 0");
  expect_rejected(Param::k, -1.0, "k = -1", "k > 0");
  expect_rejected(Param::sigma0, -1.0, "sigma0 = -1", "sigma0 > 0");
  expect_rejected(Param::sigma1, -0.5, "sigma1 = -0.5", "sigma1 >= 0");
  expect_rejected(Param::sigma2, -0.25, "sigma2 = -0.25", "sigma2 >= 0");
  expect_rejected(Param::Fs, 0.5, "Fs = 0.5", "Fs >= Fc");
  expect_rejected(Param::vs, 0.0, "vs = 0", "vs > 0");
  expect_rejected(Param::vs, -1e-3, "vs = -0.001", "vs > 0");
  expect_rejected(Param::Fc, 0.0, "Fc = 0", "Fc > 0");
  expect_rejected(Param::delta, 0.0, "delta = 0", "delta > 0");
  expect_rejected(Param::sigma2, std::nan(""), "sigma2 = nan", "finite");
  expect_rejected(Param::m, std::numeric_limits<double>::infinity(), "m = inf", "finite");
  expect_rejected(Param::vb, -std::numeric_limits<double>::infinity(), "vb = -inf", "finite");
  // The boundaries themselves are allowed: sigma1 = sigma2 = 0, Fs = Fc.
  EXPECT_NO_THROW(Parameters().with(Param::sigma2, 0.0).with(Param::sigma1, 0.0));
  EXPECT_NO_THROW(Parameters().with(Param::Fs, 1.0));
  // A negative belt speed is a valid parameter set (only the equilibrium needs vb > 0).
  EXPECT_NO_THROW(Parameters().with(Param::vb, -1e-3));
  // The constructor from an array validates too.
  ParamArray<double> v = Parameters().values();
  v[static_cast<std::size_t>(Param::m)] = -1;
  EXPECT_THROW(Parameters{v}, InputError);
  // A ParameterError knows which parameter.
  try {
    Parameters().with(Param::Fs, 0.2);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.param, Param::Fs);
  }
}

TEST(Parameters, WithReturnsAModifiedCopy) {
  const Parameters p;
  const Parameters q = p.with(Param::sigma2, 86.76);
  EXPECT_EQ(q[Param::sigma2], 86.76);
  EXPECT_EQ(p[Param::sigma2], 0.4);  // immutable original
}

TEST(Parameters, NamesAndAliases) {
  // The ten names of MODEL.md's table, in its order.
  const char* names[] = {"m", "k", "sigma0", "sigma1", "sigma2", "Fc", "Fs", "vs", "vb", "delta"};
  for (std::size_t i = 0; i < num_params; ++i) {
    EXPECT_EQ(param_from_name(names[i]), static_cast<Param>(i)) << names[i];
    EXPECT_EQ(info(static_cast<Param>(i)).name, names[i]);
  }
  // Aliases from STYLE.md's symbol table (v_belt, f_coulomb, stribeck_exponent)
  EXPECT_EQ(param_from_name("v_belt"), Param::vb);
  EXPECT_EQ(param_from_name("f_coulomb"), Param::Fc);
  EXPECT_EQ(param_from_name("f_static"), Param::Fs);
  EXPECT_EQ(param_from_name("stribeck_exponent"), Param::delta);
  EXPECT_EQ(param_from_name("mass"), Param::m);
  const std::string msg = error_of([] { param_from_name("sigma3"); });
  EXPECT_NE(msg.find("sigma3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sigma2"), std::string::npos) << "lists valid names: " << msg;
  EXPECT_THROW(param_from_name(""), InputError);
  EXPECT_THROW(param_from_name("Sigma2"), InputError);  // names are case-sensitive
}

TEST(Model, StribeckCurveDelta1And2) {
  // MODEL.md: g(v) = Fc + (Fs - Fc) exp(-|v/vs|^delta)
  for (double delta : {1.0, 2.0, 0.5, 1.7}) {
    const Parameters p = Parameters().with(Param::delta, delta);
    for (double v : {0.0, 1e-4, 1e-3, 2.5e-3, -1.3e-3, 1e-2}) {
      const double want = 1.0 + 0.5 * std::exp(-std::pow(std::abs(v / 1e-3), delta));
      EXPECT_NEAR(stribeck(p.values(), v), want, 1e-15) << "delta " << delta << " v " << v;
    }
  }
  // g(0) = Fs, g(inf) -> Fc (the physical meaning of the two forces)
  EXPECT_DOUBLE_EQ(stribeck(Parameters().values(), 0.0), 1.5);
  EXPECT_NEAR(stribeck(Parameters().values(), 1.0), 1.0, 1e-15);
}

TEST(Model, EquilibriumMatchesEq5AndIsAZeroOfTheField) {
  // MODEL.md Eq. 5: z_e = g(vb)/sigma0, x_e = (g(vb) + sigma2 vb)/k, y_e = 0
  for (double delta : {1.0, 2.0})
    for (double vb : {1e-4, 1.75e-3, 3e-3, 0.05})
      for (double sigma2 : {0.0, 0.4, 86.76}) {
        const Parameters p = Parameters()
                                 .with(Param::vb, vb)
                                 .with(Param::sigma2, sigma2)
                                 .with(Param::delta, delta);
        const double g = 1.0 + 0.5 * std::exp(-std::pow(vb / 1e-3, delta));
        const State<double> w = equilibrium(p);
        EXPECT_NEAR(w[2], g / 1e5, 1e-15 * g / 1e5);
        EXPECT_NEAR(w[0], (g + sigma2 * vb) / 100.0, 1e-14 * (g + sigma2 * vb) / 100.0);
        EXPECT_EQ(w[1], 0.0);
        const State<double> f = belt_rhs(p.values(), w);
        // f(w_e) = 0 relative to the scale of each component (vb for dz/dt, k x_e / m for dy/dt)
        EXPECT_NEAR(f[0], 0.0, 1e-300);
        EXPECT_NEAR(f[1], 0.0, 1e-14 * 100.0 * w[0]);
        EXPECT_NEAR(f[2], 0.0, 1e-14 * vb);
      }
}

TEST(Model, EquilibriumAtNonPositiveBeltSpeedThrowsAndSaysWhy) {
  for (double vb : {0.0, -1e-3}) {
    const std::string msg = error_of([&] { equilibrium(Parameters().with(Param::vb, vb)); });
    ASSERT_FALSE(msg.empty()) << "vb = " << vb;
    EXPECT_NE(msg.find("vb"), std::string::npos) << msg;
    EXPECT_NE(msg.find("v_r"), std::string::npos) << "says why (v_r > 0): " << msg;
    EXPECT_NE(msg.find(format_double(vb)), std::string::npos) << msg;
  }
}

TEST(Model, VectorFieldAtAnArbitraryStateMatchesMODELmd) {
  // MODEL.md System, typed here as the oracle at one state with v_r > 0 and one with v_r < 0.
  const Parameters p = Parameters().with(Param::sigma2, 2.0);
  for (const State<double> w : {State<double>{0.01, 1.75e-3 * 0.3, 1.2e-5},
                                State<double>{-0.02, 4e-3, -7e-6}}) {
    const double vr = 1.75e-3 - w[1];
    const double g = 1.0 + 0.5 * std::exp(-std::abs(vr) / 1e-3);
    const double zdot = vr - 1e5 * std::abs(vr) * w[2] / g;
    const double F = 1e5 * w[2] + std::sqrt(1e5) * zdot + 2.0 * vr;
    const State<double> f = belt_rhs(p.values(), w);
    EXPECT_DOUBLE_EQ(f[0], w[1]);
    EXPECT_NEAR(f[1], (F - 100.0 * w[0]) / 1.0, 1e-13 * std::abs(F));
    EXPECT_NEAR(f[2], zdot, 1e-15);
  }
}

TEST(Model, VectorFieldMatchesTheContactTerms) {
  // belt_rhs associates dy/dt = (F - k x)/m differently from contact_terms (for latency; see its
  // comment): both must agree to rounding, relative to the size of the terms that are added, at
  // sliding, sticking (v_r ~ 0 of either sign) and reversed states, for delta = 1 and 2 and for
  // stiff bristles.
  const Parameters base = Parameters().with(Param::sigma2, 50.0);
  for (const Parameters& p : {base, base.with(Param::delta, 2.0),
                              base.with(Param::sigma0, 1e8).with(Param::sigma1, 1e4)}) {
    const double vb = p[Param::vb];
    for (const double dy : {-3.0, -0.5, -1e-6, -1e-12, 0.0, 1e-12, 1e-6, 0.5, 2.0})
      for (const double z : {-2e-5, 1e-7, 1.1e-5}) {
        const State<double> w{0.0123, vb * (1.0 + dy), z * 1e5 / p[Param::sigma0]};
        const ContactTerms<double> c = contact_terms(p.values(), w);
        const State<double> f = belt_rhs(p.values(), w);
        const double size = (std::abs(p[Param::sigma0] * w[2]) + std::abs(p[Param::k] * w[0]) +
                             std::abs(p[Param::sigma1] * c.bristle_rate) +
                             std::abs(p[Param::sigma2] * c.relative_velocity)) / p[Param::m];
        EXPECT_EQ(f[0], w[1]);
        EXPECT_NEAR(f[1], (c.friction_force - p[Param::k] * w[0]) / p[Param::m], 8e-16 * size)
            << "dy " << dy << " z " << z;
        EXPECT_EQ(f[2], c.bristle_rate);
      }
  }
}
