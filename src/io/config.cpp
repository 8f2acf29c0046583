#include "stickslip/io/config.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <sstream>
#include <toml++/toml.h>

namespace stickslip {

namespace {

std::string where(const std::filesystem::path& file, const toml::source_region& r) {
  return fmt::format("{}:{}", file.string(), r.begin.line);
}
}  // namespace

const std::vector<std::string>& config_command_tables() {
  // Tables a command may read; anything else is a typo worth an error.
  static const std::vector<std::string> names = {"analyze", "hopf",     "hopf-curve", "chart",    "eigen",
                                                 "simulate", "sweep", "cycles",     "reproduce"};
  return names;
}

ConfigValues load_config(const std::filesystem::path& file) {
  toml::table tbl;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(fmt::format("config file {}: cannot be read (no such file)", file.string()));
  try {
    tbl = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    if (!src.path && src.begin.line == 0)
      throw InputError(fmt::format("config file {}: {}", file.string(), e.description()));
    throw InputError(fmt::format("config file {}:{}:{}: malformed TOML: {}", file.string(),
                                 src.begin.line, src.begin.column, e.description()));
  }
  ConfigValues out;
  for (const auto& [key, node] : tbl) {
    const std::string k(key.str());
    if (k == "parameters") {
      const toml::table* params = node.as_table();
      if (!params)
        throw InputError(fmt::format("config file {}: key 'parameters' must be a table "
                                     "([parameters])", where(file, node.source())));
      for (const auto& [pkey, pnode] : *params) {
        Param which;
        try {
          which = param_from_name(pkey.str());
        } catch (const InputError& e) {
          throw InputError(fmt::format("config file {}: {}", where(file, pkey.source()), e.what()));
        }
        const auto v = pnode.value<double>();
        if (!v || !pnode.is_number())
          throw InputError(fmt::format("config file {}: parameter {} must be a number",
                                       where(file, pnode.source()), pkey.str()));
        out.values.push_back({which, *v, static_cast<int>(pkey.source().begin.line)});
      }
      continue;
    }
    const auto& tables = config_command_tables();
    if (std::find(tables.begin(), tables.end(), k) == tables.end() || !node.is_table()) {
      std::string allowed = "parameters";
      for (const std::string& s : tables) allowed += ", " + s;
      throw InputError(fmt::format("config file {}: unknown key '{}' (allowed top-level tables: {})",
                                   where(file, key.source()), k, allowed));
    }
    auto& settings = out.settings[k];
    for (const auto& [okey, onode] : *node.as_table()) {
      std::string text;
      if (const auto* i = onode.as_integer())
        text = std::to_string(i->get());
      else if (const auto* f = onode.as_floating_point())
        text = fmt::format("{}", f->get());
      else if (const auto* b = onode.as_boolean())
        text = b->get() ? "true" : "false";
      else if (const auto* str = onode.as_string())
        text = str->get();
      else
        throw InputError(fmt::format("config file {}: [{}] {} must be a number, a string or a "
                                     "boolean", where(file, onode.source()), k, okey.str()));
      settings.push_back({std::string(okey.str()), text, static_cast<int>(okey.source().begin.line)});
    }
    // toml++ iterates a table by key; report in file order.
    std::sort(settings.begin(), settings.end(),
              [](const ConfigSetting& a, const ConfigSetting& b) { return a.line < b.line; });
  }
  return out;
}

std::pair<Param, double> parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}' is not NAME=VALUE (e.g. --set sigma2=86.76)", text));
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  const Param which = param_from_name(name);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE)
    throw InputError(fmt::format("--set {}: value '{}' is not a number", name, value));
  return {which, v};
}

Parameters resolve_parameters(const std::filesystem::path& config,
                              const std::vector<std::string>& assignments, ConfigValues* loaded) {
  ParamArray<double> v = Parameters().values();
  if (!config.empty()) {
    ConfigValues c = load_config(config);
    for (const auto& cv : c.values) v[static_cast<std::size_t>(cv.param)] = cv.value;
    try {
      validate(v);
    } catch (const ParameterError& e) {
      // Point at the line that set the offending parameter (the last one, if set twice).
      int line = 0;
      for (const auto& cv : c.values)
        if (cv.param == e.param) line = cv.line;
      const std::string at = line > 0 ? fmt::format("{}:{}", config.string(), line) : config.string();
      throw ParameterError(e.param, fmt::format("config file {}: {}", at, e.what()));
    }
    if (loaded) *loaded = std::move(c);
  }
  for (const auto& a : assignments) {
    const auto [which, value] = parse_assignment(a);
    v[static_cast<std::size_t>(which)] = value;
  }
  validate(v);
  return Parameters(v);
}

}  // namespace stickslip
