// The paper's model as a model file (configs/models/belt_lugre.toml, an interpreter over the AD
// scalars: models/file_model.hpp) against the built-in model (belt, friction lugre: fixed size 3,
// fused stages), in the same run. Arg 0: built-in, 1: the file. S3 simulation (sigma2 = 50, 100 s
// from the paper's initial state, rtol 1e-8), the Hopf scan (sigma2 on [0, 200], 2001 samples),
// l1 at the Hopf point of S2, the cycle branch from the Hopf point to sigma2 = 50 (ntst 100), and
// the time to load the file (read, parse, check, compile). Results: bench/README.md, "Model
// files".
#include <benchmark/benchmark.h>

#include <string>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

namespace {

using namespace stickslip;

const std::string paper_file = std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/belt_lugre.toml";

// 0: built-in, 1: the file's interpreter, 2: the file compiled (models/compiled_model.hpp; the
// first run compiles it into the cache, outside the timed loops).
Parameters model_parameters(int which) {
  if (which == 0) return Parameters();
  if (which == 1) {
    static const Model m = models::load_model_file(paper_file);
    return m.defaults();
  }
  static const Model c = models::load_model_file(paper_file, models::FileBackend::compiled);
  return c.defaults();
}
const char* label(int which) {
  return which == 0 ? "built-in belt" : which == 1 ? "model file, interpreter" : "model file, compiled";
}

void BM_FileSimulateS3(benchmark::State& st) {
  const Parameters p = model_parameters(int(st.range(0))).with("sigma2", 50.0);
  IntegrateOptions io;
  io.rtol = 1e-8;
  AttractorOptions ao;
  ao.stop_when_converged = false;
  for (auto _ : st) {
    const SimulationResult r = simulate(p, paper_initial_state(p), 0.0, 100.0, io, ao);
    benchmark::DoNotOptimize(r.integration.w.data());
    st.counters["steps"] = double(r.integration.stats.steps);
  }
  st.SetLabel(label(int(st.range(0))));
}
BENCHMARK(BM_FileSimulateS3)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_FileHopfScan(benchmark::State& st) {
  const Parameters p = model_parameters(int(st.range(0)));
  const ParamRange r{"sigma2", 0.0, 200.0, 2001, Spacing::linear};
  for (auto _ : st) {
    const HopfScan s = hopf_points(p, r);
    benchmark::DoNotOptimize(s.points.data());
    st.counters["hopf_points"] = double(s.points.size());
  }
  st.SetLabel(label(int(st.range(0))));
}
BENCHMARK(BM_FileHopfScan)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_FileFirstLyapunov(benchmark::State& st) {
  const Parameters p = model_parameters(int(st.range(0))).with("sigma2", 86.75722581230696);
  for (auto _ : st) {
    const LyapunovResult l = first_lyapunov(p);
    benchmark::DoNotOptimize(l.l1);
  }
  st.SetLabel(label(int(st.range(0))));
}
BENCHMARK(BM_FileFirstLyapunov)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_FileCyclesTo50(benchmark::State& st) {
  const Parameters p = model_parameters(int(st.range(0)));
  CycleOptions opt;
  opt.ntst = 100;
  opt.param_end = 50.0;
  for (auto _ : st) {
    const CycleRun r = cycles(p, "sigma2", 86.76, opt);
    benchmark::DoNotOptimize(r.branch.points.data());
    st.counters["points"] = double(r.branch.points.size());
    st.counters["period"] = r.branch.points.empty() ? 0.0 : r.branch.points.back().period;
  }
  st.SetLabel(label(int(st.range(0))));
}
BENCHMARK(BM_FileCyclesTo50)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_FileLoad(benchmark::State& st) {
  for (auto _ : st) {
    const Model m = models::load_model_file(paper_file);
    benchmark::DoNotOptimize(&m);
  }
}
BENCHMARK(BM_FileLoad)->Unit(benchmark::kMillisecond);

// Loading the compiled model when it is in the cache: read, parse, check, generate the source,
// find it in the cache, dlopen (the first load, which compiles, is not timed).
void BM_FileLoadCompiledCached(benchmark::State& st) {
  (void)model_parameters(2);
  for (auto _ : st) {
    const Model m = models::load_model_file(paper_file, models::FileBackend::compiled);
    benchmark::DoNotOptimize(&m);
  }
}
BENCHMARK(BM_FileLoadCompiledCached)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
