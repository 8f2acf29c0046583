// Model files (models/file_model.hpp, docs/model_files.md): TOML read by toml++, expressions
// parsed by Boost.Spirit X3 into a small tree with source offsets, checked like a compiler (each
// mistake one InputError "FILE:LINE:COLUMN: ..."), compiled into FilePrograms with common
// subexpressions merged.
//
// Why Spirit X3 and not GiNaC or muparser: the checks need the column of every mistake (GiNaC's
// parser reports line 0, column 0 for every syntax error; muparser gives a position but no tree,
// and evaluates in double only), and the file's own association order is kept (GiNaC rewrites
// (F - k x) / m into a canonical sum), so a file computes what its author wrote. Derivatives come
// from the AD scalar types running the compiled program (file_model.hpp), not from symbolic
// differentiation.
#include "stickslip/models/file_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/spirit/home/x3.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <unordered_map>

#include "stickslip/core/error.hpp"
#include "stickslip/models/compiled_model.hpp"

namespace stickslip::models {

namespace {

// ---- the expression tree -------------------------------------------------------------------

enum class Kind { number, name, call, neg, binary };
struct Node {
  Kind kind = Kind::number;
  char op = 0;             ///< + - * / ^ for binary
  double value = 0;        ///< number
  std::string name;        ///< name, call
  std::vector<int> args;   ///< call arguments; binary: {lhs, rhs}; neg: {operand}
  std::size_t offset = 0;  ///< byte offset in the expression text
};

struct Arena {
  std::vector<Node> nodes;
  const char* begin = nullptr;
  int add(Node n) {
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size() - 1);
  }
};

// ---- the grammar (Boost.Spirit X3) ----------------------------------------------------------

namespace x3 = boost::spirit::x3;
struct arena_tag;

// Numbers in C notation without inf and nan (those are names, and unknown ones).
struct no_inf_nan_policies : x3::ureal_policies<double> {
  template <class It, class Attr>
  static bool parse_nan(It&, It const&, Attr&) { return false; }
  template <class It, class Attr>
  static bool parse_inf(It&, It const&, Attr&) { return false; }
};
const x3::real_parser<double, no_inf_nan_policies> number_p{};

template <class Ctx>
Arena& arena_of(Ctx& ctx) {
  return x3::get<arena_tag>(ctx).get();
}
template <class Ctx>
std::size_t offset_of(Ctx& ctx) {
  return static_cast<std::size_t>(x3::_where(ctx).begin() - arena_of(ctx).begin);
}

x3::rule<class expr_id, int> const expr = "expression";
x3::rule<class term_id, int> const term = "term";
x3::rule<class unary_id, int> const unary = "operand";
x3::rule<class power_id, int> const power = "operand";
x3::rule<class primary_id, int> const primary = "operand";
x3::rule<class ident_id, boost::iterator_range<const char*>> const ident = "name";
x3::rule<class args_id, std::vector<int>> const args = "arguments";

// A name as the range of text it spans (x3::raw), so that a message points at its first character.
const auto ident_def = x3::raw[x3::lexeme[(x3::alpha | x3::char_('_')) >> *(x3::alnum | x3::char_('_'))]];

const auto make_number = [](auto& ctx) {
  Node n;
  n.kind = Kind::number;
  n.value = x3::_attr(ctx);
  n.offset = offset_of(ctx);
  x3::_val(ctx) = arena_of(ctx).add(std::move(n));
};
const auto make_name = [](auto& ctx) {
  Node n;
  const auto& attr = x3::_attr(ctx);
  const auto& range = boost::fusion::at_c<0>(attr);
  n.name.assign(range.begin(), range.end());
  const auto& call_args = boost::fusion::at_c<1>(attr);
  n.kind = call_args ? Kind::call : Kind::name;
  if (call_args) n.args = *call_args;
  n.offset = static_cast<std::size_t>(range.begin() - arena_of(ctx).begin);
  x3::_val(ctx) = arena_of(ctx).add(std::move(n));
};
const auto pass_through = [](auto& ctx) { x3::_val(ctx) = x3::_attr(ctx); };
const auto make_neg = [](auto& ctx) {
  Node n;
  n.kind = Kind::neg;
  n.args = {x3::_attr(ctx)};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = arena_of(ctx).add(std::move(n));
};
const auto make_binary = [](auto& ctx) {
  Node n;
  n.kind = Kind::binary;
  n.op = boost::fusion::at_c<0>(x3::_attr(ctx));
  n.args = {x3::_val(ctx), boost::fusion::at_c<1>(x3::_attr(ctx))};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = arena_of(ctx).add(std::move(n));
};
const auto make_power = [](auto& ctx) {
  Node n;
  n.kind = Kind::binary;
  n.op = '^';
  n.args = {x3::_val(ctx), x3::_attr(ctx)};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = arena_of(ctx).add(std::move(n));
};

const auto args_def = '(' > (expr % ',') > ')';
const auto primary_def = number_p[make_number] | (ident >> -args)[make_name] |
                         ('(' > expr > ')')[pass_through];
// x^y binds tighter than unary minus (-x^2 = -(x^2)) and is right-associative; its exponent may
// carry a sign (x^-2).
const auto power_def = primary[pass_through] >> -('^' > unary)[make_power];
const auto unary_def = ('-' > unary)[make_neg] | ('+' > unary)[pass_through] | power[pass_through];
const auto term_def = unary[pass_through] >> *((x3::char_("*/") > unary)[make_binary]);
const auto expr_def = term[pass_through] >> *((x3::char_("+-") > term)[make_binary]);
BOOST_SPIRIT_DEFINE(expr, term, unary, power, primary, ident, args)

// ---- positions and messages ----------------------------------------------------------------

/// Where an expression's text lies in the file: the line and column of its first character.
struct Origin {
  std::string file;
  std::size_t line = 0, column = 0;
};

std::string at(const Origin& o) { return fmt::format("{}:{}:{}", o.file, o.line, o.column); }

/// The position of byte `offset` of a string whose first character is at `o`.
Origin shifted(const Origin& o, std::string_view text, std::size_t offset) {
  Origin r = o;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++r.line;
      r.column = 1;
    } else {
      ++r.column;
    }
  }
  return r;
}

Origin origin_of(const std::string& file, const toml::node& node) {
  const auto& s = node.source();
  return {file, static_cast<std::size_t>(s.begin.line), static_cast<std::size_t>(s.begin.column)};
}
Origin origin_of_key(const std::string& file, const toml::key& key) {
  const auto& s = key.source();
  return {file, static_cast<std::size_t>(s.begin.line), static_cast<std::size_t>(s.begin.column)};
}

[[noreturn]] void fail(const Origin& o, const std::string& what) {
  throw InputError(at(o) + ": " + what);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}
std::string nearest(std::string_view name, const std::vector<std::string>& valid) {
  std::string best;
  std::size_t bd = std::numeric_limits<std::size_t>::max();
  for (const auto& v : valid) {
    const std::size_t d = edit_distance(name, v);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  // Close enough to be a typo, and not a one-letter name for another (q for x).
  return bd <= std::max<std::size_t>(1, name.size() / 2) && bd < name.size() ? best : std::string();
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// ---- one parsed expression -------------------------------------------------------------------

struct Expression {
  std::string text;
  Origin origin;  ///< of the first character of text
  int root = -1;
  Origin at_offset(std::size_t offset) const { return shifted(origin, text, offset); }
};

void parse_expression(Expression& e, Arena& arena) {
  const char* first = e.text.data();
  const char* it = first;
  const char* last = first + e.text.size();
  arena.begin = first;
  int root = -1;
  bool ok = false;
  try {
    ok = x3::phrase_parse(it, last, x3::with<arena_tag>(std::ref(arena))[expr], x3::space, root);
  } catch (const x3::expectation_failure<const char*>& f) {
    const std::size_t off = static_cast<std::size_t>(f.where() - first);
    const std::string got = f.where() == last ? "the end of the expression"
                                              : fmt::format("'{}'", *f.where());
    fail(e.at_offset(off), fmt::format("syntax error in \"{}\": expected {}, found {}", e.text,
                                       f.which() == "')'" ? "')'" : f.which(), got));
  }
  while (it != last && std::isspace(static_cast<unsigned char>(*it))) ++it;
  if (!ok || it != last) {
    const std::size_t off = static_cast<std::size_t>(it - first);
    if (it == last)
      fail(e.at_offset(off), fmt::format("syntax error in \"{}\": expected an expression", e.text));
    fail(e.at_offset(off), fmt::format("syntax error in \"{}\": unexpected '{}' (allowed: numbers, "
                                       "names, + - * / ^, parentheses, function calls)", e.text, *it));
  }
  e.root = root;
}

// ---- the model file as read ------------------------------------------------------------------

enum class SymbolKind { parameter, state, definition, constant };
struct Symbol {
  SymbolKind kind;
  int index = 0;
  Origin where;
};

struct Definition {
  std::string name;
  Expression expr;
  Origin key;
  bool uses_state = false;  ///< set by the check
};

const std::map<std::string, int>& functions() {
  static const std::map<std::string, int> f = {
      {"abs", 1}, {"sign", 1}, {"exp", 1},  {"log", 1},  {"sqrt", 1}, {"pow", 2}, {"sin", 1},
      {"cos", 1}, {"tan", 1},  {"tanh", 1}, {"atan", 1}, {"min", 2},  {"max", 2}};
  return f;
}

struct Switch {
  std::string name;
  Expression expr;
  std::optional<Expression> scale;
  SwitchingKind kind = SwitchingKind::contact;
  std::string unit;
};

struct FileContents {
  std::string file;
  std::string name, description;
  std::vector<std::string> states, units;
  std::vector<ParameterInfo> params;
  std::vector<Origin> param_origin;
  std::vector<Definition> defs;
  std::vector<std::optional<Expression>> equations, guess, initial, scales, continuation_scales;
  std::vector<Switch> switches;
  std::optional<Expression> stick_speed;
  std::optional<Origin> exact_equilibrium;  ///< where `exact_equilibrium = true` is written
  std::map<std::string, Symbol> symbols;
  Arena arena;
};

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
    const auto it = std::find(fc.states.begin(), fc.states.end(), name);
    if (it == fc.states.end()) {
      const std::string near = nearest(name, fc.states);
      fail(origin_of_key(fc.file, *k),
           fmt::format("[model.{}] has an expression for '{}', which is not a state (states: {}){}",
                       key, name, join(fc.states), near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    out[static_cast<std::size_t>(it - fc.states.begin())] =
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
    const std::string what = "parameter " + p.name;
    if (const toml::table* pt = n->as_table()) {
      bool has_value = false;
      for (const auto& [pk, pn] : in_file_order(*pt)) {
        const std::string key(pk->str());
        if (key == "value") {
          p.default_value = number_of(fc, *pn, what + " value");
          has_value = true;
        } else if (key == "min") {
          p.min = number_of(fc, *pn, what + " min");
        } else if (key == "max") {
          p.max = number_of(fc, *pn, what + " max");
        } else if (key == "min_open" || key == "max_open") {
          const auto* b = pn->as_boolean();
          if (!b) fail(origin_of(fc.file, *pn), what + " " + key + " must be true or false");
          (key == "min_open" ? p.min_open : p.max_open) = b->get();
        } else if (key == "unit" || key == "description") {
          const auto* s = pn->as_string();
          if (!s) fail(origin_of(fc.file, *pn), what + " " + key + " must be a string");
          (key == "unit" ? p.unit : p.description) = s->get();
        } else {
          fail(origin_of_key(fc.file, *pk),
               fmt::format("{} has no key '{}' (allowed: value, unit, min, max, min_open, "
                           "max_open, description)", what, key));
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

FileContents read_file(std::string_view text, const std::string& file) {
  FileContents fc;
  fc.file = file;
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    fail({file, static_cast<std::size_t>(s.begin.line), static_cast<std::size_t>(s.begin.column)},
         std::string("malformed TOML: ") + std::string(e.description()));
  }
  for (const auto& [k, n] : doc)
    if (k.str() != "model")
      fail(origin_of_key(file, k), fmt::format("a model file has one table, [model]; '{}' is not "
                                               "allowed", k.str()));
  const toml::table* model = doc["model"].as_table();
  if (!model) fail({file, 1, 1}, "a model file needs a [model] table (docs/model_files.md)");
  static const std::set<std::string> keys = {"name", "description", "states", "units",
                                             "parameters", "definitions", "equations", "switching",
                                             "equilibrium", "initial", "scales",
                                             "continuation_scales", "stick_speed",
                                             "exact_equilibrium"};
  for (const auto& [k, n] : *model)
    if (!keys.count(std::string(k.str()))) {
      std::vector<std::string> valid(keys.begin(), keys.end());
      const std::string near = nearest(k.str(), valid);
      fail(origin_of_key(file, k), fmt::format("[model] has no key '{}' (allowed: {}){}", k.str(),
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
  auto list = [&](const char* key, std::vector<std::string>& out, bool required) {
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
    }
  };
  list("states", fc.states, true);
  list("units", fc.units, false);
  const Origin states_at = origin_of(file, *model->get("states"));
  if (fc.states.empty()) fail(states_at, "[model] states is empty (at least one state)");
  if (!fc.units.empty() && fc.units.size() != fc.states.size())
    fail(origin_of(file, *model->get("units")),
         fmt::format("[model] units has {} entries for {} states", fc.units.size(), fc.states.size()));
  for (std::size_t i = 0; i < fc.states.size(); ++i) {
    const std::string& s = fc.states[i];
    const bool is_name = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') &&
                       std::all_of(s.begin(), s.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                       });
    if (!is_name) fail(states_at, fmt::format("state name '{}' is not a name (letters, digits, _)", s));
    declare(fc, s, {SymbolKind::state, static_cast<int>(i), states_at});
  }
  read_parameters(fc, *model);
  if (const toml::node* n = model->get("definitions")) {
    const toml::table* t = n->as_table();
    if (!t) fail(origin_of(file, *n), "[model] definitions must be a table ([model.definitions])");
    for (const auto& [k, v] : in_file_order(*t)) {
      Definition d;
      d.name = std::string(k->str());
      d.key = origin_of_key(file, *k);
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
  if (const toml::node* n = model->get("switching")) {
    const toml::table* t = n->as_table();
    if (!t) fail(origin_of(file, *n), "[model] switching must be a table ([model.switching])");
    for (const auto& [k, v] : in_file_order(*t)) {
      Switch s;
      s.name = std::string(k->str());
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
          } else if (key == "kind") {
            const auto* u = sn->as_string();
            if (!u || (u->get() != "contact" && u->get() != "kink"))
              fail(origin_of(file, *sn), "switching " + s.name + " kind must be \"contact\" or \"kink\"");
            s.kind = u->get() == "contact" ? SwitchingKind::contact : SwitchingKind::kink;
          } else {
            fail(origin_of_key(file, *sk), fmt::format("switching {} has no key '{}' (allowed: "
                                                       "expression, scale, unit, kind)", s.name, key));
          }
        }
        if (!has) fail(origin_of_key(file, *k), "switching " + s.name + " has no expression");
      } else {
        s.expr = string_expression(fc, *v, "switching " + s.name);
      }
      for (const auto& o : fc.switches)
        if (o.name == s.name) fail(origin_of_key(file, *k), "switching '" + s.name + "' is defined twice");
      fc.switches.push_back(std::move(s));
    }
  }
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

// ---- checks: names, definitions, which expressions depend on the state ---------------------

struct Checker {
  FileContents& fc;
  std::vector<std::string> valid_names() const {
    std::vector<std::string> v;
    for (const auto& [n, s] : fc.symbols) v.push_back(n);
    v.push_back("pi");
    return v;
  }
  /// Resolve and check the tree of e. `def` >= 0: inside definition def (may use earlier ones).
  /// Returns whether it depends on the state.
  bool check(const Expression& e, int node, int def, bool params_only, const std::string& where) {
    const Node& n = fc.arena.nodes[static_cast<std::size_t>(node)];
    switch (n.kind) {
      case Kind::number: return false;
      case Kind::neg: return check(e, n.args[0], def, params_only, where);
      case Kind::binary: {
        const bool a = check(e, n.args[0], def, params_only, where);
        const bool b = check(e, n.args[1], def, params_only, where);
        return a || b;
      }
      case Kind::call: {
        const auto f = functions().find(n.name);
        if (f == functions().end()) {
          std::vector<std::string> names;
          for (const auto& [k, a] : functions()) names.push_back(k);
          const std::string near = nearest(n.name, names);
          fail(e.at_offset(n.offset), fmt::format("unknown function '{}' in {}{} (functions: {})",
                                                  n.name, where,
                                                  near.empty() ? "" : "; did you mean '" + near + "'?",
                                                  join(names)));
        }
        if (static_cast<int>(n.args.size()) != f->second)
          fail(e.at_offset(n.offset), fmt::format("{} takes {} argument{}, not {}", n.name, f->second,
                                                  f->second == 1 ? "" : "s", n.args.size()));
        bool dep = false;
        for (int a : n.args) dep = check(e, a, def, params_only, where) || dep;
        return dep;
      }
      case Kind::name: {
        if (n.name == "pi") return false;
        const auto s = fc.symbols.find(n.name);
        if (s == fc.symbols.end()) {
          const std::string near = nearest(n.name, valid_names());
          fail(e.at_offset(n.offset),
               fmt::format("unknown name '{}' in {}{}", n.name, where,
                           near.empty() ? " (names: " + join(valid_names()) + ")"
                                        : "; did you mean '" + near + "'?"));
        }
        const Symbol& sym = s->second;
        if (sym.kind == SymbolKind::state) {
          if (params_only)
            fail(e.at_offset(n.offset), fmt::format("{} may use parameters only, not the state '{}'",
                                                    where, n.name));
          return true;
        }
        if (sym.kind == SymbolKind::definition) {
          const Definition& d = fc.defs[static_cast<std::size_t>(sym.index)];
          if (def >= 0 && sym.index == def)
            fail(e.at_offset(n.offset), fmt::format("definition '{}' uses itself", n.name));
          if (def >= 0 && sym.index > def) {
            // A cycle if the later one uses this one (directly or through others), else an order error.
            std::vector<std::string> path;
            if (reaches(sym.index, def, path))
              fail(e.at_offset(n.offset),
                   fmt::format("cycle of definitions: {} -> {}", fc.defs[static_cast<std::size_t>(def)].name,
                               [&] {
                                 std::string s2;
                                 for (const auto& p : path) s2 += (s2.empty() ? "" : " -> ") + p;
                                 return s2;
                               }()));
            fail(e.at_offset(n.offset),
                 fmt::format("definition '{}' is used before it is defined (line {}); a definition may "
                             "use only the ones above it", n.name, d.key.line));
          }
          if (params_only && d.uses_state)
            fail(e.at_offset(n.offset), fmt::format("{} may use parameters only, and '{}' depends on "
                                                    "the state", where, n.name));
          return d.uses_state;
        }
        return false;  // parameter
      }
    }
    return false;
  }
  /// Does definition `from` use `target` (directly or through other definitions)? path: names.
  bool reaches(int from, int target, std::vector<std::string>& path) {
    std::set<int> seen;
    std::function<bool(int)> dfs = [&](int d) -> bool {
      path.push_back(fc.defs[static_cast<std::size_t>(d)].name);
      if (d == target) return true;
      if (!seen.insert(d).second) {
        path.pop_back();
        return false;
      }
      std::vector<int> stack = {fc.defs[static_cast<std::size_t>(d)].expr.root};
      while (!stack.empty()) {
        const Node& n = fc.arena.nodes[static_cast<std::size_t>(stack.back())];
        stack.pop_back();
        for (int a : n.args) stack.push_back(a);
        if (n.kind == Kind::name) {
          const auto s = fc.symbols.find(n.name);
          if (s != fc.symbols.end() && s->second.kind == SymbolKind::definition && dfs(s->second.index))
            return true;
        }
      }
      path.pop_back();
      return false;
    };
    return dfs(from);
  }
};

// ---- compilation ---------------------------------------------------------------------------

struct Compiler {
  const FileContents& fc;
  FileProgram prog;
  std::map<std::uint64_t, std::int32_t> constant_slot;  // by bit pattern
  std::map<std::tuple<int, int, int>, std::int32_t> cse;
  std::vector<std::pair<FileOp, std::pair<int, int>>> pending;  // instructions before renumbering
  std::map<int, std::int32_t> def_slot;
  std::vector<bool> temp_depends;  // per temporary: depends on the state
  /// Kinks met while compiling (argument expressions as (expression, node) pairs).
  std::vector<std::pair<const Expression*, int>>* kinks = nullptr;
  std::vector<std::pair<const Expression*, std::pair<int, int>>>* kink_pairs = nullptr;

  // Slots are numbered later (constants before temporaries): here constants are -(k+1) - 1e6
  // and temporaries t >= 0 indexes into pending; states and parameters are final.
  static constexpr std::int32_t const_base = -1000000;
  static constexpr std::int32_t none = std::numeric_limits<std::int32_t>::min();  // no operand b
  explicit Compiler(const FileContents& f) : fc(f) {
    prog.num_params = static_cast<int>(f.params.size());
    prog.num_states = static_cast<int>(f.states.size());
  }
  int np() const { return prog.num_params; }
  int inputs() const { return prog.num_params + prog.num_states; }

  std::int32_t constant(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const auto [it, fresh] = constant_slot.emplace(bits, static_cast<std::int32_t>(prog.constants.size()));
    if (fresh) prog.constants.push_back(v);
    return const_base - it->second;
  }
  bool depends(std::int32_t s) const {
    if (s <= const_base) return false;
    if (s >= 0 && s < inputs()) return s >= np();
    return temp_depends[static_cast<std::size_t>(-(s + 1))];
  }
  std::int32_t emit(FileOp op, std::int32_t a, std::int32_t b = none) {
    const auto key = std::make_tuple(static_cast<int>(op), a, b);
    const auto it = cse.find(key);
    if (it != cse.end()) return it->second;
    pending.push_back({op, {a, b}});
    temp_depends.push_back(depends(a) || (b != none && depends(b)));
    const std::int32_t s = -static_cast<std::int32_t>(pending.size());  // temporaries: -1, -2, ...
    cse.emplace(key, s);
    return s;
  }
  std::int32_t compile(const Expression& e, int node) {
    const Node& n = fc.arena.nodes[static_cast<std::size_t>(node)];
    switch (n.kind) {
      case Kind::number: return constant(n.value);
      case Kind::neg: return emit(FileOp::neg, compile(e, n.args[0]));
      case Kind::binary: {
        const std::int32_t a = compile(e, n.args[0]), b = compile(e, n.args[1]);
        switch (n.op) {
          case '+': return emit(FileOp::add, a, b);
          case '-': return emit(FileOp::sub, a, b);
          case '*': return emit(FileOp::mul, a, b);
          case '/': return emit(FileOp::div, a, b);
          default: return emit(FileOp::pow, a, b);
        }
      }
      case Kind::call: {
        static const std::map<std::string, FileOp> ops = {
            {"abs", FileOp::abs},   {"sign", FileOp::sign}, {"exp", FileOp::exp},
            {"log", FileOp::log},   {"sqrt", FileOp::sqrt}, {"pow", FileOp::pow},
            {"sin", FileOp::sin},   {"cos", FileOp::cos},   {"tan", FileOp::tan},
            {"tanh", FileOp::tanh}, {"atan", FileOp::atan}, {"min", FileOp::min},
            {"max", FileOp::max}};
        const FileOp op = ops.at(n.name);
        const std::int32_t a = compile(e, n.args[0]);
        const std::int32_t b = n.args.size() > 1 ? compile(e, n.args[1]) : none;
        if ((op == FileOp::abs || op == FileOp::sign) && kinks && depends(a))
          kinks->push_back({&e, n.args[0]});
        if ((op == FileOp::min || op == FileOp::max) && kink_pairs && (depends(a) || depends(b)))
          kink_pairs->push_back({&e, {n.args[0], n.args[1]}});
        return emit(op, a, b);
      }
      case Kind::name: {
        if (n.name == "pi") return constant(3.14159265358979323846);
        const Symbol& s = fc.symbols.at(n.name);
        if (s.kind == SymbolKind::parameter) return s.index;
        if (s.kind == SymbolKind::state) return np() + s.index;
        const auto it = def_slot.find(s.index);
        if (it != def_slot.end()) return it->second;
        const Definition& d = fc.defs[static_cast<std::size_t>(s.index)];
        const std::int32_t slot = compile(d.expr, d.expr.root);
        def_slot.emplace(s.index, slot);
        return slot;
      }
    }
    return 0;
  }
  std::int32_t output(std::int32_t s) {
    prog.outputs.push_back(s);
    return s;
  }
  /// Renumber: constants after the inputs, temporaries after the constants.
  FileProgram finish() {
    const int c0 = inputs();
    const int t0 = c0 + static_cast<int>(prog.constants.size());
    auto final_slot = [&](std::int32_t s) -> std::int32_t {
      if (s == none) return -1;
      if (s <= const_base) return c0 + (const_base - s);
      if (s < 0) return t0 + (-s - 1);
      return s;
    };
    for (const auto& [op, ab] : pending) prog.code.push_back({op, final_slot(ab.first), final_slot(ab.second)});
    for (auto& o : prog.outputs) o = final_slot(o);
    return prog;
  }
};

std::vector<double> run(const FileProgram& prog, const double* p, const double* w) {
  return eval_file_program_at(prog, p, w);  // a copy: the checks hold two results at once
}

Model build(std::string_view text, const std::string& file, FileBackend backend,
            CompileReport* report) {
  FileContents fc = read_file(text, file);
  // Parse every expression (syntax errors first, in file order).
  auto parse = [&](Expression& e) { parse_expression(e, fc.arena); };
  for (auto& d : fc.defs) parse(d.expr);
  for (auto& e : fc.equations) parse(*e);
  for (auto& s : fc.switches) {
    parse(s.expr);
    if (s.scale) parse(*s.scale);
  }
  for (auto* v : {&fc.guess, &fc.initial, &fc.scales, &fc.continuation_scales})
    for (auto& e : *v)
      if (e) parse(*e);
  if (fc.stick_speed) parse(*fc.stick_speed);
  // Names, definitions, what depends on the state.
  Checker ck{fc};
  for (std::size_t i = 0; i < fc.defs.size(); ++i)
    fc.defs[i].uses_state = ck.check(fc.defs[i].expr, fc.defs[i].expr.root, static_cast<int>(i), false,
                                     "definition " + fc.defs[i].name);
  for (std::size_t i = 0; i < fc.states.size(); ++i)
    ck.check(*fc.equations[i], fc.equations[i]->root, -1, false, "the equation of " + fc.states[i]);
  for (const auto& s : fc.switches) {
    ck.check(s.expr, s.expr.root, -1, false, "switching " + s.name);
    if (s.scale) ck.check(*s.scale, s.scale->root, -1, true, "the scale of switching " + s.name);
  }
  const char* tables[] = {"[model.equilibrium]", "[model.initial]", "[model.scales]",
                          "[model.continuation_scales]"};
  int ti = 0;
  for (auto* v : {&fc.guess, &fc.initial, &fc.scales, &fc.continuation_scales}) {
    for (std::size_t i = 0; i < v->size(); ++i)
      if ((*v)[i]) ck.check(*(*v)[i], (*v)[i]->root, -1, true, std::string(tables[ti]) + " " + fc.states[i]);
    ++ti;
  }
  if (fc.stick_speed) ck.check(*fc.stick_speed, fc.stick_speed->root, -1, true, "[model] stick_speed");

  auto progs = std::make_shared<FilePrograms>();
  // The field, and the kinks it has.
  std::vector<std::pair<const Expression*, int>> kinks;
  std::vector<std::pair<const Expression*, std::pair<int, int>>> kink_pairs;
  {
    Compiler c(fc);
    c.kinks = &kinks;
    c.kink_pairs = &kink_pairs;
    for (auto& e : fc.equations) c.output(c.compile(*e, e->root));
    progs->field = c.finish();
  }
  // Switching functions: the declared ones, then each distinct kink (merged by the slot it gets
  // in the same program, so abs(vr) with vr declared adds nothing).
  std::vector<SwitchingInfo> sw_info;
  {
    Compiler c(fc);
    std::set<std::int32_t> seen;
    for (const auto& s : fc.switches) {
      const std::int32_t slot = c.compile(s.expr, s.expr.root);
      seen.insert(slot);
      c.output(slot);
      sw_info.push_back({s.name, s.unit, s.kind, -1});
      if (s.kind == SwitchingKind::contact) ++progs->contacts;
    }
    int k = 0;
    auto add_kink = [&](std::int32_t slot) {
      if (!seen.insert(slot).second) return;
      c.output(slot);
      sw_info.push_back({"kink_" + std::to_string(++k), "", SwitchingKind::kink, -1});
    };
    for (const auto& [e, node] : kinks) add_kink(c.compile(*e, node));
    for (const auto& [e, ab] : kink_pairs)
      add_kink(c.emit(FileOp::sub, c.compile(*e, ab.first), c.compile(*e, ab.second)));
    progs->switching = c.finish();
  }
  // Parameter-only expressions; a missing one is NaN here, filled in by the model (file_model.cpp).
  auto tail = [&](const std::vector<std::optional<Expression>>& v) {
    Compiler c(fc);
    for (const auto& e : v) c.output(e ? c.compile(*e, e->root) : c.constant(std::numeric_limits<double>::quiet_NaN()));
    return c.finish();
  };
  progs->guess = tail(fc.guess);
  progs->initial = tail(fc.initial);
  progs->scales = tail(fc.scales);
  progs->continuation_scales = tail(fc.continuation_scales);
  {
    Compiler c(fc);
    for (const auto& s : fc.switches)
      c.output(s.scale ? c.compile(*s.scale, s.scale->root) : c.constant(std::numeric_limits<double>::quiet_NaN()));
    for (std::size_t i = fc.switches.size(); i < sw_info.size(); ++i)
      c.output(c.constant(std::numeric_limits<double>::quiet_NaN()));
    progs->switching_scales = c.finish();
  }
  if (fc.stick_speed) {
    Compiler c(fc);
    c.output(c.compile(*fc.stick_speed, fc.stick_speed->root));
    progs->stick_speed = c.finish();
    progs->has_stick_speed = true;
  }

  // Finite at the defaults and the equilibrium guess: every definition, equation, switching
  // function, each blamed at its own expression.
  std::vector<double> p(fc.params.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = fc.params[i].default_value;
  std::vector<double> w = run(progs->guess, p.data(), nullptr);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!fc.guess[i]) {
      w[i] = 0.0;
      continue;
    }
    if (!std::isfinite(w[i]))
      fail(fc.guess[i]->origin, fmt::format("[model.equilibrium] {} = \"{}\" is {} at the default "
                                            "parameters", fc.states[i], fc.guess[i]->text, w[i]));
  }
  auto finite_at_guess = [&](const Expression& e, const std::string& what) {
    Compiler c(fc);
    c.output(c.compile(e, e.root));
    const double v = run(c.finish(), p.data(), w.data())[0];
    if (!std::isfinite(v))
      fail(e.origin, fmt::format("{} = \"{}\" is {} at the default parameters and the equilibrium "
                                 "guess (the value must be finite there)", what, e.text, v));
  };
  for (const auto& d : fc.defs) finite_at_guess(d.expr, "definition " + d.name);
  for (std::size_t i = 0; i < fc.states.size(); ++i)
    finite_at_guess(*fc.equations[i], "the equation of " + fc.states[i]);
  for (const auto& s : fc.switches) finite_at_guess(s.expr, "switching " + s.name);

  // exact_equilibrium: the guess must be an equilibrium at the defaults, by Newton's acceptance
  // test (model/concept.hpp: max |f_i| / scale_i below 1e-8).
  if (fc.exact_equilibrium) {
    progs->exact_equilibrium = true;
    const std::vector<double> f = run(progs->field, p.data(), w.data());
    const std::vector<double> sc = run(progs->scales, p.data(), nullptr);
    for (std::size_t i = 0; i < f.size(); ++i) {
      double s = std::isfinite(sc[i]) && sc[i] != 0 ? std::abs(sc[i]) : std::max(std::abs(w[i]), 1.0);
      if (!(std::abs(f[i]) / s < 1e-8))
        fail(*fc.exact_equilibrium,
             fmt::format("exact_equilibrium = true, but [model.equilibrium] is not an equilibrium "
                         "at the default parameters: d{}/dt = {} there (allowed: |d{}/dt| / scale "
                         "below 1e-8, the scale {})", fc.states[i], f[i], fc.states[i], s));
    }
  }

  auto info = std::make_shared<ModelInfo>();
  info->name = fc.name;
  info->description = fc.description.empty() ? "a model from the file " + file : fc.description;
  // The file and a hash of its text go into every output's metadata (the model's options), so a
  // result names the exact equations it came from. FNV-1a, 64 bits: an identity, not a signature.
  const std::uint64_t h = fnv1a64(text);
  info->options = {{"file", file}, {"text_fnv1a64", fmt::format("{:016x}", h)},
                   {"backend", to_string(backend)}};
  info->option_info = {{"file", "the model file", file, {}},
                       {"text_fnv1a64", "FNV-1a hash of the file's text (64 bits, hex)", "", {}},
                       {"backend", "how the file is evaluated", "interpreter", {"interpreter", "compiled"}}};
  for (std::size_t i = 0; i < fc.states.size(); ++i) {
    StateInfo s{fc.states[i], fc.units.empty() ? "" : fc.units[i], -1};
    // d(state)/dt = another state: that one is its rate (extremes are located at its zeros).
    const Node& root = fc.arena.nodes[static_cast<std::size_t>(fc.equations[i]->root)];
    if (root.kind == Kind::name) {
      const auto it = fc.symbols.find(root.name);
      if (it != fc.symbols.end() && it->second.kind == SymbolKind::state) s.rate = it->second.index;
    }
    info->states.push_back(s);
  }
  info->parameters = std::make_shared<const ParameterSet>(fc.params);
  info->switching = sw_info;
  if (backend == FileBackend::compiled)
    return compile_file_model(std::move(info), std::move(progs), report);
  return make_file_model(std::move(info), std::move(progs));
}

}  // namespace

bool names_model_file(std::string_view name) {
  return name.size() > 5 && name.substr(name.size() - 5) == ".toml";
}

Model model_from_string(std::string_view text, std::string_view origin, FileBackend backend,
                        CompileReport* report) {
  return build(text, std::string(origin), backend, report);
}

Model load_model_file(const std::filesystem::path& file, FileBackend backend, CompileReport* report) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("model file {}: cannot be read (does it exist?)", file.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return build(ss.str(), file.string(), backend, report);
}

}  // namespace stickslip::models
