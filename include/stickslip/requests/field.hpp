// The field table of a request: what a command takes, written once for every front end.
//
// A request (requests/<command>.hpp) is a plain struct of options with their defaults, a table of
// its fields (this header), validate() and run(). The table says for each field its name, meaning,
// unit and allowed values; the CLI turns it into options (apps/stickslip/request_options.hpp), the
// Python bindings into keyword arguments and a docstring (python/src/request_binding.hpp). The
// requests live in their own folder, not beside each algorithm, so that no algorithm depends on
// how a front end spells its options and the front ends find every request in one place.
//
// validate() reports bad input as a RequestError that carries the fields it is about; each front
// end spells them (spell()): the CLI as its flags ("--rtol 1 is out of range (allowed: 1e-14 <=
// rtol <= 1e-2)"), Python as its keyword arguments ("rtol=1 is out of range (allowed: 1e-14 <=
// rtol <= 1e-2)"). what() is the CLI's spelling, for C++ callers.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "stickslip/core/error.hpp"

namespace stickslip {

/// Which front ends offer a field (a CLI file path may be a Python array, e.g. basin's initial
/// states).
enum class FrontEnds { both, cli, python };

/// One field of a request, without its type (the typed RequestField below adds the member).
struct FieldInfo {
  std::string name{};       ///< snake_case; the key of the config file's command table
  std::string meaning{};    ///< the --help text and the docstring line
  std::string unit{};       ///< SI unit, "" for none
  std::string allowed{};    ///< allowed values in words ("" for counts: from min, max)
  /// @var FieldInfo::min
  /// Counts: the smallest integer allowed on the command line (see max).
  long long min = 0, max = 0;  ///< counts: the integers allowed on the command line
  std::string cli{};        ///< CLI11 name; "" = "--" + name with '-' for '_'
  std::string cli_second{}; ///< a pair of numbers given as two options: the second's name
  std::string meaning_second{};  ///< ... and its --help text
  std::string python{};     ///< Python keyword; "" = name
  FrontEnds fronts = FrontEnds::both;  ///< the front ends that offer it
  bool keyword_only = false;  ///< Python: after `*`
  bool required = false;      ///< Python: no default (the CLI checks it itself, require_given)

  std::string flag() const;     ///< the CLI's long name, "--t-end" (the first of cli's names)
  std::string keyword() const;  ///< the Python keyword, "t_end"
  bool on_cli() const { return fronts != FrontEnds::python; }  ///< the CLI offers it
  bool on_python() const { return fronts != FrontEnds::cli; }  ///< Python offers it
};

/// A field and the request member it fills. The member's type says how a front end reads it:
/// double a number, optional<double> a number or nothing, integers a count in [min, max], string
/// a text, optional<string> a text or nothing, bool a flag, vector<string> repeatable texts, a pair
/// of doubles a range "A:B" (or two options when cli_second is set), vectors of states an array
/// (Python only, through a converter of the binding).
template <class R>
struct RequestField {
  /// A pointer to the request's member, of one of the types the front ends read.
  using Member =
      std::variant<double R::*, std::optional<double> R::*, std::size_t R::*, int R::*,
                   long long R::*, std::string R::*, std::optional<std::string> R::*, bool R::*,
                   std::vector<std::string> R::*, std::pair<double, double> R::*,
                   std::vector<Eigen::VectorXd> R::*>;
  Member member;   ///< the member it fills
  FieldInfo info;  ///< its name, meaning, unit, allowed values and front ends
};

/// Every field of request R, in the order of the CLI's --help and of the Python function's
/// arguments.
template <class R>
using FieldTable = std::vector<RequestField<R>>;

/// The untyped view of a table (for the front ends' checks and Python's exported table).
template <class R>
std::vector<FieldInfo> field_infos() {
  std::vector<FieldInfo> out;
  for (const RequestField<R>& f : R::fields()) out.push_back(f.info);
  return out;
}

/// What a message is about: a field and its value as text ("" for none).
struct Subject {
  std::string field;  ///< the field's table name
  std::string value;  ///< its value as text ("" for none)
};

/// How a front end names fields in messages.
enum class Spelling { cli, python };

/// Bad input in a request. The detail may name fields by their table names in backquotes:
/// `max_rows` is spelled as the front end's option (--max-rows, max_rows), `=rel_tol` as the
/// bare name (rel-tol, rel_tol).
class RequestError : public InputError {
 public:
  /// The error about `subjects` (fields of the table `fields`), with the detail in table names;
  /// what() spells it for the CLI.
  RequestError(std::vector<FieldInfo> fields, std::vector<Subject> subjects, std::string detail);
  const std::vector<Subject>& subjects() const { return subjects_; }  ///< what it is about
  /// The message with the fields spelled for a front end.
  std::string spelled(Spelling how) const;

 private:
  std::vector<FieldInfo> fields_;
  std::vector<Subject> subjects_;
  std::string detail_;
};

/// Throw a RequestError about fields of R.
template <class R>
[[noreturn]] void fail(std::vector<Subject> subjects, std::string detail) {
  throw RequestError(field_infos<R>(), std::move(subjects), std::move(detail));
}

/// f(), with an InputError whose message starts with a field's CLI flag ("--x-range for sigma2:
/// ...", from a check of the library that names the option) made a RequestError about that field.
template <class R, class F>
decltype(auto) as_fields(F&& f) {
  try {
    return f();
  } catch (const RequestError&) {
    throw;
  } catch (const InputError& e) {
    const std::string text = e.what();
    for (const FieldInfo& info : field_infos<R>()) {
      const std::string flag = info.flag();
      if (!info.on_cli() || text.rfind(flag, 0) != 0 || text.size() == flag.size()) continue;
      const char next = text[flag.size()];
      if (next != ' ' && next != ':') continue;
      fail<R>({{info.name, ""}}, text.substr(next == ' ' ? flag.size() + 1 : flag.size()));
    }
    throw;
  }
}

/// `text` with the fields it names in backquotes spelled for a front end, as a RequestError's
/// detail is: a meaning may name other fields ("with `from`, `to`": the CLI's --help says "with
/// --from, --to", Python's docstring "with start, stop").
std::string spell_names(const std::vector<FieldInfo>& fields, const std::string& text, Spelling how);

/// The untyped view of a table with its meanings spelled for a front end (spell_names).
template <class R>
std::vector<FieldInfo> field_infos(Spelling how) {
  std::vector<FieldInfo> out = field_infos<R>();
  for (FieldInfo& f : out) {
    f.meaning = spell_names(field_infos<R>(), f.meaning, how);
    f.meaning_second = spell_names(field_infos<R>(), f.meaning_second, how);
  }
  return out;
}

/// A number as the messages show it (shortest round trip, as fmt's "{}").
std::string value_text(double v);

}  // namespace stickslip
