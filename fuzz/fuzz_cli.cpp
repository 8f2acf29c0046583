// libFuzzer harness of the command-line parsing of every command. The input
// is a command line, one argument per line ("hopf\n--n\n-1"), optionally followed by a line "%%"
// and the text of a config file, written to fuzz.toml beside it (so "--config\nfuzz.toml" reads
// fuzzed command tables too). The command line runs through the tool's own
// run() (apps/stickslip/commands.hpp) with the commands registered as in the real binary, in
// parse-only mode: every option callback, the config file and its command table, --set and each
// command's own checks run, and the command stops at start_computation(), before any numerical
// work. So an input costs microseconds, never a computation.
//
// What must hold: exit status 0 (stopped before computing, or --help / --version), 2 with one
// line "stickslip: error: ..." on stderr, or 1 only for an --out folder that cannot be created.
// Anything else (another exception reaching run(), a crash, a sanitizer report) is a finding.
//
// Files: the harness runs in a fresh temporary folder holding copies of configs/*.toml (so that
// "--config table1.toml" reads a real config), and skips inputs with a '/' in any argument, so
// that it never reads outside that folder (a path such as /proc/kmsg would block). Parse-only
// mode writes nothing; the harness writes only fuzz.toml.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <string>
#include <vector>

#include "commands.hpp"

namespace fs = std::filesystem;

namespace {
fs::path& work_dir() {
  static fs::path d;
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char name[] = "/tmp/stickslip_fuzz_cli_XXXXXX";
  if (::mkdtemp(name) == nullptr) std::abort();
  work_dir() = name;
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(work_dir(), ec);
  });
  for (const auto& e : fs::directory_iterator(fs::path(STICKSLIP_SOURCE_DIR) / "configs"))
    if (e.path().extension() == ".toml") fs::copy_file(e.path(), fs::path(name) / e.path().filename());
  fs::current_path(name);
  stickslip::cli::set_parse_only(true);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n%%\n");
  {
    std::ofstream config("fuzz.toml", std::ios::binary | std::ios::trunc);
    if (split != std::string_view::npos) config << input.substr(split + 4);
  }
  const std::size_t n = split == std::string_view::npos ? size : split;  // the command line
  std::vector<std::string> words{"stickslip"};
  std::string w;
  for (std::size_t i = 0; i <= n; ++i) {
    const char c = i < n ? input[i] : '\n';
    if (c == '\n') {
      words.push_back(w);
      w.clear();
    } else if (c == '/' || c == '\0') {
      return 0;  // a path outside the folder, or an argument C cannot carry
    } else {
      w += c;
    }
  }
  if (n == 0) words.pop_back();
  std::vector<char*> argv;
  for (std::string& s : words) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  const int status = stickslip::cli::run(static_cast<int>(words.size()), argv.data(), out, err);
  const std::string e = err.str();
  const bool one_line = !e.empty() && e.find('\n') == e.size() - 1;
  const bool ok = status == 0 ||
                  (status == 2 && one_line && e.rfind("stickslip: error: ", 0) == 0) ||
                  (status == 1 && one_line && e.rfind("stickslip: failure: --out ", 0) == 0);
  if (!ok) {
    std::fprintf(stderr, "unexpected exit %d: %s\n", status, e.c_str());
    std::abort();
  }
  return 0;
}
