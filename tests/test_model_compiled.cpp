// The compiled backend of model files (models/compiled_model.hpp, docs/model_files.md).
//
// Oracles:
//   - the built-in model `belt` (friction lugre) against configs/models/belt_lugre.toml compiled:
//     the Hopf point of S2 (paper: sigma2 = 86.7572), omega, l1, the S3 end state, event log and
//     cycle period, the S2 branch's fold of cycles (AUTO-07p: 86.90504), each to 1e-10 relative;
//   (the two-block chain file is checked against belt_chain through the interpreter,
//   test_model_file.cpp: compiled, its 6 states take 40 s to compile, too much for CI's budget;
//   `stickslip hopf --model configs/models/belt_chain2_lugre.toml --model-option backend=compiled`
//   gives belt_chain's Hopf points to 1e-10 as well);
//   - the interpreter (file_model.hpp) on a file that uses every operation: the vector field, its
//     AD Jacobian, the switching functions and the event log of an integration that lands on the
//     kinks of abs, sign, min and max;
//   - the cache: a second load compiles nothing; a compiler that fails is one clear InputError;
//     an origin with code in it loads the plain origin's object and a marker file it would
//     create stays absent; a truncated object is compiled again (the CLI's exit status 0 and
//     its notice, not SIGBUS); another model's object is refused by its identity.
//   (The cache's folders, files and temporary files without a real compile: test_model_cache.cpp.)
// Three compiles (the paper's file, every_op, the paper's file again after its object is
// truncated), about 20 s each; the ctest lock "model_cache" keeps them from running twice at
// once (tests/CMakeLists.txt), the sanitized CI run skips the label "compiled" (tools/ci.sh).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>

#include "input_error.hpp"
#include "subprocess.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/compiled_model.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;
using testing_input::error_of;

namespace {

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

const std::string models_dir = std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/";

Model compiled(const std::string& file) {
  return models::load_model_file(models_dir + file, models::FileBackend::compiled);
}

std::string option(const Model& m, const std::string& key) {
  for (const auto& [k, v] : m.info().options)
    if (k == key) return v;
  return {};
}

// Every operation of the expression language, two kinks (abs(x) with sign(x), min's arguments)
// and a declared contact: a damped oscillator with a friction-like term.
const std::string every_op = R"toml([model]
name = "every_op"
states = ["x", "y"]

[model.parameters]
k = {value = 4.0, min = 0.0}
c = 0.1
a = 0.3
e = 1.5

[model.definitions]
v = "y"
s = "sin(x)*cos(y) + tan(0.1*x) + tanh(y) + atan(2*x) + sqrt(1 + x^2) + log(2 + cos(x))"
q = "exp(-x^2)*pow(abs(v) + 1, e) + (abs(v) + 0.5)^a + 2^x"

[model.equations]
x = "v"
y = "-k*x - c*v - 0.1*abs(x)*sign(x) + 0.01*min(x, 0.5) - 0.02*max(v, -0.25) - 0.2*abs(v) + 0.01*s - 0.01*q/(1 + k)"

[model.switching]
contact = "v"
)toml";

}  // namespace

TEST(CompiledModel, PaperFileMatchesTheBuiltInHopfPointL1AndSimulation) {
  const Model m = compiled("belt_lugre.toml");
  EXPECT_EQ(option(m, "backend"), "compiled");
  const Parameters b;
  const Parameters f = m.defaults();
  const ParamRange r{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan hb = hopf_points(b, r), hf = hopf_points(f, r);
  ASSERT_EQ(hb.points.size(), 1u);
  ASSERT_EQ(hf.points.size(), 1u);
  // Paper S2: sigma2 = 86.7572 (docs/model.md); the compiled file's to 1e-10 of the built-in's.
  EXPECT_NEAR(hb.points[0].value, 86.7572, 1e-4);
  EXPECT_LT(rel(hf.points[0].value, hb.points[0].value), 1e-10);
  EXPECT_LT(rel(hf.points[0].omega, hb.points[0].omega), 1e-10);
  EXPECT_LT(rel(hf.points[0].first_lyapunov, hb.points[0].first_lyapunov), 1e-10);
  EXPECT_EQ(hf.points[0].criticality, Criticality::subcritical);
  // exact_equilibrium: the file's closed form, the built-in's to rounding.
  const LinearAnalysis ab = analyze(b.with("sigma2", 50.0)), af = analyze(f.with("sigma2", 50.0));
  for (int i = 0; i < 3; ++i) EXPECT_LT(rel(af.equilibrium[i], ab.equilibrium[i]), 1e-14);

  // S3 (sigma2 = 50): the end state at t = 100 s, the event log, the cycle's period.
  IntegrateOptions io;
  io.rtol = 1e-10;
  const Parameters b3 = b.with("sigma2", 50.0), f3 = f.with("sigma2", 50.0);
  const IntegrationResult ib = integrate(b3, paper_initial_state(b3), 0, 100, io);
  const IntegrationResult jf = integrate(f3, paper_initial_state(f3), 0, 100, io);
  ASSERT_TRUE(ib.ok());
  ASSERT_TRUE(jf.ok());
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(jf.w[i] - ib.w[i]), 1e-10 * physical_scales(b3)[i]) << i;
  std::vector<const Event*> eb, ef;
  for (const auto& e : ib.events)
    if (e.kind == EventKind::switching) eb.push_back(&e);
  for (const auto& e : jf.events)
    if (e.kind == EventKind::switching) ef.push_back(&e);
  ASSERT_GT(eb.size(), 50u);
  ASSERT_EQ(ef.size(), eb.size());
  for (std::size_t k = 0; k < eb.size(); ++k) {
    EXPECT_EQ(ef[k]->index, eb[k]->index);
    EXPECT_EQ(ef[k]->direction, eb[k]->direction);
    EXPECT_NEAR(ef[k]->t, eb[k]->t, 1e-10 * 100) << k;
  }
  const SimulationResult sb = simulate(b3, paper_initial_state(b3), 0, 100, io, {});
  const SimulationResult sf = simulate(f3, paper_initial_state(f3), 0, 100, io, {});
  ASSERT_EQ(sf.attractor, AttractorKind::cycle);
  EXPECT_LT(rel(sf.cycle.period, sb.cycle.period), 1e-10);
  EXPECT_LT(rel(sf.cycle.amplitude, sb.cycle.amplitude), 1e-10);
}

// The S2 branch past the canard explosion's fold of cycles (86.905; AUTO-07p 86.90504,
// docs/periodic.md): the collocation Jacobian of the compiled field, the built-in's fold.
TEST(CompiledModel, PaperFileMatchesTheBuiltInFoldOfCycles) {
  CycleOptions opt;
  opt.ntst = 100;
  opt.param_end = 86.5;
  const CycleRun rb = cycles(Parameters(), "sigma2", 86.76, opt);
  const CycleRun rf = cycles(compiled("belt_lugre.toml").defaults(), "sigma2", 86.76, opt);
  auto fold_of = [](const CycleRun& r) {
    for (const auto& sp : r.branch.special)
      if (sp.type == CycleEvent::fold) return sp.point.param;
    return std::nan("");
  };
  EXPECT_NEAR(fold_of(rb), 86.905, 1e-3);
  EXPECT_LT(rel(fold_of(rf), fold_of(rb)), 1e-10);
  // (Not the points one by one: the compiled field differs from the built-in by rounding, which
  // changes the adaptive mesh and steps by a point or two; the fold is a property of the branch.)
}

TEST(CompiledModel, EveryOperationAndKinkMatchesTheInterpreter) {
  const Model mi = models::model_from_string(every_op, "every_op.toml");
  const Model mc = models::model_from_string(every_op, "every_op.toml", models::FileBackend::compiled);
  ASSERT_EQ(mc.info().switching.size(), mi.info().switching.size());
  ASSERT_EQ(mi.info().switching.size(), 4u);  // contact, abs(x) = sign(x), min, max
  const Parameters pi = mi.defaults(), pc = mc.defaults();
  for (const double x : {-0.7, 0.0, 0.3}) {
    for (const double y : {-0.4, 0.2}) {
      Eigen::VectorXd w(2);
      w << x, y;
      // Same operations, same order: equal but for the reciprocals of parameter-only divisors
      // (one rounding each).
      const Eigen::VectorXd fi = mi.impl().rhs(pi, w), fc = mc.impl().rhs(pc, w);
      for (int i = 0; i < 2; ++i) EXPECT_NEAR(fc[i], fi[i], 1e-15 * (1 + std::abs(fi[i]))) << x << " " << y;
      const Eigen::MatrixXd ji = mi.impl().jacobian(pi, w), jc = mc.impl().jacobian(pc, w);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) EXPECT_NEAR(jc(i, j), ji(i, j), 1e-14 * (1 + std::abs(ji(i, j))));
      const Eigen::VectorXd gi = mi.impl().switching(pi, w), gc = mc.impl().switching(pc, w);
      for (int i = 0; i < gi.size(); ++i) EXPECT_EQ(gc[i], gi[i]);
    }
  }
  // The event log of a decaying oscillation: the same kinks crossed at the same times.
  IntegrateOptions io;
  io.rtol = 1e-10;
  Eigen::VectorXd w0(2);
  w0 << 1.0, 0.0;
  const IntegrationResult ri = integrate(pi, w0, 0, 10, io), rc = integrate(pc, w0, 0, 10, io);
  ASSERT_TRUE(ri.ok());
  ASSERT_TRUE(rc.ok());
  ASSERT_GE(ri.events.size(), 10u);
  ASSERT_EQ(rc.events.size(), ri.events.size());
  for (std::size_t k = 0; k < ri.events.size(); ++k) {
    EXPECT_EQ(rc.events[k].kind, ri.events[k].kind);
    EXPECT_EQ(rc.events[k].index, ri.events[k].index);
    EXPECT_NEAR(rc.events[k].t, ri.events[k].t, 1e-9) << k;
  }
}

TEST(CompiledModel, SecondLoadFindsTheCacheAndAFailedCompileIsOneClearError) {
  const std::string text = every_op;
  models::CompileReport first, second;
  (void)models::model_from_string(text, "every_op.toml", models::FileBackend::compiled, &first);
  (void)models::model_from_string(text, "every_op.toml", models::FileBackend::compiled, &second);
  EXPECT_TRUE(second.cached);
  EXPECT_EQ(second.library, first.library);
  EXPECT_TRUE(std::filesystem::is_regular_file(second.library));
  // The cached source is the generator's text.
  std::ifstream src(second.source);
  const std::string cached((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  EXPECT_NE(cached.find("static constexpr int dim = 2;"), std::string::npos);
  EXPECT_NE(cached.find("file_detail::pow_by<T>("), std::string::npos);  // (abs(v) + 1)^e

  // Another compiler (STICKSLIP_CXX) is another key: it compiles, fails, and says where the log is.
  const char* old = std::getenv("STICKSLIP_CXX");
  const std::string saved = old ? old : "";
  ::setenv("STICKSLIP_CXX", "/bin/false", 1);
  const std::string err = error_of([&] {
    models::model_from_string(text, "every_op.toml", models::FileBackend::compiled);
  });
  if (old)
    ::setenv("STICKSLIP_CXX", saved.c_str(), 1);
  else
    ::unsetenv("STICKSLIP_CXX");
  EXPECT_EQ(err.rfind("model file every_op.toml: the compiled backend failed: /bin/false exited with "
                      "status 1; the log is ", 0), 0u) << err;
  EXPECT_NE(err.find(models::model_cache_dir().string()), std::string::npos) << err;
}

// The CLI: --model-option backend=compiled, and [model] backend in a config; the backend is in
// the metadata; a wrong value is exit status 2 naming the valid ones.
TEST(CompiledModel, CliTakesTheBackendFromTheOptionAndTheConfig) {
  using stickslip::testing_process::run_process;
  const std::string file = models_dir + "belt_lugre.toml";
  const auto r = run_process({STICKSLIP_CLI, "hopf", "--model", file, "--model-option",
                              "backend=compiled", "--param", "sigma2", "--from", "0", "--to", "200", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("86.7572258123"), std::string::npos);
  EXPECT_NE(r.out.find("\"backend\":\"compiled\""), std::string::npos) << r.out;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stickslip_compiled_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "run.toml") << "[model]\nfile = \"" << file << "\"\nbackend = \"compiled\"\n";
  const auto c = run_process({STICKSLIP_CLI, "analyze", "--config", (dir / "run.toml").string(), "--json"});
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("\"backend\":\"compiled\""), std::string::npos) << c.out;
  std::ofstream(dir / "bad.toml") << "[model]\nfile = \"" << file << "\"\nbackend = \"jit\"\n";
  const auto bad = run_process({STICKSLIP_CLI, "analyze", "--config", (dir / "bad.toml").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "stickslip: error: config file " + (dir / "bad.toml").string() +
                         ":3: model file option backend = 'jit' (allowed: interpreter, compiled)\n");
  const auto opt = run_process({STICKSLIP_CLI, "analyze", "--model", file, "--model-option", "speed=fast"});
  EXPECT_EQ(opt.status, 2);
  EXPECT_EQ(opt.err, "stickslip: error: model file " + file + " has no option 'speed' (its options: backend)\n");
  std::filesystem::remove_all(dir);
}

// An origin with code in it (a newline ends a // comment): no text of the model is in the
// generated source, so the origin changes nothing: the same object as the plain origin's, and
// the code in it never runs.
TEST(CompiledModel, AnOriginWithCodeInItRunsNothingAndLoadsTheSameObject) {
  const std::filesystem::path marker =
      std::filesystem::temp_directory_path() / fmt::format("stickslip_injected_{}", ::getpid());
  std::filesystem::remove(marker);
  const std::string origin = "every_op.toml\n#include <cstdlib>\nstatic int injected = std::system(\"touch " +
                             marker.string() + "\");\n//";
  models::CompileReport plain, hostile;
  const Model mp = models::model_from_string(every_op, "every_op.toml", models::FileBackend::compiled, &plain);
  const Model mh = models::model_from_string(every_op, origin, models::FileBackend::compiled, &hostile);
  EXPECT_FALSE(std::filesystem::exists(marker));
  EXPECT_EQ(hostile.library, plain.library);
  EXPECT_TRUE(hostile.cached);
  EXPECT_EQ(option(mh, "file"), origin);  // the origin is still the model's, in its metadata
  Eigen::VectorXd w(2);
  w << 0.3, -0.2;
  EXPECT_EQ(mh.impl().rhs(mh.defaults(), w), mp.impl().rhs(mp.defaults(), w));
  std::filesystem::remove(marker);
}

// A cached object that was truncated (the reported SIGBUS: dlopen maps past the end of the file)
// is compiled again, found by its record before it is mapped; one that another model's object
// replaced is refused by the identity it exports before its factory runs. The CLI runs the
// truncated case (a SIGBUS would end the test program); a stand-in compiler that copies the other
// model's object makes the foreign case without a second compile.
TEST(CompiledModel, ATruncatedOrForeignObjectInTheCacheIsNeverRun) {
  namespace fs = std::filesystem;
  using stickslip::testing_process::run_process;
  const std::string file = models_dir + "belt_lugre.toml";
  models::CompileReport belt, other;
  (void)models::load_model_file(file, models::FileBackend::compiled, &belt);
  (void)models::model_from_string(every_op, "every_op.toml", models::FileBackend::compiled, &other);
  const fs::path t = fs::temp_directory_path() / fmt::format("stickslip_compiled_damage_{}", ::getpid());
  fs::remove_all(t);
  fs::create_directories(t / "models");
  ::chmod(t.c_str(), 0700);
  ::chmod((t / "models").c_str(), 0700);
  const fs::path rec = t / "models" / belt.record.filename(), obj = t / "models" / belt.library.filename();
  fs::copy_file(belt.record, rec);
  fs::copy_file(belt.library, obj);
  const std::uintmax_t size = fs::file_size(obj);
  ASSERT_GT(size, 100000u);
  fs::resize_file(obj, 100000);
  const auto r = run_process({STICKSLIP_CLI, "analyze", "--model", file, "--model-option", "backend=compiled",
                              "--json"}, {"STICKSLIP_CACHE_DIR=" + t.string()});
  EXPECT_EQ(r.signal, 0);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string entry = (t / "models" / belt.record.stem()).string();
  EXPECT_NE(r.err.find(fmt::format("stickslip: the compiled model cache entry {}: its object {} has 100000 "
                                   "bytes (its record: {}); compiling it again\n",
                                   entry, obj.filename().string(), size)), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"backend\":\"compiled\""), std::string::npos);

  const fs::path cxx = t / "copy_other.sh";
  std::ofstream(cxx) << "#!/bin/sh\nwhile [ $# -gt 1 ]; do\n  if [ \"$1\" = -o ]; then cp '"
                     << other.library.string() << "' \"$2\"; fi\n  shift\ndone\n";
  fs::permissions(cxx, fs::perms::owner_all);
  const char* old = std::getenv("STICKSLIP_CXX");
  const char* old_dir = std::getenv("STICKSLIP_CACHE_DIR");
  const std::string saved = old ? old : "", saved_dir = old_dir ? old_dir : "";
  ::setenv("STICKSLIP_CXX", cxx.c_str(), 1);
  ::setenv("STICKSLIP_CACHE_DIR", t.c_str(), 1);
  const std::string err = error_of([&] { models::load_model_file(file, models::FileBackend::compiled); });
  old ? ::setenv("STICKSLIP_CXX", saved.c_str(), 1) : ::unsetenv("STICKSLIP_CXX");
  old_dir ? ::setenv("STICKSLIP_CACHE_DIR", saved_dir.c_str(), 1) : ::unsetenv("STICKSLIP_CACHE_DIR");
  EXPECT_EQ(err.rfind("model file " + file + ": the compiled backend failed: the object it compiled "
                      "fails its check: its object model-", 0), 0u) << err;
  EXPECT_NE(err.find(" is not this model's (its embedded key differs)"), std::string::npos) << err;
  fs::remove_all(t);
}
