// Basin stability per sample (integrate/basin.hpp, one thread) against the plain loop a user
// writes with the Python API: stickslip.simulate once per initial state (SimulateRequest's
// defaults: the whole t_end integrated, every accepted step kept as an output row, the attractor
// classified at the end), on the same initial states, in the same run. Two cases: near the Hopf
// point S2 (sigma2 = 86.85, the bistable band: slow decay to the equilibrium, or the growth to
// the stick-slip cycle) and S3 (sigma2 = 50: every sample a stick-slip transient). Counters:
// samples per second (one core) and the labels' agreement. Results: bench/README.md, "Basin
// stability".
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "stickslip/integrate/basin.hpp"
#include "stickslip/integrate/simulate_request.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace {

using namespace stickslip;

constexpr std::size_t kSamples = 64;
constexpr double kTEnd = 300;

BasinOptions options(double sigma2) {
  const LinearAnalysis a = analyze(Parameters().with("sigma2", sigma2));
  BasinOptions o;
  o.samples = kSamples;
  o.seed = 11;
  // Near S2 this box straddles the unstable cycle (amplitude 3.1e-5 m at sigma2 = 86.85): about
  // 40 % of the samples end on the equilibrium. At S3 every one is a stick-slip transient.
  o.boxes = {{"x", a.equilibrium[0] - 6e-5, a.equilibrium[0] + 6e-5}, {"y", -3e-4, 3e-4}};
  o.t_end = kTEnd;
  o.threads = 1;
  o.chunk = 8;
  return o;
}

void BM_Basin(benchmark::State& st) {
  const double sigma2 = st.range(0) == 0 ? 86.85 : 50.0;
  const Parameters p = Parameters().with("sigma2", sigma2);
  const BasinOptions o = options(sigma2);
  std::size_t cycles = 0;
  for (auto _ : st) {
    const BasinResult r = basin_stability(p, o);
    cycles = 0;
    for (const auto& s : r.points[0].results) cycles += s.kind == AttractorKind::cycle ? 1 : 0;
    benchmark::DoNotOptimize(r.points.data());
  }
  st.counters["samples_per_s"] = benchmark::Counter(double(kSamples), benchmark::Counter::kIsIterationInvariantRate);
  st.counters["cycles"] = double(cycles);
  st.SetLabel(st.range(0) == 0 ? "basin, sigma2 = 86.85" : "basin, sigma2 = 50");
}
BENCHMARK(BM_Basin)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg 0/1: the case; arg 2: 0 the Python API's defaults (the whole t_end), 1 with
// stop_when_converged=True (simulate stops once the attractor is decided; no linear rule).
void BM_SimulateLoop(benchmark::State& st) {
  const double sigma2 = st.range(0) == 0 ? 86.85 : 50.0;
  const Parameters p = Parameters().with("sigma2", sigma2);
  const BasinPlan plan(p, options(sigma2));
  SimulateRequest req;  // stickslip.simulate's defaults (python/src/bind_simulate.cpp)
  req.t_end = kTEnd;
  req.stop_when_converged = st.range(1) == 1;
  const SimulateSetup setup = prepare_simulation(p, req);
  std::size_t cycles = 0;
  for (auto _ : st) {
    cycles = 0;
    for (std::size_t i = 0; i < kSamples; ++i) {
      const SimulationResult r = simulate(p, plan.initial_state(i), 0.0, setup.t_end, setup.integrate, setup.attractor);
      cycles += r.attractor == AttractorKind::cycle ? 1 : 0;
      benchmark::DoNotOptimize(r.integration.w.data());
    }
  }
  st.counters["samples_per_s"] = benchmark::Counter(double(kSamples), benchmark::Counter::kIsIterationInvariantRate);
  st.counters["cycles"] = double(cycles);
  st.SetLabel(fmt::format("simulate loop{}, sigma2 = {}", st.range(1) ? " (stop when converged)" : "", sigma2));
}
BENCHMARK(BM_SimulateLoop)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
