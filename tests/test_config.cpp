// Config loading and --set parsing (io/config.hpp): each error names the file and line (or the
// text) and the offending key/value (docs/cli.md).
#include <gtest/gtest.h>

#include "input_error.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "stickslip/io/config.hpp"

using namespace stickslip;
namespace fs = std::filesystem;

using stickslip::testing_input::error_of;

namespace {
class Config : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("stickslip_test_config_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
};
}  // namespace

TEST_F(Config, ValidFileSetsValuesAndReturnsCommandTables) {
  const fs::path p = write("ok.toml",
                           "# paper S2\n"
                           "[parameters]\n"
                           "sigma2 = 86.76\n"
                           "vb = 1.75e-3\n"
                           "v_s = 2e-3   # alias\n"
                           "k = 100      # integer accepted\n"
                           "\n"
                           "[simulate]\n"
                           "t_end = 10.0\n"
                           "method = \"rodas4\"\n"
                           "x0 = 1e-2\n");
  const ConfigValues c = load_config(p);
  ASSERT_EQ(c.values.size(), 4u);
  // Values are returned by name as written; the model's parameter set resolves names and aliases.
  const ParameterSet& set = Parameters().set();
  auto find = [&](const std::string& which) -> const ConfigValue* {
    for (const auto& v : c.values)
      if (set.index(v.name) == set.index(which)) return &v;
    return nullptr;
  };
  ASSERT_NE(find("sigma2"), nullptr);
  EXPECT_EQ(find("sigma2")->value, 86.76);
  EXPECT_EQ(find("sigma2")->line, 3);
  ASSERT_NE(find("vs"), nullptr);  // via the alias v_s
  EXPECT_EQ(find("vs")->name, "v_s");
  EXPECT_EQ(find("vs")->value, 2e-3);
  EXPECT_EQ(find("vs")->line, 5);
  ASSERT_NE(find("k"), nullptr);
  EXPECT_EQ(find("k")->value, 100.0);
  EXPECT_EQ(find("vb")->value, 1.75e-3);
  // The [simulate] table, as command-line text with its lines (applied by the CLI).
  ASSERT_EQ(c.settings.count("simulate"), 1u);
  const auto& sim = c.settings.at("simulate");
  ASSERT_EQ(sim.size(), 3u);
  EXPECT_EQ(sim[0].key, "t_end");
  EXPECT_EQ(sim[0].text, "10");  // shortest round-trip form of 10.0
  EXPECT_EQ(sim[0].line, 9);
  EXPECT_EQ(sim[1].text, "rodas4");
  EXPECT_EQ(sim[2].text, "0.01");
  // Defaults, then file, then --set (later wins).
  const Parameters r = resolve_parameters(p, {"sigma2=90", "m=2"});
  EXPECT_EQ(r["sigma2"], 90.0);
  EXPECT_EQ(r["vs"], 2e-3);
  EXPECT_EQ(r["m"], 2.0);
  EXPECT_EQ(r["Fs"], 1.5);  // Table 1 default untouched
  EXPECT_EQ(resolve_parameters({}, {})["sigma2"], 0.4);
}

TEST_F(Config, UnknownKeyNamesFileLineAndKey) {
  // Parameter names are resolved against the model (which a [model] table may choose), so an
  // unknown parameter key is reported when the parameters are resolved, still with file and line.
  const fs::path p = write("bad_key.toml", "[parameters]\nsigma2 = 1\nsigma9 = 2\n");
  const std::string msg = error_of([&] { resolve_parameters(p, {}); });
  EXPECT_NE(msg.find(p.string() + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sigma9"), std::string::npos) << msg;
  const fs::path q = write("bad_table.toml", "[parameters]\nsigma2 = 1\n\n[simulat]\nx = 1\n");
  const std::string msg2 = error_of([&] { load_config(q); });
  EXPECT_NE(msg2.find(q.string() + ":4"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("simulat"), std::string::npos) << msg2;
}

TEST_F(Config, MalformedTomlNamesFileAndLine) {
  const fs::path p = write("bad.toml", "[parameters]\nsigma2 = 1\nvb = = 3\n");
  const std::string msg = error_of([&] { load_config(p); });
  EXPECT_NE(msg.find(p.string() + ":3"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  // A missing file is bad input too.
  EXPECT_FALSE(error_of([&] { load_config(dir / "missing.toml"); }).empty());
}

TEST_F(Config, NonNumericValueNamesFileLineAndKey) {
  const fs::path p = write("str.toml", "[parameters]\n\nsigma2 = \"fast\"\n");
  const std::string msg = error_of([&] { load_config(p); });
  EXPECT_NE(msg.find(p.string() + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sigma2"), std::string::npos) << msg;
  const fs::path q = write("bool.toml", "[parameters]\nm = true\n");
  EXPECT_NE(error_of([&] { load_config(q); }).find(":2"), std::string::npos);
}

TEST_F(Config, BadValueNamesTheLineOfThatKey) {
  const fs::path p = write("range.toml", "[parameters]\nsigma2 = 1\n\nFs = 0.5\nvb = 1e-3\n");
  const std::string msg = error_of([&] { resolve_parameters(p, {}); });
  EXPECT_NE(msg.find(p.string() + ":4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Fs = 0.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Fs >= Fc"), std::string::npos) << msg;
  const fs::path q = write("neg.toml", "[parameters]\nm = -1\n");
  const std::string msg2 = error_of([&] { resolve_parameters(q, {}); });
  EXPECT_NE(msg2.find(q.string() + ":2"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("m = -1"), std::string::npos) << msg2;
  // nan is a TOML float: it must be rejected as not finite, with the line.
  const fs::path r = write("nan.toml", "[parameters]\nk = nan\n");
  const std::string msg3 = error_of([&] { resolve_parameters(r, {}); });
  EXPECT_NE(msg3.find(r.string() + ":2"), std::string::npos) << msg3;
  EXPECT_NE(msg3.find("finite"), std::string::npos) << msg3;
}

TEST_F(Config, SetParsingErrors) {
  EXPECT_EQ(parse_assignment("sigma2=86.76"), (std::pair<std::string, double>{"sigma2", 86.76}));
  // The name as written; the model resolves the alias (parse_assignment does not know the model).
  EXPECT_EQ(parse_assignment("v_belt=1e-3").first, "v_belt");
  EXPECT_EQ(Parameters().index(parse_assignment("v_belt=1e-3").first), Parameters().index("vb"));
  EXPECT_EQ(resolve_parameters({}, {"v_belt=1e-3"})["vb"], 1e-3);
  const std::string no_eq = error_of([] { parse_assignment("sigma2"); });
  EXPECT_NE(no_eq.find("sigma2"), std::string::npos) << no_eq;
  EXPECT_NE(no_eq.find("NAME=VALUE"), std::string::npos) << no_eq;
  EXPECT_FALSE(error_of([] { parse_assignment("=3"); }).empty());
  const std::string bad_num = error_of([] { parse_assignment("sigma2=fast"); });
  EXPECT_NE(bad_num.find("fast"), std::string::npos) << bad_num;
  EXPECT_FALSE(error_of([] { parse_assignment("sigma2="); }).empty());
  EXPECT_FALSE(error_of([] { parse_assignment("sigma2=1.5x"); }).empty());
  EXPECT_FALSE(error_of([] { parse_assignment("sigma2=1e999"); }).empty());
  // An unknown name is found when it is resolved against the model.
  const std::string unknown = error_of([] { resolve_parameters({}, {"sigma9=1"}); });
  EXPECT_NE(unknown.find("sigma9"), std::string::npos) << unknown;
  // A --set value out of range fails validation naming the parameter.
  const std::string range = error_of([] { resolve_parameters({}, {"m=0"}); });
  EXPECT_NE(range.find("m = 0"), std::string::npos) << range;
  const std::string nan = error_of([] { resolve_parameters({}, {"sigma2=nan"}); });
  EXPECT_NE(nan.find("sigma2"), std::string::npos) << nan;
}

// The text overload (what the fuzz harness parses), two spellings of one
// key, underflow, numbers as users write them, and paths that are not files.
TEST_F(Config, TextOverloadNamesTheGivenFile) {
  const ConfigValues c = load_config("[parameters]\nsigma2 = 50\n[hopf]\nn = 11\n", "inline.toml");
  ASSERT_EQ(c.values.size(), 1u);
  EXPECT_EQ(c.values[0].line, 2);
  EXPECT_EQ(c.settings.at("hopf")[0].text, "11");
  EXPECT_EQ(error_of([] { load_config("[parameters]\nm = = 1\n", "inline.toml"); })
                .rfind("config file inline.toml:2:", 0), 0u);
}

TEST_F(Config, TwoSpellingsOfOneKeyNameBothLines) {
  // Parameter names and aliases are the model's ([model] may choose it): found when the values
  // are resolved against the model.
  EXPECT_EQ(error_of([] {
              const ConfigValues c =
                  load_config("[parameters]\nFs = 1.5\nF_S = 1.6\nf_static = 1.7\n", "f.toml");
              resolve_parameters(Model(), &c, "f.toml", {});
            }),
            "config file f.toml:3: [parameters] 'F_S' and 'Fs' (line 2) both set parameter Fs (give it once)");
  EXPECT_EQ(error_of([] { load_config("[sweep]\nt_end = 1\n\nt-end = 2\n", "f.toml"); }),
            "config file f.toml:4: [sweep] 't-end' and 't_end' (line 2) both set option --t-end (give it once)");
  // Different tables may each have their own.
  EXPECT_NO_THROW(load_config("[simulate]\nt_end = 1\n[sweep]\nt-end = 2\n", "f.toml"));
}

TEST_F(Config, UnderflowIsRefusedSubnormalsAreNumbers) {
  EXPECT_EQ(error_of([] { load_config("[parameters]\nk = 1_0.0e-400 # typo\n", "u.toml"); }),
            "config file u.toml:2: k = 1_0.0e-400 underflows to 0 (allowed: 0, or a magnitude of at least 5e-324)");
  EXPECT_EQ(load_config("[parameters]\nsigma2 = 1e-310\n", "u.toml").values[0].value, 1e-310);
  EXPECT_EQ(load_config("[parameters]\nsigma2 = 0.0e-999\n", "u.toml").values[0].value, 0.0);  // zero
  EXPECT_EQ(parse_number("1e-310").status, ParsedNumber::Status::ok);
  EXPECT_EQ(parse_number("1e-310").value, 1e-310);
  EXPECT_EQ(parse_number("1e-400").status, ParsedNumber::Status::underflow);
  EXPECT_EQ(parse_number("-1e400").status, ParsedNumber::Status::overflow);
  EXPECT_EQ(parse_number(" 1").status, ParsedNumber::Status::not_a_number);
  EXPECT_EQ(parse_number("1 ").status, ParsedNumber::Status::not_a_number);
  EXPECT_EQ(parse_number("").status, ParsedNumber::Status::not_a_number);
  EXPECT_EQ(parse_assignment("sigma2=1e-310").second, 1e-310);
}

TEST_F(Config, PathsThatAreNotFiles) {
  EXPECT_EQ(error_of([&] { load_config(dir); }),
            "config file " + dir.string() + ": is a folder, not a file (allowed: a TOML file)");
  EXPECT_EQ(error_of([] { load_config("/dev/null"); }),
            "config file /dev/null: is a character device, not a file (allowed: a TOML file)");
  // /proc files report size 0: read by streaming, so this is malformed TOML, not an empty file.
  EXPECT_EQ(error_of([] { load_config("/proc/self/cmdline"); }).rfind("config file /proc/self/cmdline:1:", 0), 0u);
}

// Found by fuzz_config (fuzz/regressions/config/toml-description-with-newline): toml++ quotes what
// it saw, newline included, and a quoted key may hold any character; every message stays one line.
TEST_F(Config, MessagesStayOneLine) {
  EXPECT_EQ(error_of([] { load_config("to = n\n", "n.toml"); }),
            "config file n.toml:1:7: malformed TOML: Error while parsing floating-point: expected "
            "'nan', saw 'n\\n'");
  // Parameter names are checked against the model when the parameters are resolved.
  const fs::path kp = write("k.toml", "[parameters]\n\"a\\nb\" = 1\n");
  const std::string key = error_of([&] { resolve_parameters(kp, {}); });
  EXPECT_EQ(key.find('\n'), std::string::npos) << key;
  EXPECT_NE(key.find("'a\\nb'"), std::string::npos) << key;
  EXPECT_EQ(one_line("a\nb\tc\x01\x7f" "d\xcf\x83"), "a\\nb\\tc\\x01\\x7fd\xcf\x83");  // UTF-8 kept
}
