// libFuzzer harness of the model-file reader (models/file_model.hpp, docs/model_files.md): any
// text, read as the model file fuzz.toml (model_from_string, the interpreter backend; no files),
// through toml++, the expression grammar, the checks and the compiler into programs.
//
// What must hold: the reader returns a model or throws InputError, whose message is one line,
// valid UTF-8, starting with "fuzz.toml:LINE:COLUMN: " (every mistake in a file has a place). A
// model it returns has names that are names and units a CSV header can hold (the reader's own
// promises, docs/model_files.md), and its programs run: the field, its Jacobian, the switching
// functions and the scales at the default parameters and the initial state (for up to 16 states,
// so that one input stays milliseconds). Anything else (another exception, a crash, a stack
// overflow, a sanitizer report) is a finding. Built with -fsanitize=fuzzer (fuzz_model), or with
// regression_driver.cpp to replay fuzz/regressions/model and the seeds in the normal test suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "stickslip/model/model_concept.hpp"
#include "stickslip/models/file_model.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& text) {
  std::fprintf(stderr, "fuzz_model: %s: %s\n", what, text.c_str());
  std::abort();
}

// Well-formed UTF-8 (Unicode 15, Table 3-7): no overlong forms, no surrogates, <= U+10FFFF.
bool valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int len = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) return false;
    for (int k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]) & 0xC0) != 0x80) return false;
    if (len > 2) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F) || (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 > 0x8F))
        return false;
    }
    i += static_cast<std::size_t>(len);
  }
  return true;
}

bool is_name(std::string_view s) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (s.empty() || !letter(s[0])) return false;
  for (const char c : s)
    if (!letter(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

bool csv_safe(std::string_view unit) {
  for (const char ch : unit) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F || ch == ',' || ch == '"' || ch == '$') return false;
  }
  return valid_utf8(unit);
}

// "fuzz.toml:LINE:COLUMN: ", LINE and COLUMN positive.
bool has_place(const std::string& m) {
  const std::string prefix = "fuzz.toml:";
  if (m.rfind(prefix, 0) != 0) return false;
  std::size_t i = prefix.size();
  for (int field = 0; field < 2; ++field) {
    const std::size_t from = i;
    while (i < m.size() && m[i] >= '0' && m[i] <= '9') ++i;
    if (i == from || (i - from == 1 && m[from] == '0') || i >= m.size() || m[i] != ':') return false;
    ++i;
  }
  return i < m.size() && m[i] == ' ';
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const stickslip::Model m = stickslip::models::model_from_string(text, "fuzz.toml");
    const stickslip::ModelInfo& info = m.info();
    if (info.states.empty()) finding("a model without states", info.name);
    for (const auto& s : info.states) {
      if (!is_name(s.name)) finding("a state name that is not a name", s.name);
      if (!csv_safe(s.unit)) finding("a state unit that breaks a CSV header", s.unit);
    }
    for (const auto& p : m.parameter_set().infos()) {
      if (!is_name(p.name)) finding("a parameter name that is not a name", p.name);
      if (!csv_safe(p.unit)) finding("a parameter unit that breaks a CSV header", p.unit);
    }
    for (const auto& s : info.switching)
      if (!csv_safe(s.unit)) finding("a switching unit that breaks a CSV header", s.unit);
    if (info.states.size() <= 16) {
      const stickslip::Parameters p = m.defaults();
      const Eigen::VectorXd w = m.impl().initial_state(p);
      const auto n = static_cast<Eigen::Index>(info.states.size());
      if (w.size() != n || m.impl().rhs(p, w).size() != n || m.impl().jacobian(p, w).rows() != n ||
          m.impl().scales(p).size() != n ||
          m.impl().switching(p, w).size() != static_cast<Eigen::Index>(info.switching.size()))
        finding("a program of the wrong size", info.name);
    }
  } catch (const stickslip::InputError& e) {
    const std::string msg = e.what();
    if (!has_place(msg)) finding("a message without fuzz.toml:LINE:COLUMN", msg);
    if (msg.find_first_of("\n\r") != std::string::npos) finding("a message of several lines", msg);
    if (!valid_utf8(msg)) finding("a message that is not UTF-8", msg);
  }
  return 0;
}
