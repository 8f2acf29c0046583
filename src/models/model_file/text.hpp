// Positions and messages of model files: where a piece of text lies in the file (FILE:LINE:COL),
// the one-line InputError that blames it, and the quoting of file text in messages (printable,
// valid UTF-8, long text cut). Also the rules for names and units. Internal to the model-file
// reader (src/models/model_file.cpp and the files of this folder).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>
#include <vector>

namespace stickslip::models::file_detail {

/// Where an expression's text lies in the file: the line and column of its first character.
struct Origin {
  std::string file;
  std::size_t line = 0, column = 0;
};

std::string at(const Origin& o);
/// The position of byte `offset` of a string whose first character is at `o`.
Origin shifted(const Origin& o, std::string_view text, std::size_t offset);
Origin origin_of(const std::string& file, const toml::node& node);
Origin origin_of_key(const std::string& file, const toml::key& key);
[[noreturn]] void fail(const Origin& o, const std::string& what);
std::size_t edit_distance(std::string_view a, std::string_view b);
std::string nearest(std::string_view name, const std::vector<std::string>& valid);
/// "a, b, c"; after 20 names, the number of the others.
std::string join(const std::vector<std::string>& v);
/// The code point of the UTF-8 sequence that starts at p (p < last) and its length in bytes; none
/// for a byte that starts no well-formed sequence (overlong forms, surrogates and values above
/// U+10FFFF are not UTF-8 either).
std::optional<std::pair<char32_t, int>> utf8_at(const char* p, const char* last);
/// Characters beyond ASCII that a message escapes and a unit may not hold: the C1 controls, the
/// line and paragraph separators (Python's str.splitlines breaks at them), the byte-order mark
/// (invisible).
bool unprintable(char32_t cp);
/// Text as a message quotes it: one_line's escapes, and the unprintable characters as \uXXXX.
std::string printable(std::string_view text);
/// Text of the file as a message quotes it (an expression, a key, a unit): printable, and a long
/// one cut after 60 bytes (at a character boundary) with the number of bytes left out, so that a
/// message about a megabyte-long sum stays readable.
std::string excerpt(std::string_view text);
/// The character at p (p < last) as a message shows it: 'c' for printable ASCII, its escape for
/// a control character, the whole UTF-8 sequence and its code point for any other ('µ' (U+00B5)),
/// the code point alone for an unprintable one, a byte that starts no UTF-8 sequence as such.
/// Messages stay valid UTF-8 (pybind11 cannot pass anything else to Python).
std::string describe_char(const char* p, const char* last);
/// A name as expressions write one: a letter or _, then letters, digits and _ (ASCII), so that
/// an expression, `--set NAME=VALUE` and a CSV header (`name [unit]`) can hold it.
bool is_name(std::string_view s);
void check_name(const Origin& at, const std::string& what, const std::string& name);
/// A unit goes into CSV headers (`x [m/s]`), JSON and plot labels as written: refused if it holds
/// what would break one of them: a comma or a double quote (CSV), a dollar sign (matplotlib takes
/// $...$ for mathematics), a control character, a line separator (one header line) or a
/// byte-order mark (invisible). Any other printable character is allowed (N*s/m, m/s^2, µm, °C).
void check_unit(const Origin& at, const std::string& what, const std::string& unit);
}  // namespace stickslip::models::file_detail
