// Hardening tests that run `stickslip reproduce`: plot.py spawned without a
// shell, plotting failures as failures of the run, and the report stating the parameters it used.
// A separate executable because each reproduce costs seconds (a minute under the sanitizers):
// tools/ci.sh skips the label "reproduce" in the sanitized build (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_folder.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using stickslip::testing_cli::CliRun;
using stickslip::testing_cli::fake_plot;
using stickslip::testing_cli::Hardening;
using stickslip::testing_cli::run;
using stickslip::testing_cli::slurp;

namespace {
class Reproduce : public Hardening {};
}  // namespace

// --- no shell ---------------------------------------------------------------------------------

TEST_F(Reproduce, OutWithQuotesRunsNoShell) {
  // With a shell, `touch INJECTED` would run in the working folder.
  const std::string odd = "out'; touch INJECTED; echo '";
  const CliRun r = run({"reproduce", "--quiet", "--out", odd}, {"MPLBACKEND=Agg"}, dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "INJECTED"));
  EXPECT_FALSE(fs::exists("INJECTED"));
  // The folder has exactly that name, and every figure report.md links (drawn by plot.py).
  EXPECT_EQ(entries(dir), std::vector<std::string>{odd});
  for (const char* f : {"report.md", "summary.json", "fig2_delta1.png", "fig4_chart.svg",
                        "fig9_imag.png", "bifurcation_diagram.png"})
    EXPECT_TRUE(fs::is_regular_file(dir / odd / f)) << f;
  EXPECT_EQ(fs::path(json::parse(slurp(dir / odd / "summary.json"))["metadata"]["argv"][4].get<std::string>()),
            odd);
  // Table 1 itself is said plainly.
  EXPECT_NE(slurp(dir / odd / "report.md").find("parameters: paper Table 1 (see summary.json for every "
                                                "value).\n\nsigma2 and v_b are set by the paper's study"),
            std::string::npos);
}

TEST_F(Reproduce, PlottingFailureIsAFailureAndWritesNothing) {
  // A previous output in --out must survive every failed run untouched.
  const fs::path out = dir / "results";
  ASSERT_EQ(run({"analyze", "--quiet", "--out", out.string()}).status, 0);
  const std::string before = slurp(out / "summary.json");
  const std::vector<std::string> before_files = entries(out);
  struct Case {
    std::vector<std::string> env;
    std::string message;
  };
  const fs::path silent = fake_plot(dir / "silent", "");
  const fs::path killed = fake_plot(dir / "killed", "os.kill(os.getpid(), signal.SIGKILL)\n");
  const Case cases[] = {
      {{"STICKSLIP_PYTHON=/nonexistent/python3"},
       "stickslip: failure: drawing the figures failed: cannot start /nonexistent/python3 (No such "
       "file or directory) (is python3-matplotlib installed for /nonexistent/python3?)\n"},
      {{"STICKSLIP_PYTHON_DIR=" + killed.string()},
       "stickslip: failure: drawing the figures failed: " STICKSLIP_PYTHON " was killed by signal 9 "
       "(Killed) (is python3-matplotlib installed for " STICKSLIP_PYTHON "?)\n"},
      {{"STICKSLIP_PYTHON_DIR=" + silent.string()},
       "stickslip: failure: drawing the figures failed: " + (silent / "stickslip/plot.py").string() +
           " did not write fig2_delta1.png\n"},
  };
  for (const Case& c : cases) {
    const CliRun r = run({"reproduce", "--quiet", "--out", out.string()}, c.env);
    EXPECT_EQ(r.status, 1) << c.env[0];
    EXPECT_EQ(r.err, c.message);
    EXPECT_EQ(slurp(out / "summary.json"), before) << c.env[0];
    EXPECT_EQ(entries(out), before_files);
    EXPECT_EQ(entries(dir), (std::vector<std::string>{"killed", "results", "silent"})) << "staging left";
  }
}

// --- reproduce --set ---------------------------------------------------------------------------

TEST_F(Reproduce, ReportStatesTheParametersItUsed) {
  // With vb = 0, which must not be blamed on --x-range (vb is not used).
  const fs::path out = dir / "r";
  const CliRun r = run({"reproduce", "--no-figures", "--set", "sigma1=100", "--set", "vb=0",
                        "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string report = slurp(out / "report.md");
  EXPECT_NE(report.find("parameters: paper Table 1 except sigma1 = 100 (Table 1: 316.22776601683796) "),
            std::string::npos) << report;
  EXPECT_NE(report.find("Sec. 4.2 (S1-S3, the Hopf point, Figs. 5-9), the sweeps and the cycle branch "
                        "are at the paper's v_b = 1.75e-3 m/s. Not used: vb = 0 (for another belt "
                        "speed or damping, run hopf, cycles or sweep with --set)."),
            std::string::npos) << report;
  EXPECT_EQ(report.find("parameters: paper Table 1 (see"), std::string::npos);
  EXPECT_EQ(r.out.rfind("parameters: paper Table 1 except sigma1 = 100 (Table 1: 316.22776601683796); "
                        "not used (set by the study): vb = 0\n", 0), 0u) << r.out;
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["study"]["differ_from_table1"]["sigma1"]["value"].get<double>(), 100.0);
  EXPECT_EQ(s["study"]["differ_from_table1"].size(), 1u);
  EXPECT_EQ(s["study"]["not_used"]["vb"].get<double>(), 0.0);
  EXPECT_EQ(s["study"]["vb_sec_4_2"].get<double>(), 1.75e-3);
  EXPECT_EQ(s["parameters"]["sigma1"].get<double>(), 100.0);  // used: the study runs at sigma1 = 100
  // Every number of the report comes from the data: the check of the cycle branch names the Hopf
  // point of these parameters, not Table 1's 86.7572 (study/reproduce.hpp).
  const double hopf = s["cycles"]["hopf"]["value"].get<double>();
  EXPECT_GT(std::abs(hopf - 86.7572), 1e-2) << "sigma1 = 100 moves the Hopf point";
  const std::string computed = s["checks"].back()["computed"].get<std::string>();
  if (computed.rfind("subcritical", 0) == 0) {
    EXPECT_NE(computed.find(fmt::format("(sigma2 > {:.4f})", hopf)), std::string::npos) << computed;
  }
  EXPECT_EQ(report.find("86.7572"), std::string::npos) << report;
}
