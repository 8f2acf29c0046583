// What a Python call costs on top of the C++ work it runs.
//
// The same two tasks, from C++ (Google Benchmark) and from Python (timeit in a child
// /usr/bin/python3 started as a process (no shell): CPU time (time.process_time) per call, best of 5 repeats
// of an autoranged loop, reported as the manual time of one iteration so that both sides appear
// in the same table). Compare the Python rows' Time with the C++ rows' CPU: both are CPU time,
// which a machine shared with other jobs disturbs less than wall time. (The CPU column of a
// Python row is this process's, not the child's: ignore it.)
//   analyze    the linear analysis at one point (paper S3, sigma2 = 50);
//   hopf_1e4   a 10^4-point Hopf scan of sigma2 on [0, 200] (refinement and Liu's criterion
//              included), as `stickslip hopf --n 10000`;
// plus the Python-only costs of building Parameters and of reading a result array (a numpy view).
// The overhead is python - cpp on the same row pair; see bench/README.md.
//
// The Python package is found in <build>/python (this binary is <build>/bench/...), or in
// $STICKSLIP_PYTHONPATH if set.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/linear/analysis.hpp"
#include "subprocess.hpp"

namespace {

using namespace stickslip;

const Parameters& s3() {
  static const Parameters p = Parameters().with("sigma2", 50.0);
  return p;
}

void BM_analyze_cpp(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(analyze(s3()));
}
BENCHMARK(BM_analyze_cpp)->Unit(benchmark::kMicrosecond);

void BM_hopf_1e4_cpp(benchmark::State& state) {
  const ParamRange range{"sigma2", 0.0, 200.0, 10000, Spacing::linear};
  for (auto _ : state) benchmark::DoNotOptimize(hopf_points(s3(), range));
}
BENCHMARK(BM_hopf_1e4_cpp)->Unit(benchmark::kMicrosecond);

std::string python_path() {
  if (const char* env = std::getenv("STICKSLIP_PYTHONPATH")) return env;
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "python")
      .string();
}

// Seconds per call of `stmt` in Python (setup: import stickslip as ss; p = S3 parameters).
double python_seconds(const std::string& stmt) {
  static std::map<std::string, double> cache;
  if (auto it = cache.find(stmt); it != cache.end()) return it->second;
  const std::string code =
      "import time, timeit, stickslip as ss\n"
      "p = ss.Parameters(sigma2=50.0)\n"
      "a = ss.analyze(p)\n"
      "t = timeit.Timer(" "'" + stmt + "'" ", timer=time.process_time, globals=globals())\n"
      "n, _ = t.autorange()\n"
      "print(min(t.repeat(5, n)) / n)\n";
  // No shell: the interpreter with an argument vector (tests/subprocess.hpp).
  const auto run = stickslip::testing_process::run_process({STICKSLIP_PYTHON, "-c", code},
                                                           {"PYTHONPATH=" + python_path()});
  if (run.status != 0) throw std::runtime_error("cannot run " STICKSLIP_PYTHON ": " + run.err);
  const std::string& out = run.out;
  const double s = std::strtod(out.c_str(), nullptr);
  if (!(s > 0)) throw std::runtime_error("python timing failed for: " + stmt + " (output: " + out + ")");
  return cache[stmt] = s;
}

void python_bench(benchmark::State& state, const std::string& stmt) {
  double s = 0;
  try {
    s = python_seconds(stmt);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) state.SetIterationTime(s);
}

#define PY_BENCH(name, stmt)                                                      \
  void name(benchmark::State& state) { python_bench(state, stmt); }               \
  BENCHMARK(name)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond)

PY_BENCH(BM_analyze_python, "ss.analyze(p)");
PY_BENCH(BM_hopf_1e4_python, "ss.hopf_points(p, \\\"sigma2\\\", 0, 200, n=10000)");
PY_BENCH(BM_parameters_python, "ss.Parameters(sigma2=50.0)");
PY_BENCH(BM_result_view_python, "a.eigenvalues");
PY_BENCH(BM_analyze_to_json_python, "ss.analyze(p).to_json()");

}  // namespace

BENCHMARK_MAIN();
