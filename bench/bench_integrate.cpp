// Work-precision of the integrators against SUNDIALS CVODE (BDF, AD Jacobian, dense
// linear solver) and Boost.Odeint's controlled runge_kutta_dopri5, in one binary, and the timing of
// the brute-force sweep against plain loops.
//
// Problems (t in [0, 100], from the paper's initial state x0 = 0.01, y0 = v_b, z0 = 1.1e-5):
//   S3      sigma2 = 50  (stick-slip cycle)
//   S1      sigma2 = 100 (decays to the equilibrium)
//   S3stiff sigma0 = 1e8, sigma1 = 1e4, sigma2 = 50, z0 = 1.1e-8 (same initial bristle force)
//   S1stiff the same with sigma2 = 100
// Error: |x(100) - x_ref(100)| / |x_ref(100)|, counter "err_x"; "err" is the max over components
// of |w - w_ref| / physical scale. The reference is our dopri5 at rtol 1e-13, checked against
// Boost.Odeint's runge_kutta_fehlberg78 at 1e-13 (an independent method and implementation);
// their disagreement is the counter "ref_disagreement" of BM_Reference.
#include <benchmark/benchmark.h>

#include "integrate_problems.hpp"

using namespace stickslip;
using namespace stickslip::bench_integrate;

namespace {

const W& reference(int id) {
  static std::map<int, W> cache;
  auto it = cache.find(id);
  if (it != cache.end()) return it->second;
  // Non-stiff problems: dopri5 at 1e-13; stiff ones: rodas4 at 1e-12 (dopri5 would need ~1e7
  // stability-bound steps). BM_Reference checks each against a second method.
  return cache[id] = id < 2 ? run_ours(problem(id), Method::dopri5, 1e-13)
                            : run_ours(problem(id), Method::rodas4, 1e-12);
}

// |x(100) - x_ref(100)| / |x_ref(100)|.
double err_x(const W& w, const W& ref) { return std::abs(w[0] - ref[0]) / std::abs(ref[0]); }

void set_error(benchmark::State& st, int id, const W& w) {
  const W& ref = reference(id);
  const W sc = to_w(physical_scales(problem(id).p));
  double e = 0;
  for (int i = 0; i < 3; ++i) e = std::max(e, std::abs(w[i] - ref[i]) / sc[i]);
  st.counters["err_x"] = err_x(w, ref);
  st.counters["err"] = e;
}

double rtol_of(std::int64_t k) { return std::pow(10.0, -static_cast<double>(k)); }

// One of our methods on problem id at rtol, with or without landing on v_r = 0.
void bench_ours(benchmark::State& st, Method m, bool land, int id, double rtol, bool fused = true) {
  const Problem pr = problem(id);
  reference(id);
  W w{};
  IntegrationStats s;
  for (auto _ : st) {
    w = run_ours(pr, m, rtol, &s, land, fused);
    benchmark::DoNotOptimize(w);
  }
  set_error(st, id, w);
  st.counters["steps"] = static_cast<double>(s.steps);
  st.counters["rejected"] = static_cast<double>(s.rejected);
  st.counters["f_evals"] = static_cast<double>(s.f_evals);
  st.counters["jac"] = static_cast<double>(s.jacobian_evals);
  st.SetLabel(std::string(problem_name(id)) + " " + std::string(method_name(m)) +
              (land ? "" : " no landing") + (fused ? "" : " generic stages"));
}

// Problem range(0) at rtol 10^-range(1).
template <Method M>
void BM_Ours(benchmark::State& st) {
  bench_ours(st, M, true, static_cast<int>(st.range(0)), rtol_of(st.range(1)));
}

// Ablation: the same methods without landing on v_r = 0 (the kink is stepped across).
template <Method M>
void BM_OursNoLanding(benchmark::State& st) {
  bench_ours(st, M, false, static_cast<int>(st.range(0)), rtol_of(st.range(1)));
}
BENCHMARK(BM_OursNoLanding<Method::dopri5>)->Args({0, 6})->Args({0, 8})->Args({0, 10})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OursNoLanding<Method::rodas4>)->Args({0, 6})->Args({0, 8})->Args({0, 10})->Unit(benchmark::kMillisecond);

void bench_odeint(benchmark::State& st, int id, double rtol) {
  const Problem pr = problem(id);
  reference(id);
  W w{};
  std::size_t steps = 0;
  for (auto _ : st) {
    w = run_odeint_dopri5(pr, rtol, &steps);
    benchmark::DoNotOptimize(w);
  }
  set_error(st, id, w);
  st.counters["steps"] = static_cast<double>(steps);
  st.SetLabel(std::string(problem_name(id)) + " odeint dopri5");
}

void BM_OdeintDopri5(benchmark::State& st) {
  bench_odeint(st, static_cast<int>(st.range(0)), rtol_of(st.range(1)));
}

// The S3 speed target (err_x <= 2e-8 in at most half of odeint dopri5's time, bench/README.md)
// on a dense tolerance grid, rtol = 10^(-range(0)/10). Why a grid:
// the error in x(100) is not monotone in rtol, for odeint's dopri5 as for ours (each tolerance
// gives another step sequence, and the phase errors of the 36 cycles add with their signs), so a
// single tolerance can hit a lucky or an unlucky error. The target is read off the grid as the
// time from which on every tighter rtol keeps err_x <= 2e-8 (bench/README.md).
double rtol_of_tenths(std::int64_t k10) { return std::pow(10.0, -static_cast<double>(k10) / 10.0); }
void BM_S3GridOurs(benchmark::State& st) {
  bench_ours(st, Method::automatic, true, 0, rtol_of_tenths(st.range(0)));
}
void BM_S3GridOdeint(benchmark::State& st) { bench_odeint(st, 0, rtol_of_tenths(st.range(0))); }
// The S3 grid, robust form: at each grid tolerance, 8 runs at rtol (1 + j / 32), j = 0..7 (a 20%
// spread). Why: the error in x(100) of either code jumps by up to 30x between neighbouring
// tolerances (each gives another step pattern on the cycle, and the per-cycle phase errors of 36
// cycles add up), so one run per tolerance lets luck decide a comparison at 2e-8. The 8 runs
// sample the step patterns near rtol; the counters are the RMS and the largest err_x of the 8,
// and the CPU time per run (`s_per_run`). /0/k: ours (auto), /1/k: odeint dopri5, /2/k: ours
// (auto) with dop853's generic stage chain (the ablation of the fused one).
constexpr int spread_runs = 8;
double spread_rtol(double rtol, int j) { return rtol * (1.0 + j / 32.0); }

void BM_S3Spread(benchmark::State& st) {
  const bool odeint = st.range(0) == 1;
  const bool fused = st.range(0) != 2;
  const double rtol = rtol_of_tenths(st.range(1));
  const Problem pr = problem(0);
  const W& ref = reference(0);
  constexpr int runs = spread_runs;
  std::array<double, runs> err{};
  for (auto _ : st) {
    for (int j = 0; j < runs; ++j) {
      const double r = spread_rtol(rtol, j);
      const W w = odeint ? run_odeint_dopri5(pr, r)
                         : run_ours(pr, Method::automatic, r, nullptr, true, fused);
      benchmark::DoNotOptimize(w);
      err[j] = err_x(w, ref);
    }
  }
  double sq = 0, mx = 0;
  for (double e : err) {
    sq += e * e;
    mx = std::max(mx, e);
  }
  st.counters["err_rms"] = std::sqrt(sq / runs);
  st.counters["err_max"] = mx;
  st.counters["s_per_run"] = benchmark::Counter(
      runs, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.SetLabel(odeint ? "S3 odeint dopri5, 8 tolerances"
                      : (fused ? "S3 ours auto, 8 tolerances" : "S3 ours auto generic stages, 8 tolerances"));
}
BENCHMARK(BM_S3Spread)
    ->ArgsProduct({{0}, benchmark::CreateDenseRange(50, 74, 2)})
    ->ArgsProduct({{1}, benchmark::CreateDenseRange(70, 88, 2)})
    ->ArgsProduct({{2}, benchmark::CreateDenseRange(60, 68, 2)})
    ->Unit(benchmark::kMillisecond);

// The ratio itself, paired: ours (auto) at grid point range(0) and odeint at range(1), the 8
// spread tolerances of BM_S3Spread each, run alternately (ours j, odeint j, ours j+1, ...) and
// timed one by one (steady clock, single thread). Why: the two codes' times in separate
// benchmarks are minutes apart, and this shared VM drifts by ~5-20% over minutes (BM_RhsLatency
// 21.0 ns in one session, 25.5 ns in the next), which is as large as the margin to the target.
// Counters: ours_s and odeint_s (time per run), ratio = ours_s / odeint_s, and the largest err_x
// of each code over its 8 runs. range(2) = 0: ours with dop853's generic stage chain (ablation).
void BM_S3PairedRatio(benchmark::State& st) {
  const double rtol_ours = rtol_of_tenths(st.range(0)), rtol_odeint = rtol_of_tenths(st.range(1));
  const bool fused = st.range(2) != 0;
  const Problem pr = problem(0);
  const W& ref = reference(0);
  constexpr int runs = spread_runs;
  double t_ours = 0, t_odeint = 0, e_ours = 0, e_odeint = 0;
  using clock = std::chrono::steady_clock;
  for (auto _ : st) {
    for (int j = 0; j < runs; ++j) {
      const auto t0 = clock::now();
      const W a = run_ours(pr, Method::automatic, spread_rtol(rtol_ours, j), nullptr, true, fused);
      const auto t1 = clock::now();
      const W b = run_odeint_dopri5(pr, spread_rtol(rtol_odeint, j));
      const auto t2 = clock::now();
      benchmark::DoNotOptimize(a);
      benchmark::DoNotOptimize(b);
      t_ours += std::chrono::duration<double>(t1 - t0).count();
      t_odeint += std::chrono::duration<double>(t2 - t1).count();
      e_ours = std::max(e_ours, err_x(a, ref));
      e_odeint = std::max(e_odeint, err_x(b, ref));
    }
  }
  const double n = static_cast<double>(st.iterations()) * runs;
  st.counters["ours_s"] = t_ours / n;
  st.counters["odeint_s"] = t_odeint / n;
  st.counters["ratio"] = t_ours / t_odeint;
  st.counters["err_max_ours"] = e_ours;
  st.counters["err_max_odeint"] = e_odeint;
  st.SetLabel(std::string("S3 ours auto") + (fused ? "" : " (generic stages)") +
              " vs odeint dopri5, 8 tolerances each, alternating");
}
// (64, 78): each code's first grid point from which the largest error of the 8 runs stays <= 2e-8
// (BM_S3Spread); (64, 76): odeint one grid point looser (RMS 2.1e-8, largest 2.5e-8); (64, 80):
// odeint at rtol 1e-8, the CLI's default tolerance; (64, 78, 0): the first with the generic chain.
BENCHMARK(BM_S3PairedRatio)
    ->Args({64, 78, 1})
    ->Args({64, 76, 1})
    ->Args({64, 80, 1})
    ->Args({64, 78, 0})
    ->Unit(benchmark::kMillisecond);

// Ablation: ours with dop853's generic stage chain instead of the fused one (belt_rhs_stage_form).
void BM_S3GridOursGeneric(benchmark::State& st) {
  bench_ours(st, Method::automatic, true, 0, rtol_of_tenths(st.range(0)), false);
}

#ifdef STICKSLIP_HAVE_SUNDIALS
void BM_Cvode(benchmark::State& st) {
  const int id = static_cast<int>(st.range(0));
  const double rtol = rtol_of(st.range(1));
  const Problem pr = problem(id);
  reference(id);
  Cvode cv(pr, rtol);
  W w{};
  long steps = 0;
  for (auto _ : st) {
    w = cv.run(pr.w0, pr.t_end, &steps);
    benchmark::DoNotOptimize(w);
  }
  set_error(st, id, w);
  st.counters["steps"] = static_cast<double>(steps);
  st.SetLabel(std::string(problem_name(id)) + " cvode bdf");
}
#endif

// The reference solution and its independent checks: our other method (rodas4 at 1e-12 for the
// non-stiff problems, dopri5 at 1e-11 for the stiff ones) and, for the non-stiff problems,
// Boost.Odeint's runge_kutta_fehlberg78 at 1e-13 (independent implementation, no landing on the
// kink, hence less accurate there).
void BM_Reference(benchmark::State& st) {
  const int id = static_cast<int>(st.range(0));
  W w{};
  for (auto _ : st)
    w = id < 2 ? run_ours(problem(id), Method::rodas4, 1e-12) : run_ours(problem(id), Method::dopri5, 1e-11);
  set_error(st, id, w);
  st.counters["ref_vs_other_method"] = st.counters["err_x"];
  if (id < 2) {
    const W& ref = reference(id);
    const W v = run_odeint_rkf78(problem(id), 1e-13);
    st.counters["ref_vs_odeint_rkf78"] = std::abs(v[0] - ref[0]) / std::abs(ref[0]);
  }
  st.counters["x_ref"] = reference(id)[0];
  st.SetLabel(std::string(problem_name(id)) + (id < 2 ? " ref dopri5 1e-13 vs rodas4 1e-12" : " ref rodas4 1e-12 vs dopri5 1e-11"));
}

void work_precision_args(benchmark::internal::Benchmark* b) {
  for (int id = 0; id < 4; ++id)
    for (int k : {4, 6, 8, 10}) b->Args({id, k});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Ours<Method::automatic>)->Apply(work_precision_args);
BENCHMARK(BM_Ours<Method::dopri5>)->Apply(work_precision_args);
BENCHMARK(BM_Ours<Method::rodas4>)->Apply(work_precision_args);
BENCHMARK(BM_Ours<Method::dop853>)->Apply(work_precision_args);
BENCHMARK(BM_Ours<Method::rodas5p>)->Apply(work_precision_args);
// S3 at the odd tolerances too, to bracket the error 2e-8 of the speed target.
BENCHMARK(BM_Ours<Method::dop853>)->Args({0, 7})->Args({0, 9})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ours<Method::automatic>)->Args({0, 7})->Args({0, 9})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OdeintDopri5)->Args({0, 7})->Args({0, 9})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OdeintDopri5)->Apply(work_precision_args);
#ifdef STICKSLIP_HAVE_SUNDIALS
BENCHMARK(BM_Cvode)->Apply(work_precision_args);
#endif
BENCHMARK(BM_Reference)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_S3GridOurs)->DenseRange(50, 80, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_S3GridOdeint)->DenseRange(70, 90, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_S3GridOursGeneric)->DenseRange(50, 80, 2)->Unit(benchmark::kMillisecond);

// Latency of f: a chain of dependent evaluations, each state an Euler step (h = 1e-9 s) from the
// last, as the stages of a Runge-Kutta step depend on each other. /0: belt_rhs; /1: dy/dt as
// (F - k x)/m from contact_terms, the same sum without belt_rhs's reassociation for latency.
// flatten: f inlined, as in the integrator's stages (a call would add its own latency).
[[gnu::flatten]] void BM_RhsLatency(benchmark::State& st) {
  const Problem pr = problem(0);
  const std::vector<double> pv = pr.p.values();
  const bool contact = st.range(0) == 1;
  W w = pr.w0;
  for (auto _ : st) {
    W d;
    if (contact) {
      using Law = models::Belt<models::LuGre>::Law;
      double zdot, force;
      const double vr = pv[8] - w[1];
      Law::rates(pv.data(), vr, &w[2], &zdot, force);
      d = {w[1], (force - pv[1] * w[0]) / pv[0], zdot};
    } else {
      d = belt_rhs(pv, w);
    }
    for (int i = 0; i < 3; ++i) w[i] += 1e-9 * d[i];
  }
  benchmark::DoNotOptimize(w);
  st.SetLabel(contact ? "(F - k x)/m from the law's rates" : "belt rhs (stage form)");
}
BENCHMARK(BM_RhsLatency)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
