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
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <toml++/toml.h>
#include <unordered_map>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/core/input_text.hpp"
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
  int add(Node n) {
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size() - 1);
  }
};

// ---- the grammar (Boost.Spirit X3) ----------------------------------------------------------

namespace x3 = boost::spirit::x3;
struct arena_tag;

// How deep an expression may nest: parentheses, function calls, unary signs and powers each open
// one level (the operand of `-x`, `x^y`'s exponent, `(x)` and `sin(x)` are one level below their
// own). Every cycle of the grammar below passes through the rule `unary` (a parenthesis or an
// argument: expr -> term -> unary; a sign: unary -> unary; an exponent: power -> unary), so the
// number of `unary` rules active on the parser's stack bounds its recursion; it is counted in
// ParseState::depth. 256 levels take at most 0.4 MB of stack in the Release build and 1.5 MB in
// the sanitized one (clang -O1, ASan's larger frames; measured with ulimit -s, function calls the
// deepest), against 8 MB for a process's main thread; real models nest fewer than 20. Everything after the parser walks the tree with explicit stacks, so
// long flat sums and products and long chains of definitions have no limit of their own.
constexpr int max_nesting = 256;

/// The parser's state, reached from the semantic actions through the context (x3::with).
struct ParseState {
  Arena& arena;
  const char* begin;  ///< the expression's first character: offsets are counted from it
  int depth = 0;      ///< `unary` rules active
};

// Thrown where parsing cannot go on, caught in parse_expression: a number outside the range of a
// double (1e400, 1e-400), an operand nested deeper than max_nesting.
struct BadNumber {
  const char *first, *last;
};
struct TooDeep {
  const char* where;
};

template <class Ctx>
ParseState& state_of(Ctx& ctx) {
  return x3::get<arena_tag>(ctx).get();
}
template <class Ctx>
std::size_t offset_of(Ctx& ctx) {
  return static_cast<std::size_t>(x3::_where(ctx).begin() - state_of(ctx).begin);
}

/// nesting[p]: p, counted in ParseState::depth while it runs; refused (TooDeep) where the count
/// would pass max_nesting + 1 (the outermost operand is level 0).
template <class Subject>
struct nesting_directive : x3::unary_parser<Subject, nesting_directive<Subject>> {
  using base_type = x3::unary_parser<Subject, nesting_directive<Subject>>;
  static bool const is_pass_through_unary = true;
  static bool const handles_container = Subject::handles_container;
  constexpr explicit nesting_directive(Subject const& s) : base_type(s) {}
  template <class It, class Ctx, class RCtx, class Attr>
  bool parse(It& first, It const& last, Ctx const& ctx, RCtx& rctx, Attr& attr) const {
    int& depth = state_of(ctx).depth;
    if (depth > max_nesting) throw TooDeep{first};
    ++depth;
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth};
    return this->subject.parse(first, last, ctx, rctx, attr);
  }
};
struct nesting_gen {
  template <class Subject>
  constexpr nesting_directive<typename x3::extension::as_parser<Subject>::value_type> operator[](
      Subject const& subject) const {
    return nesting_directive<typename x3::extension::as_parser<Subject>::value_type>(x3::as_parser(subject));
  }
};
constexpr nesting_gen nesting{};

x3::rule<class expr_id, int> const expr = "expression";
x3::rule<class term_id, int> const term = "term";
x3::rule<class unary_id, int> const unary = "operand";
x3::rule<class power_id, int> const power = "operand";
x3::rule<class primary_id, int> const primary = "operand";
x3::rule<class ident_id, boost::iterator_range<const char*>> const ident = "name";
x3::rule<class number_id, boost::iterator_range<const char*>> const number = "number";
x3::rule<class args_id, std::vector<int>> const args = "arguments";
// Named, so that "sin()" expects an argument (X3 names an unnamed list by its mangled type).
x3::rule<class arglist_id, std::vector<int>> const arglist = "argument";

// Character classes spelled out: x3::alpha, digit and space follow the C locale of the process
// (a Python process sets LC_CTYPE from the environment), names and numbers are ASCII.
const auto digit_c = x3::char_('0', '9');
const auto space_c = x3::char_(" \t\n\r\f\v");

// A name as the range of text it spans (x3::raw), so that a message points at its first character.
const auto ident_def = x3::raw[x3::lexeme[x3::char_("a-zA-Z_") >> *x3::char_("a-zA-Z0-9_")]];
// A number in C notation without sign, inf and nan (those are names, and unknown ones): 1, 2.5,
// .5, 1., 1e-3. Its text is converted by std::from_chars (correctly rounded, whatever the locale).
const auto number_def =
    x3::raw[x3::lexeme[((+digit_c >> -('.' >> *digit_c)) | ('.' >> +digit_c)) >>
                       -(x3::char_("eE") >> -x3::char_("+-") >> +digit_c)]];

const auto make_number = [](auto& ctx) {
  const auto& range = x3::_attr(ctx);
  Node n;
  n.kind = Kind::number;
  const auto [end, ec] = std::from_chars(range.begin(), range.end(), n.value);
  if (ec != std::errc() || end != range.end()) throw BadNumber{range.begin(), range.end()};
  n.offset = static_cast<std::size_t>(range.begin() - state_of(ctx).begin);
  x3::_val(ctx) = state_of(ctx).arena.add(std::move(n));
};
const auto make_name = [](auto& ctx) {
  Node n;
  const auto& attr = x3::_attr(ctx);
  const auto& range = boost::fusion::at_c<0>(attr);
  n.name.assign(range.begin(), range.end());
  const auto& call_args = boost::fusion::at_c<1>(attr);
  n.kind = call_args ? Kind::call : Kind::name;
  if (call_args) n.args = *call_args;
  n.offset = static_cast<std::size_t>(range.begin() - state_of(ctx).begin);
  x3::_val(ctx) = state_of(ctx).arena.add(std::move(n));
};
const auto pass_through = [](auto& ctx) { x3::_val(ctx) = x3::_attr(ctx); };
const auto make_neg = [](auto& ctx) {
  Node n;
  n.kind = Kind::neg;
  n.args = {x3::_attr(ctx)};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = state_of(ctx).arena.add(std::move(n));
};
const auto make_binary = [](auto& ctx) {
  Node n;
  n.kind = Kind::binary;
  n.op = boost::fusion::at_c<0>(x3::_attr(ctx));
  n.args = {x3::_val(ctx), boost::fusion::at_c<1>(x3::_attr(ctx))};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = state_of(ctx).arena.add(std::move(n));
};
const auto make_power = [](auto& ctx) {
  Node n;
  n.kind = Kind::binary;
  n.op = '^';
  n.args = {x3::_val(ctx), x3::_attr(ctx)};
  n.offset = offset_of(ctx);
  x3::_val(ctx) = state_of(ctx).arena.add(std::move(n));
};

// After a comma, an argument is expected ("max(x, )" is an error there, not at the comma).
const auto arglist_def = expr >> *(',' > expr);
const auto args_def = '(' > arglist > ')';
const auto primary_def = number[make_number] | (ident >> -args)[make_name] |
                         ('(' > expr > ')')[pass_through];
// x^y binds tighter than unary minus (-x^2 = -(x^2)) and is right-associative; its exponent may
// carry a sign (x^-2).
const auto power_def = primary[pass_through] >> -('^' > unary)[make_power];
const auto unary_def =
    nesting[('-' > unary)[make_neg] | ('+' > unary)[pass_through] | power[pass_through]];
const auto term_def = unary[pass_through] >> *((x3::char_("*/") > unary)[make_binary]);
const auto expr_def = term[pass_through] >> *((x3::char_("+-") > term)[make_binary]);
BOOST_SPIRIT_DEFINE(expr, term, unary, power, primary, ident, number, arglist, args)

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
  const std::size_t close = std::max<std::size_t>(1, name.size() / 2);
  for (const auto& v : valid) {
    // The distance is at least the difference in length: skip what cannot be close enough (a
    // name of a megabyte against thousands of names would cost minutes).
    if ((v.size() > name.size() ? v.size() - name.size() : name.size() - v.size()) > close) continue;
    const std::size_t d = edit_distance(name, v);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  // Close enough to be a typo, and not a one-letter name for another (q for x).
  return bd <= close && bd < name.size() ? best : std::string();
}
/// "a, b, c"; after 20 names, the number of the others.
std::string join(const std::vector<std::string>& v) {
  constexpr std::size_t shown = 20;
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < shown; ++i) s += (i == 0 ? "" : ", ") + v[i];
  if (v.size() > shown) s += fmt::format(", ... ({} more)", v.size() - shown);
  return s;
}

/// The code point of the UTF-8 sequence that starts at p (p < last) and its length in bytes; none
/// for a byte that starts no well-formed sequence (overlong forms, surrogates and values above
/// U+10FFFF are not UTF-8 either).
std::optional<std::pair<char32_t, int>> utf8_at(const char* p, const char* last) {
  const auto c = static_cast<unsigned char>(*p);
  if (c < 0x80) return std::pair<char32_t, int>{c, 1};
  const int len = c >= 0xF8 ? 0 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
  if (len == 0 || last - p < len) return std::nullopt;
  char32_t cp = c & (0x7Fu >> len);
  for (int i = 1; i < len; ++i) {
    const auto b = static_cast<unsigned char>(p[i]);
    if ((b & 0xC0) != 0x80) return std::nullopt;
    cp = (cp << 6) | (b & 0x3Fu);
  }
  static constexpr char32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < smallest[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return std::nullopt;
  return std::pair<char32_t, int>{cp, len};
}

/// Characters beyond ASCII that a message escapes and a unit may not hold: the C1 controls, the
/// line and paragraph separators (Python's str.splitlines breaks at them), the byte-order mark
/// (invisible).
bool unprintable(char32_t cp) { return (cp >= 0x80 && cp <= 0x9F) || cp == 0x2028 || cp == 0x2029 || cp == 0xFEFF; }

/// Text as a message quotes it: one_line's escapes, and the unprintable characters as \uXXXX.
std::string printable(std::string_view text) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (static_cast<unsigned char>(text[i]) < 0x80) continue;
    const auto u = utf8_at(text.data() + i, text.data() + text.size());
    if (!u || !unprintable(u->first)) continue;
    out += one_line(text.substr(from, i - from)) + fmt::format("\\u{:04x}", static_cast<std::uint32_t>(u->first));
    from = i + static_cast<std::size_t>(u->second);
    i = from - 1;
  }
  return out + one_line(text.substr(from));
}

/// Text of the file as a message quotes it (an expression, a key, a unit): printable, and a long
/// one cut after 60 bytes (at a character boundary) with the number of bytes left out, so that a
/// message about a megabyte-long sum stays readable.
std::string excerpt(std::string_view text) {
  constexpr std::size_t keep = 60;
  if (text.size() <= keep + 20) return printable(text);
  std::size_t cut = keep;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return fmt::format("{}... ({} more bytes)", printable(text.substr(0, cut)), text.size() - cut);
}

/// The character at p (p < last) as a message shows it: 'c' for printable ASCII, its escape for
/// a control character, the whole UTF-8 sequence and its code point for any other ('µ' (U+00B5)),
/// the code point alone for an unprintable one, a byte that starts no UTF-8 sequence as such.
/// Messages stay valid UTF-8 (pybind11 cannot pass anything else to Python).
std::string describe_char(const char* p, const char* last) {
  const auto u = utf8_at(p, last);
  if (!u) return fmt::format("the byte \\x{:02x} (not UTF-8)", static_cast<unsigned char>(*p));
  const auto [cp, len] = *u;
  if (cp < 0x80) return "'" + one_line(std::string_view(p, 1)) + "'";
  if (cp == 0xFEFF) return "U+FEFF (a byte-order mark, invisible in most editors)";
  if (unprintable(cp))
    return fmt::format("U+{:04X} (a control character or line separator)", static_cast<std::uint32_t>(cp));
  return fmt::format("'{}' (U+{:04X})", std::string_view(p, static_cast<std::size_t>(len)),
                     static_cast<std::uint32_t>(cp));
}

/// A name as expressions write one: a letter or _, then letters, digits and _ (ASCII), so that
/// an expression, `--set NAME=VALUE` and a CSV header (`name [unit]`) can hold it.
bool is_name(std::string_view s) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  return !s.empty() && letter(s[0]) &&
         std::all_of(s.begin(), s.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}
void check_name(const Origin& at, const std::string& what, const std::string& name) {
  if (!is_name(name))
    fail(at, fmt::format("{} name '{}' is not a name (allowed: a letter or _, then letters, digits "
                         "and _)", what, excerpt(name)));
}

/// A unit goes into CSV headers (`x [m/s]`), JSON and plot labels as written: refused if it holds
/// what would break one of them: a comma or a double quote (CSV), a dollar sign (matplotlib takes
/// $...$ for mathematics), a control character, a line separator (one header line) or a
/// byte-order mark (invisible). Any other printable character is allowed (N*s/m, m/s^2, µm, °C).
void check_unit(const Origin& at, const std::string& what, const std::string& unit) {
  const char* last = unit.data() + unit.size();
  for (const char* p = unit.data(); p != last;) {
    const auto u = utf8_at(p, last);
    const char32_t cp = u ? u->first : 0;
    if (!u || cp < 0x20 || cp == 0x7F || cp == ',' || cp == '"' || cp == '$' || unprintable(cp))
      fail(at, fmt::format("{} unit \"{}\" holds {} (allowed in a unit: printable characters but , "
                           "\" and $, e.g. \"N*s/m\")", what, excerpt(unit), describe_char(p, last)));
    p += u->second;
  }
}

// ---- one parsed expression -------------------------------------------------------------------

struct Expression {
  std::string text;
  Origin origin;  ///< of the first character of text
  int root = -1;
  Origin at_offset(std::size_t offset) const { return shifted(origin, text, offset); }
};

/// Of a number out of the range of a double: too large (1e400), else too small (1e-400), by the
/// decimal exponent of its first nonzero digit (the results differ by hundreds of decades).
bool too_large(std::string_view t) {
  long int_digits = 0, frac_zeros = 0;
  bool point = false, seen = false;
  std::size_t i = 0;
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      point = true;
    } else if (!point) {
      if (seen || t[i] != '0') {
        seen = true;
        ++int_digits;
      }
    } else if (!seen) {
      if (t[i] == '0')
        ++frac_zeros;
      else
        seen = true;
    }
  }
  long exponent = 0;
  if (i < t.size()) {
    ++i;
    const bool negative = i < t.size() && t[i] == '-';
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    for (; i < t.size(); ++i) exponent = std::min(exponent * 10 + (t[i] - '0'), 1'000'000L);
    if (negative) exponent = -exponent;
  }
  return (int_digits > 0 ? int_digits - 1 : -(frac_zeros + 1)) + exponent > 0;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

void parse_expression(Expression& e, Arena& arena) {
  const char* first = e.text.data();
  const char* it = first;
  const char* last = first + e.text.size();
  ParseState state{arena, first};
  int root = -1;
  bool ok = false;
  try {
    ok = x3::phrase_parse(it, last, x3::with<arena_tag>(std::ref(state))[expr], space_c, root);
  } catch (const x3::expectation_failure<const char*>& f) {
    // Where the skipper stopped: the character that is not what was expected.
    const char* at = f.where();
    while (at != last && is_space(*at)) ++at;
    const std::size_t off = static_cast<std::size_t>(at - first);
    const std::string got = at == last ? "the end of the expression" : describe_char(at, last);
    fail(e.at_offset(off), fmt::format("syntax error in \"{}\": expected {}, found {}", excerpt(e.text),
                                       f.which(), got));
  } catch (const BadNumber& b) {
    const std::string_view t(b.first, static_cast<std::size_t>(b.last - b.first));
    const Origin at = e.at_offset(static_cast<std::size_t>(b.first - first));
    if (too_large(t))
      fail(at, fmt::format("the number {} in \"{}\" is out of the range of a double (allowed: a "
                           "magnitude of at most {})", excerpt(t), excerpt(e.text),
                           std::numeric_limits<double>::max()));
    fail(at, fmt::format("the number {} in \"{}\" underflows to 0 (allowed: 0, or a magnitude of at "
                         "least {})", excerpt(t), excerpt(e.text), std::numeric_limits<double>::denorm_min()));
  } catch (const TooDeep& d) {
    const char* at = d.where;
    while (at != last && is_space(*at)) ++at;
    fail(e.at_offset(static_cast<std::size_t>(at - first)),
         fmt::format("\"{}\" nests more than {} levels deep here (allowed: at most {} levels of "
                     "parentheses, function calls, unary signs and powers)", excerpt(e.text),
                     max_nesting, max_nesting));
  }
  while (it != last && is_space(*it)) ++it;
  if (!ok || it != last) {
    const std::size_t off = static_cast<std::size_t>(it - first);
    if (it == last)
      fail(e.at_offset(off), fmt::format("syntax error in \"{}\": expected an expression", excerpt(e.text)));
    fail(e.at_offset(off), fmt::format("syntax error in \"{}\": unexpected {} (allowed: numbers, "
                                       "names, + - * / ^, parentheses, function calls)",
                                       excerpt(e.text), describe_char(it, last)));
  }
  e.root = root;
}

// ---- the model file as read ------------------------------------------------------------------

enum class SymbolKind { parameter, state, definition, constant, force, slip };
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
  bool uses_force = false;  ///< depends on a contact's friction force (set by the check)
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

/// A set-valued contact, [model.contacts.NAME] (model/contacts.hpp): its relative velocity
/// (affine in the state), its static bound (parameters only), its kinetic force for the slip
/// direction s = +-1, and the name its friction force has in the equations.
struct Contact {
  std::string name;
  Origin key;
  Expression relative_velocity, static_bound, kinetic_force;
  std::string force;
  Origin force_at;
  std::optional<Expression> scale;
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
  std::vector<Contact> contacts;
  std::optional<Origin> contacts_at;  ///< where [model.contacts] is written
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
                                             "exact_equilibrium", "contacts"};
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

// ---- checks: names, definitions, which expressions depend on the state ---------------------

struct Checker {
  FileContents& fc;
  /// The expression being checked may use the contacts' friction forces (the equations and the
  /// definitions) / the slip direction s (a kinetic force); saw_force: it did use a force.
  bool allow_force = false, allow_slip = false;
  mutable bool saw_force = false;
  std::vector<std::string> valid_names() const {
    std::vector<std::string> v;
    for (const auto& [n, s] : fc.symbols) v.push_back(n);
    v.push_back("pi");
    return v;
  }
  const Node& node(int i) const { return fc.arena.nodes[static_cast<std::size_t>(i)]; }
  /// Resolve and check the tree of e below `root`. `def` >= 0: inside definition def (may use
  /// earlier ones). Returns whether it depends on the state. The nodes are visited in the order
  /// of the text (an explicit stack: a tree may be as deep as a flat sum is long), so the first
  /// mistake written is the one reported.
  bool check(const Expression& e, int root, int def, bool params_only, const std::string& where) {
    bool dep = false;
    std::vector<int> todo = {root};
    while (!todo.empty()) {
      const Node& n = node(todo.back());
      todo.pop_back();
      todo.insert(todo.end(), n.args.rbegin(), n.args.rend());
      if (n.kind == Kind::call) check_call(e, n, where);
      if (n.kind == Kind::name) dep = check_name(e, n, def, params_only, where) || dep;
    }
    return dep;
  }
  void check_call(const Expression& e, const Node& n, const std::string& where) const {
    const auto f = functions().find(n.name);
    if (f == functions().end()) {
      std::vector<std::string> names;
      for (const auto& [k, a] : functions()) names.push_back(k);
      const std::string near = nearest(n.name, names);
      fail(e.at_offset(n.offset), fmt::format("unknown function '{}' in {}{} (functions: {})", n.name,
                                              where, near.empty() ? "" : "; did you mean '" + near + "'?",
                                              join(names)));
    }
    if (static_cast<int>(n.args.size()) != f->second)
      fail(e.at_offset(n.offset), fmt::format("{} takes {} argument{}, not {}", n.name, f->second,
                                              f->second == 1 ? "" : "s", n.args.size()));
  }
  /// Whether the name depends on the state.
  bool check_name(const Expression& e, const Node& n, int def, bool params_only,
                  const std::string& where) const {
    if (n.name == "pi") return false;
    const auto s = fc.symbols.find(n.name);
    if (s == fc.symbols.end()) {
      const std::vector<std::string> valid = valid_names();
      const std::string near = nearest(n.name, valid);
      fail(e.at_offset(n.offset),
           fmt::format("unknown name '{}' in {}{}", n.name, where,
                       near.empty() ? " (names: " + join(valid) + ")" : "; did you mean '" + near + "'?"));
    }
    const Symbol& sym = s->second;
    if (sym.kind == SymbolKind::state) {
      if (params_only)
        fail(e.at_offset(n.offset), fmt::format("{} may use parameters only, not the state '{}'",
                                                where, n.name));
      return true;
    }
    if (sym.kind == SymbolKind::force) {
      if (!allow_force)
        fail(e.at_offset(n.offset),
             fmt::format("{} may not use the friction force '{}' (only [model.equations] and "
                         "[model.definitions] may: the force is the contact's mode's)", where, n.name));
      saw_force = true;
      return true;
    }
    if (sym.kind == SymbolKind::slip) {
      if (!allow_slip)
        fail(e.at_offset(n.offset), fmt::format("{} may not use 's', the slip direction (only a "
                                                "contact's kinetic_force may)", where));
      return false;
    }
    if (sym.kind != SymbolKind::definition) return false;  // a parameter
    const Definition& d = fc.defs[static_cast<std::size_t>(sym.index)];
    if (d.uses_force && !allow_force)
      fail(e.at_offset(n.offset), fmt::format("{} may not use '{}', which depends on a friction "
                                              "force", where, n.name));
    if (d.uses_force) saw_force = true;
    if (def >= 0 && sym.index == def)
      fail(e.at_offset(n.offset), fmt::format("definition '{}' uses itself", n.name));
    if (def >= 0 && sym.index > def) {
      // A cycle if the later one uses this one (directly or through others), else an order error.
      const std::vector<int> path = chain(sym.index, def);
      if (!path.empty()) {
        std::vector<std::string> names = {fc.defs[static_cast<std::size_t>(def)].name};
        for (const int p : path) names.push_back(fc.defs[static_cast<std::size_t>(p)].name);
        fail(e.at_offset(n.offset), "cycle of definitions: " + chain_text(names));
      }
      fail(e.at_offset(n.offset),
           fmt::format("definition '{}' is used before it is defined (line {}); a definition may "
                       "use only the ones above it", n.name, d.key.line));
    }
    if (params_only && d.uses_state)
      fail(e.at_offset(n.offset), fmt::format("{} may use parameters only, and '{}' depends on the "
                                              "state", where, n.name));
    return d.uses_state;
  }
  /// A shortest chain of definitions from `from` to `target`, each using the next (breadth first
  /// over the definitions, with explicit queues: a chain may be as long as the file); empty if
  /// `from` does not reach `target`.
  std::vector<int> chain(int from, int target) const {
    std::vector<int> parent(fc.defs.size(), -2);  // -2: not reached; -1: the start
    std::deque<int> queue = {from};
    parent[static_cast<std::size_t>(from)] = -1;
    while (!queue.empty()) {
      const int d = queue.front();
      queue.pop_front();
      if (d == target) {
        std::vector<int> path;
        for (int p = d; p != -1; p = parent[static_cast<std::size_t>(p)]) path.push_back(p);
        std::reverse(path.begin(), path.end());
        return path;
      }
      std::vector<int> todo = {fc.defs[static_cast<std::size_t>(d)].expr.root};
      while (!todo.empty()) {
        const Node& n = node(todo.back());
        todo.pop_back();
        todo.insert(todo.end(), n.args.begin(), n.args.end());
        if (n.kind != Kind::name) continue;
        const auto s = fc.symbols.find(n.name);
        if (s == fc.symbols.end() || s->second.kind != SymbolKind::definition) continue;
        int& seen = parent[static_cast<std::size_t>(s->second.index)];
        if (seen != -2) continue;
        seen = d;
        queue.push_back(s->second.index);
      }
    }
    return {};
  }
  /// "u -> v -> u"; a long cycle with its middle left out.
  static std::string chain_text(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names.size() > 12 && i == 6) {
        s += fmt::format(" -> ... ({} more) ...", names.size() - 12);
        i = names.size() - 6;
      }
      s += (i == 0 ? "" : " -> ") + names[i];
    }
    return s;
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
  /// The contacts' friction forces: inputs (the slots after the states: field_forces), or
  /// pointwise, each the contact's kinetic force at s = sgn(v_r), compiled where first used (the
  /// field and everything checked with it). The slip direction's slot while a kinetic force is
  /// compiled.
  enum class Forces { none, inputs, pointwise };
  Forces forces = Forces::pointwise;
  std::map<int, std::int32_t> force_slot;
  std::int32_t slip_slot = std::numeric_limits<std::int32_t>::min();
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
  /// The slot of the tree of e below `root`. Operands are compiled before their operation and
  /// left before right, and a definition where it is first used (then its slot is reused), as a
  /// recursive descent would; the walk keeps its own stack (a tree may be as deep as a flat sum is
  /// long, a definition may use one that uses another, ..., down a chain as long as the file).
  std::int32_t compile(const Expression& e, int root) {
    struct Step {
      const Expression* e;
      int node;
      int def = -1;          ///< >= 0: the value on top of `values` is this definition's
      bool operands = false; ///< the operands' slots are on `values`: emit the operation
    };
    std::vector<Step> todo = {{&e, root}};
    std::vector<std::int32_t> values;
    auto pop = [&values] {
      const std::int32_t v = values.back();
      values.pop_back();
      return v;
    };
    while (!todo.empty()) {
      const Step step = todo.back();
      todo.pop_back();
      if (step.def >= 0) {
        def_slot.emplace(step.def, values.back());
        continue;
      }
      const Node& n = fc.arena.nodes[static_cast<std::size_t>(step.node)];
      if (!n.args.empty() && !step.operands) {
        todo.push_back({step.e, step.node, -1, true});
        for (auto a = n.args.rbegin(); a != n.args.rend(); ++a) todo.push_back({step.e, *a});
        continue;
      }
      switch (n.kind) {
        case Kind::number: values.push_back(constant(n.value)); break;
        case Kind::neg: values.push_back(emit(FileOp::neg, pop())); break;
        case Kind::binary: {
          const std::int32_t b = pop(), a = pop();
          const FileOp op = n.op == '+' ? FileOp::add : n.op == '-' ? FileOp::sub : n.op == '*' ? FileOp::mul
                          : n.op == '/' ? FileOp::div : FileOp::pow;
          values.push_back(emit(op, a, b));
          break;
        }
        case Kind::call: {
          static const std::map<std::string, FileOp> ops = {
              {"abs", FileOp::abs},   {"sign", FileOp::sign}, {"exp", FileOp::exp},
              {"log", FileOp::log},   {"sqrt", FileOp::sqrt}, {"pow", FileOp::pow},
              {"sin", FileOp::sin},   {"cos", FileOp::cos},   {"tan", FileOp::tan},
              {"tanh", FileOp::tanh}, {"atan", FileOp::atan}, {"min", FileOp::min},
              {"max", FileOp::max}};
          const FileOp op = ops.at(n.name);
          const std::int32_t b = n.args.size() > 1 ? pop() : none;
          const std::int32_t a = pop();
          if ((op == FileOp::abs || op == FileOp::sign) && kinks && depends(a))
            kinks->push_back({step.e, n.args[0]});
          if ((op == FileOp::min || op == FileOp::max) && kink_pairs && (depends(a) || depends(b)))
            kink_pairs->push_back({step.e, {n.args[0], n.args[1]}});
          values.push_back(emit(op, a, b));
          break;
        }
        case Kind::name: {
          if (n.name == "pi") {
            values.push_back(constant(3.14159265358979323846));
            break;
          }
          const Symbol& s = fc.symbols.at(n.name);
          if (s.kind == SymbolKind::parameter) {
            values.push_back(s.index);
          } else if (s.kind == SymbolKind::state) {
            values.push_back(np() + s.index);
          } else if (s.kind == SymbolKind::force) {
            values.push_back(force(s.index));
          } else if (s.kind == SymbolKind::slip) {
            if (slip_slot == none) throw std::logic_error("the slip direction outside a kinetic force");
            values.push_back(slip_slot);
          } else if (const auto it = def_slot.find(s.index); it != def_slot.end()) {
            values.push_back(it->second);
          } else {
            const Definition& d = fc.defs[static_cast<std::size_t>(s.index)];
            todo.push_back({nullptr, -1, s.index});
            todo.push_back({&d.expr, d.expr.root});
          }
          break;
        }
      }
    }
    return values.back();
  }
  std::int32_t output(std::int32_t s) {
    prog.outputs.push_back(s);
    return s;
  }
  /// Contact c's friction force (see `forces`).
  std::int32_t force(int c) {
    if (forces == Forces::inputs) return inputs() - static_cast<int>(fc.contacts.size()) + c;
    if (forces == Forces::none) throw std::logic_error("a friction force in a program without forces");
    const auto it = force_slot.find(c);
    if (it != force_slot.end()) return it->second;
    const Contact& k = fc.contacts[static_cast<std::size_t>(c)];
    // The kinks of a kinetic force are not switching functions: a mode uses it at fixed s, smooth
    // (its kink at v_r = 0 is the contact's own event).
    auto* saved = kinks;
    auto* saved_pairs = kink_pairs;
    kinks = nullptr;
    kink_pairs = nullptr;
    slip_slot = emit(FileOp::sign, compile(k.relative_velocity, k.relative_velocity.root));
    const std::int32_t slot = compile(k.kinetic_force, k.kinetic_force.root);
    slip_slot = none;
    kinks = saved;
    kink_pairs = saved_pairs;
    force_slot.emplace(c, slot);
    return slot;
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

/// The contacts at the default parameters and the equilibrium guess w: a positive finite static
/// bound, finite kinetic forces in both directions, equations affine in each friction force and a
/// relative velocity affine in the state (the modes form W_SS and grad v_r from them:
/// model/contacts.hpp), each blamed at its own key.
void check_contacts(const FileContents& fc, const FilePrograms& progs, const std::vector<double>& p,
                    const std::vector<double>& w) {
  const std::size_t n = w.size(), nc = fc.contacts.size();
  const std::vector<double> bounds = run(progs.static_bounds, p.data(), nullptr);
  for (std::size_t c = 0; c < nc; ++c) {
    const Contact& k = fc.contacts[c];
    if (!(std::isfinite(bounds[c]) && bounds[c] > 0))
      fail(k.static_bound.origin, fmt::format("the static_bound of contact {} = \"{}\" is {} at the "
                                              "default parameters (allowed: a finite number > 0)",
                                              k.name, excerpt(k.static_bound.text), bounds[c]));
    for (double sgn : {1.0, -1.0}) {
      std::vector<double> in(w);
      in.push_back(sgn);
      const double f = run(progs.kinetic, p.data(), in.data())[c];
      if (!std::isfinite(f))
        fail(k.kinetic_force.origin, fmt::format("the kinetic_force of contact {} is {} at the default "
                                                 "parameters and the equilibrium guess for s = {} (the "
                                                 "value must be finite there)", k.name, f, sgn));
    }
  }
  using D = Dual<double, 1>;
  std::vector<D> slots, out(n);
  // d f / d F_c at F = 0 and at F = the bounds: equal for a field affine in the forces.
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> der[2];
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<D> in(n + nc);
      for (std::size_t i = 0; i < n; ++i) in[i] = D(w[i]);
      for (std::size_t j = 0; j < nc; ++j) in[n + j] = D(pass == 0 ? 0.0 : 1.3 * bounds[j]);
      in[n + c].der[0] = 1.0;
      eval_file_program(progs.field_forces, p.data(), in.data(), out.data(), slots);
      for (const D& o : out) der[pass].push_back(o.der[0]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!(std::abs(der[0][i] - der[1][i]) <= 1e-12 * (std::abs(der[0][i]) + std::abs(der[1][i])) + 1e-300) &&
          !(der[0][i] == der[1][i]))
        fail(fc.contacts[c].force_at,
             fmt::format("the equation of {} is not affine in the friction force '{}' of contact {} "
                         "(its derivative by {} is {} at {} = 0 and {} at {} = {}; allowed: f = f0 + b "
                         "{}, b independent of {})", fc.states[i], fc.contacts[c].force, fc.contacts[c].name,
                         fc.contacts[c].force, der[0][i], fc.contacts[c].force, der[1][i],
                         fc.contacts[c].force, 1.3 * bounds[c], fc.contacts[c].force, fc.contacts[c].force));
  }
  // grad v_r at the guess and at a point away from it: equal for a relative velocity affine in
  // the state.
  const std::vector<double> sc = run(progs.scales, p.data(), nullptr);
  std::vector<D> sw(static_cast<std::size_t>(progs.switching.outputs.size()));
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> der[2];
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<D> in(n);
      for (std::size_t j = 0; j < n; ++j) {
        const double step = std::isfinite(sc[j]) && sc[j] != 0 ? sc[j] : std::max(std::abs(w[j]), 1.0);
        in[j] = D(w[j] + (pass == 0 ? 0.0 : 0.37 * step));
      }
      in[i].der[0] = 1.0;
      eval_file_program(progs.switching, p.data(), in.data(), sw.data(), slots);
      for (std::size_t c = 0; c < nc; ++c) der[pass].push_back(sw[c].der[0]);
    }
    for (std::size_t c = 0; c < nc; ++c)
      if (!(std::abs(der[0][c] - der[1][c]) <= 1e-12 * (std::abs(der[0][c]) + std::abs(der[1][c])) + 1e-300) &&
          !(der[0][c] == der[1][c]))
        fail(fc.contacts[c].relative_velocity.origin,
             fmt::format("the relative_velocity of contact {} is not affine in the state (its "
                         "derivative by {} changes from {} to {}; allowed: a + sum_i b_i {}_i with "
                         "constant a, b)", fc.contacts[c].name, fc.states[i], der[0][c], der[1][c],
                         "state"));
  }
}

Model build(std::string_view text, const std::string& file, FileBackend backend,
            CompileReport* report) {
  FileContents fc = read_file(text, file);
  // Set-valued contacts: their relative velocities are the first switching functions (the
  // contacts); [model.switching] then holds kinks only.
  if (!fc.contacts.empty()) {
    for (const Switch& sw : fc.switches)
      if (sw.kind == SwitchingKind::contact)
        fail(sw.expr.origin, fmt::format("switching {} is a contact, but this file declares its "
                                         "contacts in [model.contacts] (a switching function "
                                         "here needs kind = \"kink\")", sw.name));
    std::vector<Switch> with_contacts;
    for (const Contact& c : fc.contacts)
      with_contacts.push_back({c.name, c.relative_velocity, c.scale, SwitchingKind::contact, c.unit});
    with_contacts.insert(with_contacts.end(), fc.switches.begin(), fc.switches.end());
    fc.switches = std::move(with_contacts);
    if (backend == FileBackend::compiled)
      fail(*fc.contacts_at, "[model.contacts] runs on the interpreter backend only (allowed: "
                            "backend = \"interpreter\"; the compiled backend has no contact modes)");
  }
  // Parse every expression (syntax errors first, in file order).
  auto parse = [&](Expression& e) { parse_expression(e, fc.arena); };
  for (auto& c : fc.contacts) {
    parse(c.relative_velocity);
    parse(c.static_bound);
    parse(c.kinetic_force);
  }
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
  // The friction forces may enter the definitions and the equations only; s, the kinetic forces.
  ck.allow_force = true;
  for (std::size_t i = 0; i < fc.defs.size(); ++i) {
    ck.saw_force = false;
    fc.defs[i].uses_state = ck.check(fc.defs[i].expr, fc.defs[i].expr.root, static_cast<int>(i), false,
                                     "definition " + fc.defs[i].name);
    fc.defs[i].uses_force = ck.saw_force;
  }
  for (std::size_t i = 0; i < fc.states.size(); ++i)
    ck.check(*fc.equations[i], fc.equations[i]->root, -1, false, "the equation of " + fc.states[i]);
  ck.allow_force = false;
  for (const Contact& c : fc.contacts) {
    ck.check(c.static_bound, c.static_bound.root, -1, true, "the static_bound of contact " + c.name);
    ck.allow_slip = true;
    ck.check(c.kinetic_force, c.kinetic_force.root, -1, false, "the kinetic_force of contact " + c.name);
    ck.allow_slip = false;
  }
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
  // Set-valued contacts: the field with the friction forces as inputs, the kinetic forces with s
  // as input, the static bounds.
  const int nc = static_cast<int>(fc.contacts.size());
  if (nc > 0) {
    progs->set_valued = true;
    {
      Compiler c(fc);
      c.prog.num_states = static_cast<int>(fc.states.size()) + nc;
      c.forces = Compiler::Forces::inputs;
      for (auto& e : fc.equations) c.output(c.compile(*e, e->root));
      progs->field_forces = c.finish();
    }
    {
      Compiler c(fc);
      c.prog.num_states = static_cast<int>(fc.states.size()) + 1;
      c.forces = Compiler::Forces::none;
      c.slip_slot = c.inputs() - 1;
      for (const Contact& k : fc.contacts) c.output(c.compile(k.kinetic_force, k.kinetic_force.root));
      progs->kinetic = c.finish();
    }
    {
      Compiler c(fc);
      for (const Contact& k : fc.contacts) c.output(c.compile(k.static_bound, k.static_bound.root));
      progs->static_bounds = c.finish();
    }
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
                                            "parameters", fc.states[i], excerpt(fc.guess[i]->text), w[i]));
  }
  {
    // One program for all of them: a program each would compile again every definition the
    // expression uses (quadratic in a chain of definitions); the values are the same.
    std::vector<std::pair<const Expression*, std::string>> checked;
    for (const auto& d : fc.defs) checked.emplace_back(&d.expr, "definition " + d.name);
    for (std::size_t i = 0; i < fc.states.size(); ++i)
      checked.emplace_back(&*fc.equations[i], "the equation of " + fc.states[i]);
    for (const auto& s : fc.switches) checked.emplace_back(&s.expr, "switching " + s.name);
    Compiler c(fc);
    for (const auto& [e, what] : checked) c.output(c.compile(*e, e->root));
    const std::vector<double> v = run(c.finish(), p.data(), w.data());
    for (std::size_t i = 0; i < checked.size(); ++i)
      if (!std::isfinite(v[i]))
        fail(checked[i].first->origin,
             fmt::format("{} = \"{}\" is {} at the default parameters and the equilibrium guess (the "
                         "value must be finite there)", checked[i].second,
                         excerpt(checked[i].first->text), v[i]));
  }

  if (nc > 0) check_contacts(fc, *progs, p, w);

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

// Largest model file read: the shipped ones are a few kilobytes, a generated model with thousands
// of definitions a few hundred; this bounds what a wrong path can make the loader swallow.
constexpr std::size_t max_model_file_bytes = 16u << 20;

bool names_model_file(std::string_view name) {
  return name.size() > 5 && name.substr(name.size() - 5) == ".toml";
}

Model model_from_string(std::string_view text, std::string_view origin, FileBackend backend,
                        CompileReport* report) {
  return build(text, std::string(origin), backend, report);
}

Model load_model_file(const std::filesystem::path& file, FileBackend backend, CompileReport* report) {
  return build(read_text_file(file, "model file", max_model_file_bytes), file.string(), backend, report);
}

}  // namespace stickslip::models
