// The grammar of model-file expressions (Boost.Spirit X3) and parse_expression
// (model_file/expression.hpp). Its own translation unit: X3's templates are most of the reader's
// compile time, and nothing else needs them.
#include <fmt/format.h>

#include <boost/spirit/home/x3.hpp>
#include <charconv>
#include <limits>
#include <string_view>

#include "expression.hpp"

namespace stickslip::models::file_detail {

namespace {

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

}  // namespace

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

}  // namespace stickslip::models::file_detail
