// What the collocation tests of stick-slip cycles share (test_cycle_segments.cpp,
// test_cycle_segments_branches.cpp): the S3 period, the S2 branch per mesh size (computed once per
// process), the simulated cycle, a model's field as the collocation sees it, meshes, order studies
// and the multipliers of a monodromy matrix.
#pragma once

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


namespace stickslip::cycle_tests {

using BeltLuGre = models::Belt<models::LuGre>;         // the default model's type
using ChainLuGre = models::BeltChain<models::LuGre>;  // belt_chain(friction=lugre)

// 2.754838088669713 s: the period of the event-located simulation of S3 (sigma2 = 50, Table 1
// otherwise; dop853 at rtol 1e-12, docs/periodic.md "Grazing and the non-smooth field"; also
// tests/test_cycle_convergence.cpp).
inline constexpr double s3_period = 2.754838088669713;

// The branch from the Hopf point at S2 (sigma2 = 86.7572) down to sigma2 = 50, per mesh size
// (computed once per process: several tests use it).
inline const CycleRun& s2_branch(int ntst) {
  static std::map<int, CycleRun> cache;
  auto it = cache.find(ntst);
  if (it == cache.end()) {
    CycleOptions opt;
    opt.ntst = ntst;
    opt.param_end = 50;
    it = cache.emplace(ntst, cycles(Parameters(), "sigma2", 86.76, opt)).first;
  }
  return it->second;
}

// The event-located simulation (dop853, rtol 1e-12: it lands on every crossing of v_r = 0, so it
// keeps its order through the kinks) of p's model from w0, measured on its converged cycle.
inline SimulationResult simulated_cycle(const Parameters& p, const Eigen::VectorXd& w0, double t_end) {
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
  CycleOptions options(int ntst) const {
    CycleOptions o;
    o.ntst = ntst;
    o.adapt_every = 0;  // the mesh stays the one given (doubled), except for the crossings
    o.error_estimate = false;
    o.continuation.newton.tolerance = 1e-12;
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
inline PeriodicOrbit on_mesh(const PeriodicOrbit& o, const std::vector<double>& mesh, int m) {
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
inline PeriodicOrbit doubled(const PeriodicOrbit& o) {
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
inline PeriodicOrbit orbit_from_simulation(const Parameters& p, const Eigen::VectorXd& w, double t, int n,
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
inline Eigen::MatrixXd monodromy_by_differences(const Parameters& p, const Eigen::VectorXd& w, double t,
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
inline double divergence_integral(const Parameters& p, const Eigen::VectorXd& w, double t, int n) {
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
inline std::vector<std::complex<double>> nontrivial(const Eigen::MatrixXd& mono) {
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

inline double trivial_distance(const Eigen::MatrixXd& mono) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(mono, false);
  double best = INFINITY;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    best = std::min(best, std::abs(es.eigenvalues()(i) - 1.0));
  return best;
}

inline std::vector<std::complex<double>> nontrivial(const CyclePoint& p) {
  std::vector<std::complex<double>> out;
  for (std::size_t i = 0; i < p.multipliers.size(); ++i)
    if (int(i) != p.trivial) out.push_back(p.multipliers[i]);
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return out;
}

inline double observed_order(double coarse, double fine) { return std::log2(coarse / fine); }

// The stable stick-slip cycle S3 (sigma2 = 50): its collocation multipliers (the branch's end
// point, N = 200) against the eigenvalues of the flow map's Jacobian over one period, by central
// differences of the event-located simulation started on its own converged cycle.
// Measured (current code): collocation nontrivial multipliers -4.18e-10 and -1.7e-124 (trivial

}  // namespace stickslip::cycle_tests
