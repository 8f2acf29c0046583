// Model files at their limits (models/file_model.hpp, docs/model_files.md, "Limits"): inputs of
// any length or depth, paths that are not files, units and names that would break the outputs,
// and messages that stay one line of valid UTF-8 with the place of the mistake.
//
// Oracles:
//   - long flat sums and products and long chains of definitions: their values in closed form
//     (n x, x^n, x + n y);
//   - deep nesting: 256 levels load and evaluate to the same nesting computed in C++, 257 are
//     refused at the first character of the operand that is 257 deep (its byte offset, known from
//     how the text was built);
//   - every refused input: its exact message, FILE:LINE:COLUMN counted from the text as written;
//     through the CLI, exit status 2 and that message as the one line on stderr.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_folder.hpp"
#include "input_error.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;
using stickslip::testing_cli::CliRun;
using stickslip::testing_cli::run;
using testing_input::error_of;
namespace fs = std::filesystem;

namespace {

// Two states; the expression of dy/dt is on line 6 and starts at column 6 (after `y = "`).
std::string with_dy(const std::string& expr, const std::string& before_equations = "") {
  return "[model]\nname = \"t\"\nstates = [\"x\", \"y\"]\n[model.equations]\nx = \"y\"\ny = \"" + expr +
         "\"\n" + before_equations;
}
constexpr int expr_column = 6;

std::string error_in(const std::string& text) {
  return error_of([&] { models::model_from_string(text, "m.toml"); });
}

// dy/dt of the model of `text` at x, y and the default parameters.
double dy_at(const std::string& text, double x, double y) {
  const Model m = models::model_from_string(text, "m.toml");
  Eigen::VectorXd w(2);
  w << x, y;
  return m.impl().rhs(m.defaults(), w)[1];
}

std::string repeat(const std::string& s, int n) {
  std::string r;
  for (int i = 0; i < n; ++i) r += s;
  return r;
}
std::string joined(const std::string& item, const std::string& sep, int n) {
  std::string r = item;
  for (int i = 1; i < n; ++i) r += sep + item;
  return r;
}

// How a message quotes an expression: whole up to 80 bytes, else its first 60 and a count.
std::string quoted(const std::string& text) {
  if (text.size() <= 80) return fmt::format("\"{}\"", text);
  return fmt::format("\"{}... ({} more bytes)\"", text.substr(0, 60), text.size() - 60);
}
std::string too_deep(const std::string& text, std::size_t offset, const std::string& file = "m.toml") {
  return file + ":6:" + std::to_string(expr_column + offset) + ": " + quoted(text) +
         " nests more than 256 levels deep here (allowed: at most 256 levels of parentheses, "
         "function calls, unary signs and powers)";
}

// The chain d0 = "x + y", d_i = "d_{i-1} + y": d_{n-1} = x + n y.
std::string chain_of_definitions(int n) {
  std::string t = "[model]\nname = \"t\"\nstates = [\"x\", \"y\"]\n[model.definitions]\nd0 = \"x + y\"\n";
  for (int i = 1; i < n; ++i) t += fmt::format("d{} = \"d{} + y\"\n", i, i - 1);
  return t + fmt::format("[model.equations]\nx = \"y\"\ny = \"-1e-6*d{} - x\"\n", n - 1);
}

class ModelFileLimits : public stickslip::testing_cli::Hardening {};

}  // namespace

// ---- length and depth ------------------------------------------------------------------------

TEST(ModelFileLength, LongFlatSumsProductsAndChainsOfDefinitionsLoad) {
  // 20000 terms: a tree 20000 deep on its left side, walked by the checker and the compiler.
  EXPECT_EQ(dy_at(with_dy(joined("x", " + ", 20000)), 1.5, 0.0), 20000 * 1.5);
  EXPECT_EQ(dy_at(with_dy(joined("x", "-", 20000)), 1.5, 0.0), 1.5 - 19999 * 1.5);
  // x^20000 as a product, each step one rounding: 2e4 roundings of 1.1e-16 relative at most.
  const double x = 1.00001;
  EXPECT_NEAR(dy_at(with_dy(joined("x", "*", 20000)), x, 0.0) / std::pow(x, 20000), 1.0, 1e-11);
  // (finite at the guess x = 0, as every expression must be)
  const double ex = 1e-5;
  EXPECT_NEAR(dy_at(with_dy(joined("(1 + x)", "/", 20000)), ex, 0.0) * std::pow(1 + ex, 19998), 1.0, 1e-11);
  // 20000 definitions, each using the one above: d19999 = x + 20000 y (integers, exact).
  EXPECT_DOUBLE_EQ(dy_at(chain_of_definitions(20000), 1.0, 2.0), -1e-6 * 40001 - 1.0);
}

TEST_F(ModelFileLimits, CliAnalyzesALongFlatSumAndALongChain) {
  const fs::path sum = write("s.toml", with_dy(joined("x", "+", 20000)));
  const CliRun r = run({"analyze", "--model", sum.string(), "--json", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
  // x' = y, y' = 20000 x: eigenvalues +-sqrt(20000), a saddle.
  EXPECT_NE(r.out.find("141.42135623730"), std::string::npos) << r.out.substr(0, 2000);
  const fs::path chain = write("c.toml", chain_of_definitions(20000));
  const CliRun c = run({"analyze", "--model", chain.string(), "--quiet"});
  EXPECT_EQ(c.status, 0) << c.err;
}

TEST(ModelFileDepth, TwoHundredFiftySixLevelsLoadAndOneMoreIsRefusedWhereItStarts) {
  // Parentheses: the operand inside the 257th is 257 deep; it starts at byte 257.
  EXPECT_EQ(dy_at(with_dy(repeat("(", 256) + "x" + repeat(")", 256)), 0.25, 0.0), 0.25);
  const std::string p = repeat("(", 257) + "x" + repeat(")", 257);
  EXPECT_EQ(error_in(with_dy(p)), too_deep(p, 257));
  // Unary signs: each opens a level; 256 minus signs are +x.
  EXPECT_EQ(dy_at(with_dy(repeat("-", 256) + "x"), 0.25, 0.0), 0.25);
  EXPECT_EQ(dy_at(with_dy(repeat("+-", 128) + "x"), 0.25, 0.0), 0.25);
  const std::string u = repeat("-", 257) + "x";
  EXPECT_EQ(error_in(with_dy(u)), too_deep(u, 257));
  // Powers (right-associative: each exponent one level down): 2^1^...^1 = 2.
  EXPECT_DOUBLE_EQ(dy_at(with_dy(fmt::format("2{}*x", repeat("^1", 256))), 0.25, 0.0), 0.5);
  const std::string w = joined("y", "^", 258);  // the 258th y is 257 deep, at byte 2 * 257
  EXPECT_EQ(error_in(with_dy(w)), too_deep(w, 2 * 257));
  // Function calls.
  double s = 0.25;
  for (int i = 0; i < 256; ++i) s = std::sin(s);
  EXPECT_DOUBLE_EQ(dy_at(with_dy(repeat("sin(", 256) + "x" + repeat(")", 256)), 0.25, 0.0), s);
  const std::string f = repeat("sin(", 257) + "x" + repeat(")", 257);
  EXPECT_EQ(error_in(with_dy(f)), too_deep(f, 4 * 257));
  // Mixed: -sin(+( opens four levels; 64 of them are 256, one more sign is 257 (at byte 256).
  double m = 0.25;
  for (int i = 0; i < 64; ++i) m = -std::sin(m);
  EXPECT_DOUBLE_EQ(dy_at(with_dy(repeat("-sin(+(", 64) + "x" + repeat("))", 64)), 0.25, 0.0), m);
  const std::string mixed = repeat("-sin(+(", 64) + "-x" + repeat("))", 64);
  EXPECT_EQ(error_in(with_dy(mixed)), too_deep(mixed, 7 * 64 + 1));
  // Spaces before the operand: the position is its first character.
  const std::string spaced = repeat("( ", 257) + "x" + repeat(")", 257);
  EXPECT_EQ(error_in(with_dy(spaced)), too_deep(spaced, 2 * 257));
}

TEST_F(ModelFileLimits, CliRefusesDeepNestingWithFileLineColumn) {
  const std::string parens = repeat("(", 14000) + "x" + repeat(")", 14000);
  const std::string minus = repeat("-", 100000) + "x";
  const std::string powers = joined("y", "^", 20000);
  const std::string calls = repeat("sin(", 20000) + "x" + repeat(")", 20000);
  const std::pair<std::string, std::size_t> cases[] = {{parens, 257}, {minus, 257}, {powers, 2 * 257}, {calls, 4 * 257}};
  for (const auto& [expr, offset] : cases) {
    const fs::path f = write("deep.toml", with_dy(expr));
    expect_error({"analyze", "--model", f.string()}, too_deep(expr, offset, f.string()));
  }
}

TEST(ModelFileLength, CycleThroughManyDefinitionsIsFoundAndShortened) {
  // d0 uses d19999, which uses d19998, ..., which uses d0: found without recursion, named with
  // its middle left out.
  std::string t = "[model]\nname = \"t\"\nstates = [\"x\"]\n[model.definitions]\nd0 = \"d19999\"\n";
  for (int i = 1; i < 20000; ++i) t += fmt::format("d{} = \"d{}\"\n", i, i - 1);
  t += "[model.equations]\nx = \"-x\"\n";
  EXPECT_EQ(error_in(t), "m.toml:5:7: cycle of definitions: d0 -> d19999 -> d19998 -> d19997 -> "
                         "d19996 -> d19995 -> ... (19989 more) ... -> d5 -> d4 -> d3 -> d2 -> d1 -> d0");
}

TEST(ModelFileLength, LoadingTimeGrowsLinearlyWithTheNumberOfDefinitions) {
  // Each definition is compiled once for the check that it is finite at the defaults (a program
  // per definition compiled the whole chain below it again: 5.2 s for 5000 in the Release build,
  // 16 times as long for 4 times as many). Four times as many definitions must take less than
  // eight times as long (linear: 4; quadratic: 16), each time the fastest of three, so that a
  // slower build (the sanitized one) or a busy machine changes both alike; both sizes are past
  // the caches (2000 against 8000 gave up to 9 on a busy machine). Measured in the Release build on a
  // busy machine: 30-35 ms for 4000, 125-160 ms for 16000.
  auto seconds = [](int n) {
    const std::string text = chain_of_definitions(n);
    double best = 1e300;
    for (int k = 0; k < 3; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      models::model_from_string(text, "m.toml");
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  const double small = seconds(4000), large = seconds(16000);
  EXPECT_LT(large, 8 * small) << small << " s for 4000 definitions, " << large << " s for 16000";
}

// ---- the file ----------------------------------------------------------------------------------

TEST_F(ModelFileLimits, ModelFilePathsThatAreNotFilesAreRefused) {
  const fs::path folder = dir / "folder.toml";
  fs::create_directory(folder);
  expect_error({"analyze", "--model", folder.string()},
               "model file " + folder.string() + ": is a folder, not a file (allowed: a TOML file)");
  const fs::path fifo = dir / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_error({"analyze", "--model", fifo.string()},
               "model file " + fifo.string() + ": is a FIFO (named pipe), not a file (allowed: a TOML file)");
  const fs::path zero = dir / "zero.toml";
  fs::create_symlink("/dev/zero", zero);
  expect_error({"analyze", "--model", zero.string()},
               "model file " + zero.string() + ": is a character device, not a file (allowed: a TOML file)");
  const fs::path missing = dir / "missing.toml";
  expect_error({"analyze", "--model", missing.string()},
               "model file " + missing.string() + ": cannot be read (no such file)");
  // Larger than 16 MiB (a sparse file: nothing written).
  const fs::path big = write("big.toml", "");
  fs::resize_file(big, (16u << 20) + 1);
  expect_error({"analyze", "--model", big.string()},
               "model file " + big.string() + ": larger than 16777216 bytes (allowed: a TOML file of "
               "at most 16777216 bytes)");
  // Through a config's [model] file, and through the library.
  const fs::path cfg = write("run.toml", "[model]\nfile = \"fifo.toml\"\n");
  expect_error({"analyze", "--config", cfg.string()},
               "model file " + fifo.string() + ": is a FIFO (named pipe), not a file (allowed: a TOML file)");
  EXPECT_EQ(error_of([&] { models::load_model_file(dir); }),
            "model file " + dir.string() + ": is a folder, not a file (allowed: a TOML file)");
}

// ---- names and units ---------------------------------------------------------------------------

TEST_F(ModelFileLimits, UnitsThatWouldBreakACsvHeaderAreRefused) {
  const std::string head = "[model]\nname = \"t\"\nstates = [\"x\", \"y\"]\n";
  const std::string eqs = "[model.equations]\nx = \"y\"\ny = \"-x\"\n";
  // The position is the unit's string (line 4: `units = [` is 9 characters).
  EXPECT_EQ(error_in(head + "units = [\"m,evil\", \"m/s\"]\n" + eqs),
            "m.toml:4:10: state x unit \"m,evil\" holds ',' (allowed in a unit: printable characters "
            "but , \" and $, e.g. \"N*s/m\")");
  EXPECT_EQ(error_in(head + "units = [\"m\", \"m/s\\nzzz\"]\n" + eqs),
            "m.toml:4:15: state y unit \"m/s\\nzzz\" holds '\\n' (allowed in a unit: printable "
            "characters but , \" and $, e.g. \"N*s/m\")");
  EXPECT_EQ(error_in(head + "units = [\"m\", \"\\\"m\"]\n" + eqs),
            "m.toml:4:15: state y unit \"\"m\" holds '\"' (allowed in a unit: printable characters "
            "but , \" and $, e.g. \"N*s/m\")");
  EXPECT_EQ(error_in(head + "units = [\"$m$\", \"m\"]\n" + eqs),
            "m.toml:4:10: state x unit \"$m$\" holds '$' (allowed in a unit: printable characters "
            "but , \" and $, e.g. \"N*s/m\")");
  EXPECT_EQ(error_in(head + "units = [\"m\\u2028\", \"m\"]\n" + eqs),
            "m.toml:4:10: state x unit \"m\\u2028\" holds U+2028 (a control character or line "
            "separator) (allowed in a unit: printable characters but , \" and $, e.g. \"N*s/m\")");
  // A parameter's and a switching function's unit.
  EXPECT_EQ(error_in(head + "[model.parameters]\nk = {value = 1.0, unit = \"N\\tm\"}\n" + eqs),
            "m.toml:5:26: parameter k unit \"N\\tm\" holds '\\t' (allowed in a unit: printable "
            "characters but , \" and $, e.g. \"N*s/m\")");
  EXPECT_EQ(error_in(head + eqs + "[model.switching]\nv = {expression = \"y\", unit = \"m/s,\"}\n"),
            "m.toml:8:31: switching v unit \"m/s,\" holds ',' (allowed in a unit: printable "
            "characters but , \" and $, e.g. \"N*s/m\")");
  // Any other printable character is a unit: N*s/m, m/s^2, µm, °C, [1].
  const Model ok = models::model_from_string(
      head + "units = [\"µm\", \"m/s^2 [SI]\"]\n[model.parameters]\nk = {value = 1.0, unit = \"°C\"}\n" + eqs);
  EXPECT_EQ(ok.info().states[0].unit, "µm");
  EXPECT_EQ(ok.info().states[1].unit, "m/s^2 [SI]");
  // Through the CLI: exit 2, nothing written.
  const fs::path f = write("u.toml", head + "units = [\"m,evil\", \"m/s\\nzzz\"]\n" + eqs);
  expect_error({"simulate", "--model", f.string(), "--t-end", "1"},
               f.string() + ":4:10: state x unit \"m,evil\" holds ',' (allowed in a unit: printable "
               "characters but , \" and $, e.g. \"N*s/m\")");
}

TEST_F(ModelFileLimits, NamesMustBeNames) {
  const std::string head = "[model]\nname = \"t\"\nstates = [\"x\", \"y\"]\n";
  const std::string eqs = "[model.equations]\nx = \"y\"\ny = \"-x\"\n";
  const std::string rule = " is not a name (allowed: a letter or _, then letters, digits and _)";
  EXPECT_EQ(error_in(head + "[model.parameters]\n\"\" = 1.0\n" + eqs), "m.toml:5:1: parameter name ''" + rule);
  EXPECT_EQ(error_in(head + "[model.parameters]\n\"a=b\" = 1.0\n" + eqs), "m.toml:5:1: parameter name 'a=b'" + rule);
  EXPECT_EQ(error_in(head + "[model.parameters]\n\"k\\n\" = 1.0\n" + eqs), "m.toml:5:1: parameter name 'k\\n'" + rule);
  EXPECT_EQ(error_in(head + "[model.definitions]\n\"v r\" = \"y\"\n" + eqs), "m.toml:5:1: definition name 'v r'" + rule);
  EXPECT_EQ(error_in(head + eqs + "[model.switching]\n\"v-r\" = \"y\"\n"), "m.toml:8:1: switching function name 'v-r'" + rule);
  // A state's position is its own string in the list; non-ASCII letters are not name letters.
  EXPECT_EQ(error_in("[model]\nname = \"t\"\nstates = [\"x\", \"1y\"]\n" + eqs), "m.toml:3:16: state name '1y'" + rule);
  EXPECT_EQ(error_in("[model]\nname = \"t\"\nstates = [\"x\", \"yµ\"]\n" + eqs), "m.toml:3:16: state name 'yµ'" + rule);
  // A parameter's name is a name --set can give (before, "a=b" was accepted and could not be set).
  const fs::path f = write("p.toml", head + "[model.parameters]\n\"a=b\" = 1.0\n" + eqs);
  expect_error({"analyze", "--model", f.string(), "--set", "a=b=2"}, f.string() + ":5:1: parameter name 'a=b'" + rule);
}

// ---- messages ----------------------------------------------------------------------------------

TEST(ModelFileMessages, ByteOrderMarkIsAcceptedAtTheStartAndNamedInAnExpression) {
  const std::string bom = "\xEF\xBB\xBF";
  EXPECT_EQ(dy_at(bom + with_dy("-3*x"), 1.0, 0.0), -3.0);
  // Positions on the first line are not shifted by it.
  EXPECT_EQ(error_in(bom + "[modl]\n"), "m.toml:1:2: a model file has one table, [model]; 'modl' is not allowed");
  EXPECT_EQ(error_in(with_dy(bom + "x")),
            "m.toml:6:6: syntax error in \"\\ufeffx\": unexpected U+FEFF (a byte-order mark, invisible "
            "in most editors) (allowed: numbers, names, + - * / ^, parentheses, function calls)");
}

TEST(ModelFileMessages, NonAsciiCharacterIsShownWhole) {
  EXPECT_EQ(error_in(with_dy("-x*µ")),
            "m.toml:6:9: syntax error in \"-x*µ\": expected operand, found 'µ' (U+00B5)");
  EXPECT_EQ(error_in(with_dy("σ*x")),
            "m.toml:6:6: syntax error in \"σ*x\": unexpected 'σ' (U+03C3) (allowed: numbers, names, "
            "+ - * / ^, parentheses, function calls)");
  EXPECT_EQ(error_in(with_dy("x + 😀")),
            "m.toml:6:10: syntax error in \"x + 😀\": expected term, found '😀' (U+1F600)");
}

TEST(ModelFileMessages, WhatIsExpectedIsNamedInWords) {
  // X3 named an unnamed rule by its mangled C++ type ("expected N5boost6spirit2x34listI...").
  EXPECT_EQ(error_in(with_dy("sin()")), "m.toml:6:10: syntax error in \"sin()\": expected argument, found ')'");
  EXPECT_EQ(error_in(with_dy("max(x, )")), "m.toml:6:13: syntax error in \"max(x, )\": expected expression, found ')'");
  EXPECT_EQ(error_in(with_dy("sin(x")), "m.toml:6:11: syntax error in \"sin(x\": expected ')', found the end of the expression");
}

TEST(ModelFileMessages, NonFiniteParameterBoundIsRefusedAtItsPosition) {
  const std::string head = "[model]\nname = \"t\"\nstates = [\"x\"]\n[model.parameters]\n";
  const std::string eqs = "[model.equations]\nx = \"-k*x\"\n";
  EXPECT_EQ(error_in(head + "k = {value = 1.0, min = nan}\n" + eqs),
            "m.toml:5:25: parameter k min = nan is not a finite number (allowed: a finite number; "
            "leave min out for no lower bound)");
  EXPECT_EQ(error_in(head + "k = {value = 1.0, max = -inf}\n" + eqs),
            "m.toml:5:25: parameter k max = -inf is not a finite number (allowed: a finite number; "
            "leave max out for no upper bound)");
}

TEST(ModelFileMessages, NumberOutOfTheRangeOfADoubleIsRefusedAtItsPosition) {
  EXPECT_EQ(error_in(with_dy("-x*1e400")),
            "m.toml:6:9: the number 1e400 in \"-x*1e400\" is out of the range of a double (allowed: "
            "a magnitude of at most 1.7976931348623157e+308)");
  EXPECT_EQ(error_in(with_dy("-x*1.7976931348623159e308")),
            "m.toml:6:9: the number 1.7976931348623159e308 in \"-x*1.7976931348623159e308\" is out of "
            "the range of a double (allowed: a magnitude of at most 1.7976931348623157e+308)");
  EXPECT_EQ(error_in(with_dy("-x - 0.001e-398")),
            "m.toml:6:11: the number 0.001e-398 in \"-x - 0.001e-398\" underflows to 0 (allowed: 0, "
            "or a magnitude of at least 5e-324)");
  // In range: the largest double, a subnormal, zero with any exponent.
  EXPECT_EQ(dy_at(with_dy("1.7976931348623157e308*x"), 1.0, 0.0), 1.7976931348623157e308);
  EXPECT_EQ(dy_at(with_dy("1e-310*x"), 1.0, 0.0), 1e-310);
  EXPECT_EQ(dy_at(with_dy("0e-999*x - x"), 1.0, 0.0), -1.0);
}

TEST(ModelFileMessages, NumbersAreReadCorrectlyRounded) {
  // sqrt(1e5) as the configs write it: the nearest double (Spirit's own reader is 14 ulp off),
  // and digits beyond a double's precision rounded once.
  EXPECT_EQ(dy_at(with_dy("316.22776601683796*x"), 1.0, 0.0), 316.22776601683796);
  EXPECT_EQ(dy_at(with_dy("123456789012345678901234567890*x"), 1.0, 0.0), 123456789012345678901234567890.0);
  EXPECT_EQ(dy_at(with_dy(".5*x + 1.*x + 2.e1*x"), 1.0, 0.0), 21.5);
}
