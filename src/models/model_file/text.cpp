// Positions and messages of model files (model_file/text.hpp).
#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "stickslip/core/error.hpp"
#include "stickslip/core/input_text.hpp"

namespace stickslip::models::file_detail {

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
  // fmt, not "'" + ... + "'": GCC 12 warns of a memcpy overlap there (-Wrestrict, a false
  // positive of its string concatenation, GCC bug 105329).
  if (cp < 0x80) return fmt::format("'{}'", one_line(std::string_view(p, 1)));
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
}  // namespace stickslip::models::file_detail
