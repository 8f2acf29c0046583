// Continuation of the cycle branch of the belt oscillator from the Hopf point at S2
// (sigma2 = 86.757..., v_b = 1.75e-3, paper parameters) to sigma2 = 50: wall time, continuation
// steps, Newton iterations, and the convergence of the period at sigma2 = 50 (relative change
// when the final orbit is re-solved on a mesh twice as fine), its error estimate and its distance
// from the event-located simulation. Arguments: ntst and error estimates on (1) or off (0); the
// crossings of v_r = 0 are segment ends with event conditions (docs/periodic.md, "Segments").
// Results: bench/README.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

namespace {

using namespace stickslip;

void BM_CyclesS2To50(benchmark::State& state) {
  CycleOptions opt;
  opt.ntst = int(state.range(0));
  opt.error_estimate = state.range(1) != 0;
  opt.param_end = 50;
  CycleRun r;
  for (auto _ : state) {
    r = cycles(Parameters(), "sigma2", 86.76, opt);
    benchmark::DoNotOptimize(r.branch.points.data());
  }
  const CycleBranch& br = r.branch;
  state.counters["steps"] = br.steps;
  state.counters["rejected"] = br.rejected;
  state.counters["newton"] = br.newton_iterations;
  state.counters["points"] = double(br.points.size());
  state.counters["reached_end"] = br.status == CycleStatus::reached_end ? 1 : 0;
  // Period at sigma2 = 50 on this mesh and re-solved with twice the intervals.
  CycleOptions fine = opt;
  fine.ntst = 2 * opt.ntst;
  const models::Belt<models::LuGre> belt;
  const Parameters p;
  const generic::ParamField<models::Belt<models::LuGre>> field{&belt, promote<double>(belt, p.data()),
                                                               p.index("sigma2")};
  const CycleSolve s = solve_cycle_at<3>(field, br.last, 50.0, fine);
  state.counters["period"] = br.points.back().period;
  state.counters["period_error"] = br.points.back().period_error;
  // 2.754838088669713: the event-located simulation (tests/test_cycle_accuracy.cpp checks it).
  state.counters["rel_error_vs_simulation"] =
      std::abs(br.points.back().period / 2.754838088669713 - 1);
  state.counters["period_rel_change_2N"] =
      s.converged ? std::abs(s.point.period / br.points.back().period - 1) : NAN;
}
BENCHMARK(BM_CyclesS2To50)
    ->Args({50, 1})
    ->Args({100, 1})
    ->Args({200, 1})
    ->Args({400, 1})
    ->Args({100, 0})
    ->Args({200, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The Stribeck belt with friction=coulomb (set-valued friction that sticks): the branch from its
// Hopf point (sigma2 = 500 exp(-1.75) = 86.887) through the grazing-sliding point to sigma2 = 50,
// pure-slip cycles then hybrid stick-slip cycles (docs/periodic.md, "Hybrid cycles"); the period
// at 50 against the event-located simulation's 3.0183762794291624 s (rtol 1e-13).
void BM_CoulombCyclesHopfTo50(benchmark::State& state) {
  CycleOptions opt;
  opt.ntst = int(state.range(0));
  opt.param_end = 50;
  const Parameters p = make_model("belt", {{"friction", "coulomb"}}).defaults();
  CycleRun r;
  for (auto _ : state) {
    r = cycles(p, "sigma2", 86.9, opt);
    benchmark::DoNotOptimize(r.branch.points.data());
  }
  const CycleBranch& br = r.branch;
  state.counters["points"] = double(br.points.size());
  state.counters["reached_end"] = br.status == CycleStatus::reached_end ? 1 : 0;
  state.counters["period_error_vs_simulation"] = std::abs(br.points.back().period - 3.0183762794291624);
}
BENCHMARK(BM_CoulombCyclesHopfTo50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

// The fold curve of cycles of the paper's model in (sigma2, vb) from its fold at vb = 1.75e-3
// (`stickslip cycle-curve`'s default): up to vb = 1.85e-3 and down through the cusp of cycles to
// the Bautin end (docs/periodic.md, "Curves of cycles in two parameters"); its end against the
// Hopf curve's Bautin point (100.6989058039006, 1.6006173065346678e-3; l1 = 0, hopf-curve).
void BM_FoldCurveToBautin(benchmark::State& state) {
  CycleCurveOptions o;
  o.x_min = 50;
  o.x_max = 150;
  o.y_min = 1.5e-3;
  o.y_max = 1.85e-3;
  o.cycle.ntst = int(state.range(0));
  CycleCurve c;
  for (auto _ : state) {
    c = cycle_curve(Parameters(), "sigma2", "vb", 86.905, 1.75e-3, o);
    benchmark::DoNotOptimize(c.points.data());
  }
  state.counters["points"] = double(c.points.size());
  state.counters["solves"] = double(c.evaluations);
  for (const CycleCurveSpecial& sp : c.special)
    if (sp.type == "bautin") {
      state.counters["bautin_dx_rel"] = std::abs(sp.x - 100.6989058039006) / 100.6989058039006;
      state.counters["bautin_dy_rel"] = std::abs(sp.y - 1.6006173065346678e-3) / 1.6006173065346678e-3;
    }
}
BENCHMARK(BM_FoldCurveToBautin)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

// The frequency-response curve of the forced belt block (belt, friction=lugre, forcing=harmonic:
// vb = 0.1 m/s, F0 = 0.02 N, the sliding equilibrium stable with damping ratio 0.02) for eta in
// [5, 15] rad/s, through the resonance at 10: collocation continuation from one simulated response
// (cycles --from-simulation, ntst 60, steps bounded so that the curve has about 200 points), and
// the brute-force alternative, a simulation to the decided response (stroboscopic map, cycle_tol
// 1e-8, rtol 1e-10) at each of 200 frequencies (the curve's first 200), each from the last one's
// state. Counters: the points, and (brute force) the largest relative amplitude difference from
// the collocation's at the same frequencies.
Parameters forced_belt() {
  return make_model("belt", {{"forcing", "harmonic"}}).defaults().with("vb", 0.1).with("F0", 0.02).with("eta", 5.0);
}
CycleRun forced_curve() {
  SimulationStart s;
  s.t_end = 300;
  s.initial = paper_initial_state(forced_belt());
  CycleOptions o;
  o.ntst = 60;
  o.param_end = 15;
  o.continuation.max_step = 0.1;
  return cycles_from_simulation(forced_belt(), "eta", s, o);
}

void BM_ForcedFrequencyResponse(benchmark::State& state) {
  CycleRun r;
  for (auto _ : state) {
    r = forced_curve();
    benchmark::DoNotOptimize(r.branch.points.data());
  }
  state.counters["points"] = double(r.branch.points.size());
  state.counters["reached_end"] = r.branch.status == CycleStatus::reached_end ? 1 : 0;
}
BENCHMARK(BM_ForcedFrequencyResponse)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ForcedFrequencyResponseBySimulation(benchmark::State& state) {
  // At the first 200 frequencies of the collocation curve (computed before the timing), so that
  // the two are compared point by point.
  const CycleRun r = forced_curve();
  const auto& pts = r.branch.points;
  const std::size_t n = std::min<std::size_t>(200, pts.size());
  std::vector<double> amp(n);
  for (auto _ : state) {
    Eigen::VectorXd w = paper_initial_state(forced_belt());
    IntegrateOptions io;
    io.rtol = 1e-10;
    AttractorOptions ao;
    ao.cycle_tol = 1e-8;
    for (std::size_t i = 0; i < n; ++i) {
      const Parameters p = forced_belt().with("eta", pts[i].param);
      const SimulationResult sim = simulate(p, w, 0.0, 2000.0, io, ao);
      amp[i] = sim.attractor == AttractorKind::cycle ? sim.cycle.amplitude : NAN;
      w = sim.cycle.section_state.size() ? sim.cycle.section_state : sim.integration.w;
    }
    benchmark::DoNotOptimize(amp.data());
  }
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(amp[i] - cycle_amplitude(pts[i])) / cycle_amplitude(pts[i]));
  state.counters["points"] = double(n);
  state.counters["amplitude_rel_diff"] = worst;
}
BENCHMARK(BM_ForcedFrequencyResponseBySimulation)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
