// libFuzzer harness of the config loader: any text, parsed as a config file
// named fuzz.toml (load_config's text overload, io/config.hpp; no files). What must hold: the
// loader returns or throws InputError, whose message is one line starting with
// "config file fuzz.toml"; anything else (another exception, a crash, a sanitizer report) is a
// finding. Built with -fsanitize=fuzzer (fuzz_config), or with regression_driver.cpp to replay
// fuzz/regressions/config and the seeds in the normal test suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "stickslip/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const stickslip::ConfigValues c = stickslip::load_config(text, "fuzz.toml");
    // Every line it returns points into the file. (A key may be empty, "" = 2: the CLI then says
    // the table has no key '' - fuzz/regressions/config/empty-quoted-key-in-command-table.)
    for (const auto& v : c.values)
      if (v.line < 1) std::abort();
    for (const auto& [table, settings] : c.settings)
      for (const auto& s : settings)
        if (s.line < 1) std::abort();
  } catch (const stickslip::InputError& e) {
    const std::string m = e.what();
    if (m.rfind("config file fuzz.toml", 0) != 0 || m.find('\n') != std::string::npos) {
      std::fprintf(stderr, "bad message: %s\n", m.c_str());
      std::abort();
    }
  }
  return 0;
}
