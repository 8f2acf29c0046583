// Speed of the core: one analyze point, one hopf scan of 10^4 points with refinement,
// the 1000 x 1000 region map of the paper's Fig. 4 window on 1 and 2 threads, and, in the same
// run, the same map in vectorised numpy from the closed forms (bench/numpy_region_map.py, run by
// STICKSLIP_PYTHON; its best-of-N time is fed back as manual time so both appear side by side).
// The numpy labels are compared with ours cell by cell (counter "mismatch"). Also the stability
// chart with traced boundaries (BM_StabilityChart401). Numbers and the command are in
// bench/README.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/linear/analysis.hpp"
#include "subprocess.hpp"

using namespace stickslip;

namespace {

constexpr std::size_t map_n = 1000;
const ParamRange map_x{"sigma2", 0.0, 200.0, map_n, Spacing::linear};
const ParamRange map_y{"vb", 1e-3, 3e-3, map_n, Spacing::linear};

// With --benchmark_repetitions, also report the fastest repetition: on a shared machine the
// minimum is the fair counterpart of numpy's best-of-N.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void BM_Analyze(benchmark::State& state) {
  const Parameters p = Parameters().with("sigma2", 86.76);
  for (auto _ : state) benchmark::DoNotOptimize(analyze(p));
}
BENCHMARK(BM_Analyze)->ComputeStatistics("min", min_of);

void BM_HopfScan10k(benchmark::State& state) {
  const Parameters p;
  const ParamRange r{"sigma2", 0.0, 200.0, 10000, Spacing::linear};
  std::size_t found = 0;
  for (auto _ : state) {
    const HopfScan s = hopf_points(p, r);
    found = s.points.size();
    benchmark::DoNotOptimize(s.points.data());
  }
  state.counters["hopf_points"] = static_cast<double>(found);
}
BENCHMARK(BM_HopfScan10k)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

void BM_RegionMap1000(benchmark::State& state) {
  const Parameters p;
  const auto threads = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    auto labels = region_map(p, map_x, map_y, threads);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["cells_per_s"] =
      benchmark::Counter(double(map_n * map_n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RegionMap1000)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->ComputeStatistics("min", min_of);

// The stability chart with its boundaries traced on the continuation engine (continuation.hpp),
// l1 along the Hopf branches and the Bautin point refined: the paper's Fig. 4 window at the seed
// grid's full resolution (401 x 401; the region map itself is BM_RegionMap1000's work).
void BM_StabilityChart401(benchmark::State& state) {
  const Parameters p;
  const ParamRange x{"sigma2", 0.0, 200.0, 401, Spacing::linear};
  const ParamRange y{"vb", 1e-3, 3e-3, 401, Spacing::linear};
  ChartOptions opt;
  opt.threads = 1;
  std::size_t points = 0, evaluations = 0;
  for (auto _ : state) {
    const StabilityChart c = stability_chart(p, x, y, opt);
    points = 0;
    for (const auto& b : c.boundaries) points += b.points.size();
    evaluations = c.stats.evaluations;
    benchmark::DoNotOptimize(c.labels.data());
  }
  state.counters["boundary_points"] = static_cast<double>(points);
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_StabilityChart401)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of);

// numpy from the closed forms: run the script once with `repeats` maps, keep the best time.
void BM_NumpyRegionMap1000(benchmark::State& state) {
  const int repeats = 30;
  const std::string labels_file = "/tmp/stickslip_bench_numpy_labels_" + std::to_string(::getpid());
  // No shell: the interpreter with an argument vector (tests/subprocess.hpp).
  const std::vector<std::string> cmd = {STICKSLIP_PYTHON,
                                        std::string(STICKSLIP_SOURCE_DIR) + "/bench/numpy_region_map.py",
                                        std::to_string(map_n), std::to_string(map_n),
                                        std::to_string(repeats), labels_file};
  const auto run = stickslip::testing_process::run_process(cmd);
  std::vector<double> times;
  if (run.status == 0) {
    std::istringstream lines(run.out);
    for (double t; lines >> t;) times.push_back(t);
  }
  if (times.empty()) {
    state.SkipWithError(("numpy reference failed: " + cmd[1] + ": " + run.err).c_str());
    return;
  }
  const double best = *std::min_element(times.begin(), times.end());
  std::vector<std::int8_t> theirs(map_n * map_n);
  {
    std::ifstream in(labels_file, std::ios::binary);
    in.read(reinterpret_cast<char*>(theirs.data()), static_cast<std::streamsize>(theirs.size()));
  }
  std::remove(labels_file.c_str());
  const auto ours = region_map(Parameters(), map_x, map_y, 1);
  std::size_t mismatch = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) mismatch += ours[i] != theirs[i];
  for (auto _ : state) state.SetIterationTime(best);
  state.counters["repeats"] = repeats;
  state.counters["mismatch"] = static_cast<double>(mismatch);
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
}
BENCHMARK(BM_NumpyRegionMap1000)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of);

}  // namespace

BENCHMARK_MAIN();
