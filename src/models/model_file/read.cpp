// Reading a model file's TOML into FileContents (model_file/contents.hpp): tables in the order
// they are written, every expression parsed where it stands, names declared once.
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <set>
#include <toml++/toml.h>

#include "contents.hpp"
#include "stickslip/core/error.hpp"

namespace stickslip::models::file_detail {

const std::map<std::string, int>& functions() {
  static const std::map<std::string, int> f = {
      {"abs", 1}, {"sign", 1}, {"exp", 1},  {"log", 1},  {"sqrt", 1}, {"pow", 2}, {"sin", 1},
      {"cos", 1}, {"tan", 1},  {"tanh", 1}, {"atan", 1}, {"min", 2},  {"max", 2}};
  return f;
}

namespace {

/// Entries of a table in the order they are written (toml++ keeps tables sorted by key).
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> v;
  for (const auto& [k, n] : t) v.emplace_back(&k, &n);
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    const auto& sa = a.first->source().begin;
    const auto& sb = b.first->source().begin;
    return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
  });
  return v;
}

Expression string_expression(const FileContents& fc, const toml::node& node, const std::string& what) {
  const auto* s = node.as_string();
  if (!s) fail(origin_of(fc.file, node), what + " must be a string holding an expression (e.g. \"k*x\")");
  Expression e;
  e.text = s->get();
  e.origin = origin_of(fc.file, node);
  // The value starts at its opening quote (one character; a multi-line string's three and its
  // newline are not counted: its columns are those of a single-line string).
  e.origin.column += 1;
  return e;
}

double number_of(const FileContents& fc, const toml::node& node, const std::string& what) {
  if (const auto* d = node.as_floating_point()) return d->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  fail(origin_of(fc.file, node), what + " must be a number");
}

void declare(FileContents& fc, const std::string& name, Symbol s) {
  static const std::set<std::string> reserved = {"pi"};
  if (functions().count(name) || reserved.count(name))
    fail(s.where, fmt::format("'{}' is the name of a {}; choose another name", name,
                              reserved.count(name) ? "constant" : "function"));
  const auto [it, fresh] = fc.symbols.emplace(name, s);
  if (!fresh)
    fail(s.where, fmt::format("'{}' is defined twice (first at line {})", name, it->second.where.line));
}

/// The per-state table [model.NAME] (equations, equilibrium, initial, scales).
void per_state(FileContents& fc, const toml::table& model, const char* key,
               std::vector<std::optional<Expression>>& out, bool required) {
  out.assign(fc.states.size(), std::nullopt);
  const toml::node* node = model.get(key);
  if (!node) {
    if (required)
      fail({fc.file, 1, 1}, fmt::format("the model has no [model.{}] table (one expression per "
                                        "state: {})", key, join(fc.states)));
    return;
  }
  const toml::table* t = node->as_table();
  if (!t) fail(origin_of(fc.file, *node), fmt::format("[model] {} must be a table", key));
  for (const auto& [k, n] : in_file_order(*t)) {
    const std::string name(k->str());
    const auto it = fc.symbols.find(name);
    if (it == fc.symbols.end() || it->second.kind != SymbolKind::state) {
      const std::string near = nearest(name, fc.states);
      fail(origin_of_key(fc.file, *k),
           fmt::format("[model.{}] has an expression for '{}', which is not a state (states: {}){}",
                       key, excerpt(name), join(fc.states), near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    out[static_cast<std::size_t>(it->second.index)] =
        string_expression(fc, *n, fmt::format("[model.{}] {}", key, name));
  }
  if (required)
    for (std::size_t i = 0; i < fc.states.size(); ++i)
      if (!out[i])
        fail(origin_of(fc.file, *node), fmt::format("state '{}' has no equation in [model.{}] "
                                                    "(every state needs d{}/dt)", fc.states[i], key,
                                                    fc.states[i]));
}

void read_parameters(FileContents& fc, const toml::table& model) {
  const toml::node* node = model.get("parameters");
  if (!node) return;
  const toml::table* t = node->as_table();
  if (!t) fail(origin_of(fc.file, *node), "[model] parameters must be a table ([model.parameters])");
  for (const auto& [k, n] : in_file_order(*t)) {
    ParameterInfo p;
    p.name = std::string(k->str());
    const Origin where = origin_of_key(fc.file, *k);
    check_name(where, "parameter", p.name);
    const std::string what = "parameter " + p.name;
    if (const toml::table* pt = n->as_table()) {
      bool has_value = false;
      for (const auto& [pk, pn] : in_file_order(*pt)) {
        const std::string key(pk->str());
        if (key == "value") {
          p.default_value = number_of(fc, *pn, what + " value");
          has_value = true;
        } else if (key == "min" || key == "max") {
          // A NaN bound would make every value out of range; an infinite one is no bound: leave
          // it out.
          const double b = number_of(fc, *pn, what + " " + key);
          if (!std::isfinite(b))
            fail(origin_of(fc.file, *pn), fmt::format("{} {} = {} is not a finite number (allowed: a "
                                                       "finite number; leave {} out for no {} bound)", what,
                                                       key, b, key, key == "min" ? "lower" : "upper"));
          (key == "min" ? p.min : p.max) = b;
        } else if (key == "min_open" || key == "max_open") {
          const auto* b = pn->as_boolean();
          if (!b) fail(origin_of(fc.file, *pn), what + " " + key + " must be true or false");
          (key == "min_open" ? p.min_open : p.max_open) = b->get();
        } else if (key == "unit" || key == "description") {
          const auto* s = pn->as_string();
          if (!s) fail(origin_of(fc.file, *pn), what + " " + key + " must be a string");
          (key == "unit" ? p.unit : p.description) = s->get();
          if (key == "unit") check_unit(origin_of(fc.file, *pn), what, p.unit);
        } else {
          fail(origin_of_key(fc.file, *pk),
               fmt::format("{} has no key '{}' (allowed: value, unit, min, max, min_open, "
                           "max_open, description)", what, excerpt(key)));
        }
      }
      if (!has_value) fail(where, what + " has no value (e.g. " + p.name + " = {value = 1.0})");
    } else {
      p.default_value = number_of(fc, *n, what + " (its default)");
    }
    if (p.unit.empty()) p.unit = "1";
    if (!std::isfinite(p.default_value))
      fail(origin_of(fc.file, *n), fmt::format("{} = {} is not a finite number", what, p.default_value));
    declare(fc, p.name, {SymbolKind::parameter, static_cast<int>(fc.params.size()), where});
    fc.params.push_back(p);
    fc.param_origin.push_back(where);
  }
  // A default outside its own range: the message of the parameter set's own check.
  const ParameterSet set(fc.params);
  for (std::size_t i = 0; i < fc.params.size(); ++i) {
    try {
      set.validate_one(i, fc.params[i].default_value);
    } catch (const InputError& e) {
      fail(fc.param_origin[i], std::string("the default is out of range: ") + e.what());
    }
  }
}

/// [model.contacts]: one table per set-valued contact. Its relative velocity becomes a switching
/// function of kind contact (before those of [model.switching], which may then hold kinks only),
/// its force name a symbol of the equations and definitions, and `s` the slip direction of the
/// kinetic forces.
void read_contacts(FileContents& fc, const toml::node& node) {
  const toml::table* t = node.as_table();
  const Origin at = origin_of(fc.file, node);
  if (!t) fail(at, "[model] contacts must be a table of contacts ([model.contacts.NAME])");
  fc.contacts_at = at;
  for (const auto& [k, v] : in_file_order(*t)) {
    Contact c;
    c.name = std::string(k->str());
    c.key = origin_of_key(fc.file, *k);
    check_name(c.key, "contact", c.name);
    const toml::table* ct = v->as_table();
    if (!ct)
      fail(c.key, fmt::format("contact {} must be a table ([model.contacts.{}] with relative_velocity, "
                              "static_bound, kinetic_force, force)", c.name, c.name));
    bool has_vr = false, has_bound = false, has_kinetic = false;
    for (const auto& [ck, cn] : in_file_order(*ct)) {
      const std::string key(ck->str());
      const std::string what = "contact " + c.name + " " + key;
      if (key == "relative_velocity") {
        c.relative_velocity = string_expression(fc, *cn, what);
        has_vr = true;
      } else if (key == "static_bound") {
        c.static_bound = string_expression(fc, *cn, what);
        has_bound = true;
      } else if (key == "kinetic_force") {
        c.kinetic_force = string_expression(fc, *cn, what);
        has_kinetic = true;
      } else if (key == "force") {
        const auto* f = cn->as_string();
        if (!f) fail(origin_of(fc.file, *cn), what + " must be a string: the name of the contact's "
                                                     "friction force in the equations");
        c.force = f->get();
        c.force_at = origin_of(fc.file, *cn);
        check_name(c.force_at, "friction force", c.force);
      } else if (key == "scale") {
        c.scale = string_expression(fc, *cn, what);
      } else if (key == "unit") {
        const auto* u = cn->as_string();
        if (!u) fail(origin_of(fc.file, *cn), what + " must be a string");
        c.unit = u->get();
        check_unit(origin_of(fc.file, *cn), "contact " + c.name, c.unit);
      } else {
        fail(origin_of_key(fc.file, *ck),
             fmt::format("contact {} has no key '{}' (allowed: relative_velocity, static_bound, "
                         "kinetic_force, force, scale, unit)", c.name, excerpt(key)));
      }
    }
    const char* missing = !has_vr ? "relative_velocity" : !has_bound ? "static_bound"
                        : !has_kinetic ? "kinetic_force" : c.force.empty() ? "force" : nullptr;
    if (missing)
      fail(c.key, fmt::format("contact {} has no {} (a contact needs relative_velocity, "
                              "static_bound, kinetic_force and force)", c.name, missing));
    fc.contacts.push_back(std::move(c));
  }
  if (fc.contacts.empty()) fail(at, "[model.contacts] holds no contact (one table [model.contacts.NAME] each)");
  if (fc.symbols.count("s"))
    fail(fc.symbols.at("s").where, "'s' is the slip direction of the kinetic forces in a file with "
                                   "[model.contacts]; choose another name");
  declare(fc, "s", {SymbolKind::slip, 0, at});
  for (std::size_t i = 0; i < fc.contacts.size(); ++i)
    declare(fc, fc.contacts[i].force, {SymbolKind::force, static_cast<int>(i), fc.contacts[i].force_at});
}

/// [model.forcing] period = "expression": the model is forced with that period, and the time t
/// becomes its last state, with dt/dt = 1, t(0) = 0 and the period as its scale (expressions of
/// the file's own text, parsed with the others).
void read_forcing(FileContents& fc, const toml::node& node) {
  const toml::table* t = node.as_table();
  if (!t) fail(origin_of(fc.file, node), "[model] forcing must be a table ([model.forcing] period = \"...\")");
  fc.forcing_at = origin_of(fc.file, node);
  // Seconds when a state has a physical unit (not "" or "1"), as the outputs' time
  // (io/output.hpp, output_units); a dimensionless file's time has none.
  std::string time_unit =
      std::any_of(fc.units.begin(), fc.units.end(), [](const std::string& u) { return !u.empty() && u != "1"; })
          ? "s" : "";
  for (const auto& [k, v] : in_file_order(*t)) {
    const std::string key(k->str());
    if (key == "period") {
      fc.forcing_period = string_expression(fc, *v, "[model.forcing] period");
    } else if (key == "time_unit") {
      const auto* u = v->as_string();
      if (!u) fail(origin_of(fc.file, *v), "[model.forcing] time_unit must be a string");
      time_unit = u->get();
      check_unit(origin_of(fc.file, *v), "[model.forcing] time_unit", time_unit);
    } else {
      fail(origin_of_key(fc.file, *k), fmt::format("[model.forcing] has no key '{}' (allowed: period, "
                                                   "time_unit)", excerpt(key)));
    }
  }
  if (!fc.forcing_period)
    fail(fc.forcing_at, "[model.forcing] needs period = \"expression\" (the forcing period, from the "
                        "parameters, e.g. \"2*pi/eta\")");
  if (const auto it = fc.symbols.find("t"); it != fc.symbols.end())
    fail(it->second.where, fmt::format("'t' is the time of a forced model ([model.forcing]); name the {} "
                                       "otherwise", it->second.kind == SymbolKind::state ? "state" :
                                       it->second.kind == SymbolKind::parameter ? "parameter" : "definition"));
  const int n = static_cast<int>(fc.states.size());
  fc.time_state = n;
  declare(fc, "t", {SymbolKind::state, n, fc.forcing_at});
  fc.states.push_back("t");
  if (!fc.units.empty()) fc.units.push_back(time_unit);
  auto synthetic = [&](std::string text) {
    Expression e;
    e.text = std::move(text);
    e.origin = fc.forcing_period->origin;
    return e;
  };
  fc.equations.push_back(synthetic("1"));
  fc.guess.push_back(synthetic("0"));
  fc.initial.push_back(synthetic("0"));
  fc.scales.push_back(*fc.forcing_period);
  fc.continuation_scales.push_back(*fc.forcing_period);
}

}  // namespace

FileContents read_file(std::string_view text, const std::string& file) {
  FileContents fc;
  fc.file = file;
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    fail({file, static_cast<std::size_t>(s.begin.line), static_cast<std::size_t>(s.begin.column)},
         "malformed TOML: " + printable(e.description()));
  }
  for (const auto& [k, n] : doc)
    if (k.str() != "model")
      fail(origin_of_key(file, k), fmt::format("a model file has one table, [model]; '{}' is not "
                                               "allowed", excerpt(k.str())));
  const toml::table* model = doc["model"].as_table();
  if (!model) fail({file, 1, 1}, "a model file needs a [model] table (docs/model_files.md)");
  static const std::set<std::string> keys = {"name", "description", "states", "units",
                                             "parameters", "definitions", "equations", "switching",
                                             "equilibrium", "initial", "scales",
                                             "continuation_scales", "stick_speed",
                                             "exact_equilibrium", "contacts", "forcing"};
  for (const auto& [k, n] : *model)
    if (!keys.count(std::string(k.str()))) {
      std::vector<std::string> valid(keys.begin(), keys.end());
      const std::string near = nearest(k.str(), valid);
      fail(origin_of_key(file, k), fmt::format("[model] has no key '{}' (allowed: {}){}", excerpt(k.str()),
                                               join(valid), near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  auto str = [&](const char* key, std::string& out, bool required) {
    const toml::node* n = model->get(key);
    if (!n) {
      if (required) fail({file, 1, 1}, fmt::format("[model] needs '{}'", key));
      return;
    }
    const auto* s = n->as_string();
    if (!s) fail(origin_of(file, *n), fmt::format("[model] {} must be a string", key));
    out = s->get();
  };
  str("name", fc.name, true);
  str("description", fc.description, false);
  // The strings of a list, each with its position.
  auto list = [&](const char* key, std::vector<std::string>& out, std::vector<Origin>& at, bool required) {
    const toml::node* n = model->get(key);
    if (!n) {
      if (required) fail({file, 1, 1}, fmt::format("[model] needs '{}' (a list of names)", key));
      return;
    }
    const toml::array* a = n->as_array();
    if (!a) fail(origin_of(file, *n), fmt::format("[model] {} must be a list of strings", key));
    for (const auto& e : *a) {
      const auto* s = e.as_string();
      if (!s) fail(origin_of(file, e), fmt::format("[model] {} must be a list of strings", key));
      out.push_back(s->get());
      at.push_back(origin_of(file, e));
    }
  };
  std::vector<Origin> state_at, unit_at;
  list("states", fc.states, state_at, true);
  list("units", fc.units, unit_at, false);
  if (fc.states.empty()) fail(origin_of(file, *model->get("states")), "[model] states is empty (at least one state)");
  if (!fc.units.empty() && fc.units.size() != fc.states.size())
    fail(origin_of(file, *model->get("units")),
         fmt::format("[model] units has {} entries for {} states", fc.units.size(), fc.states.size()));
  for (std::size_t i = 0; i < fc.states.size(); ++i) {
    check_name(state_at[i], "state", fc.states[i]);
    declare(fc, fc.states[i], {SymbolKind::state, static_cast<int>(i), state_at[i]});
  }
  for (std::size_t i = 0; i < fc.units.size(); ++i) check_unit(unit_at[i], "state " + fc.states[i], fc.units[i]);
  read_parameters(fc, *model);
  if (const toml::node* n = model->get("definitions")) {
    const toml::table* t = n->as_table();
    if (!t) fail(origin_of(file, *n), "[model] definitions must be a table ([model.definitions])");
    for (const auto& [k, v] : in_file_order(*t)) {
      Definition d;
      d.name = std::string(k->str());
      d.key = origin_of_key(file, *k);
      check_name(d.key, "definition", d.name);
      d.expr = string_expression(fc, *v, "definition " + d.name);
      declare(fc, d.name, {SymbolKind::definition, static_cast<int>(fc.defs.size()), d.key});
      fc.defs.push_back(std::move(d));
    }
  }
  per_state(fc, *model, "equations", fc.equations, true);
  per_state(fc, *model, "equilibrium", fc.guess, false);
  per_state(fc, *model, "initial", fc.initial, false);
  per_state(fc, *model, "scales", fc.scales, false);
  per_state(fc, *model, "continuation_scales", fc.continuation_scales, false);
  if (const toml::node* n = model->get("forcing")) read_forcing(fc, *n);
  if (const toml::node* n = model->get("switching")) {
    const toml::table* t = n->as_table();
    if (!t) fail(origin_of(file, *n), "[model] switching must be a table ([model.switching])");
    for (const auto& [k, v] : in_file_order(*t)) {
      Switch s;
      s.name = std::string(k->str());
      check_name(origin_of_key(file, *k), "switching function", s.name);
      if (const toml::table* st = v->as_table()) {
        bool has = false;
        for (const auto& [sk, sn] : in_file_order(*st)) {
          const std::string key(sk->str());
          if (key == "expression") {
            s.expr = string_expression(fc, *sn, "switching " + s.name + " expression");
            has = true;
          } else if (key == "scale") {
            s.scale = string_expression(fc, *sn, "switching " + s.name + " scale");
          } else if (key == "unit") {
            const auto* u = sn->as_string();
            if (!u) fail(origin_of(file, *sn), "switching " + s.name + " unit must be a string");
            s.unit = u->get();
            check_unit(origin_of(file, *sn), "switching " + s.name, s.unit);
          } else if (key == "kind") {
            const auto* u = sn->as_string();
            if (!u || (u->get() != "contact" && u->get() != "kink"))
              fail(origin_of(file, *sn), "switching " + s.name + " kind must be \"contact\" or \"kink\"");
            s.kind = u->get() == "contact" ? SwitchingKind::contact : SwitchingKind::kink;
          } else {
            fail(origin_of_key(file, *sk), fmt::format("switching {} has no key '{}' (allowed: "
                                                       "expression, scale, unit, kind)", s.name,
                                                       excerpt(key)));
          }
        }
        if (!has) fail(origin_of_key(file, *k), "switching " + s.name + " has no expression");
      } else {
        s.expr = string_expression(fc, *v, "switching " + s.name);
      }
      fc.switches.push_back(std::move(s));
    }
  }
  if (const toml::node* n = model->get("contacts")) read_contacts(fc, *n);
  if (const toml::node* n = model->get("stick_speed")) fc.stick_speed = string_expression(fc, *n, "[model] stick_speed");
  if (const toml::node* n = model->get("exact_equilibrium")) {
    const auto* b = n->as_boolean();
    if (!b) fail(origin_of(file, *n), "[model] exact_equilibrium must be true or false");
    if (b->get()) {
      fc.exact_equilibrium = origin_of(file, *n);
      for (std::size_t i = 0; i < fc.states.size(); ++i)
        if (!fc.guess[i])
          fail(*fc.exact_equilibrium, fmt::format("exact_equilibrium = true needs an expression for "
                                                  "every state in [model.equilibrium]; {} has none",
                                                  fc.states[i]));
    }
  }
  return fc;
}

}  // namespace stickslip::models::file_detail
