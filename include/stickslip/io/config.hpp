// Resolving the parameters of a run: defaults (paper Table 1), then a TOML config file, then
// NAME=VALUE overrides (the CLI's repeatable --set), later ones winning.
//
// Config file format (docs/cli.md):
//     [parameters]
//     sigma2 = 86.76
//     vb = 1.75e-3
// Keys are the ten parameter names (parameters.hpp; aliases accepted). A table named after a
// command ([simulate], [sweep], [cycles], ...) holds defaults for that command's options, keyed by
// the option name without the dashes (t_end or t-end for --t-end); they are returned as text with
// their line, for the command line tool to apply (options given on the command line win). Every
// error names the file, line and key.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// Parameter values set by a config file, with where each was set (for messages).
struct ConfigValue {
  Param param;
  double value;
  int line;  ///< 1-based line of the key in the file
};
/// One key of a command table: its value as command-line text (numbers in shortest round-trip
/// form, booleans as true/false), and where it was set.
struct ConfigSetting {
  std::string key;
  std::string text;
  int line;
};
struct ConfigValues {
  std::vector<ConfigValue> values;
  std::map<std::string, std::vector<ConfigSetting>> settings;  ///< per command table, in file order
};

/// Names of the tables a config file may have besides [parameters] (the commands).
const std::vector<std::string>& config_command_tables();

/// @throws InputError: malformed TOML, unknown table or key, non-numeric value (file:line).
ConfigValues load_config(const std::filesystem::path& file);

/// Parse "NAME=VALUE". @throws InputError naming the text.
std::pair<Param, double> parse_assignment(const std::string& text);

/// Defaults, then the config file (if not empty), then the assignments; validated. If `loaded` is
/// given, it receives what the file held (its command tables too), so that it is read only once.
/// @throws InputError with the source of the offending value.
Parameters resolve_parameters(const std::filesystem::path& config,
                              const std::vector<std::string>& assignments,
                              ConfigValues* loaded = nullptr);

}  // namespace stickslip
