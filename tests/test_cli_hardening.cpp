// Hardening of the CLI, run through the built binary (STICKSLIP_CLI) as a user runs it, with the
// exact messages (docs/cli.md): the output folder as one transaction, counts and numbers on the
// command line and in config tables, conflicting keys. The tests that run reproduce are in
// test_cli_reproduce.cpp; the kill tests are tests/kill_test.py.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_folder.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using stickslip::testing_cli::CliRun;
using stickslip::testing_cli::Hardening;
using stickslip::testing_cli::run;
using stickslip::testing_cli::slurp;


// --- the output folder as one transaction -------------------------------------------------------

TEST_F(Hardening, OutReplacesTheWholeFolderAndLeavesNothingElse) {
  const fs::path out = dir / "a";
  ASSERT_EQ(run({"simulate", "--t-end", "1", "--quiet", "--out", out.string()}).status, 0);
  EXPECT_EQ(entries(out), (std::vector<std::string>{"events.csv", "summary.json", "timeseries.csv"}));
  // A second run of another command replaces the folder: no file of the first run remains.
  ASSERT_EQ(run({"analyze", "--quiet", "--out", out.string() + "/"}).status, 0);
  EXPECT_EQ(entries(out), (std::vector<std::string>{"characteristic.csv", "eigenvalues.csv", "summary.json"}));
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a"});  // no staging folder beside it
  // A symbolic link is followed: the folder it points to is replaced, the link stays.
  fs::create_directory_symlink(out, dir / "link");
  ASSERT_EQ(run({"hopf", "--n", "201", "--quiet", "--out", (dir / "link").string()}).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_TRUE(fs::exists(out / "hopf_points.csv"));
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a", "link"}));
}

TEST_F(Hardening, OutThatCannotBeReplacedIsRefusedBeforeComputing) {
  // A folder holding something else would be deleted by the swap: refused, untouched.
  const fs::path mine = write("mine/notes.txt", "my notes\n").parent_path();
  expect_error({"analyze", "--out", mine.string()},
               "--out " + mine.string() + " is a folder that is not empty and holds no stickslip "
               "output (no summary.json written by stickslip); the output would replace it as a whole "
               "(allowed: a new folder, an empty one, or a previous stickslip output)");
  EXPECT_EQ(slurp(mine / "notes.txt"), "my notes\n");
  const fs::path file = write("file.txt", "x");
  expect_error({"analyze", "--out", file.string()},
               "--out " + file.string() + " exists and is not a folder (allowed: a new folder, an "
               "empty one, or a previous stickslip output)");
  expect_error({"analyze", "--out", ""}, "--out '' is empty (allowed: a folder path)");
  // A folder that cannot be created is a failure of the environment: exit 1 (docs/cli.md), and
  // it is known before anything is computed.
  const CliRun r = run({"hopf", "--n", "10000000", "--quiet", "--out", (file / "sub").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "stickslip: failure: --out " + (file / "sub").string() +
                       ": cannot create the folder (" + file.string() + " is not a folder)\n");
}

TEST_F(Hardening, NonUtf8ArgumentsAreRefusedUpFront) {
  // Today's failure: the CSVs were written, then the JSON writer threw.
  const std::string bad_out = (dir / "x_\xff").string();
  const CliRun r = run({"analyze", "--out", bad_out});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "stickslip: error: argument 3 '" + (dir / "x_").string() +
                       "\\xff' is not valid UTF-8 (allowed: UTF-8 text; summary.json records the "
                       "command line as JSON)\n");
  EXPECT_TRUE(entries(dir).empty());
  const CliRun s = run({"analyze", "--set", "sigma2=8\xc3", "--out", (dir / "y").string()});
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.err.find("argument 3 'sigma2=8\\xc3' is not valid UTF-8"), std::string::npos) << s.err;
  // Overlong forms and surrogates are not UTF-8 either; real UTF-8 is carried through.
  EXPECT_EQ(run({"analyze", "--quiet", "--out", (dir / "\xc0\xaf").string()}).status, 2);
  EXPECT_EQ(run({"analyze", "--quiet", "--out", (dir / "\xed\xa0\x80").string()}).status, 2);
  const fs::path greek = dir / "\xcf\x83_sigma";
  ASSERT_EQ(run({"analyze", "--quiet", "--out", greek.string()}).status, 0);
  EXPECT_EQ(json::parse(slurp(greek / "summary.json"))["metadata"]["argv"][4], greek.string());
}

// --- counts, numbers, config paths --------------------------------------------------------------

TEST_F(Hardening, CountOptionsRejectNegativeOverflowingAndOversizedInput) {
  const std::map<std::vector<std::string>, std::string> cases = {
      {{"hopf", "--n", "-1"}, "--n -1 is out of range (allowed: an integer from 2 to 10000000)"},
      {{"hopf", "--n", "99999999999999999999"},
       "--n 99999999999999999999 is out of range (allowed: an integer from 2 to 10000000)"},
      {{"hopf", "--n", "1000000000"}, "--n 1000000000 is out of range (allowed: an integer from 2 to 10000000)"},
      {{"hopf", "--n", "1e3"}, "--n 1e3 is not an integer (allowed: an integer from 2 to 10000000)"},
      {{"hopf", "--n", ""}, "--n '' is not an integer (allowed: an integer from 2 to 10000000)"},
      {{"eigen", "--n", "-1"}, "--n -1 is out of range (allowed: an integer from 2 to 100000)"},
      {{"eigen", "--n", "100000000"}, "--n 100000000 is out of range (allowed: an integer from 2 to 100000)"},
      {{"chart", "--nx", "4294967296", "--ny", "4294967296"},
       "--nx 4294967296 is out of range (allowed: an integer from 2 to 100000)"},
      {{"chart", "--nx", "100000", "--ny", "1001"},
       "--nx 100000 --ny 1001: grid out of range (allowed: nx, ny >= 2 and nx * ny <= 100000000)"},
      {{"chart", "--threads", "-1"}, "--threads -1 is out of range (allowed: an integer from 0 to 256)"},
      {{"sweep", "--n", "1000000000"}, "--n 1000000000 is out of range (allowed: an integer from 2 to 100000)"},
      {{"sweep", "--threads", "-1"}, "--threads -1 is out of range (allowed: an integer from 1 to 2)"},
      {{"sweep", "--threads", "3"}, "--threads 3 is out of range (allowed: an integer from 1 to 2)"},
      {{"sweep", "--max-steps", "99999999999999999999"},
       "--max-steps 99999999999999999999 is out of range (allowed: an integer from 1 to 1000000000)"},
      {{"simulate", "--max-rows", "-1"}, "--max-rows -1 is out of range (allowed: an integer from 1 to 10000000)"},
      {{"simulate", "--max-steps", "99999999999999999999"},
       "--max-steps 99999999999999999999 is out of range (allowed: an integer from 1 to 1000000000)"},
      {{"cycles", "--from-hopf", "86.76", "--to", "80", "--ntst", "-1"},
       "--ntst -1 is out of range (allowed: an integer from 2 to 20000)"},
      {{"cycles", "--from-hopf", "86.76", "--to", "80", "--ncol", "8"},
       "--ncol 8 is out of range (allowed: an integer from 2 to 7)"},
      {{"cycles", "--from-hopf", "86.76", "--to", "80", "--max-steps", "4294967297"},
       "--max-steps 4294967297 is out of range (allowed: an integer from 1 to 100000)"},
      {{"cycles", "--from-hopf", "86.76", "--to", "80", "--adapt-every", "-3"},
       "--adapt-every -3 is out of range (allowed: an integer from 0 to 100000)"},
  };
  for (const auto& [args, message] : cases) expect_error(args, message);
  // The same check for a config table, with file:line.
  const fs::path cfg = write("n.toml", "[hopf]\nn = -1\n");
  expect_error({"hopf", "--config", cfg.string()},
               "config file " + cfg.string() + ":2: [hopf] n = -1: --n -1 is out of range (allowed: "
               "an integer from 2 to 10000000)");
  // The bound is in --help.
  const CliRun h = run(std::vector<std::string>{"hopf", "--help"});
  EXPECT_NE(h.out.find("Number of scan points (2 .. 10000000)"), std::string::npos) << h.out;
}

TEST_F(Hardening, NumberOptionsMustBeFiniteNumbers) {
  // cycles --ds inf --ds-max inf looped forever (the halving never reached ds_min).
  expect_error({"cycles", "--from-hopf", "86.76", "--to", "80", "--ds-max", "inf"},
               "--ds-max inf is not a finite number (allowed: a finite number)");
  expect_error({"cycles", "--from-hopf", "86.76", "--to", "80", "--ds", "inf"},
               "--ds inf is not a finite number (allowed: a finite number)");
  expect_error({"hopf", "--from", ""}, "--from '' is not a number (allowed: a finite number)");
  expect_error({"simulate", "--t-end", "nan"}, "--t-end nan is not a finite number (allowed: a finite number)");
  expect_error({"simulate", "--rtol", "1e-400"},
               "--rtol 1e-400 underflows to 0 (allowed: 0, or a magnitude of at least 5e-324)");
  expect_error({"hopf-curve", "--max-step", "1e999"}, "--max-step 1e999 overflows (allowed: a finite number)");
  expect_error({"chart", "--x-range", "0:inf"}, "--x-range '0:inf' is not A:B with finite numbers A < B");
  // A subnormal --set value is that number (it was "is not a number").
  const CliRun r = run({"analyze", "--set", "sigma2=1e-310", "--json", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["parameters"]["sigma2"].get<double>(), 1e-310);
  expect_error({"analyze", "--set", "sigma2=1e-400"},
               "--set sigma2: value '1e-400' underflows to 0 (allowed: 0, or a magnitude of at least 5e-324)");
  // In a config file: underflow is refused with file:line (toml++ read it as 0), overflow too.
  const fs::path under = write("under.toml", "[parameters]\nsigma2 = 1e-400\n");
  expect_error({"analyze", "--config", under.string()},
               "config file " + under.string() + ":2: sigma2 = 1e-400 underflows to 0 (allowed: 0, or "
               "a magnitude of at least 5e-324)");
  const fs::path table = write("table.toml", "[cycles]\n\nds = 1e-400\n");
  expect_error({"cycles", "--config", table.string()},
               "config file " + table.string() + ":3: [cycles] ds = 1e-400 underflows to 0 (allowed: "
               "0, or a magnitude of at least 5e-324)");
  const fs::path over = write("over.toml", "[parameters]\nsigma2 = 1e400\n");
  const CliRun o = run({"analyze", "--config", over.string(), "--quiet"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("config file " + over.string() + ":2:"), std::string::npos) << o.err;
  const fs::path sub = write("sub.toml", "[parameters]\nsigma2 = 1e-310\n");
  const CliRun s = run({"analyze", "--config", sub.string(), "--json", "--quiet"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(json::parse(s.out)["parameters"]["sigma2"].get<double>(), 1e-310);
}

TEST_F(Hardening, ConfigPathSaysWhatItIs) {
  expect_error({"analyze", "--config", ""}, "--config '' is empty (allowed: the path of a TOML file)");
  expect_error({"analyze", "--config", dir.string()},
               "config file " + dir.string() + ": is a folder, not a file (allowed: a TOML file)");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_error({"analyze", "--config", fifo.string()},
               "config file " + fifo.string() + ": is a FIFO (named pipe), not a file (allowed: a TOML file)");
  expect_error({"analyze", "--config", "/dev/null"},
               "config file /dev/null: is a character device, not a file (allowed: a TOML file)");
  expect_error({"analyze", "--config", (dir / "missing.toml").string()},
               "config file " + (dir / "missing.toml").string() + ": cannot be read (no such file)");
  // stat() says size 0, yet there is content: it is read (and is not TOML), not taken as empty.
  const CliRun r = run({"analyze", "--config", "/proc/self/cmdline", "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("stickslip: error: config file /proc/self/cmdline:1:", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST_F(Hardening, MessagesQuotingInputStayOneLine) {
  // An argument may hold a newline; the message escapes it.
  expect_error({"analyze", "--set", "sig\nma2=1"},
               "unknown parameter 'sig\\nma2' (valid names: m, k, sigma0, sigma1, sigma2, Fc, Fs, vs, "
               "vb, delta)");
  const fs::path nl = write("nl.toml", "[simulate]\nmethod = \"rk\\n4\"\n");
  const CliRun r = run({"simulate", "--config", nl.string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find("rk\\n4"), std::string::npos) << r.err;
}

TEST_F(Hardening, ConflictingSpellingsInOneTableAreAnError) {
  const fs::path p = write("vb.toml", "[parameters]\nvb = 1e-3\nsigma2 = 50\nv_belt = 2e-3\n");
  expect_error({"analyze", "--config", p.string()},
               "config file " + p.string() + ":4: [parameters] 'v_belt' and 'vb' (line 2) both set "
               "parameter vb (give it once)");
  const fs::path q = write("t.toml", "[simulate]\nt-end = 5\nt_end = 6\n");
  expect_error({"simulate", "--config", q.string()},
               "config file " + q.string() + ":3: [simulate] 't_end' and 't-end' (line 2) both set "
               "option --t-end (give it once)");
}
