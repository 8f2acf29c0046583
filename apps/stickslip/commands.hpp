// Shared machinery of the stickslip subcommands: registration, the common options
// (--config, --set, --out, --json, --quiet), output collection and progress on stderr.
// Each subcommand lives in cmd_<name>.cpp and registers itself with STICKSLIP_COMMAND.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip::cli {

struct CommonOptions {
  CLI::App* app = nullptr;  ///< the subcommand (set by add_common_options)
  std::string model;                       ///< --model NAME (empty: the config's or the default)
  std::vector<std::string> model_options;  ///< --model-option KEY=VALUE
  std::string config;
  std::vector<std::string> set;
  std::string out;
  bool json = false;
  bool quiet = false;
};

/// Adds --model, --model-option, --config, --set, --out, --json, --quiet to a subcommand. An empty --config or --out is an
/// error, and so is an --out that cannot be replaced as a whole (check_out_folder, staging.hpp):
/// both are checked when the command line is parsed, before anything is computed.
void add_common_options(CLI::App& sub, CommonOptions& o);

/// A count option (samples, grid points, steps, threads): a decimal integer in [min, max]. Anything
/// else ("-1", "1.5", "1e3", "", "99999999999999999999") is bad input whose message echoes the
/// text as typed: "--n -1 is out of range (allowed: an integer from 2 to 10000000)". The range is
/// appended to the --help text. Values from a config table go through the same check. A value
/// from 0 to min - 1 is passed on: the check where it is used (library or command, shared with the
/// Python bindings) rejects it with the message Python gives too; every count option has one.
CLI::Option* add_count_option(CLI::App& sub, const std::string& name,
                              std::function<void(long long)> set, long long current,
                              std::string description, long long min, long long max);
template <class T>
CLI::Option* add_count_option(CLI::App& sub, const std::string& name, T& target,
                              std::string description, long long min, long long max) {
  static_assert(std::is_integral_v<T>);
  if (max < min || static_cast<unsigned long long>(max) >
                       static_cast<unsigned long long>(std::numeric_limits<T>::max()))
    throw std::logic_error("add_count_option " + name + ": bad bounds");
  return add_count_option(
      sub, name, [&target](long long v) { target = static_cast<T>(v); },
      static_cast<long long>(target), std::move(description), min, max);
}

/// A number option (a value, a step size, a tolerance): a finite number as strtod reads it (whole
/// text; subnormal values accepted). "inf", "nan", "", "1e999", "1e-400" are bad input echoing the
/// text. Ranges beyond finiteness are checked where the value is used.
CLI::Option* add_number_option(CLI::App& sub, const std::string& name,
                               std::function<void(double)> set, std::string default_text,
                               std::string description);
template <class T>
CLI::Option* add_number_option(CLI::App& sub, const std::string& name, T& target,
                               std::string description) {
  std::string shown;
  if constexpr (std::is_same_v<T, double>)
    if (std::isfinite(target)) shown = format_double(target);
  return add_number_option(
      sub, name, [&target](double v) { target = v; }, shown, std::move(description));
}

/// The integer in `text` for `option`, or InputError echoing the text (add_count_option's parser).
long long parse_count(const std::string& text, const std::string& option, long long min, long long max);
/// The finite number in `text` for `option`, or InputError echoing the text.
double parse_finite(const std::string& text, const std::string& option);

/// The model (--model and --model-option, else the config's [model], else the default), its
/// defaults, then --config, then --set: the Parameters carry their model. Also applies the config
/// file's table named after the subcommand ([simulate] t_end = 50 acts as --t-end 50) to every
/// option not given on the command line. @throws InputError (file:line for a config key that is
/// unknown or has a bad value).
Parameters resolve(const CommonOptions& o);

/// An error message, with "(set at config file F:L, [table] key)" appended when it is about an
/// option whose value came from the config file's command table (checked later than it was read).
std::string with_config_origin(const std::string& message);

/// @throws InputError unless `option` was given on the command line or in the config table.
void require_given(const CommonOptions& o, const std::string& option);

/// Output files of one run. Nothing is written until commit(): a failed run leaves nothing behind.
class Outputs {
 public:
  /// Called with the staging folder after the files are in it and before it replaces --out (e.g.
  /// reproduce draws its figures there); an exception aborts the run, --out stays as it was.
  using Finish = std::function<void(const std::filesystem::path& staging)>;

  void add(std::string filename, std::string text);
  void add_csv(std::string filename, const CsvTable& table);
  /// With --out: every file and summary.json into a staging folder, then that folder replaces
  /// --out in one step (staging.hpp). With --json, print the summary on stdout; otherwise print
  /// `text` (a human summary) unless --quiet.
  void commit(const CommonOptions& o, const nlohmann::json& summary, const std::string& text,
              const Finish& finish = {});

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

/// A progress line on stderr ("label: 42%"), silent with --quiet. With `estimate` (work in chunks
/// of similar cost: basin, map) the line also says the time left ("label: 42%, about 3 min 10 s
/// left"), extrapolated from the rate since the first update: the chunks a resumed run restores
/// from its checkpoint arrive before it and do not count as speed.
class Progress {
 public:
  Progress(std::string label, bool quiet, bool estimate = false);
  void update(double fraction);
  void done();

 private:
  std::string label_;
  bool quiet_, estimate_;
  int last_ = -1;
  std::chrono::steady_clock::time_point first_time_{}, last_time_{};
  double first_ = -1;        // the fraction at the first update
  std::size_t width_ = 0;    // the last line's length (a shorter line blanks the rest)
};

/// "12 s", "3 min 10 s", "2 h 5 min": a duration for a progress line.
std::string duration_text(double seconds);

/// "x = 0.01 m, y = 0 m/s, z = 1.1e-05 m": a state with the model's names and units.
std::string state_text(const Eigen::VectorXd& w, const ModelInfo& model);

/// The model's state columns (name, unit) of a CSV table from rows of states.
void add_state_columns(CsvTable& t, const ModelInfo& model,
                       const std::vector<Eigen::VectorXd>& states);

/// Parse "A:B" for a range option. @throws InputError naming the option.
std::pair<double, double> parse_range(const std::string& text, const std::string& option);

/// Draw figures with python/stickslip/plot.py KIND STAGING (the build's interpreter, or
/// $STICKSLIP_PYTHON; $STICKSLIP_PYTHON_DIR for the package) into the staging folder of
/// Outputs::commit; each stem must then exist as .png and .svg. @throws std::runtime_error naming
/// what failed (a failed plot fails the run; --out stays as it was).
void draw_figures(const std::string& kind, const std::filesystem::path& staging,
                  const std::vector<std::string>& stems, bool quiet);

/// The argv of this run (for metadata).
const std::vector<std::string>& argv();
void set_argv(int argc, char** argv);

using CommandSetup = void (*)(CLI::App& app);
bool register_command(int order, CommandSetup setup);
std::vector<CommandSetup> registered_commands();

/// The whole command line tool (main() is this): build the app from the registered commands,
/// parse, run. Returns the exit status: 0, 1 (a failure of the tool or its environment), 2 (bad
/// input: one line on `err`). Arguments that are not valid UTF-8 are bad input, refused before
/// parsing (summary.json records the command line as JSON text).
int run(int argc, char** argv, std::ostream& out = std::cout, std::ostream& err = std::cerr);

/// Parse-only mode, for the fuzz harness fuzz/fuzz_cli.cpp (not reachable from the command line):
/// run() parses and applies every option, the config file and its command table, and each
/// command's own checks, and stops where the command calls start_computation(), returning 0.
void set_parse_only(bool on);
/// Each command calls this after its checks, right before the computation.
void start_computation();

}  // namespace stickslip::cli

#define STICKSLIP_CONCAT2(a, b) a##b
#define STICKSLIP_CONCAT(a, b) STICKSLIP_CONCAT2(a, b)
/// Register a subcommand setup function; `order` sets its place in --help.
#define STICKSLIP_COMMAND(order, fn) \
  static const bool STICKSLIP_CONCAT(registered_, __LINE__) = ::stickslip::cli::register_command(order, fn)
