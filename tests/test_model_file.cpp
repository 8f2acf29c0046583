// Model files (models/file_model.hpp, docs/model_files.md).
//
// Oracles:
//   - configs/models/belt_lugre.toml is the paper's model written as a file: every number of the
//     built-in model `belt` (friction lugre) to 1e-10 relative (the Hopf point of S2 at sigma2 =
//     86.7572, omega, l1; the S3 simulation's end state and cycle period; the event log);
//   - configs/models/belt_chain2_lugre.toml is belt_chain with blocks = 2: its Hopf points;
//   - each mistake of a file: its exact message, file:line:column;
//   - kinks found from abs, sign, min and max: the switching functions they add, and the
//     integrator landing on them.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "input_error.hpp"
#include "subprocess.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;
using testing_input::error_of;

namespace {

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

const std::string models_dir = std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/";

Model paper_file() { return make_model(models_dir + "belt_lugre.toml"); }

// A minimal valid file with one line replaced or appended (for the error classes).
const std::string base_file = R"([model]
name = "t"
states = ["x", "y"]

[model.parameters]
k = {value = 4.0, min = 0.0}
c = 0.1

[model.definitions]
v = "y"

[model.equations]
x = "v"
y = "-k*x - c*v"
)";

std::string error_in(const std::string& text) {
  return error_of([&] { models::model_from_string(text, "m.toml"); });
}

}  // namespace

TEST(ModelFile, PaperModelMatchesTheBuiltInHopfPointAndL1) {
  const Parameters b;
  const Parameters f = paper_file().defaults();
  ASSERT_EQ(f.size(), b.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(f[i], b[i]) << b.name(i);
  const ParamRange r{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan hb = hopf_points(b, r), hf = hopf_points(f, r);
  ASSERT_EQ(hb.points.size(), 1u);
  ASSERT_EQ(hf.points.size(), 1u);
  // Paper S2: sigma2 = 86.7572 (docs/model.md); ours and the file's to 1e-10.
  EXPECT_NEAR(hb.points[0].value, 86.7572, 1e-4);
  EXPECT_LT(rel(hf.points[0].value, hb.points[0].value), 1e-10);
  EXPECT_LT(rel(hf.points[0].omega, hb.points[0].omega), 1e-10);
  EXPECT_LT(rel(hf.points[0].first_lyapunov, hb.points[0].first_lyapunov), 1e-10);
  EXPECT_EQ(hf.points[0].criticality, Criticality::subcritical);
  // The equilibrium by Newton from the file's guess equals the closed form.
  const LinearAnalysis ab = analyze(b.with("sigma2", 50.0)), af = analyze(f.with("sigma2", 50.0));
  for (int i = 0; i < 3; ++i) EXPECT_LT(rel(af.equilibrium[i], ab.equilibrium[i]), 1e-14);
}

TEST(ModelFile, PaperModelMatchesTheBuiltInSimulationAndEvents) {
  const Parameters b = Parameters().with("sigma2", 50.0);
  const Parameters f = paper_file().defaults().with("sigma2", 50.0);
  IntegrateOptions io;
  io.rtol = 1e-10;
  // The end state at t = 100 s (integrate: simulate stops when the attractor is decided).
  const IntegrationResult ib = integrate(b, paper_initial_state(b), 0, 100, io);
  const IntegrationResult jf = integrate(f, paper_initial_state(f), 0, 100, io);
  ASSERT_TRUE(ib.ok());
  ASSERT_TRUE(jf.ok());
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(jf.w[i] - ib.w[i]), 1e-10 * physical_scales(b)[i]) << i;
  // The event log: the same switching events (v_r = 0), at the same times.
  std::vector<const Event*> eb, ef;
  for (const auto& e : ib.events)
    if (e.kind == EventKind::switching) eb.push_back(&e);
  for (const auto& e : jf.events)
    if (e.kind == EventKind::switching) ef.push_back(&e);
  ASSERT_GT(eb.size(), 50u);  // S3 sticks and slips about 36 times in 100 s
  ASSERT_EQ(ef.size(), eb.size());
  for (std::size_t k = 0; k < eb.size(); ++k) {
    EXPECT_EQ(ef[k]->index, eb[k]->index);
    EXPECT_EQ(ef[k]->direction, eb[k]->direction);
    EXPECT_NEAR(ef[k]->t, eb[k]->t, 1e-10 * 100) << k;
  }
  // The cycle's period and amplitude (simulate's classification).
  const SimulationResult sb = simulate(b, paper_initial_state(b), 0, 100, io, {});
  const SimulationResult sf = simulate(f, paper_initial_state(f), 0, 100, io, {});
  ASSERT_EQ(sb.attractor, AttractorKind::cycle);
  ASSERT_EQ(sf.attractor, AttractorKind::cycle);
  EXPECT_LT(rel(sf.cycle.period, sb.cycle.period), 1e-10);
  EXPECT_LT(rel(sf.cycle.amplitude, sb.cycle.amplitude), 1e-10);
}

TEST(ModelFile, TwoBlockChainMatchesBeltChain) {
  const Model c = make_model("belt_chain", {{"blocks", "2"}});
  const Model f = make_model(models_dir + "belt_chain2_lugre.toml");
  const ParamRange r{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan hc = hopf_points(c.defaults(), r), hf = hopf_points(f.defaults(), r);
  ASSERT_EQ(hc.points.size(), 2u);
  ASSERT_EQ(hf.points.size(), hc.points.size());
  for (std::size_t k = 0; k < hc.points.size(); ++k) {
    EXPECT_LT(rel(hf.points[k].value, hc.points[k].value), 1e-10);
    EXPECT_LT(rel(hf.points[k].omega, hc.points[k].omega), 1e-10);
  }
}

TEST(ModelFile, KinksAreFoundFromAbsSignMinMax) {
  // Two kinks: abs(x) and the difference of min's arguments; abs(v) = abs(y) adds the declared
  // contact only once, sign(x) the same kink as abs(x).
  std::string text = base_file;
  text.replace(text.find("y = \"-k*x - c*v\""), 16,
               "y = \"-k*x - c*v - 0.1*abs(x)*sign(x) + 0.01*min(x, 0.5) - 0.2*abs(v)\"");
  text += "\n[model.switching]\ncontact = \"v\"\n";
  const Model m = models::model_from_string(text);
  const auto& sw = m.info().switching;
  ASSERT_EQ(sw.size(), 3u);
  EXPECT_EQ(sw[0].name, "contact");
  EXPECT_EQ(sw[0].kind, SwitchingKind::contact);
  EXPECT_EQ(sw[1].kind, SwitchingKind::kink);
  EXPECT_EQ(sw[2].kind, SwitchingKind::kink);
  // The integrator lands on x = 0 (kink_1): every x crossing of a decaying oscillation.
  IntegrateOptions io;
  io.rtol = 1e-10;
  const Parameters p = m.defaults();
  Eigen::VectorXd w0(2);
  w0 << 1.0, 0.0;
  const IntegrationResult r = integrate(p, w0, 0, 10, io);
  int on_x = 0;
  for (const auto& e : r.events)
    if (e.kind == EventKind::switching && e.index == 1) {
      ++on_x;
      EXPECT_LT(std::abs(e.w[0]), 1e-12);
    }
  EXPECT_GE(on_x, 5);
}

TEST(ModelFile, ErrorsNameFileLineColumnAndWhatIsAllowed) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = base_file;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    return t;
  };
  // Syntax error: the column of the offending character (line 13 is `x = "v"`).
  EXPECT_EQ(error_in(with("x = \"v\"", "x = \"v +* 2\"")),
            "m.toml:13:9: syntax error in \"v +* 2\": expected term, found '*'");
  EXPECT_EQ(error_in(with("x = \"v\"", "x = \"(v\"")),
            "m.toml:13:8: syntax error in \"(v\": expected ')', found the end of the expression");
  // Unknown name, with the nearest valid one.
  EXPECT_EQ(error_in(with("x = \"v\"", "x = \"kk*v\"")),
            "m.toml:13:6: unknown name 'kk' in the equation of x; did you mean 'k'?");
  EXPECT_EQ(error_in(with("x = \"v\"", "x = \"expp(v)\"")),
            "m.toml:13:6: unknown function 'expp' in the equation of x; did you mean 'exp'? "
            "(functions: abs, atan, cos, exp, log, max, min, pow, sign, sin, sqrt, tan, tanh)");
  // A state without an equation, an equation for no state.
  EXPECT_EQ(error_in(with("y = \"-k*x - c*v\"\n", "")),
            "m.toml:12:1: state 'y' has no equation in [model.equations] (every state needs dy/dt)");
  EXPECT_EQ(error_in(with("y = \"-k*x - c*v\"", "y = \"-k*x\"\nq = \"1\"")),
            "m.toml:15:1: [model.equations] has an expression for 'q', which is not a state "
            "(states: x, y)");
  // A definition used before it is defined; a cycle.
  EXPECT_EQ(error_in(with("v = \"y\"", "u = \"2*v\"\nv = \"y\"")),
            "m.toml:10:8: definition 'v' is used before it is defined (line 11); a definition may "
            "use only the ones above it");
  EXPECT_EQ(error_in(with("v = \"y\"", "u = \"v\"\nv = \"u + y\"")),
            "m.toml:10:6: cycle of definitions: u -> v -> u");
  // A default outside its range.
  EXPECT_EQ(error_in(with("k = {value = 4.0, min = 0.0}", "k = {value = -4.0, min = 0.0}")),
            "m.toml:6:1: the default is out of range: parameter k = -4 is out of range (allowed: "
            "k >= 0)");
  // A name used twice.
  EXPECT_EQ(error_in(with("v = \"y\"", "k = \"y\"")),
            "m.toml:10:1: 'k' is defined twice (first at line 6)");
  // Not finite at the defaults and the guess.
  EXPECT_EQ(error_in(with("x = \"v\"", "x = \"v + log(c - 0.1)\"")),
            "m.toml:13:6: the equation of x = \"v + log(c - 0.1)\" is -inf at the default parameters "
            "and the equilibrium guess (the value must be finite there)");
  // Not a model file at all.
  EXPECT_EQ(error_in("[model]\nname = \"t\"\nstates = [\"x\"]\n[model.equations]\nx = \"1\"\n[other]\n"),
            "m.toml:6:2: a model file has one table, [model]; 'other' is not allowed");
  // exact_equilibrium: every state needs an expression, and they must be an equilibrium (the
  // base file's origin is one: x = y = 0; x = 1 is not, dy/dt = -k = -4 there, scale 1).
  const std::string exact = with("states = [\"x\", \"y\"]\n", "states = [\"x\", \"y\"]\nexact_equilibrium = true\n");
  EXPECT_EQ(error_in(exact + "\n[model.equilibrium]\nx = \"0\"\n"),
            "m.toml:4:21: exact_equilibrium = true needs an expression for every state in "
            "[model.equilibrium]; y has none");
  EXPECT_EQ(error_in(exact + "\n[model.equilibrium]\nx = \"1\"\ny = \"0\"\n"),
            "m.toml:4:21: exact_equilibrium = true, but [model.equilibrium] is not an equilibrium "
            "at the default parameters: dy/dt = -4 there (allowed: |dy/dt| / scale below 1e-8, the "
            "scale 1)");
  EXPECT_EQ(error_in(exact + "\n[model.equilibrium]\nx = \"0\"\ny = \"0\"\n"), "");
  // Through the registry: a missing file.
  EXPECT_EQ(error_of([] { make_model("/nonexistent/m.toml"); }),
            "model file /nonexistent/m.toml: cannot be read (no such file)");
}

// The shipped literature models against their closed-form Hopf points (files' comments).
TEST(ModelFile, LiteratureModelsHaveTheirClosedFormHopfPoints) {
  // Thomsen & Fidlin (2003): trace 0 where d mu / dv_r = -2 zeta at v_b (the tanh term's slope
  // mu_s / eps sech^2(v_b / eps) is below 1e-300 there): v_b = v_m sqrt(1 - (4/3) zeta v_m /
  // (mu_s - mu_m)), omega = 1.
  const Parameters t = make_model(models_dir + "thomsen_fidlin2003.toml").defaults();
  const HopfScan ht = hopf_points(t, {"vb", 0.2, 0.5, 301, Spacing::linear});
  ASSERT_EQ(ht.points.size(), 1u);
  const double vb = 0.5 * std::sqrt(1 - 4.0 / 3.0 * 0.05 * 0.5 / 0.15);
  EXPECT_LT(rel(ht.points[0].value, vb), 1e-12);
  EXPECT_LT(rel(ht.points[0].omega, 1.0), 1e-12);
  // Leine et al. (1998) with viscous damping c: trace 0 at c = -dF/dy at the equilibrium,
  // F = (2/pi) atan(eps v) F_s / (1 + delta |v|), v = -v_dr; omega = sqrt(k / m) = 1.
  const Parameters l = make_model(models_dir + "leine1998_arctan.toml").defaults();
  const HopfScan hl = hopf_points(l, {"c", 0.0, 3.0, 301, Spacing::linear});
  ASSERT_EQ(hl.points.size(), 1u);
  const double v = -0.2, eps = 1e4, d = 3.0, pi = std::acos(-1.0);
  const double dF = 2 / pi * (eps / (1 + eps * eps * v * v) / (1 + d * std::abs(v)) +
                              std::atan(eps * v) * (-d * (v < 0 ? -1.0 : 1.0)) /
                                  ((1 + d * std::abs(v)) * (1 + d * std::abs(v))));
  EXPECT_LT(rel(hl.points[0].value, -dF), 1e-12);
  EXPECT_LT(rel(hl.points[0].omega, 1.0), 1e-12);
}

// The CLI: --model FILE.toml runs the file; a bad file is exit status 2, one line naming
// file:line:column, nothing written; a config's [model] file is relative to the config.
TEST(ModelFile, CliRunsAFileAndRejectsABadOne) {
  using stickslip::testing_process::run_process;
  const auto good = run_process({STICKSLIP_CLI, "hopf", "--model", models_dir + "belt_lugre.toml",
                                 "--param", "sigma2", "--from", "0", "--to", "200", "--json"});
  ASSERT_EQ(good.status, 0) << good.err;
  EXPECT_NE(good.out.find("86.7572258123"), std::string::npos);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stickslip_model_file_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "bad.toml") << "[model]\nname = \"b\"\nstates = [\"x\"]\n"
                                       "[model.equations]\nx = \"-k*x\"\n";
    std::ofstream(dir / "run.toml") << "[model]\nfile = \"bad.toml\"\n";
  }
  const auto bad = run_process({STICKSLIP_CLI, "hopf", "--model", (dir / "bad.toml").string(),
                                "--param", "x", "--from", "0", "--to", "1",
                                "--out", (dir / "out").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "stickslip: error: " + (dir / "bad.toml").string() +
                         ":5:7: unknown name 'k' in the equation of x (names: x, pi)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  const auto via_config = run_process({STICKSLIP_CLI, "analyze", "--config", (dir / "run.toml").string()});
  EXPECT_EQ(via_config.status, 2);
  EXPECT_NE(via_config.err.find((dir / "bad.toml").string() + ":5:7: unknown name 'k'"), std::string::npos)
      << via_config.err;
  std::filesystem::remove_all(dir);
}

// The S2 branch's fold of cycles after the canard explosion (near sigma2 = 86.905; AUTO-07p
// 86.90504, docs/periodic.md): the file's branch takes the built-in's steps (the same
// continuation scales) up to the fold and beyond, so the fold agrees to the Newton tolerance.
TEST(ModelFile, PaperModelMatchesTheBuiltInFoldOfCycles) {
  CycleOptions opt;
  opt.ntst = 100;
  opt.param_end = 86.5;  // past the fold, on the way back
  const CycleRun rb = cycles(Parameters(), "sigma2", 86.76, opt);
  const CycleRun rf = cycles(paper_file().defaults(), "sigma2", 86.76, opt);
  auto fold_of = [](const CycleRun& r) {
    for (const auto& sp : r.branch.special)
      if (sp.type == CycleEvent::fold) return sp.point.param;
    return std::nan("");
  };
  EXPECT_NEAR(fold_of(rb), 86.905, 1e-3);
  EXPECT_LT(rel(fold_of(rf), fold_of(rb)), 1e-10);
  // Up to the top of the canard explosion the two branches take the same steps (parameters and
  // periods equal to 1e-13 relative for the first 102 points, measured); there the discrete
  // problem is singular to rounding (docs/periodic.md, known limitations) and they part (117
  // against 118 points in all), to meet again at the end, 86.5, each on its own adapted mesh:
  // there the periods agree within the points' error estimates (measured: 1.1e-10 relative apart,
  // estimates 9e-8 s).
  std::size_t same = 0;
  while (same < std::min(rb.branch.points.size(), rf.branch.points.size()) &&
         rel(rf.branch.points[same].param, rb.branch.points[same].param) < 1e-10 &&
         rel(rf.branch.points[same].period, rb.branch.points[same].period) < 1e-10)
    ++same;
  EXPECT_GE(same, 100u);
  const CyclePoint& eb = rb.branch.points.back();
  const CyclePoint& ef = rf.branch.points.back();
  EXPECT_EQ(eb.param, 86.5);
  EXPECT_EQ(ef.param, 86.5);
  EXPECT_LT(std::abs(ef.period - eb.period), eb.period_error + ef.period_error);
  EXPECT_LT(rel(ef.period, eb.period), 1e-7);
}

TEST(ModelFile, TheTextHashIsFnv1a64) {
  // The published FNV-1a 64-bit test vectors (Fowler, Noll, Vo; draft-eastlake-fnv, Appendix C).
  EXPECT_EQ(models::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(models::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(models::fnv1a64("foobar"), 0x85944171f73967e8ull);
  // In pieces: the value so far continues the hash.
  EXPECT_EQ(models::fnv1a64("bar", models::fnv1a64("foo")), models::fnv1a64("foobar"));
  // A model's metadata carries its text's hash.
  const std::string text = "[model]\nname = \"h\"\nstates = [\"x\"]\n[model.equations]\nx = \"-x\"\n";
  const Model m = models::model_from_string(text, "h.toml");
  std::string recorded;
  for (const auto& [k, v] : m.info().options)
    if (k == "text_fnv1a64") recorded = v;
  EXPECT_EQ(recorded, fmt::format("{:016x}", models::fnv1a64(text)));
}
