// Answer files: compare a result with a stored answer through a tolerance, as SUNDIALS' test runner
// diffs its .out files. Numbers agree when |got - want| <= abs + rel max(|got|, |want|); strings,
// booleans and nulls must be equal; objects must have the same keys (but the ignored ones, at any
// depth) and arrays the same length. Each mismatch is one line naming its JSON pointer, both
// values and the tolerance, so a failure says what moved and by how much.
//
// Used by tests/test_answers.cpp (the cycle branch against AUTO-07p's answer file) and by
// tests/answers/compare_answers.cpp (the CLI's summary.json on the ready configs against
// tests/answers/configs/*.json).
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace stickslip::answers {

struct Tolerance {
  double rel = 1e-9;
  double abs = 0;
};

inline bool numbers_agree(double got, double want, const Tolerance& t) {
  if (std::isnan(got) || std::isnan(want)) return std::isnan(got) && std::isnan(want);
  if (got == want) return true;  // also equal infinities
  return std::abs(got - want) <= t.abs + t.rel * std::max(std::abs(got), std::abs(want));
}

namespace detail {
inline void compare(const nlohmann::json& got, const nlohmann::json& want, const std::string& path,
                    const Tolerance& t, const std::set<std::string>& ignore,
                    std::vector<std::string>& out) {
  if (want.is_number() && got.is_number()) {
    const double g = got.get<double>(), w = want.get<double>();
    if (!numbers_agree(g, w, t))
      out.push_back(fmt::format("{}: got {}, want {} (difference {:.3g}; tolerance {:.3g} + {:.3g} relative)",
                                path, g, w, std::abs(g - w), t.abs, t.rel));
    return;
  }
  if (got.type() != want.type()) {
    out.push_back(fmt::format("{}: got {} ({}), want {} ({})", path, got.dump(), got.type_name(),
                              want.dump(), want.type_name()));
    return;
  }
  if (want.is_object()) {
    for (const auto& [k, v] : want.items()) {
      if (ignore.count(k)) continue;
      if (!got.contains(k)) {
        out.push_back(fmt::format("{}/{}: missing (want {})", path, k, v.dump()));
        continue;
      }
      compare(got.at(k), v, path + "/" + k, t, ignore, out);
    }
    for (const auto& [k, v] : got.items())
      if (!ignore.count(k) && !want.contains(k))
        out.push_back(fmt::format("{}/{}: not in the answer (got {})", path, k, v.dump()));
    return;
  }
  if (want.is_array()) {
    if (got.size() != want.size()) {
      out.push_back(fmt::format("{}: got {} elements, want {}", path, got.size(), want.size()));
      return;
    }
    for (std::size_t i = 0; i < want.size(); ++i)
      compare(got[i], want[i], path + "/" + std::to_string(i), t, ignore, out);
    return;
  }
  if (got != want) out.push_back(fmt::format("{}: got {}, want {}", path, got.dump(), want.dump()));
}
}  // namespace detail

/// Every mismatch of got against want (empty: they agree).
inline std::vector<std::string> compare_json(const nlohmann::json& got, const nlohmann::json& want,
                                             const Tolerance& t,
                                             const std::set<std::string>& ignore = {}) {
  std::vector<std::string> out;
  detail::compare(got, want, "", t, ignore, out);
  return out;
}

/// A whitespace-separated table whose column names are on its first comment line
/// ("# label type sigma2 ..."); other comment lines are skipped. Cells stay text.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("answer table has no column " + name);
    return std::size_t(it - columns.begin());
  }
};

inline Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read answer table " + path);
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<std::string> cells;
    for (std::string c; s >> c;) cells.push_back(c);
    if (cells.empty()) continue;
    if (cells[0] == "#") {
      if (t.columns.empty()) t.columns.assign(cells.begin() + 1, cells.end());
      continue;
    }
    if (cells.size() != t.columns.size())
      throw std::runtime_error(fmt::format("answer table {}: a row of {} cells, {} columns", path,
                                           cells.size(), t.columns.size()));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace stickslip::answers
