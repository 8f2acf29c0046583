// Basin stability per sample (integrate/basin.hpp, one thread) against the plain loop a user
// writes with the Python API: stickslip.simulate once per initial state (SimulateRequest's
// defaults: the whole t_end integrated, every accepted step kept as an output row, the attractor
// classified at the end), on the same initial states, in the same run. Two cases: near the Hopf
// point S2 (sigma2 = 86.85, the bistable band: slow decay to the equilibrium, or the growth to
// the stick-slip cycle) and S3 (sigma2 = 50: every sample a stick-slip transient). Counters:
// samples per second (one core) and the labels' agreement. Results: bench/README.md, "Basin
// stability". BM_BasinCoulombAgainstStiffLuGre: friction=coulomb against the stiff-LuGre
// stand-in on bSTAB's friction case (below).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "stickslip/integrate/basin.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/registry.hpp"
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
  const SimulateSetup setup = req.validate(p);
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

// ---- Coulomb friction that sticks against its stiff-LuGre stand-in --------------------------
//
// The basin-stability case of bSTAB and pybasin's friction oscillator (Stender, Hoffmann, "bSTAB:
// an open-source software for computing the basin stability of multi-stable dynamical systems",
// Nonlinear Dyn. 107 (2022) 1451-1468; their hard-switching Coulomb-Stribeck law) in the belt's
// parameters: m = 1, k = 1, Fc = 0.5, Fs = 1, vs = 0.5, delta = 1, sigma2 = 0.1, vb = 1.5, where a
// stable sliding equilibrium (damping sigma2 + g'(vb) = 0.05 > 0) and a stick-slip cycle coexist.
// kBasinSamples states uniform in x in [-1, 3], y in [-2, 2], t_end 500, one thread:
// friction=coulomb (integrated in contact modes) and friction=lugre with sigma0 = 1e5, sigma1 =
// sqrt(1e5) on the same states (z at its steady value, sgn(v_r) g(v_r) / sigma0: the bristle
// already carries the kinetic force), in the same run. Counters: ms per sample of each, the
// speed-up, the undecided samples, the samples whose kinds differ and how many of those have a
// sample of the other kind within two sample spacings (on the basin boundary).
constexpr std::size_t kBasinSamples = 4000;

Parameters bstab_parameters(const std::string& friction) {
  const Parameters p = make_model("belt", {{"friction", friction}})
                           .defaults()
                           .with("m", 1.0)
                           .with("k", 1.0)
                           .with("Fc", 0.5)
                           .with("Fs", 1.0)
                           .with("vs", 0.5)
                           .with("sigma2", 0.1)
                           .with("vb", 1.5);
  if (friction == "lugre") return p.with("sigma0", 1e5).with("sigma1", std::sqrt(1e5));
  return p;
}

void BM_BasinCoulombAgainstStiffLuGre(benchmark::State& st) {
  const Parameters pc = bstab_parameters("coulomb"), pl = bstab_parameters("lugre");
  BasinOptions oc;
  oc.samples = kBasinSamples;
  oc.seed = 26;
  oc.boxes = {{"x", -1.0, 3.0}, {"y", -2.0, 2.0}};
  oc.t_end = 500;
  oc.threads = 1;
  const BasinPlan plan(pc, oc);
  BasinOptions ol = oc;
  ol.boxes.clear();
  for (std::size_t i = 0; i < kBasinSamples; ++i) {
    const Eigen::VectorXd w = plan.initial_state(i);
    const double vr = pl["vb"] - w[1], g = pl["Fc"] + (pl["Fs"] - pl["Fc"]) * std::exp(-std::abs(vr) / pl["vs"]);
    Eigen::VectorXd wl(3);
    wl << w[0], w[1], (vr > 0 ? g : -g) / pl["sigma0"];
    ol.initial_states.push_back(wl);
  }
  double t_coulomb = 0, t_lugre = 0;
  BasinResult rc, rl;
  for (auto _ : st) {
    const auto c0 = std::chrono::steady_clock::now();
    rc = basin_stability(pc, oc);
    const auto c1 = std::chrono::steady_clock::now();
    rl = basin_stability(pl, ol);
    const auto c2 = std::chrono::steady_clock::now();
    t_coulomb = std::chrono::duration<double>(c1 - c0).count();
    t_lugre = std::chrono::duration<double>(c2 - c1).count();
    st.SetIterationTime(t_coulomb);
  }
  const auto& sc = rc.points[0].results;
  const auto& sl = rl.points[0].results;
  // The kinds per sample, and the mismatches on the boundary (a sample of the other kind of the
  // Coulomb run within two spacings, in units of the box).
  const double spacing = 1.0 / std::sqrt(double(kBasinSamples));
  std::size_t mismatch = 0, on_boundary = 0, cycles = 0;
  for (std::size_t i = 0; i < kBasinSamples; ++i) {
    cycles += sc[i].kind == AttractorKind::cycle ? 1 : 0;
    if (sc[i].kind == sl[i].kind) continue;
    ++mismatch;
    const Eigen::VectorXd wi = plan.initial_state(i);
    for (std::size_t j = 0; j < kBasinSamples; ++j) {
      if (sc[j].kind == sc[i].kind) continue;
      const Eigen::VectorXd wj = plan.initial_state(j);
      if (std::hypot((wi[0] - wj[0]) / 4.0, (wi[1] - wj[1]) / 4.0) < 2 * spacing) {
        ++on_boundary;
        break;
      }
    }
  }
  st.counters["coulomb_ms_per_sample"] = 1e3 * t_coulomb / double(kBasinSamples);
  st.counters["lugre_ms_per_sample"] = 1e3 * t_lugre / double(kBasinSamples);
  st.counters["speedup"] = t_lugre / t_coulomb;
  st.counters["cycle_fraction"] = double(cycles) / double(kBasinSamples);
  st.counters["undecided_coulomb"] = double(rc.points[0].undecided_count);
  st.counters["undecided_lugre"] = double(rl.points[0].undecided_count);
  st.counters["kinds_differ"] = double(mismatch);
  st.counters["differ_off_boundary"] = double(mismatch - on_boundary);
  st.SetLabel("basin, bSTAB friction case, coulomb vs lugre sigma0 = 1e5");
}
BENCHMARK(BM_BasinCoulombAgainstStiffLuGre)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
