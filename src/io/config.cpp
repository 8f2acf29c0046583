#include "stickslip/io/config.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <toml++/toml.h>

#include "stickslip/models/file_model.hpp"

namespace stickslip {

namespace {

std::string where(const std::filesystem::path& file, const toml::source_region& r) {
  return fmt::format("{}:{}", file.string(), r.begin.line);
}


// The text of a value as written in the file (toml++ columns count code points, 1-based, the end
// exclusive), for messages about values the parser accepted but changed (underflow to 0).
std::string source_text(std::string_view doc, const toml::source_region& r) {
  std::size_t pos = 0;
  for (toml::source_index line = 1; line < r.begin.line && pos != std::string_view::npos; ++line) {
    pos = doc.find('\n', pos);
    if (pos != std::string_view::npos) ++pos;
  }
  if (pos == std::string_view::npos || r.end.line != r.begin.line) return {};
  auto advance = [&](std::size_t from, toml::source_index points) {
    while (points > 0 && from < doc.size() && doc[from] != '\n') {
      ++from;
      while (from < doc.size() && (static_cast<unsigned char>(doc[from]) & 0xC0) == 0x80) ++from;
      --points;
    }
    return from;
  };
  const std::size_t begin = advance(pos, r.begin.column - 1);
  const std::size_t end = advance(begin, r.end.column - r.begin.column);
  return std::string(doc.substr(begin, end - begin));
}

// toml++ rejects a float that overflows, but reads one that underflows (1e-400) as 0: reject that
// too, or a typo in an exponent silently becomes zero. Subnormal values (1e-310) are numbers.
void reject_underflow(std::string_view doc, const std::filesystem::path& file,
                      const toml::node& node, std::string_view what) {
  const auto* f = node.as_floating_point();
  if (f == nullptr || f->get() != 0.0) return;
  const std::string text = source_text(doc, node.source());
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9')
      throw InputError(fmt::format("config file {}: {} = {} underflows to 0 (allowed: 0, or a "
                                   "magnitude of at least {})", where(file, node.source()), what,
                                   text, std::numeric_limits<double>::denorm_min()));
  }
}

// Two keys of one table that mean the same thing: an error naming both lines (the later one is
// where the error is).
[[noreturn]] void throw_conflict(const std::filesystem::path& file, const std::string& table,
                                 const std::pair<std::string, int>& first,
                                 const std::pair<std::string, int>& second, const std::string& what) {
  const auto& [a, b] = first.second <= second.second ? std::pair{first, second} : std::pair{second, first};
  throw InputError(fmt::format("config file {}:{}: {} '{}' and '{}' (line {}) both set {} (give it "
                               "once)", file.string(), b.second, table, one_line(b.first),
                               one_line(a.first), a.second, what));
}

// Largest config file read: a config is a few hundred bytes; this bounds what a wrong path (a log,
// /proc/kmsg's endless neighbours) can make the loader swallow.
constexpr std::size_t max_config_bytes = 1 << 20;
}  // namespace

const std::vector<std::string>& config_command_tables() {
  // Tables a command may read; anything else is a typo worth an error.
  static const std::vector<std::string> names = {
      "analyze", "hopf", "hopf-curve", "chart",  "eigen",       "simulate",
      "sweep",   "basin", "map",       "cycles", "cycle-curve", "reproduce"};
  return names;
}

ConfigValues load_config(const std::filesystem::path& file) {
  return load_config(read_text_file(file, "config file", max_config_bytes), file);
}

namespace {
ConfigValues load_config_text(std::string_view text, const std::filesystem::path& file) {
  toml::table tbl;
  const std::string path = file.string();
  try {
    tbl = toml::parse(text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    if (src.begin.line == 0)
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
        const auto v = pnode.value<double>();
        if (!v || !pnode.is_number())
          throw InputError(fmt::format("config file {}: parameter {} must be a number",
                                       where(file, pnode.source()), pkey.str()));
        reject_underflow(text, file, pnode, pkey.str());
        // Names and aliases are the model's, and the model may come from [model] below: two
        // spellings of one parameter (vb and v_belt) are found by resolve_parameters.
        out.values.push_back({std::string(pkey.str()), *v, static_cast<int>(pkey.source().begin.line)});
      }
      // toml++ iterates a table by key; keep file order (the last of two settings wins).
      std::stable_sort(out.values.begin(), out.values.end(),
                       [](const ConfigValue& a, const ConfigValue& b) { return a.line < b.line; });
      continue;
    }
    if (k == "model") {
      const toml::table* mt = node.as_table();
      if (!mt)
        throw InputError(fmt::format("config file {}: key 'model' must be a table ([model])",
                                     where(file, node.source())));
      ConfigModel m;
      m.line = static_cast<int>(node.source().begin.line);
      for (const auto& [mkey, mnode] : *mt) {
        const std::string mk(mkey.str());
        if (mk == "name") {
          const auto* str = mnode.as_string();
          if (!str)
            throw InputError(fmt::format("config file {}: [model] name must be a string (e.g. "
                                         "name = \"belt_chain\")", where(file, mnode.source())));
          m.name = str->get();
        } else if (mk == "options") {
          const toml::table* ot = mnode.as_table();
          if (!ot)
            throw InputError(fmt::format("config file {}: [model] options must be a table (e.g. "
                                         "options = {{ blocks = 5 }})", where(file, mnode.source())));
          for (const auto& [okey, onode] : *ot) {
            std::string value;  // not `text`: that is the file's text (reject_underflow)
            if (const auto* i = onode.as_integer())
              value = std::to_string(i->get());
            else if (const auto* str = onode.as_string())
              value = str->get();
            else
              throw InputError(fmt::format("config file {}: [model] option {} must be an integer "
                                           "or a string", where(file, onode.source()), okey.str()));
            m.options.emplace_back(std::string(okey.str()), value);
          }
        } else if (mk == "file") {
          const auto* str = mnode.as_string();
          if (!str)
            throw InputError(fmt::format("config file {}: [model] file must be a string (the path "
                                         "of a model file, relative to this config file)",
                                         where(file, mnode.source())));
          // Relative to the config file's directory, so a config and its model travel together.
          const std::filesystem::path mf(str->get());
          m.file = (mf.is_relative() ? file.parent_path() / mf : mf).lexically_normal().string();
        } else if (mk == "backend") {
          const auto* str = mnode.as_string();
          try {
            if (!str) throw InputError("[model] backend must be a string (allowed: interpreter, compiled)");
            m.backend = models::parse_file_backend(str->get());
          } catch (const InputError& e) {
            throw InputError(fmt::format("config file {}: {}", where(file, mnode.source()), e.what()));
          }
          m.has_backend = true;
        } else {
          throw InputError(fmt::format("config file {}: [model] has no key '{}' (allowed: name, "
                                       "options, file, backend)", where(file, mkey.source()), mk));
        }
      }
      if (!m.file.empty() && (!m.name.empty() || !m.options.empty()))
        throw InputError(fmt::format("config file {}: [model] has a file and a name or options "
                                     "(a model file is the whole model: give file alone)",
                                     where(file, node.source())));
      if (m.has_backend && m.file.empty())
        throw InputError(fmt::format("config file {}: [model] backend is for a model file (give "
                                     "file = \"...\" too)", where(file, node.source())));
      if (m.name.empty() && m.file.empty())
        throw InputError(fmt::format("config file {}: [model] needs a name (e.g. name = "
                                     "\"belt_chain\") or a file (file = \"my_model.toml\")",
                                     where(file, node.source())));
      out.model = m;
      continue;
    }
    const auto& tables = config_command_tables();
    if (std::find(tables.begin(), tables.end(), k) == tables.end() || !node.is_table()) {
      std::string allowed = "model, parameters";
      for (const std::string& s : tables) allowed += ", " + s;
      throw InputError(fmt::format("config file {}: unknown key '{}' (allowed top-level tables: {})",
                                   where(file, key.source()), k, allowed));
    }
    auto& settings = out.settings[k];
    // The same option under two spellings (t_end and t-end) is a conflict.
    std::map<std::string, std::pair<std::string, int>> set_by;
    for (const auto& [okey, onode] : *node.as_table()) {
      std::string option(okey.str());
      std::replace(option.begin(), option.end(), '_', '-');
      const int line = static_cast<int>(okey.source().begin.line);
      const auto [it, fresh] = set_by.try_emplace(option, std::string(okey.str()), line);
      if (!fresh) throw_conflict(file, "[" + k + "]", it->second, {std::string(okey.str()), line},
                                 "option --" + option);
      reject_underflow(text, file, onode, fmt::format("[{}] {}", k, okey.str()));
      std::string value_text;
      if (const auto* i = onode.as_integer())
        value_text = std::to_string(i->get());
      else if (const auto* f = onode.as_floating_point())
        value_text = fmt::format("{}", f->get());
      else if (const auto* b = onode.as_boolean())
        value_text = b->get() ? "true" : "false";
      else if (const auto* str = onode.as_string())
        value_text = str->get();
      else
        throw InputError(fmt::format("config file {}: [{}] {} must be a number, a string or a "
                                     "boolean", where(file, onode.source()), k, okey.str()));
      settings.push_back({std::string(okey.str()), value_text, line});
    }
    // toml++ iterates a table by key; report in file order.
    std::sort(settings.begin(), settings.end(),
              [](const ConfigSetting& a, const ConfigSetting& b) { return a.line < b.line; });
  }
  return out;
}
}  // namespace

ConfigValues load_config(std::string_view text, const std::filesystem::path& file) {
  try {
    return load_config_text(text, file);
  } catch (const InputError& e) {
    throw InputError(one_line(e.what()));
  }
}

ParsedNumber parse_number(std::string_view text) {
  ParsedNumber r;
  // strtod skips leading white space and stops at the first character it cannot use: require the
  // whole text to be the number.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return r;
  const std::string s(text);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return r;
  r.value = v;
  // glibc sets ERANGE for subnormal results too: those are numbers (with fewer digits).
  if (errno == ERANGE && std::isinf(v))
    r.status = ParsedNumber::Status::overflow;
  else if (errno == ERANGE && v == 0)
    r.status = ParsedNumber::Status::underflow;
  else
    r.status = ParsedNumber::Status::ok;
  return r;
}

std::pair<std::string, double> parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}' is not NAME=VALUE (e.g. --set sigma2=86.76)", text));
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  const ParsedNumber v = parse_number(value);
  switch (v.status) {
    case ParsedNumber::Status::ok:
      return {name, v.value};
    case ParsedNumber::Status::underflow:
      throw InputError(fmt::format("--set {}: value '{}' underflows to 0 (allowed: 0, or a "
                                   "magnitude of at least {})", name, value,
                                   std::numeric_limits<double>::denorm_min()));
    case ParsedNumber::Status::overflow:
      throw InputError(fmt::format("--set {}: value '{}' overflows (allowed: a magnitude of at most "
                                   "{})", name, value, std::numeric_limits<double>::max()));
    default:
      throw InputError(fmt::format("--set {}: value '{}' is not a number", name, value));
  }
}

Model resolve_model(const std::string& name, const ModelOptions& options, const ConfigValues* cfg,
                    const std::filesystem::path& config) {
  if (!name.empty()) return make_model(name, options);
  if (cfg && cfg->model) {
    try {
      // A model file's own messages carry its file:line:column already.
      if (!cfg->model->file.empty()) return models::load_model_file(cfg->model->file, cfg->model->backend);
      return make_model(cfg->model->name, cfg->model->options);
    } catch (const InputError& e) {
      if (!cfg->model->file.empty()) throw;
      throw InputError(fmt::format("config file {}:{}: [model]: {}", config.string(),
                                   cfg->model->line, one_line(e.what())));
    }
  }
  if (!options.empty()) return make_model(default_model().name(), options);
  return default_model();
}

Parameters resolve_parameters(const Model& model, const ConfigValues* cfg,
                              const std::filesystem::path& config,
                              const std::vector<std::string>& assignments) {
  const ParameterSet& set = model.parameter_set();
  std::vector<double> v = set.defaults();
  if (cfg) {
    std::vector<std::size_t> which;
    // The key that set each parameter: an alias (v_belt) beside its name (vb) is a conflict.
    std::map<std::size_t, std::pair<std::string, int>> set_by;
    for (const auto& cv : cfg->values) {
      std::size_t i;
      try {
        i = set.index(cv.name);
      } catch (const InputError& e) {
        // The key may hold any character; the message stays one line.
        throw InputError(fmt::format("config file {}:{}: {}", config.string(), cv.line,
                                     one_line(e.what())));
      }
      const auto [it, fresh] = set_by.try_emplace(i, cv.name, cv.line);
      if (!fresh)
        throw_conflict(config, "[parameters]", it->second, {cv.name, cv.line},
                       fmt::format("parameter {}", set.info(i).name));
      v[i] = cv.value;
      which.push_back(i);
    }
    try {
      set.validate(v);
    } catch (const ParameterError& e) {
      // Point at the line that set the offending parameter (the last one, if set twice).
      int line = 0;
      for (std::size_t k = 0; k < cfg->values.size(); ++k)
        if (which[k] == e.param) line = cfg->values[k].line;
      const std::string at = line > 0 ? fmt::format("{}:{}", config.string(), line) : config.string();
      throw ParameterError(e.param, fmt::format("config file {}: {}", at, e.what()));
    }
  }
  for (const auto& a : assignments) {
    const auto [name, value] = parse_assignment(a);
    v[set.index(name)] = value;
  }
  return Parameters(model, std::move(v));
}

Parameters resolve_parameters(const std::filesystem::path& config,
                              const std::vector<std::string>& assignments, ConfigValues* loaded) {
  ConfigValues c;
  if (!config.empty()) c = load_config(config);
  const Model model = resolve_model({}, {}, config.empty() ? nullptr : &c, config);
  Parameters p = resolve_parameters(model, config.empty() ? nullptr : &c, config, assignments);
  if (loaded) *loaded = std::move(c);
  return p;
}

}  // namespace stickslip
