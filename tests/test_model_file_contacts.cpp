// Model files with [model.contacts] (docs/model_files.md): a file model of one's own gets the
// contact modes of the built-in coulomb law. Oracles: the closed-form stick-slip cycle of the block
// with constant kinetic friction (tests/test_coulomb.cpp derives it: T = 2 (Fs - Fc) / (k vb) +
// (2 pi - 2 atan2(w (Fs - Fc) / k, vb)) / w), and the built-in belt_chain with friction=coulomb
// against the same chain written as a file (configs/models/belt_chain2_coulomb.toml). Bad input:
// each mistake one line with its position, exit status 2, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "cli_run.hpp"
#include "input_error.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;
using testing_input::error_of;

namespace {

// The block on the belt with a constant kinetic level Fc and a static bound Fs.
const std::string kBlock = R"([model]
name = "block"
states = ["x", "y"]
[model.parameters]
m = 1.0
k = 100.0
Fc = 1.0
Fs = 1.5
vb = 1.75e-3
[model.equations]
x = "y"
y = "(F - k*x)/m"
[model.contacts.v_r]
relative_velocity = "vb - y"
static_bound = "Fs"
kinetic_force = "s*Fc"
force = "F"
[model.equilibrium]
x = "Fc/k"
y = "0"
[model.initial]
x = "0.01"
y = "vb"
[model.scales]
x = "Fs/k"
y = "vb"
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST(ModelFileContacts, SingleBlockFileReproducesTheClosedFormCycle) {
  const Model m = models::model_from_string(kBlock);
  const Parameters p = m.defaults();
  const double w = std::sqrt(p["k"] / p["m"]), xi0 = (p["Fs"] - p["Fc"]) / p["k"];
  const double period = 2 * (p["Fs"] - p["Fc"]) / (p["k"] * p["vb"]) +
                        (2 * std::numbers::pi - 2 * std::atan2(w * xi0, p["vb"])) / w;
  IntegrateOptions o;
  o.rtol = 1e-10;
  AttractorOptions a;
  a.cycle_tol = 1e-9;
  const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 40.0, o, a);
  ASSERT_EQ(r.attractor, AttractorKind::cycle) << r.message;
  EXPECT_LT(std::abs(r.cycle.period - period) / period, 1e-10) << r.cycle.period << " " << period;
  ASSERT_GE(r.integration.transitions.size(), 2u);
  EXPECT_EQ(r.integration.transitions[0].from, ContactMode::stick);
  EXPECT_EQ(r.integration.transitions[0].to, ContactMode::slip_positive);
  EXPECT_NEAR(r.integration.transitions[0].t, (p["Fs"] / p["k"] - 0.01) / p["vb"], 1e-9);
}

TEST(ModelFileContacts, TwoBlockChainFileMatchesTheBuiltInChain) {
  const Model file = models::load_model_file(std::string(STICKSLIP_SOURCE_DIR) +
                                             "/configs/models/belt_chain2_coulomb.toml");
  const Model built = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}});
  const Parameters pf = file.defaults(), pb = built.defaults();
  Eigen::VectorXd w0(4);
  w0 << 0.01, pb["vb"], 0.004, pb["vb"];
  IntegrateOptions o;
  o.rtol = 1e-10;
  const IntegrationResult a = integrate(pb, w0, 0.0, 20.0, o);
  const IntegrationResult b = integrate(pf, w0, 0.0, 20.0, o);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  ASSERT_EQ(a.transitions.size(), b.transitions.size());
  EXPECT_GE(a.transitions.size(), 6u);
  for (std::size_t i = 0; i < a.transitions.size(); ++i) {
    EXPECT_EQ(a.transitions[i].contact, b.transitions[i].contact) << i;
    EXPECT_EQ(a.transitions[i].to, b.transitions[i].to) << i;
    EXPECT_NEAR(a.transitions[i].t, b.transitions[i].t, 1e-9 * (1 + a.transitions[i].t)) << i;
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.w[i], b.w[i], 1e-10) << i;
  // The sliding equilibrium's analyses on the pointwise field: the same Hopf points.
  const HopfScan hb = hopf_points(pb, {"sigma2", 0.0, 200.0, 201, Spacing::linear});
  const HopfScan hf = hopf_points(pf, {"sigma2", 0.0, 200.0, 201, Spacing::linear});
  ASSERT_EQ(hb.points.size(), hf.points.size());
  ASSERT_GE(hb.points.size(), 1u);
  for (std::size_t i = 0; i < hb.points.size(); ++i)
    EXPECT_NEAR(hb.points[i].value, hf.points[i].value, 1e-9 * hb.points[i].value);
}

TEST(ModelFileContacts, MistakesAreOneLineWithTheirPosition) {
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {replaced(kBlock, "static_bound = \"Fs\"\n", ""), "<string>:13:17: contact v_r has no static_bound"},
      {replaced(kBlock, "static_bound = \"Fs\"", "static_bound = \"Fs + x\""),
       "the static_bound of contact v_r may use parameters only, not the state 'x'"},
      {replaced(kBlock, "static_bound = \"Fs\"", "static_bound = \"-Fs\""),
       "the static_bound of contact v_r = \"-Fs\" is -1.5 at the default parameters"},
      {replaced(kBlock, "y = \"(F - k*x)/m\"", "y = \"(F*F - k*x)/m\""),
       "the equation of y is not affine in the friction force 'F' of contact v_r"},
      {replaced(kBlock, "y = \"(F - k*x)/m\"", "y = \"(s*F - k*x)/m\""),
       "the equation of y may not use 's', the slip direction"},
      {replaced(kBlock, "kinetic_force = \"s*Fc\"", "kinetic_force = \"s*Fc + 0*F\""),
       "the kinetic_force of contact v_r may not use the friction force 'F'"},
      {replaced(kBlock, "relative_velocity = \"vb - y\"", "relative_velocity = \"vb - y*y\""),
       "the relative_velocity of contact v_r is not affine in the state"},
      {replaced(kBlock, "Fs = 1.5\n", "Fs = 1.5\ns = 2.0\n"), "'s' is the slip direction of the kinetic forces"},
      {kBlock + "[model.switching]\nq = \"x\"\n", "switching q is a contact, but this file declares its contacts"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of([&] { models::model_from_string(c.text); });
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  }
  const std::string compiled = error_of([&] {
    models::model_from_string(kBlock, "<string>", models::FileBackend::compiled);
  });
  EXPECT_NE(compiled.find("[model.contacts] runs on the interpreter backend only"), std::string::npos) << compiled;
}

TEST(ModelFileContacts, CliRefusesAContactWithoutAStaticBoundWritingNothing) {
  const auto dir = testing_cli::fresh_dir("contact_file");
  std::filesystem::create_directories(dir);
  const auto file = dir / "block.toml";
  std::ofstream(file) << replaced(kBlock, "static_bound = \"Fs\"\n", "");
  const auto out = dir / "out";
  const testing_cli::CliRun r =
      testing_cli::run({"simulate", "--model", file.string(), "--quiet", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("block.toml:13:17: contact v_r has no static_bound"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}
