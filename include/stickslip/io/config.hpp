// Resolving the model and the parameters of a run: the model (default: the paper's belt with
// LuGre friction), its defaults, then a TOML config file, then NAME=VALUE overrides (the CLI's
// repeatable --set), later ones winning.
//
// Config file format (docs/cli.md):
//     [model]                       optional; the CLI's --model / --model-option win
//     name = "belt_chain"
//     options = { blocks = 5, friction = "lugre_vd" }
//     [parameters]
//     sigma2 = 86.76
//     vb = 1.75e-3
// Keys of [parameters] are the model's parameter names (aliases accepted). A table named after a
// command ([simulate], [sweep], [cycles], ...) holds defaults for that command's options, keyed by
// the option name without the dashes (t_end or t-end for --t-end); they are returned as text with
// their line, for the command line tool to apply (options given on the command line win). Every
// error names the file, line and key.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/core/input_text.hpp"  // one_line: every message of load_config is passed through it
#include "stickslip/model/parameters.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip {

/// A parameter value set by a config file, and where it was set (for messages).
struct ConfigValue {
  std::string name;  ///< as written (resolved against the model later)
  double value;      ///< the value, in the parameter's unit
  int line;          ///< 1-based line of the key in the file
};
/// One key of a command table: its value as command-line text (numbers in shortest round-trip
/// form, booleans as true/false), and where it was set.
struct ConfigSetting {
  std::string key;   ///< the key as written
  std::string text;  ///< its value as command-line text
  int line;          ///< 1-based line of the key in the file
};
/// The [model] table.
struct ConfigModel {
  std::string name;  ///< [model] name, a registry name (e.g. "belt_chain"); empty if not given
  std::string file;  ///< a model file (docs/model_files.md), relative paths resolved; else empty
  models::FileBackend backend = models::FileBackend::interpreter;  ///< [model] backend (with file)
  bool has_backend = false;  ///< the table sets backend
  ModelOptions options;      ///< the model's options, KEY = VALUE
  int line = 0;              ///< 1-based line of [model] in the file
};
/// What a config file holds: the [parameters] values, the command tables' keys and the [model].
struct ConfigValues {
  std::vector<ConfigValue> values;  ///< [parameters], in file order
  std::map<std::string, std::vector<ConfigSetting>> settings;  ///< per command table, in file order
  std::optional<ConfigModel> model;  ///< [model], if the file has one
};

/// Names of the tables a config file may have besides [model] and [parameters] (the commands).
const std::vector<std::string>& config_command_tables();

/// @throws InputError: a path that is not a readable regular file (a folder, FIFO or device is
/// named as such), malformed TOML, unknown table or key, a key given twice under two spellings
/// (vb and v_belt, t_end and t-end: both lines named), a non-numeric value, a float that
/// underflows to 0 (file:line). The file is read by streaming (files in /proc report size 0), up
/// to 1 MiB.
ConfigValues load_config(const std::filesystem::path& file);

/// The same for TOML text already in memory; `file` is the name used in messages (the fuzz
/// harness fuzz/fuzz_config.cpp parses without files).
ConfigValues load_config(std::string_view text, const std::filesystem::path& file);


/// A number as a user writes it (strtod syntax: decimal or hexadecimal, inf, nan; the whole text,
/// no spaces). A subnormal value (1e-310) is a number; a nonzero value that underflows to 0
/// (1e-400) or overflows (1e400) is not.
struct ParsedNumber {
  /// A number, not one, or one out of the double range.
  enum class Status { ok, not_a_number, underflow, overflow };
  Status status = Status::not_a_number;  ///< whether the text is a number
  double value = 0;                      ///< the number (status ok)
};
/// The number `text` writes (see ParsedNumber).
ParsedNumber parse_number(std::string_view text);

/// Parse "NAME=VALUE" (NAME resolved against the model later). @throws InputError naming the text.
std::pair<std::string, double> parse_assignment(const std::string& text);

/// The model of a run: `name` (if not empty) with `options`, else the config's [model], else the
/// default. @throws InputError (with file:line for the config's [model]).
Model resolve_model(const std::string& name, const ModelOptions& options, const ConfigValues* cfg,
                    const std::filesystem::path& config);

/// The model's defaults, then the config's [parameters] (if cfg), then the assignments;
/// validated. @throws InputError with the source of the offending value.
Parameters resolve_parameters(const Model& model, const ConfigValues* cfg,
                              const std::filesystem::path& config,
                              const std::vector<std::string>& assignments);

/// The default model (or the config's [model]) and its parameters from the config file (if not
/// empty) and the assignments. If `loaded` is given, it receives what the file held.
Parameters resolve_parameters(const std::filesystem::path& config,
                              const std::vector<std::string>& assignments,
                              ConfigValues* loaded = nullptr);

}  // namespace stickslip
