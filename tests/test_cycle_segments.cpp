// Oracle tests of the collocation of stick-slip cycles (cycles past grazing, whose orbit crosses
// the kink v_r = 0 of each contact): the Floquet multipliers against an independent monodromy
// matrix, the fold and grazing points of S2 against a finer mesh and AUTO-07p, and the order of
// accuracy 2m of the period and amplitude under mesh doubling, for the belt's S3 cycle (one
// contact) and for a chain of two blocks (two contacts). Public API only (cycles, solve_cycle_at,
// the mesh tools of collocation.hpp, integrate and simulate), so that the tests hold across a
// rewrite of the collocation internals.
// Label "heavy" (tests/CMakeLists.txt): three branches from S2 to sigma2 = 50 (N = 200 once, shared
// by three tests, and N = 400) and a dozen fixed-parameter solves up to N = 1600: 4 s in Release,
// minutes in the sanitized build (like test_cycle_convergence.cpp), which skips it (tools/ci.sh).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip {
namespace {

using BeltLuGre = models::Belt<models::LuGre>;         // the default model's type
using ChainLuGre = models::BeltChain<models::LuGre>;  // belt_chain(friction=lugre)

// 2.754838088669713 s: the period of the event-located simulation of S3 (sigma2 = 50, Table 1
// otherwise; dop853 at rtol 1e-12, docs/periodic.md "Grazing and the non-smooth field"; also
// tests/test_cycle_convergence.cpp).
constexpr double s3_period = 2.754838088669713;

// The branch from the Hopf point at S2 (sigma2 = 86.7572) down to sigma2 = 50, per mesh size,
// with segments (the default) or with the mesh points moved onto the crossings by re-solving
// (computed once per process: several tests use it).
const CycleRun& s2_branch(int ntst, bool segments = false) {
  static std::map<std::pair<int, bool>, CycleRun> cache;
  auto it = cache.find({ntst, segments});
  if (it == cache.end()) {
    CycleOptions opt;
    opt.ntst = ntst;
    opt.param_end = 50;
    opt.segments = segments;
    it = cache.emplace(std::pair{ntst, segments}, cycles(Parameters(), "sigma2", 86.76, opt)).first;
  }
  return it->second;
}

// The event-located simulation (dop853, rtol 1e-12: it lands on every crossing of v_r = 0, so it
// keeps its order through the kinks) of p's model from w0, measured on its converged cycle.
SimulationResult simulated_cycle(const Parameters& p, const Eigen::VectorXd& w0, double t_end) {
  IntegrateOptions io;
  io.method = Method::dop853;
  io.rtol = 1e-12;
  AttractorOptions ao;
  ao.stop_when_converged = false;
  return simulate(p, w0, 0.0, t_end, io, ao);
}

// A model's field with one parameter free, and what solve_cycle_at needs besides: the unknowns'
// scales (cycles() fills them the same way) and the switching functions (the kinks).
template <class M>
struct FieldOf {
  FieldOf(const M& m, const Parameters& p, const std::string& param)
      : model(m), base(p), which(p.index(param)),
        field{&model, promote<double>(model, base.data()), which} {}
  FieldOf(const FieldOf&) = delete;  // field points at model
  M model;
  Parameters base;
  std::size_t which;
  generic::ParamField<M> field;
  bool segments = CycleOptions{}.segments;  // the crossings as segment ends (the default)
  CycleOptions options(int ntst) const {
    CycleOptions o;
    o.ntst = ntst;
    o.segments = segments;
    o.adapt_every = 0;  // the mesh stays the one given (doubled), except for the crossings
    o.error_estimate = false;
    o.newton_tol = 1e-12;
    const auto s = continuation_scales(model, base.data());
    o.state_scale.assign(s.data(), s.data() + s.size());
    o.param_scale = 0.1 * std::abs(base[which]);
    const M* mp = &model;
    const auto pb = promote<double>(model, base.data());
    const std::size_t w = which;
    o.switching = [mp, pb, w](const Eigen::VectorXd& u, double mu, Eigen::VectorXd& g) {
      auto q = pb;
      q[w] = mu;
      g.resize(mp->switching_count());
      mp->switching(q.data(), u.data(), g.data());
    };
    return o;
  }
  // The switching functions at a fixed parameter, for switching_crossings.
  SwitchingValues at(double mu) const {
    const CycleOptions o = options(2);
    return [sw = o.switching, mu](const Eigen::VectorXd& u, Eigen::VectorXd& g) { sw(u, mu, g); };
  }
};

// The orbit o as a guess of degree m on `mesh` (node values of o at the new nodes).
PeriodicOrbit on_mesh(const PeriodicOrbit& o, const std::vector<double>& mesh, int m) {
  PeriodicOrbit g;
  g.mesh = mesh;
  g.ncol = m;
  g.period = o.period;
  g.param = o.param;
  const int n = int(mesh.size()) - 1;
  g.nodes.resize(o.nodes.rows(), n * m + 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      g.nodes.col(j * m + i) = o.at(mesh[j] + i * (mesh[j + 1] - mesh[j]) / m);
  g.nodes.col(n * m) = g.nodes.col(0);
  return g;
}

// Every interval of o's mesh split in two; the guess is o interpolated onto it (same degree).
PeriodicOrbit doubled(const PeriodicOrbit& o) {
  std::vector<double> mesh;
  for (std::size_t j = 0; j + 1 < o.mesh.size(); ++j) {
    mesh.push_back(o.mesh[j]);
    mesh.push_back(0.5 * (o.mesh[j] + o.mesh[j + 1]));
  }
  mesh.push_back(1.0);
  PeriodicOrbit g = o;
  g.nodes = interpolate_piecewise(o.mesh, o.nodes, o.ncol, mesh);
  g.mesh = mesh;
  return g;
}

struct OrderStudy {
  std::vector<double> period, amplitude;
  std::vector<int> ntst, crossings;
};

// Solves on n0 intervals (degree m; the mesh adapted to `ref` with its crossings as mesh points),
// then on 2 n0 and 4 n0 by splitting every interval (adapt_every = 0: only the crossings' mesh
// points follow the crossings).
template <class M>
OrderStudy mesh_doubling(const FieldOf<M>& f, const PeriodicOrbit& ref, int n0, int m,
                         int levels = 3) {
  const std::vector<double> kinks =
      switching_crossings(ref.mesh, ref.nodes, ref.ncol, f.at(ref.param));
  const std::vector<double> mesh0 =
      adapted_mesh(ref.mesh, ref.nodes, ref.ncol, n0, CycleOptions{}.adapt_floor, kinks);
  PeriodicOrbit guess = on_mesh(ref, mesh0, m);
  OrderStudy out;
  for (int level = 0; level < levels; ++level) {
    const CycleSolve s = solve_cycle_at<M::dim>(f.field, guess, ref.param, f.options(guess.ntst()));
    EXPECT_TRUE(s.converged) << "N = " << guess.ntst() << ", m = " << m;
    if (!s.converged) return out;
    out.ntst.push_back(s.orbit.ntst());
    out.period.push_back(s.point.period);
    out.amplitude.push_back(cycle_amplitude(s.point));
    out.crossings.push_back(s.point.crossings);
    guess = doubled(s.orbit);
  }
  return out;
}

// The simulated cycle through w (period t) as a guess of degree m on a uniform mesh of n intervals.
PeriodicOrbit orbit_from_simulation(const Parameters& p, const Eigen::VectorXd& w, double t, int n,
                                    int m) {
  IntegrateOptions io;
  io.method = Method::dop853;
  io.rtol = 1e-12;
  PeriodicOrbit g;
  g.mesh = uniform_mesh(n);
  g.ncol = m;
  g.period = t;
  g.param = p["sigma2"];
  g.nodes.resize(w.size(), n * m + 1);
  g.nodes.col(0) = w;
  Eigen::VectorXd u = w;
  for (int k = 1; k <= n * m; ++k) {
    const IntegrationResult r = integrate(p, u, t * (k - 1) / (n * m), t * k / (n * m), io);
    u = r.w;
    g.nodes.col(k) = u;
  }
  return g;
}

// The flow map's Jacobian over time t from w (event-located dop853 at rtol 1e-12), by central
// differences with the step delta * scale_i in component i.
Eigen::MatrixXd monodromy_by_differences(const Parameters& p, const Eigen::VectorXd& w, double t,
                                         double delta, double rtol = 1e-12) {
  IntegrateOptions io;
  io.method = Method::dop853;
  io.rtol = rtol;
  const Eigen::VectorXd s = physical_scales(p);
  const Eigen::Index n = w.size();
  Eigen::MatrixXd mono(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd plus = w, minus = w;
    const double h = delta * s(j);
    plus(j) += h;
    minus(j) -= h;
    const IntegrationResult rp = integrate(p, plus, 0.0, t, io);
    const IntegrationResult rm = integrate(p, minus, 0.0, t, io);
    EXPECT_TRUE(rp.ok() && rm.ok());
    mono.col(j) = (rp.w - rm.w) / (2 * h);
  }
  return mono;
}

// Liouville: det of the monodromy matrix = exp(integral over the period of div f). The integral
// along the simulated cycle from w (dop853 at rtol 1e-12, its dense output sampled n + 1 times),
// by the trapezoidal rule on the AD Jacobian's trace (div f is continuous: the kinks of |v_r| make
// it only Lipschitz, the rule stays O(h^2)).
double divergence_integral(const Parameters& p, const Eigen::VectorXd& w, double t, int n) {
  IntegrateOptions io;
  io.method = Method::dop853;
  io.rtol = 1e-12;
  io.output = OutputMode::uniform;
  io.output_step = t / n;
  const IntegrationResult r = integrate(p, w, 0.0, t, io);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.samples.size(), std::size_t(n) + 1);
  const FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  double sum = 0, previous = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const Eigen::VectorXd u = r.samples.state(k);
    const double tr = field_jacobian<3>(f.field, u, p["sigma2"]).trace();
    if (k > 0) sum += 0.5 * (tr + previous) * (r.samples.t[k] - r.samples.t[k - 1]);
    previous = tr;
  }
  return sum;
}

// The eigenvalues of a matrix without the one nearest 1, by decreasing modulus.
std::vector<std::complex<double>> nontrivial(const Eigen::MatrixXd& mono) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(mono, false);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(),
                                       es.eigenvalues().data() + es.eigenvalues().size());
  std::size_t t = 0;
  for (std::size_t i = 0; i < ev.size(); ++i)
    if (std::abs(ev[i] - 1.0) < std::abs(ev[t] - 1.0)) t = i;
  ev.erase(ev.begin() + std::ptrdiff_t(t));
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return ev;
}

double trivial_distance(const Eigen::MatrixXd& mono) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(mono, false);
  double best = INFINITY;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    best = std::min(best, std::abs(es.eigenvalues()(i) - 1.0));
  return best;
}

std::vector<std::complex<double>> nontrivial(const CyclePoint& p) {
  std::vector<std::complex<double>> out;
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial) out.push_back(p.multipliers[i]);
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return out;
}

double observed_order(double coarse, double fine) { return std::log2(coarse / fine); }

// The stable stick-slip cycle S3 (sigma2 = 50): its collocation multipliers (the branch's end
// point, N = 200) against the eigenvalues of the flow map's Jacobian over one period, by central
// differences of the event-located simulation started on its own converged cycle.
// Measured (current code): collocation nontrivial multipliers -4.18e-10 and -1.7e-124 (trivial
// error 4.2e-10); differences (Richardson, delta = 1e-5 and 2e-5): 3.2e-10 and -3.2e-11.
TEST(SegmentedCycle, MultipliersMatchTheSimulationsMonodromy) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const CyclePoint& end = run.branch.points.back();
  ASSERT_EQ(end.param, 50.0);
  ASSERT_TRUE(end.stable);
  const Parameters p = Parameters().with("sigma2", 50.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  const Eigen::VectorXd w = sim.cycle.section_state;
  const double period = sim.cycle.period;
  EXPECT_NEAR(period, s3_period, 1e-12);  // the event-located period above
  // The start is on the cycle: one period returns to it (scaled by the physical scales).
  {
    IntegrateOptions io;
    io.method = Method::dop853;
    io.rtol = 1e-12;
    const IntegrationResult r = integrate(p, w, 0.0, period, io);
    const Eigen::VectorXd s = physical_scales(p);
    EXPECT_LT(((r.w - w).array() / s.array()).abs().maxCoeff(), 1e-9);
  }
  // Central differences: truncation error c delta^2 (measured: the nontrivial eigenvalue is
  // -2.0e-5, -2.2e-7, -2.2e-9 at delta = 1e-3, 1e-4, 1e-5: quadratic), the integration's
  // tolerance-level noise divided by delta. delta = 1e-5 and 2e-5 (of each component's physical
  // scale: x, y, z differ by two orders) and Richardson's combination (4 M(delta) - M(2 delta)) / 3
  // removes the delta^2 term (the two sizes' values agree with c delta^2 to 6e-11).
  const Eigen::MatrixXd m1 = monodromy_by_differences(p, w, period, 1e-5);
  const Eigen::MatrixXd m2 = monodromy_by_differences(p, w, period, 2e-5);
  const Eigen::MatrixXd mr = (4 * m1 - m2) / 3;
  const auto fd1 = nontrivial(m1), fd2 = nontrivial(m2), fd = nontrivial(mr);
  const auto colloc = nontrivial(end);
  ASSERT_EQ(colloc.size(), 2u);
  ASSERT_EQ(fd.size(), 2u);
  std::printf("collocation: trivial error %.3g, nontrivial %.6g%+.3gi, %.6g%+.3gi\n",
              end.trivial_error, colloc[0].real(), colloc[0].imag(), colloc[1].real(),
              colloc[1].imag());
  std::printf("differences: trivial distance %.3g (delta 1e-5) %.3g (2e-5) %.3g (Richardson)\n",
              trivial_distance(m1), trivial_distance(m2), trivial_distance(mr));
  for (std::size_t i = 0; i < 2; ++i)
    std::printf("  multiplier %zu: %.6g (1e-5), %.6g (2e-5), %.6g (Richardson)\n", i,
                fd1[i].real(), fd2[i].real(), fd[i].real());
  const double div1 = divergence_integral(p, w, period, 1 << 17);
  const double div2 = divergence_integral(p, w, period, 1 << 18);
  const double log_det = std::log(std::abs(colloc[0])) + std::log(std::abs(colloc[1]));
  std::printf("Liouville: integral of div f %.12g (2^17 samples) %.12g (2^18); collocation log|m1 m2| %.12g\n",
              div1, div2, log_det);
  // Resolution of the differences (measured, Richardson over delta = 1e-5 .. 1.6e-4 and rtol
  // 1e-12 .. 1e-14): the trivial eigenvalue within 7e-10 of 1, the nontrivial ones scattered
  // within 1.4e-9 of 0 (mean 1e-10). So the oracle resolves the multipliers to 1e-9 absolute; a
  // relative comparison means nothing for multipliers this small (the stick phase contracts
  // the state onto the belt's motion; the bristle mode decays like exp(-sigma0 |v_r| t / g)).
  EXPECT_LT(trivial_distance(mr), 1e-9);
  EXPECT_LT(trivial_distance(m1), 1e-9);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(colloc[i].real(), fd[i].real(), 1e-9) << "multiplier " << i;
    EXPECT_NEAR(colloc[i].imag(), fd[i].imag(), 1e-9) << "multiplier " << i;
  }
  // The collocation's own indicator: its trivial multiplier is as close to 1 as the differences'
  // (its deflated nontrivial multiplier inherits that error).
  EXPECT_LT(end.trivial_error, 1e-9);
  // Liouville (det M = exp of the integral of div f) for the product of the two nontrivial
  // multipliers, far below what the differences resolve: e^-667.11 (the trapezoidal sums on 2^17
  // and 2^18 samples agree to 1e-4). Measured: the collocation's product is e^-306.6, presumably
  // because Gauss collocation is A-stable but not L-stable (|R(-inf)| = 1) and h |lambda| >> 1 for
  // the bristle mode on part of the cycle: that multiplier is "small, if inaccurate"
  // (periodic.hpp). Only "far inside the unit circle" is checked for it here.
  EXPECT_NEAR(div1, div2, 1e-3);
  EXPECT_LT(div2, std::log(1e-200));
  EXPECT_LT(log_det, std::log(1e-100));
}

// The fold of cycles at the top of the canard explosion and the grazing point of S2's branch:
// the same on N = 200 and N = 400 (the parameter of the vertical stretch is determined to ~1e-11,
// docs/periodic.md), and the fold is AUTO-07p's.
TEST(SegmentedCycle, FoldAndGrazingOfS2AgreeUnderMeshDoubling) {
  std::map<CycleEvent, std::vector<double>> at200, at400;
  for (int ntst : {200, 400}) {
    const CycleRun& run = s2_branch(ntst, true);  // segments, the default
    EXPECT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
    auto& found = ntst == 200 ? at200 : at400;
    for (const auto& sp : run.branch.special) {
      found[sp.type].push_back(sp.point.param);
      std::printf("N = %d: %s at sigma2 = %.15g (refined %d)\n", ntst, to_string(sp.type),
                  sp.point.param, int(sp.refined));
    }
  }
  for (CycleEvent e : {CycleEvent::fold, CycleEvent::grazing}) {
    ASSERT_FALSE(at200[e].empty()) << to_string(e);
    ASSERT_FALSE(at400[e].empty()) << to_string(e);
    for (double v : at200[e]) EXPECT_NEAR(v, at200[e].front(), 1e-10) << to_string(e);
    for (double v : at400[e]) EXPECT_NEAR(v, at200[e].front(), 1e-10) << to_string(e);
  }
  // tools/auto07p/auto_cycles_reference.txt: AUTO-07p's 72 LP labels (NTST 200, NCOL 4), all
  // printed as 86.905037821 (9 decimals: rounding 5e-10), plus as much again for AUTO's own
  // location.
  for (double v : at200[CycleEvent::fold]) EXPECT_NEAR(v, 86.905037821, 1e-9);
  for (double v : at400[CycleEvent::fold]) EXPECT_NEAR(v, 86.905037821, 1e-9);
  // The grazing point lies in the canard explosion too (docs/periodic.md: 86.9050378), where
  // sigma2 stays within 1e-11 along the branch: AUTO prints every label there (BP 7, 11, 12, min
  // v_r 3.4e-5 .. 2.3e-5 m/s, on the way to sticking) at the same 86.905037821.
  for (double v : at200[CycleEvent::grazing]) EXPECT_NEAR(v, 86.905037821, 1e-9);
}

// S3 (sigma2 = 50: crossings of v_r = 0 at two points of the cycle) on N, 2N, 4N intervals, every
// interval split in two (the mesh points on the crossings follow them), with degree m = 2 and 3:
// the errors of the period (against the event-located simulation) and of the amplitude (against
// the simulation's) drop like h^(2m).
TEST(SegmentedCycle, PeriodAndAmplitudeConvergeAtOrderTwoMOnTheS3Cycle) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 50.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  // The simulation at rtol 1e-12: 2e-14 in T (test_cycle_convergence.cpp), ~1e-16 m in amplitude.
  EXPECT_NEAR(sim.cycle.period, s3_period, 1e-12);
  const FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  // N = 100: in the asymptotic range for both degrees (N = 25 and 50 are not: the stretch with
  // v_r < 0, 0.4 % of the period, has too few intervals), and the finest errors (2e-8, 5e-12 in T)
  // are well above rounding (1e-15 in T).
  for (int m : {2, 3}) {
    const OrderStudy st = mesh_doubling(f, run.branch.last, 100, m);
    ASSERT_EQ(st.period.size(), 3u);
    std::vector<double> et, ea;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(st.crossings[i], 2) << "N = " << st.ntst[i];
      et.push_back(std::abs(st.period[i] - s3_period));
      ea.push_back(std::abs(st.amplitude[i] - sim.cycle.amplitude));
      std::printf("m = %d, N = %d: period error %.3e, amplitude error %.3e\n", m, st.ntst[i],
                  et.back(), ea.back());
    }
    for (std::size_t i = 0; i + 1 < 3; ++i) {
      std::printf("m = %d, N = %d -> %d: order %.2f (period), %.2f (amplitude)\n", m, st.ntst[i],
                  st.ntst[i + 1], observed_order(et[i], et[i + 1]),
                  observed_order(ea[i], ea[i + 1]));
      EXPECT_NEAR(observed_order(et[i], et[i + 1]), 2 * m, 0.5) << "period, m = " << m;
      // The amplitude's extrema lie between mesh points, where the polynomial has order m + 1
      // only; their values come from a Gauss step from the mesh point before each (measure,
      // collocation_problem.hpp), which keeps 2m (measured 3.95, 3.97 for m = 2 and 6.02, 5.84
      // for m = 3; the polynomial's own values gave 5.6, 5.6 and 5.3, 6.9).
      EXPECT_NEAR(observed_order(ea[i], ea[i + 1]), 2 * m, 0.5) << "amplitude, m = " << m;
    }
  }
}

// solve_cycle_at from an orbit far from the target parameter: the S3 cycle (sigma2 = 50, the end of
// the segmented branch) solved at sigma2 = 65, where the stick phase is shorter. Newton from the
// sigma2 = 50 orbit does not converge at 65 directly; the solve walks there in the parameter
// (cycle_driver.hpp, walk_to), anchoring the crossings on the way. Oracle: the event-located
// simulation's period at 65.
TEST(SegmentedCycle, SolveAtAFarParameterWalksThere) {
  const CycleRun& run = s2_branch(200, true);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 65.0);
  const SimulationResult sim = simulated_cycle(p, paper_initial_state(p), 100.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  f.segments = true;
  const CycleSolve s = solve_cycle_at<3>(f.field, run.branch.last, 65.0, f.options(200));
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.orbit.param, 65.0);
  EXPECT_EQ(s.point.crossings, 2);
  EXPECT_LT(s.point.kink_offset, 1e-12);
  EXPECT_TRUE(s.point.stable);
  // N = 200, m = 4, segmented: ~1e-12 relative in T at 50 (bench/README.md); 1e-10 here.
  EXPECT_NEAR(s.point.period / sim.cycle.period, 1.0, 1e-10);
}

// The segmented solution (the crossings' times as Newton unknowns with event conditions) against
// the aligned one (mesh points moved onto the crossings by re-solving): at a fixed parameter both
// are the discrete solution with the crossings on mesh points, so on the same meshes their periods
// agree to the Newton tolerance, and both converge at order 2m (the errors: docs/periodic.md).
TEST(SegmentedCycle, SegmentsAndTheAlignedMeshGiveTheSameDiscreteSolution) {
  const CycleRun& run = s2_branch(200);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  const Parameters p = Parameters().with("sigma2", 50.0);
  FieldOf<BeltLuGre> seg(BeltLuGre(), p, "sigma2"), aligned(BeltLuGre(), p, "sigma2");
  seg.segments = true;
  aligned.segments = false;
  for (int m : {2, 3, 4}) {
    const int n0 = m == 4 ? 50 : 100;
    const OrderStudy a = mesh_doubling(seg, run.branch.last, n0, m);
    const OrderStudy b = mesh_doubling(aligned, run.branch.last, n0, m);
    ASSERT_EQ(a.period.size(), 3u);
    ASSERT_EQ(b.period.size(), 3u);
    std::vector<double> et;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(a.crossings[i], 2) << "N = " << a.ntst[i];
      EXPECT_NEAR(a.period[i], b.period[i], 1e-11) << "m = " << m << ", N = " << a.ntst[i];
      et.push_back(std::abs(a.period[i] - s3_period));
      std::printf("segments m = %d, N = %d: period %.16g, error %.3e (aligned: %.3e)\n", m,
                  a.ntst[i], a.period[i], et.back(), std::abs(b.period[i] - s3_period));
    }
    for (std::size_t i = 0; i + 1 < 3; ++i)
      EXPECT_NEAR(observed_order(et[i], et[i + 1]), 2 * m, m == 4 ? 1.5 : 0.5) << "m = " << m;
    if (m == 4) {
      EXPECT_LT(et.back(), 1e-10 * s3_period);  // N = 200, m = 4: the defaults
    }
  }
}

// The branch with segments (CycleOptions::segments, the default) from S2's Hopf point to
// sigma2 = 50: past the top of the canard explosion every point has its crossings as segment ends
// to rounding, Newton takes at most 5 iterations there, and the period at 50 is the simulation's
// to 1e-10; the fold and the grazing point are those of the aligned branch to 1e-11.
TEST(SegmentedCycle, TheBranchPastGrazingIsSegmented) {
  const CycleRun& run = s2_branch(200, true);
  ASSERT_EQ(run.branch.status, CycleStatus::reached_end) << run.branch.message;
  int segmented = 0;
  for (const CyclePoint& q : run.branch.points) {
    if (q.crossings == 0 || q.param > 86.9043) continue;  // (docs/periodic.md: the canard's top)
    EXPECT_EQ(q.crossings, 2) << q.param;
    EXPECT_LT(q.kink_offset, 1e-12) << q.param;
    EXPECT_LE(q.newton_iterations, 5) << q.param;
    ++segmented;
  }
  EXPECT_GE(segmented, 10);
  EXPECT_NEAR(run.branch.points.back().period / s3_period, 1.0, 1e-10);
  const CycleRun& aligned = s2_branch(200);
  for (const CycleEvent e : {CycleEvent::fold, CycleEvent::grazing}) {
    std::vector<double> a, b;
    for (const auto& sp : run.branch.special)
      if (sp.type == e) a.push_back(sp.point.param);
    for (const auto& sp : aligned.branch.special)
      if (sp.type == e) b.push_back(sp.point.param);
    ASSERT_EQ(a.size(), 1u) << to_string(e);
    ASSERT_EQ(b.size(), 1u) << to_string(e);
    EXPECT_NEAR(a[0], b[0], 1e-11) << to_string(e);
  }
}

// The S2 branch the other way round: from the stable stick-slip cycle at sigma2 = 50 up towards
// the canard explosion, where the stretch with v_r < 0 shrinks to a tangency (grazing) and the two
// crossings merge and vanish: the segmented steps fail there and are retried without anchors
// (cycle_driver.hpp, trial). The grazing point is that of the branch from the Hopf point
// (s2_branch(200, true)) to 1e-10 in sigma2.
TEST(SegmentedCycle, TheBranchFromStickSlipUpToGrazingFindsIt) {
  const CycleRun& fwd = s2_branch(200, true);
  ASSERT_EQ(fwd.branch.status, CycleStatus::reached_end) << fwd.branch.message;
  const Parameters p;
  FieldOf<BeltLuGre> f(BeltLuGre(), p, "sigma2");
  f.segments = true;
  CycleOptions o = f.options(200);
  o.adapt_every = CycleOptions{}.adapt_every;
  o.newton_tol = CycleOptions{}.newton_tol;
  o.param_scale = 0.1 * fwd.hopf.value;  // as cycles() sets it
  o.max_steps = 80;  // past the grazing (measured: after point 50 or so)
  const BeltLuGre* mp = &f.model;
  const auto pb = promote<double>(f.model, p.data());
  const std::size_t w = f.which;
  o.grazing = [mp, pb, w](const PeriodicOrbit& orb, const CyclePoint& pt) {
    return generic::min_relative_velocity(*mp, pb.data(), w, orb, pt);
  };
  const CycleBranch up = continue_cycles<3>(f.field, fwd.branch.last, +1.0, o);
  ASSERT_EQ(up.status, CycleStatus::max_steps) << up.message;
  double fwd_grazing = NAN;
  for (const auto& sp : fwd.branch.special)
    if (sp.type == CycleEvent::grazing) fwd_grazing = sp.point.param;
  const CycleSpecialPoint* grazing = nullptr;
  for (const auto& sp : up.special)
    if (sp.type == CycleEvent::grazing && grazing == nullptr) grazing = &sp;
  ASSERT_NE(grazing, nullptr);
  std::printf("up: grazing at %.12f (from the Hopf point: %.12f), after point %zu of %zu\n",
              grazing->point.param, fwd_grazing, grazing->after, up.points.size());
  EXPECT_TRUE(grazing->refined);
  EXPECT_NEAR(grazing->point.param, fwd_grazing, 1e-10);  // measured 7.7e-11
  // Stick-slip (two crossings, as segment ends) up to the grazing, smooth (none) after it.
  for (std::size_t i = 0; i <= grazing->after; ++i) {
    EXPECT_EQ(up.points[i].crossings, 2) << i;
    // Segment ends to rounding, except on the top of the canard explosion (T from 3.49 to 3.86 s,
    // docs/periodic.md: J0 is singular to rounding there; measured: 4 points, offsets 1e-4).
    if (up.points[i].period < 3.45) EXPECT_LT(up.points[i].kink_offset, 1e-12) << i;
  }
  ASSERT_LT(grazing->after + 1, up.points.size());
  EXPECT_EQ(up.points[grazing->after + 1].crossings, 0);
}

// belt_chain of two LuGre blocks. At the default coupling (kc = 20) the stable stick-slip cycle at
// sigma2 = 50 is the synchronous one (both blocks move as the single belt: their crossings of
// v_r = 0 coincide, a degenerate case); with kc = 5 at sigma2 = 20 the simulation from an
// anti-phase start settles on an asymmetric stable cycle on which each contact crosses v_r = 0
// at its own times (8 crossings). Oracle: Richardson-style differences |T_N - T_2N| on N, 2N,
// 4N, 8N (the event-located simulation's period drifts by 3e-7 between 300 s runs there: its
// section returns do not settle to the accuracy needed).
TEST(SegmentedCycle, TwoContactChainConvergesAtOrderTwoM) {
  const Model chain = make_model("belt_chain", {{"blocks", "2"}, {"friction", "lugre"}});
  std::vector<double> v = chain.parameter_set().defaults();
  const Parameters single;
  for (std::size_t i = 0; i < single.size(); ++i)
    if (const auto j = chain.parameter_set().find(single.name(i))) v[*j] = single[i];
  const Parameters p = chain.parameters(v).with("sigma2", 20.0).with("kc", 5.0);
  Eigen::VectorXd w0 = equilibrium(p);
  w0(0) += 2e-3;  // anti-phase start
  w0(3) -= 2e-3;
  const SimulationResult sim = simulated_cycle(p, w0, 300.0);
  ASSERT_EQ(sim.attractor, AttractorKind::cycle);
  EXPECT_EQ(sim.cycle.switchings, 8);
  const PeriodicOrbit guess =
      orbit_from_simulation(p, sim.cycle.section_state, sim.cycle.period, 200, 4);
  // First the mesh points moved onto the crossings by re-solving (segments off), then segments.
  FieldOf<ChainLuGre> f(ChainLuGre(2), p, "sigma2");
  f.segments = false;
  CycleOptions o = f.options(200);
  o.adapt_every = 3;  // the reference orbit on an adapted mesh
  const CycleSolve ref = solve_cycle_at<Eigen::Dynamic>(f.field, guess, 20.0, o);
  ASSERT_TRUE(ref.converged);
  EXPECT_TRUE(ref.point.stable);
  EXPECT_EQ(ref.point.crossings, 8);
  // Asymmetric: the blocks' states differ, and each contact sticks (v_r < 0 somewhere).
  const Eigen::VectorXd s = ref.orbit.at(0.0);
  EXPECT_GT(std::abs(s(0) - s(3)), 1e-6);
  EXPECT_LT(p["vb"] - ref.point.max(1), 0.0);
  EXPECT_LT(p["vb"] - ref.point.max(4), 0.0);
  // The simulation's period (2.8052208 s at 300 s; 2.8052211 s after 300 s more) agrees with the
  // collocation's (2.80522152 s) to its own drift.
  EXPECT_NEAR(sim.cycle.period, ref.point.period, 1e-6);
  // m = 2 from N = 200 (4 meshes, 2 orders); m = 3 from N = 400 (3 meshes: from 200 the first
  // difference is not yet asymptotic, order 3.4; beyond 1600 the differences near 1e-13).
  for (const auto& [m, n0, levels] : {std::array{2, 200, 4}, std::array{3, 400, 3}}) {
    const OrderStudy st = mesh_doubling(f, ref.orbit, n0, m, levels);
    ASSERT_EQ(int(st.period.size()), levels);
    std::vector<double> d, da;
    for (int i = 0; i < levels; ++i) {
      EXPECT_EQ(st.crossings[i], 8) << "N = " << st.ntst[i];
      std::printf("chain m = %d, N = %d: T = %.16g, A = %.16g\n", m, st.ntst[i], st.period[i],
                  st.amplitude[i]);
      if (i > 0) d.push_back(std::abs(st.period[i - 1] - st.period[i]));
      if (i > 0) da.push_back(std::abs(st.amplitude[i - 1] - st.amplitude[i]));
    }
    for (std::size_t i = 0; i + 1 < d.size(); ++i) {
      std::printf("chain m = %d: |T_N - T_2N| %.3e, %.3e: order %.2f; |A_N - A_2N| %.3e, %.3e: "
                  "order %.2f\n", m, d[i], d[i + 1], observed_order(d[i], d[i + 1]), da[i],
                  da[i + 1], observed_order(da[i], da[i + 1]));
      EXPECT_GT(d[i + 1], 1e-13);  // above rounding (T to ~1e-15; measured >= 1.5e-12)
      EXPECT_NEAR(observed_order(d[i], d[i + 1]), 2 * m, 0.5) << "m = " << m << ", i = " << i;
      EXPECT_GT(da[i + 1], 1e-17);  // above rounding (the amplitude is ~1e-3 m)
      EXPECT_NEAR(observed_order(da[i], da[i + 1]), 2 * m, 0.5) << "amplitude, m = " << m;
    }
  }
  // With segments: all 8 crossings are segment ends, and the period converges at order 4 for
  // m = 2 to the same value (measured: differences 5.8e-7, 3.3e-8, 2.1e-9, orders 4.16, 3.96; for
  // m = 3 from N = 400 the finer difference, 5.5e-13, is too close to the floor for an order).
  FieldOf<ChainLuGre> fs(ChainLuGre(2), p, "sigma2");
  fs.segments = true;
  CycleOptions os = fs.options(200);
  os.adapt_every = 3;
  const CycleSolve rs = solve_cycle_at<Eigen::Dynamic>(fs.field, guess, 20.0, os);
  ASSERT_TRUE(rs.converged);
  EXPECT_EQ(rs.point.crossings, 8);
  EXPECT_LT(rs.point.kink_offset, 1e-12);
  const OrderStudy st = mesh_doubling(fs, rs.orbit, 200, 2, 4);
  ASSERT_EQ(st.period.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(st.crossings[i], 8) << "N = " << st.ntst[i];
  const double d0 = std::abs(st.period[0] - st.period[1]), d1 = std::abs(st.period[1] - st.period[2]),
               d2 = std::abs(st.period[2] - st.period[3]);
  EXPECT_NEAR(observed_order(d0, d1), 4, 0.5);
  EXPECT_NEAR(observed_order(d1, d2), 4, 0.5);
  EXPECT_NEAR(st.period[3], ref.point.period, 1e-8);  // the aligned reference (N = 200, m = 4)
}

}  // namespace
}  // namespace stickslip
