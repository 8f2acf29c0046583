// Command tables of a config file ([simulate], [sweep], [cycles], ...): defaults for the options
// of that command, as the built CLI applies them. Options on the command line win; an unknown key
// or a bad value is an error naming the file, the line and the key (exit status 2, nothing
// written). docs/cli.md, "Config files".
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace fs = std::filesystem;
using stickslip::testing_cli::fresh_dir;
using stickslip::testing_cli::run;

namespace {

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("stickslip_cfg_" + name + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(p) << text;
  return p;
}

const char* const kConfig =
    "[parameters]\n"
    "sigma2 = 50\n"          // S3 (paper Sec. 4.2): stick-slip
    "\n"
    "[simulate]\n"
    "t_end = 7.5\n"          // line 5
    "rtol = 1e-7\n"
    "method = \"dop853\"\n"
    "\n"
    "[sweep]\n"
    "param = \"sigma2\"\n"
    "from = 80\n"
    "to = 95\n"
    "n = 3\n"
    "t_end = 5\n"
    "\n"
    "[cycles]\n"
    "from_hopf = 86.76\n"
    "to = 86.8\n"
    "ntst = 20\n";

TEST(ConfigTables, SimulateTableSetsOptionsAndTheCommandLineWins) {
  const fs::path cfg = write_config("sim", kConfig);
  auto r = run("simulate --config '" + cfg.string() + "' --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["final_state"]["t"], 7.5);
  EXPECT_EQ(j["method"], "dop853");
  EXPECT_EQ(j["rtol"], 1e-7);
  EXPECT_EQ(j["parameters"]["sigma2"], 50.0);
  r = run("simulate --config '" + cfg.string() + "' --t-end 2 --method rodas4 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["final_state"]["t"], 2.0);
  EXPECT_EQ(j["method"], "rodas4");
  EXPECT_EQ(j["rtol"], 1e-7);  // still from the file
}

TEST(ConfigTables, SweepAndCyclesTables) {
  const fs::path cfg = write_config("sweep", kConfig);
  auto r = run("sweep --config '" + cfg.string() + "' --direction up --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 3u) << r.out.substr(0, 400);
  EXPECT_EQ(j["param"], "sigma2");
  // [cycles] gives the required --from-hopf and --to.
  r = run("cycles --config '" + cfg.string() + "' --set sigma2=86 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
}

// Flags in a table mean what they mean on the command line: `no_error_estimate = true` acts as
// --no-error-estimate (not the opposite, as storing the value as it is would).
TEST(ConfigTables, NegatingFlagsKeepTheirMeaning) {
  struct Case {
    const char* line;
    bool error_estimate;
  };
  for (const Case& c : {Case{"no_error_estimate = true", false}, Case{"no_error_estimate = false", true}}) {
    const fs::path cfg = write_config(
        "flags", std::string("[cycles]\nfrom_hopf = 86.76\nto = 86.8\nntst = 20\n") + c.line +
                     "\n");
    const auto r = run("cycles --config '" + cfg.string() + "' --json --quiet");
    ASSERT_EQ(r.status, 0) << c.line << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["options"]["error_estimate"], c.error_estimate) << c.line;
    fs::remove(cfg);
  }
}

TEST(ConfigTables, BadKeysAndValuesNameFileLineAndKey) {
  struct Case {
    std::string text, command, needle;
  };
  const Case cases[] = {
      {"[simulate]\nt_edn = 3\n", "simulate", ":2: [simulate] has no key 't_edn'"},
      {"[simulate]\n\nt_end = -1\n", "simulate", ":3, [simulate] t_end)"},
      {"[simulate]\nrtol = \"small\"\n", "simulate", ":2: [simulate] rtol = small"},
      {"[simulate]\nmethod = \"rk99\"\n", "simulate", ":2, [simulate] method)"},
      {"[simulate]\nx0 = [1, 2]\n", "simulate", ":2: [simulate] x0 must be a number, a string or a boolean"},
      {"[cycles]\nto = 80\n", "cycles", "--from-hopf is required"},
      {"[simualte]\nt_end = 3\n", "simulate", ":1: unknown key 'simualte'"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const fs::path cfg = write_config("bad" + std::to_string(k++), c.text);
    const fs::path out = fresh_dir("cfg_bad");
    const auto r = run(c.command + " --config '" + cfg.string() + "' --quiet --out '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << c.text;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.text << "\n" << r.err;
    if (c.needle.find("required") == std::string::npos) {  // a missing key has no line
      EXPECT_NE(r.err.find(cfg.string()), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;  // no crash
    EXPECT_FALSE(fs::exists(out)) << c.text;
  }
}

}  // namespace
