#include "commands.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "distributed.hpp"  // is_output_rank
#include "staging.hpp"
#include "stickslip/io/config.hpp"
#include "stickslip/models/compiled_model.hpp"
#include "stickslip/version.hpp"

namespace stickslip::cli {

namespace {
// Text as the user typed it, for messages: quoted when it is empty or has spaces.
std::string echo(const std::string& text) {
  if (!text.empty() && text.find_first_of(" \t") == std::string::npos) return text;
  return "'" + text + "'";
}
}  // namespace

void add_common_options(CLI::App& sub, CommonOptions& o) {
  o.app = &sub;
  sub.add_option("--model", o.model,
                 "Model by name (default belt, the paper's; `stickslip models` lists them), or a "
                 "model file FILE.toml (docs/model_files.md)");
  sub.add_option("--model-option", o.model_options,
                 "Model option KEY=VALUE, e.g. friction=lugre_vd or blocks=5 (repeatable); for a model "
                 "file of 2 to 24 states, backend=compiled compiles it to C++ once (cached) for built-in "
                 "speed (other sizes run in the interpreter, with a notice)")
      ->take_all();
  sub.add_option_function<std::string>(
         "--config",
         [&o](const std::string& path) {
           if (path.empty())
             throw InputError("--config '' is empty (allowed: the path of a TOML file)");
           o.config = path;
         },
         "TOML file with [model] and [parameters] tables (see docs/cli.md)")
      ->type_name("FILE");
  sub.add_option("--set", o.set,
                 "Override one parameter of the model, NAME=VALUE (repeatable; after --config)")
      ->take_all();
  sub.add_option_function<std::string>(
         "--out",
         [&o](const std::string& dir) {
           // Under mpirun only rank 0 writes --out: the others' file system (another node's) has
           // no say in it.
           if (is_output_rank()) check_out_folder(dir);
           o.out = dir;
         },
         "Folder for the CSV tables and summary.json, replaced as a whole when the run succeeds "
         "(it must be new, empty, or a previous stickslip output)")
      ->type_name("DIR");
  sub.add_flag("--json", o.json, "Print the summary as one JSON object on stdout");
  sub.add_flag("--quiet", o.quiet, "No progress on stderr");
}

long long parse_count(const std::string& text, const std::string& option, long long min,
                      long long max) {
  const std::string allowed = fmt::format("allowed: an integer from {} to {}", min, max);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;  // from_chars takes '-' but not '+'
  long long v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (first == last || end != last || (ec != std::errc() && ec != std::errc::result_out_of_range))
    throw InputError(fmt::format("{} {} is not an integer ({})", option, echo(text), allowed));
  // Values from 0 to min - 1 are left to the check where the value is used (the library's, or the
  // command's own): Python's bindings make the same check, and its message is the same from both
  // (docs/python.md). Negative, overflowing and oversized values never get that far.
  if (ec == std::errc::result_out_of_range || v < std::min(min, 0LL) || v > max)
    throw InputError(fmt::format("{} {} is out of range ({})", option, echo(text), allowed));
  return v;
}

double parse_finite(const std::string& text, const std::string& option) {
  const ParsedNumber v = parse_number(text);
  switch (v.status) {
    case ParsedNumber::Status::ok:
      if (std::isfinite(v.value)) return v.value;
      throw InputError(fmt::format("{} {} is not a finite number (allowed: a finite number)", option,
                                   echo(text)));
    case ParsedNumber::Status::underflow:
      throw InputError(fmt::format("{} {} underflows to 0 (allowed: 0, or a magnitude of at least "
                                   "{})", option, echo(text), std::numeric_limits<double>::denorm_min()));
    case ParsedNumber::Status::overflow:
      throw InputError(fmt::format("{} {} overflows (allowed: a finite number)", option, echo(text)));
    default:
      throw InputError(fmt::format("{} {} is not a number (allowed: a finite number)", option,
                                   echo(text)));
  }
}

CLI::Option* add_count_option(CLI::App& sub, const std::string& name,
                              std::function<void(long long)> set, long long current,
                              std::string description, long long min, long long max) {
  description += fmt::format(" ({} .. {})", min, max);
  return sub
      .add_option_function<std::string>(
          name, [name, set = std::move(set), min, max](const std::string& text) {
            set(parse_count(text, name, min, max));
          },
          std::move(description))
      ->type_name("INT")
      ->default_str(std::to_string(current));
}

CLI::Option* add_number_option(CLI::App& sub, const std::string& name,
                               std::function<void(double)> set, std::string default_text,
                               std::string description) {
  auto* opt = sub.add_option_function<std::string>(
                     name, [name, set = std::move(set)](const std::string& text) {
                       set(parse_finite(text, name));
                     },
                     std::move(description))
                  ->type_name("FLOAT");
  if (!default_text.empty()) opt->default_str(default_text);
  return opt;
}

namespace {
// Options set from a config table, and where (for with_config_origin).
std::vector<std::pair<std::string, std::string>>& config_origins() {
  static std::vector<std::pair<std::string, std::string>> v;
  return v;
}

// The config key of an option: "--t-end" -> "t_end".
std::string config_key(const std::string& option) {
  std::string key = option.rfind("--", 0) == 0 ? option.substr(2) : option;
  std::replace(key.begin(), key.end(), '-', '_');
  return key;
}

// Options that are not settings of the command, so not keys of its table.
bool is_table_option(const std::string& option) {
  return option.rfind("--", 0) == 0 && option != "--config" && option != "--set" &&
         option != "--help" && option != "--model" && option != "--model-option";
}

// The [<command>] table of the config file: each key names an option of the subcommand (without
// the leading dashes; '_' and '-' alike). Command-line values win; a key the command does not have,
// or a value the option rejects, is an error at the key's line.
void apply_command_table(const CommonOptions& o, const ConfigValues& cfg) {
  if (o.config.empty() || o.app == nullptr) return;
  const std::string table = o.app->get_name();
  const auto it = cfg.settings.find(table);
  if (it == cfg.settings.end()) return;
  for (const ConfigSetting& s : it->second) {
    std::string name = s.key;
    std::replace(name.begin(), name.end(), '_', '-');
    const std::string at = fmt::format("config file {}:{}", o.config, s.line);
    CLI::Option* opt =
        is_table_option("--" + name) ? o.app->get_option_no_throw("--" + name) : nullptr;
    if (opt == nullptr) {
      std::string keys;
      for (const CLI::Option* c : o.app->get_options())
        if (is_table_option(c->get_name()))
          keys += (keys.empty() ? "" : ", ") + config_key(c->get_name());
      throw InputError(fmt::format("{}: [{}] has no key '{}' (the options of '{}': {})", at, table,
                                   s.key, table, keys));
    }
    if (opt->count() > 0) continue;  // given on the command line
    config_origins().emplace_back("--" + name, fmt::format("{}, [{}] {}", at, table, s.key));
    try {
      // A flag's value goes through the flag's own meaning, as on the command line: for a
      // negating name (--no-error-estimate) `true` stores false. (add_result of the raw text
      // would store `true` for `no_error_estimate = true`.)
      opt->add_result(opt->get_expected_min() == 0 ? opt->get_flag_value(name, s.text) : s.text);
      opt->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(fmt::format("{}: [{}] {} = {}: {}", at, table, s.key, s.text, e.what()));
    } catch (const InputError& e) {  // the checks of add_count_option, add_number_option, --out
      throw InputError(fmt::format("{}: [{}] {} = {}: {}", at, table, s.key, s.text, e.what()));
    }
  }
}
}  // namespace

Parameters resolve(const CommonOptions& o) {
  ConfigValues cfg;
  if (!o.config.empty()) cfg = load_config(o.config);
  ModelOptions options;
  for (const std::string& text : o.model_options) options.push_back(parse_model_option(text));
  models::set_compile_notices(!o.quiet);  // "compiling the model file ..." (compiled backend)
  const Model model = resolve_model(o.model, options, o.config.empty() ? nullptr : &cfg, o.config);
  Parameters p = resolve_parameters(model, o.config.empty() ? nullptr : &cfg, o.config, o.set);
  apply_command_table(o, cfg);
  return p;
}

std::string with_config_origin(const std::string& message) {
  if (message.rfind("config file ", 0) == 0) return message;  // already says where
  for (const auto& [option, where] : config_origins())
    if (message.rfind(option + " ", 0) == 0 || message.rfind(option.substr(2) + " ", 0) == 0 ||
        message.find(" " + option + " ") != std::string::npos)
      return message + " (set at " + where + ")";
  return message;
}

void require_given(const CommonOptions& o, const std::string& option) {
  if (o.app == nullptr || o.app->get_option(option)->count() > 0) return;
  throw InputError(fmt::format("{} is required: give it on the command line, or as {} in the [{}] "
                               "table of --config", option, config_key(option), o.app->get_name()));
}

void Outputs::add(std::string filename, std::string text) {
  files_.emplace_back(std::move(filename), std::move(text));
}

void Outputs::add_csv(std::string filename, const CsvTable& table) {
  add(std::move(filename), to_csv(table));
}

void Outputs::commit(const CommonOptions& o, const nlohmann::json& summary,
                     const std::string& text, const Finish& finish) {
  // Every text first: a summary that cannot be written as JSON fails before any file exists.
  const std::string json_file = summary.dump(2) + "\n";
  const std::string json_line = o.json ? summary.dump() : std::string();
  if (!o.out.empty()) {
    StagedFolder folder(o.out);
    for (const auto& [name, body] : files_) folder.write(name, body);
    folder.write("summary.json", json_file);
    if (finish) finish(folder.path());
    folder.commit();
  }
  if (o.json)
    std::cout << json_line << std::endl;
  else if (!o.quiet)
    std::cout << text << std::flush;
}

namespace {
std::string python_dir() {
  if (const char* env = std::getenv("STICKSLIP_PYTHON_DIR")) return env;
  return STICKSLIP_PYTHON_DIR;
}
// The interpreter that draws the figures: the build's (with numpy and matplotlib), or another one.
std::string python_interpreter() {
  if (const char* env = std::getenv("STICKSLIP_PYTHON"); env != nullptr && *env != '\0') return env;
  return STICKSLIP_PYTHON;
}
}  // namespace

void draw_figures(const std::string& kind, const std::filesystem::path& staging,
                  const std::vector<std::string>& stems, bool quiet) {
  const std::vector<std::string> cmd = {python_interpreter(), python_dir() + "/stickslip/plot.py", kind,
                                        staging.string()};
  try {
    run_child(cmd, quiet);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("drawing the figures failed: {} (is python3-matplotlib "
                                         "installed for {}?)", e.what(), cmd[0]));
  }
  for (const std::string& stem : stems)
    for (const char* ext : {".png", ".svg"})
      if (!std::filesystem::is_regular_file(staging / (stem + ext)))
        throw std::runtime_error(fmt::format("drawing the figures failed: {} did not write {}{}", cmd[1],
                                             stem, ext));
}

Progress::Progress(std::string label, bool quiet, bool estimate)
    : label_(std::move(label)), quiet_(quiet), estimate_(estimate) {}

std::string duration_text(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {} s", s / 60, s % 60);
  const long m = (s + 30) / 60;
  return fmt::format("{} h {} min", m / 60, m % 60);
}

void Progress::update(double fraction) {
  if (quiet_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int pct = static_cast<int>(100.0 * fraction);
  const auto now = std::chrono::steady_clock::now();
  if (first_ < 0) {
    first_ = fraction;
    first_time_ = now;
  }
  // A new line when the percentage changes; with an estimate also once a second (the time left
  // moves between percentages of a long job).
  const bool tick = estimate_ && now - last_time_ >= std::chrono::seconds(1);
  if (pct == last_ && !tick) return;
  last_ = pct;
  last_time_ = now;
  std::string line = fmt::format("{}: {}%", label_, pct);
  const double elapsed = std::chrono::duration<double>(now - first_time_).count();
  // The rate once it means something: a second of work and a percent of the job since the first
  // update.
  if (estimate_ && elapsed >= 1.0 && fraction - first_ >= 0.01 && fraction < 1.0)
    line += fmt::format(", about {} left", duration_text(elapsed * (1.0 - fraction) / (fraction - first_)));
  const std::size_t w = line.size();
  if (line.size() < width_) line.append(width_ - line.size(), ' ');
  width_ = w;
  std::cerr << "\r" << line << std::flush;
}

void Progress::done() {
  if (quiet_) return;
  std::string line = label_ + ": done";
  if (line.size() < width_) line.append(width_ - line.size(), ' ');
  std::cerr << "\r" << line << std::endl;
}

std::string state_text(const Eigen::VectorXd& w, const ModelInfo& model) {
  std::string out;
  for (std::size_t i = 0; i < model.states.size() && Eigen::Index(i) < w.size(); ++i)
    out += fmt::format("{}{} = {}{}", out.empty() ? "" : ", ", model.states[i].name,
                       w[Eigen::Index(i)], unit_suffix(model.states[i].unit));
  return out;
}

void add_state_columns(CsvTable& t, const ModelInfo& model,
                       const std::vector<Eigen::VectorXd>& states) {
  for (std::size_t i = 0; i < model.states.size(); ++i) {
    std::vector<double> col;
    col.reserve(states.size());
    for (const auto& w : states) col.push_back(w[Eigen::Index(i)]);
    t.add_column(model.states[i].name, model.states[i].unit, std::move(col));
  }
}

std::pair<double, double> parse_range(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  auto num = [&](const std::string& s) {
    const ParsedNumber v = parse_number(s);
    if (v.status != ParsedNumber::Status::ok || !std::isfinite(v.value))
      throw InputError(fmt::format("{} '{}' is not A:B with finite numbers A < B", option, text));
    return v.value;
  };
  if (colon == std::string::npos)
    throw InputError(fmt::format("{} '{}' is not A:B with numbers A < B", option, text));
  return {num(text.substr(0, colon)), num(text.substr(colon + 1))};
}

namespace {
std::vector<std::string>& argv_store() {
  static std::vector<std::string> a;
  return a;
}
std::vector<std::pair<int, CommandSetup>>& registry() {
  static std::vector<std::pair<int, CommandSetup>> r;
  return r;
}
}  // namespace

const std::vector<std::string>& argv() { return argv_store(); }
void set_argv(int argc, char** av) { argv_store().assign(av, av + argc); }

bool register_command(int order, CommandSetup setup) {
  registry().emplace_back(order, setup);
  return true;
}

std::vector<CommandSetup> registered_commands() {
  auto r = registry();
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CommandSetup> out;
  for (const auto& [o, s] : r) out.push_back(s);
  return out;
}

namespace {
bool parse_only_mode = false;
struct ParseOnlyStop {};  // not a std::exception: nothing but run() catches it

// Well-formed UTF-8 (Unicode 15, Table 3-7): no overlong forms, no surrogates, <= U+10FFFF.
bool valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;  // continuation bytes
    unsigned char lo = 0x80, hi = 0xBF;  // range of the first continuation byte
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // beyond U+10FFFF
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;  // truncated sequence
    if (b(i + 1) < lo || b(i + 1) > hi) return false;
    for (std::size_t k = 2; k <= n; ++k)
      if (b(i + k) < 0x80 || b(i + k) > 0xBF) return false;
    i += n + 1;
  }
  return true;
}

// Bytes as \xNN where they are not printable ASCII (a message must not carry them).
std::string escape_bytes(std::string_view s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7F) out += ch;
    else out += fmt::format("\\x{:02x}", c);
  }
  return out;
}
}  // namespace

void set_parse_only(bool on) { parse_only_mode = on; }

void start_computation() {
  if (parse_only_mode) throw ParseOnlyStop{};
}

int run(int argc, char** argv, std::ostream& out, std::ostream& err) {
  for (int i = 1; i < argc; ++i)
    if (!valid_utf8(argv[i])) {
      err << fmt::format("stickslip: error: argument {} '{}' is not valid UTF-8 (allowed: UTF-8 "
                         "text; summary.json records the command line as JSON)\n",
                         i, escape_bytes(argv[i]));
      return 2;
    }
  set_argv(argc, argv);
  config_origins().clear();
  CLI::App app{"stickslip: stability and bifurcation analysis of friction oscillators; by default "
               "the paper's mass on a moving belt with LuGre friction and the Stribeck effect "
               "(`stickslip models` lists the models; see docs/)."};
  app.set_version_flag("--version", std::string("stickslip ") + stickslip::version);
  app.require_subcommand(1);
  for (auto setup : registered_commands()) setup(app);
  // Under mpirun every process parses the same command line and fails the same way: rank 0 alone
  // prints the one line (basin and map agree on failures in their checks: distributed.hpp).
  std::ostringstream silenced;
  std::ostream& report = is_output_rank() ? err : silenced;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {  // one_line: an argument may hold a newline
    report << "stickslip: error: " + one_line(e.what()) + "\n";  // one write: mpirun relays it whole
    return 2;
  } catch (const InputError& e) {
    report << "stickslip: error: " + one_line(with_config_origin(e.what())) + "\n";
    return 2;
  } catch (const ParseOnlyStop&) {
    return 0;
  } catch (const std::exception& e) {
    report << "stickslip: failure: " + one_line(e.what()) + "\n";
    return 1;
  }
  return 0;
}

}  // namespace stickslip::cli
