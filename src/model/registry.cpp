#include "stickslip/model/registry.hpp"

#include <charconv>
#include <filesystem>
#include <fmt/format.h>
#include <mutex>

#include "../models/factories.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/coulomb.hpp"
#include "stickslip/models/dahl.hpp"
#include "stickslip/models/elastoplastic.hpp"
#include "stickslip/models/file_model.hpp"
#include "stickslip/models/lugre.hpp"
#include "stickslip/models/lugre_vd.hpp"

namespace stickslip {

namespace {

template <class L>
FrictionLawInfo law_info() {
  FrictionLawInfo f{L::name, L::description, L::source, L::main_parameters()};
  for (auto& p : L::shape_parameters()) f.parameters.push_back(p);
  return f;
}

std::string law_names() {
  std::string out;
  for (const auto& f : friction_laws()) out += (out.empty() ? "" : ", ") + f.name;
  return out;
}

ModelOption friction_option() {
  ModelOption o{"friction", "the friction law of the contacts", "lugre", {}};
  for (const auto& f : friction_laws()) o.choices.push_back(f.name);
  return o;
}

std::string option_value(const ModelOptions& options, const std::string& key) {
  for (const auto& [k, v] : options)
    if (k == key) return v;
  return {};
}

Model belt_of(const std::string& friction) {
  if (friction == "lugre") return models::make_belt_lugre();
  if (friction == "lugre_vd") return models::make_belt_lugre_vd();
  if (friction == "dahl") return models::make_belt_dahl();
  if (friction == "elastoplastic") return models::make_belt_elastoplastic();
  if (friction == "coulomb") return models::make_belt_coulomb();
  throw InputError(fmt::format("model option friction = '{}' is unknown (allowed: {})", friction,
                               law_names()));
}

Model chain_of(const std::string& friction, const std::string& blocks_text) {
  int blocks = 0;
  const char* b = blocks_text.data();
  const char* e = b + blocks_text.size();
  const auto r = std::from_chars(b, e, blocks);
  if (r.ec != std::errc() || r.ptr != e || blocks < 1 || blocks > models::max_chain_blocks)
    throw InputError(fmt::format("model option blocks = '{}' is out of range (allowed: an integer "
                                 "1 .. {})", blocks_text, models::max_chain_blocks));
  if (friction == "lugre") return models::make_chain_lugre(blocks);
  if (friction == "lugre_vd") return models::make_chain_lugre_vd(blocks);
  if (friction == "dahl") return models::make_chain_dahl(blocks);
  if (friction == "elastoplastic") return models::make_chain_elastoplastic(blocks);
  if (friction == "coulomb") return models::make_chain_coulomb(blocks);
  throw InputError(fmt::format("model option friction = '{}' is unknown (allowed: {})", friction,
                               law_names()));
}

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::vector<ModelEntry>& registry() {
  static std::vector<ModelEntry> r = [] {
    std::vector<ModelEntry> v;
    v.push_back({"belt", "the paper's block on a moving belt (friction=lugre: the default model)",
                 models::belt_options(),
                 [](const ModelOptions& o) { return belt_of(option_value(o, "friction")); }});
    v.push_back({"belt_chain",
                 "N identical blocks on the belt, neighbours coupled by springs kc, free ends",
                 models::belt_chain_options(),
                 [](const ModelOptions& o) {
                   return chain_of(option_value(o, "friction"), option_value(o, "blocks"));
                 }});
    return v;
  }();
  return r;
}

}  // namespace

namespace models {
std::vector<ModelOption> belt_options() { return {friction_option()}; }
std::vector<ModelOption> belt_chain_options() {
  return {{"blocks", fmt::format("the number of blocks N (1 .. {})", max_chain_blocks), "2", {}},
          friction_option()};
}
}  // namespace models

const std::vector<FrictionLawInfo>& friction_laws() {
  static const std::vector<FrictionLawInfo> laws = {
      law_info<models::LuGre>(), law_info<models::LuGreVd>(), law_info<models::Dahl>(),
      law_info<models::ElastoPlastic>(), law_info<models::Coulomb>()};
  return laws;
}

const std::vector<ModelEntry>& registered_models() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  return registry();
}

void register_model(ModelEntry entry) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  for (const auto& m : registry())
    if (m.name == entry.name)
      throw InputError(fmt::format("a model named '{}' is registered already", entry.name));
  registry().push_back(std::move(entry));
}

Model make_model(std::string_view name, const ModelOptions& options) {
  // A model file (docs/model_files.md): its own parameters and states; one option, the backend.
  if (models::names_model_file(name)) {
    models::FileBackend backend = models::FileBackend::interpreter;
    for (const auto& [k, v] : options) {
      if (k != "backend")
        throw InputError(fmt::format("model file {} has no option '{}' (its options: backend)", name, k));
      backend = models::parse_file_backend(v);
    }
    return models::load_model_file(std::filesystem::path(std::string(name)), backend);
  }
  const ModelEntry* entry = nullptr;
  std::string names;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    for (const auto& m : registry()) {
      names += (names.empty() ? "" : ", ") + m.name;
      if (m.name == name) entry = &m;
    }
  }
  if (!entry) throw InputError(fmt::format("unknown model '{}' (valid models: {})", name, names));
  // Check the keys, fill in the defaults, in the model's order.
  for (std::size_t i = 0; i < options.size(); ++i) {
    bool known = false;
    for (const auto& o : entry->options) known = known || o.name == options[i].first;
    if (!known) {
      std::string keys;
      for (const auto& o : entry->options) keys += (keys.empty() ? "" : ", ") + o.name;
      throw InputError(fmt::format("model {} has no option '{}' (its options: {})", entry->name,
                                   options[i].first, keys.empty() ? "none" : keys));
    }
    for (std::size_t j = 0; j < i; ++j)
      if (options[j].first == options[i].first)
        throw InputError(fmt::format("model option {} is given twice ({} and {})", options[i].first,
                                     options[j].second, options[i].second));
  }
  ModelOptions resolved;
  for (const auto& o : entry->options) {
    std::string value = o.default_value;
    for (const auto& [k, v] : options)
      if (k == o.name) value = v;
    if (!o.choices.empty()) {
      bool ok = false;
      std::string allowed;
      for (const auto& c : o.choices) {
        ok = ok || c == value;
        allowed += (allowed.empty() ? "" : ", ") + c;
      }
      if (!ok)
        throw InputError(fmt::format("model option {} = '{}' is unknown (allowed: {})", o.name,
                                     value, allowed));
    }
    resolved.emplace_back(o.name, value);
  }
  return entry->make(resolved);
}

const Model& default_model() {
  static const Model m = models::make_belt_lugre();
  return m;
}

std::pair<std::string, std::string> parse_model_option(const std::string& text,
                                                       std::string_view what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(fmt::format("{} '{}' is not KEY=VALUE (e.g. {} friction=lugre_vd)", what, text,
                                 what));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace stickslip
