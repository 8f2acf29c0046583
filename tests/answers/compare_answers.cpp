// compare_answers GOT.json WANT.json [--rel R] [--abs A] [--ignore KEY,...] [--update]
//
// The CLI's summary.json against a stored answer (tests/answers/compare.hpp): exit 0 when they
// agree, 1 with one line per mismatch when they do not, 2 for bad arguments or unreadable files.
// --update writes GOT over WANT without the ignored keys (after a change of the numbers that is
// understood: say why in the commit). Used by tests/configs.cmake on every ready config and command.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "compare.hpp"

namespace {
// The answer keeps what is compared: the ignored keys (dates, command lines, timings) are dropped.
void drop_keys(nlohmann::json& j, const std::set<std::string>& ignore) {
  if (j.is_object()) {
    for (const auto& k : ignore) j.erase(k);
    for (auto& [k, v] : j.items()) drop_keys(v, ignore);
  } else if (j.is_array()) {
    for (auto& v : j) drop_keys(v, ignore);
  }
}

nlohmann::json read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace stickslip::answers;
  if (argc < 3) {
    std::cerr << "usage: compare_answers GOT.json WANT.json [--rel R] [--abs A] [--ignore K,...] [--update]\n";
    return 2;
  }
  const std::string got_path = argv[1], want_path = argv[2];
  Tolerance t;
  std::set<std::string> ignore;
  bool update = false;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--update") {
      update = true;
    } else if ((a == "--rel" || a == "--abs" || a == "--ignore") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--rel") t.rel = std::stod(v);
      if (a == "--abs") t.abs = std::stod(v);
      if (a == "--ignore") {
        std::size_t start = 0;
        while (start <= v.size()) {
          const std::size_t comma = std::min(v.find(',', start), v.size());
          if (comma > start) ignore.insert(v.substr(start, comma - start));
          start = comma + 1;
        }
      }
    } else {
      std::cerr << "compare_answers: unknown argument " << a << "\n";
      return 2;
    }
  }
  try {
    nlohmann::json got = read(got_path);
    if (update) {
      drop_keys(got, ignore);
      std::ofstream out(want_path);
      out << got.dump(1) << "\n";
      return out ? 0 : 2;
    }
    const nlohmann::json want = read(want_path);
    const std::vector<std::string> diffs = compare_json(got, want, t, ignore);
    for (const auto& d : diffs) std::cout << d << "\n";
    if (!diffs.empty()) {
      std::cout << diffs.size() << " mismatch(es) of " << got_path << " against " << want_path << "\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compare_answers: " << e.what() << "\n";
    return 2;
  }
}
