#include "stickslip/requests/field.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace stickslip {

std::string FieldInfo::flag() const {
  if (cli.empty()) {
    std::string s = "--" + name;
    std::replace(s.begin(), s.end(), '_', '-');
    return s;
  }
  // "--name,!--no-name", "--no-error-estimate{false}": the first name, without a value.
  std::string s = cli.substr(0, cli.find(','));
  return s.substr(0, s.find('{'));
}

std::string FieldInfo::keyword() const { return python.empty() ? name : python; }

namespace {

const FieldInfo* find(const std::vector<FieldInfo>& fields, const std::string& name) {
  for (const FieldInfo& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

// `name` as an option (--max-rows, max_rows) or, bare, as a word (rel-tol, rel_tol).
std::string spell_name(const std::vector<FieldInfo>& fields, const std::string& name, Spelling how,
                       bool bare) {
  const FieldInfo* f = find(fields, name);
  if (f == nullptr) return name;
  if (how == Spelling::python) return f->keyword();
  const std::string flag = f->flag();
  return bare ? flag.substr(2) : flag;
}

std::string spell_subject(const std::vector<FieldInfo>& fields, const Subject& s, Spelling how) {
  const FieldInfo* f = find(fields, s.field);
  // A pair given as two options: "--seed-x 500 --seed-y 0.00175" / "seed=(500, 0.00175)".
  if (f != nullptr && !f->cli_second.empty()) {
    const auto tab = s.value.find('\t');
    const std::string a = s.value.substr(0, tab);
    const std::string b = tab == std::string::npos ? "" : s.value.substr(tab + 1);
    if (how == Spelling::cli) return fmt::format("{} {} {} {}", f->flag(), a, f->cli_second, b);
    return fmt::format("{}=({}, {})", f->keyword(), a, b);
  }
  const std::string name = spell_name(fields, s.field, how, false);
  if (s.value.empty()) return name;
  return name + (how == Spelling::cli ? " " : "=") + s.value;
}

std::string spell(const std::vector<FieldInfo>& fields, const std::vector<Subject>& subjects,
                  const std::string& text, Spelling how) {
  std::string out;
  for (const Subject& s : subjects)
    out += (out.empty() ? "" : how == Spelling::cli ? " " : ", ") + spell_subject(fields, s, how);
  std::string detail;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t close = text[i] == '`' ? text.find('`', i + 1) : std::string::npos;
    if (close == std::string::npos) {
      detail += text[i];
      continue;
    }
    std::string name = text.substr(i + 1, close - i - 1);
    const bool bare = !name.empty() && name[0] == '=';
    if (bare) name.erase(0, 1);
    detail += spell_name(fields, name, how, bare);
    i = close;
  }
  if (out.empty()) return detail;
  if (detail.empty()) return out;
  return out + (detail[0] == ':' || detail[0] == ',' ? "" : " ") + detail;
}

}  // namespace

RequestError::RequestError(std::vector<FieldInfo> fields, std::vector<Subject> subjects,
                           std::string detail)
    : InputError(spell(fields, subjects, detail, Spelling::cli)), fields_(std::move(fields)),
      subjects_(std::move(subjects)), detail_(std::move(detail)) {}

std::string RequestError::spelled(Spelling how) const {
  return spell(fields_, subjects_, detail_, how);
}

std::string spell_names(const std::vector<FieldInfo>& fields, const std::string& text, Spelling how) {
  return spell(fields, {}, text, how);
}

std::string value_text(double v) { return fmt::format("{}", v); }

}  // namespace stickslip
