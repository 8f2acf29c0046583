// The measures of a point of the collocation problem (collocation_problem.hpp): its extrema (by a
// Gauss step from the mesh point before each), its multipliers and its error estimates on the
// halved mesh.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
inline void CollocationProblem<N>::estimate(const Vec& x, CyclePoint& p) {
  if (!opt_.error_estimate || ntst() < 4) return;
  sync(x);
  const std::vector<double> fine = mesh_;
  const std::vector<int> fine_anchors = anchors_, fine_events = events_;
  const std::vector<double> fine_xi = xi_;  // (set_mesh would recompute it to within an ulp)
  const std::vector<double> k = kinks(x);
  const std::vector<double> coarse = halved_mesh(mesh_, k);
  const double mu = x(imu());  // (imu() moves with the mesh size)
  // The coarse problem has the same segments (its anchors on the same crossings) when x has.
  std::vector<int> ca = ns() > 0 ? points_on(coarse, k) : std::vector<int>{};
  if (ca.size() != anchors_.size()) ca.clear();
  Vec xc = remesh(x, coarse, ca);
  set_mesh(coarse, ca, ca.empty() ? std::vector<int>{} : fine_events);
  Vec a = Vec::Zero(nv());
  a(imu()) = 1;
  // One Newton step from the fine solution: the fine and coarse solutions differ by d (the
  // coarse error, small), so one step lands within O(d^2) of the coarse solution, and the
  // change it makes is d to relative O(d). (Newton to convergence cost 3.7 factorisations per
  // point here, for the same estimate to 1e-3 of itself.)
  const Vec ref = xc;
  Vec res;
  bool ok = linearize(xc, phase_row(ref), a, mu, res, nullptr);
  if (ok) {
    const Vec dx = solve(res);
    ok = dx.allFinite();
    if (ok) xc -= dx;
  }
  const int its = 1;
  if (ok && xc(it()) > 0) {
    const CyclePoint q = measure(xc, false);
    p.period_error = std::abs(q.period - p.period);
    p.max_error = (q.max - p.max).cwiseAbs();
    p.min_error = (q.min - p.min).cwiseAbs();
    p.grazing_error = std::abs(q.grazing_value - p.grazing_value);
  }
  estimate_iterations_ += its;
  set_mesh(fine, fine_anchors, fine_events);
  xi_ = fine_xi;  // the estimate leaves the branch alone, to the bit
}

template <int N>
inline CyclePoint CollocationProblem<N>::measure(const Vec& x, bool multipliers) const {
  CyclePoint p;
  const PeriodicOrbit o = orbit(x);
  p.param = o.param;
  p.period = o.period;
  // The extrema's times from the polynomials, their values by a Gauss step from the mesh point
  // before each (gauss_step_to): order 2m, not the polynomials' m + 1 between mesh points.
  Eigen::MatrixXd where;
  Eigen::MatrixXd ext = piecewise_extrema(o.mesh, o.nodes, o.ncol, &where);
  VecN u(nn());
  for (int c = 0; c < nn(); ++c)
    for (int e = 0; e < 2; ++e)
      if (gauss_step_to(x, where(c, e), u)) ext(c, e) = scale_[c] * u[c];
  p.max = ext.col(0);
  p.min = ext.col(1);
  p.ntst = ntst();
  if (multipliers) {
    double ld = 0, sg = 1;
    const Eigen::MatrixXd mono = monodromy(x, &ld, &sg);
    if (forced()) {
      // The time's row and column are e_t (dt/dt = 1 depends on nothing): the other states' block
      // has the multipliers, and det M is its determinant.
      const int ts = opt_.time_state, k = nn() - 1;
      Eigen::MatrixXd mx(k, k);
      for (int r = 0, rr = 0; r < nn(); ++r) {
        if (r == ts) continue;
        for (int c = 0, cc = 0; c < nn(); ++c)
          if (c != ts) mx(rr, cc++) = mono(r, c);
        ++rr;
      }
      classify_forced_multipliers(mx, p, ld, sg);
    } else {
      classify_multipliers(mono, p, ld, sg);
    }
  }
  if (opt_.grazing) p.grazing_value = opt_.grazing(o, p);
  if (opt_.reversal) p.reversal_margin = opt_.reversal(o, p);
  return p;
}

template <int N>
inline bool CollocationProblem<N>::gauss_step_to(const Vec& x, double t, VecN& out) const {
  const auto v = nodes_of(x);
  const double period = x(it()), mu = x(imu());
  const int n = nn();
  int j = int(std::upper_bound(mesh_.begin(), mesh_.end(), t) - mesh_.begin()) - 1;
  j = std::clamp(j, 0, ntst() - 1);
  const double tau = t - mesh_[j], hj = mesh_[j + 1] - mesh_[j];
  const VecN u0 = v.col(j * m_);
  if (!(tau > 0)) {
    out = u0;
    return true;
  }
  const Eigen::VectorXd& c = tab_.gauss;
  const Eigen::VectorXd& w = tab_.gauss_weights;  // the Butcher weights b
  const Eigen::MatrixXd& A = tab_.gauss_butcher;
  const double step = tau * period;  // dv/dt = T f in the mesh's time (residual: dk - h T f)
  Eigen::MatrixXd Y(n, m_), F(n, m_);
  for (int i = 0; i < m_; ++i)  // the start: the collocation polynomial at the stages
    Y.col(i) = v.middleCols(j * m_, m_ + 1) * lagrange_values(m_, tau * c[i] / hj);
  VecN f(n), jmu(n);
  MatN jv(n, n);
  // Chord iterations: the stage Jacobian I - step (A kron J) once, at the start (within
  // O(h^(m+1)) of the stages, so the iterations contract fast); then values only.
  Eigen::MatrixXd G = Eigen::MatrixXd::Identity(n * m_, n * m_);
  for (int k = 0; k < m_; ++k) {
    const VecN yk = Y.col(k);
    eval(yk, mu, f, jv, jmu);
    F.col(k) = f;
    for (int i = 0; i < m_; ++i) G.block(i * n, k * n, n, n) -= step * A(i, k) * jv;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(G);
  Eigen::VectorXd R(n * m_);
  for (int iter = 0; iter < 20; ++iter) {
    for (int i = 0; i < m_; ++i)
      R.segment(i * n, n) = Y.col(i) - u0 - step * F * A.row(i).transpose();
    const Eigen::VectorXd d = lu.solve(R);
    if (!d.allFinite()) return false;
    for (int i = 0; i < m_; ++i) Y.col(i) -= d.segment(i * n, n);
    for (int k = 0; k < m_; ++k) {
      value_scaled(Y.col(k), mu, f);
      F.col(k) = f;
    }
    if (d.lpNorm<Eigen::Infinity>() <= 1e-13 * (1 + Y.lpNorm<Eigen::Infinity>())) {
      out = u0 + step * F * w;
      return out.allFinite();
    }
  }
  return false;
}

}  // namespace detail

}  // namespace stickslip
