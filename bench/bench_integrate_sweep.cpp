// The brute-force sweep (sweep.hpp) against plain loops of Boost.Odeint and CVODE: sigma2 in
// [40, 120], 200 points, rtol 1e-8, up to 200 s per point. Part of the bench_integrate program
// (bench/CMakeLists.txt); its problems and references: integrate_problems.hpp.
#include <benchmark/benchmark.h>

#include "integrate_problems.hpp"
#include "stickslip/integrate/sweep.hpp"

using namespace stickslip;
using namespace stickslip::bench_integrate;

namespace {

SweepOptions sweep_options(SweepDirection d, int threads) {
  SweepOptions so;
  so.param = "sigma2";
  so.from = 40;
  so.to = 120;
  so.n = 200;
  so.direction = d;
  so.duration = 200;
  so.integrate.rtol = 1e-8;
  so.integrate.record_switching = false;
  so.threads = threads;
  return so;
}

// Amplitude (half peak-to-peak of x over t in [150, 200]) of the plain loops, for comparison.
std::vector<double> plain_loop_amplitudes_odeint() {
  std::vector<double> amp;
  const SweepOptions so = sweep_options(SweepDirection::up, 1);
  for (std::size_t j = 0; j < so.n; ++j) {
    const double s2 = so.from + (so.to - so.from) * static_cast<double>(j) / static_cast<double>(so.n - 1);
    const Parameters p = Parameters().with("sigma2", s2);
    W x = to_w(paper_initial_state(p));
    const double rtol = 1e-8, atol = rtol * physical_scales(p)[2];
    auto stepper = odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<W>());
    double lo = 1e300, hi = -1e300;
    odeint::integrate_adaptive(stepper, OdeintSys{fixed_params(p)}, x, 0.0, 200.0, 1e-6,
                               [&](const W& w, double t) {
                                 if (t >= 150) {
                                   lo = std::min(lo, w[0]);
                                   hi = std::max(hi, w[0]);
                                 }
                               });
    amp.push_back(0.5 * (hi - lo));
  }
  return amp;
}

void BM_SweepOurs(benchmark::State& st) {
  const auto dir = static_cast<SweepDirection>(st.range(0));
  const int threads = static_cast<int>(st.range(1));
  SweepResult r;
  for (auto _ : st) r = sweep(Parameters(), sweep_options(dir, threads));
  std::int64_t steps = 0;
  int cycles = 0;
  for (const auto* l : {&r.up, &r.down})
    for (const auto& pt : *l) {
      steps += pt.stats.steps;
      cycles += pt.attractor == AttractorKind::cycle;
    }
  st.counters["steps"] = static_cast<double>(steps);
  st.counters["cycles"] = cycles;
  if (dir == SweepDirection::up) {
    // Agreement with the plain odeint loop at the points that are cycles in both (the plain loop
    // samples x at its steps only: its amplitude is a lower bound accurate to ~1e-5 relative).
    static const std::vector<double> plain = plain_loop_amplitudes_odeint();
    double worst = 0;
    for (std::size_t j = 0; j < r.up.size(); ++j)
      if (r.up[j].attractor == AttractorKind::cycle && plain[j] > 1e-4)
        worst = std::max(worst, std::abs(r.up[j].cycle.amplitude - plain[j]) / plain[j]);
    st.counters["amp_rel_diff_vs_plain"] = worst;
  }
  st.SetLabel(dir == SweepDirection::up ? "up" : "both");
}
BENCHMARK(BM_SweepOurs)->Args({0, 1})->Args({2, 1})->Args({2, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SweepPlainOdeint(benchmark::State& st) {
  std::vector<double> a;
  for (auto _ : st) a = plain_loop_amplitudes_odeint();
  benchmark::DoNotOptimize(a);
}
BENCHMARK(BM_SweepPlainOdeint)->Unit(benchmark::kMillisecond)->Iterations(1);

#ifdef STICKSLIP_HAVE_SUNDIALS
void BM_SweepPlainCvode(benchmark::State& st) {
  const SweepOptions so = sweep_options(SweepDirection::up, 1);
  for (auto _ : st) {
    for (std::size_t j = 0; j < so.n; ++j) {
      const double s2 = so.from + (so.to - so.from) * static_cast<double>(j) / static_cast<double>(so.n - 1);
      const Problem pr{Parameters().with("sigma2", s2), {}, 200.0};
      Cvode cv(pr, 1e-8);
      W w = cv.run(to_w(paper_initial_state(pr.p)), 200.0);
      benchmark::DoNotOptimize(w);
    }
  }
}
BENCHMARK(BM_SweepPlainCvode)->Unit(benchmark::kMillisecond)->Iterations(1);
#endif

}  // namespace
