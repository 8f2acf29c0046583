// Running the built command-line tool (STICKSLIP_CLI) from a test, as a user runs it: exit status,
// stdout and stderr. Shared by the CLI tests (test_*_cli.cpp, test_config_tables.cpp, ...).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace stickslip::testing_cli {

struct CliRun {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh (removed, not created) folder under the temporary directory, unique per process.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("stickslip_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

/// Run `stickslip <args>`; stdout and stderr captured through temporary files.
inline CliRun run(const std::string& args) {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("stickslip_cli_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string o = base.string() + ".out", e = base.string() + ".err";
  const std::string cmd = std::string("'") + STICKSLIP_CLI + "' " + args + " > '" + o + "' 2> '" + e + "'";
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return r;
}

/// Bad input: `stickslip <args> --quiet --out DIR` exits with status 2 and creates nothing.
inline void expect_bad_input(const std::string& args) {
  const auto d = fresh_dir("bad");
  const CliRun r = run(args + " --quiet --out '" + d.string() + "'");
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_FALSE(std::filesystem::exists(d)) << args;
}

}  // namespace stickslip::testing_cli
