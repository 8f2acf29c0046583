// Command tables of a config file ([simulate], [sweep], [cycles], ...): defaults for the options
// of that command, as the built CLI applies them. Options on the command line win; an unknown key
// or a bad value is an error naming the file, the line and the key (exit status 2, nothing
// written). docs/cli.md, "Config files".
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "cli_run.hpp"

namespace fs = std::filesystem;
using stickslip::testing_cli::fresh_dir;
using stickslip::testing_cli::run;
using stickslip::testing_cli::slurp;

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

// The comma-separated list that follows `lead` in `text`, up to `end`.
std::vector<std::string> list_after(const std::string& text, const std::string& lead, char end) {
  const std::size_t at = text.find(lead);
  if (at == std::string::npos) return {};
  const std::size_t from = at + lead.size();
  std::stringstream items(text.substr(from, text.find(end, from) - from));
  std::vector<std::string> out;
  for (std::string item; std::getline(items, item, ',');) out.push_back(item.substr(item.find_first_not_of(' ')));
  return out;
}

TEST(ConfigTables, TheDocumentedKeysOfEveryCommandAreTheKeysItsTableAccepts) {
  // docs/cli.md lists the keys of each command's table; the parser's list is the one its error
  // for an unknown key gives (the command's own options, apply_command_table in
  // apps/stickslip/commands.cpp).
  const std::string doc = slurp(fs::path(STICKSLIP_SOURCE_DIR) / "docs" / "cli.md");
  const std::regex row(R"(\| `\[([a-z-]+)\]` \| ([^|]*) \|)");
  std::set<std::string> documented;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string command = (*it)[1];
    documented.insert(command);
    std::set<std::string> keys = {"out", "json", "quiet"};
    const std::string cell = (*it)[2];
    const std::regex key("`([a-z0-9_]+)`");
    for (auto k = std::sregex_iterator(cell.begin(), cell.end(), key); k != std::sregex_iterator(); ++k)
      keys.insert((*k)[1]);
    const fs::path cfg = write_config("keys_" + command, "[" + command + "]\nnot_a_key = 1\n");
    const auto r = run({command, "--config", cfg.string(), "--quiet"});
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    const std::vector<std::string> accepted = list_after(r.err, "(the options of '" + command + "': ", ')');
    EXPECT_EQ(std::set<std::string>(accepted.begin(), accepted.end()), keys) << command << ": " << r.err;
  }
  // Every command that reads a config file has its row, and the loader accepts exactly these
  // tables besides [model] and [parameters].
  const std::string help = run(std::vector<std::string>{"--help"}).out;
  std::set<std::string> with_config;
  const std::regex sub(R"(\n  ([a-z][a-z-]*) {2,})");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), sub); it != std::sregex_iterator(); ++it) {
    const std::string command = (*it)[1];
    if (run({command, "--help"}).out.find("--config") != std::string::npos) with_config.insert(command);
  }
  EXPECT_GE(with_config.size(), 12u) << help;
  EXPECT_EQ(documented, with_config);
  const fs::path cfg = write_config("keys_table", "[not_a_command]\n");
  const std::vector<std::string> tables =
      list_after(run({"analyze", "--config", cfg.string(), "--quiet"}).err, "(allowed top-level tables: ", ')');
  std::set<std::string> expected = documented;
  expected.insert({"model", "parameters"});
  EXPECT_EQ(std::set<std::string>(tables.begin(), tables.end()), expected);
}

}  // namespace
