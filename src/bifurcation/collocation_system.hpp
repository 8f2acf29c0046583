// The collocation system of the problem (collocation_problem.hpp): the residual (the collocation
// equations, periodicity, the integral phase condition and one linear constraint), its Jacobian
// condensed interval by interval and factorised by CyclicBorderedSolver, and Newton on it.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
inline bool CollocationProblem<N>::tangent_at(const Vec& x, const Vec& dir, Vec& t, int& its) {
  const Vec a = weighted(dir);
  Vec xx = x;
  return newton(xx, phase_row(x), a, a.dot(x), its, &t);
}

template <int N>
inline bool CollocationProblem<N>::resolve_at(Vec& x, double mu, int& its) {
  Vec a = Vec::Zero(nv());
  a(imu()) = 1;
  const Vec ref = x;
  return newton(x, phase_row(ref), a, mu, its, nullptr);
}

template <int N>
inline double CollocationProblem<N>::period_residual(const Vec& x) const {
  return x(it()) - opt_.period_multiple * opt_.forced_period(x(imu()), nullptr);
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::forced_row(const Vec& x) const {
  Vec p = Vec::Zero(nv());
  double dperiod = 0;
  opt_.forced_period(x(imu()), &dperiod);
  p(it()) = 1;
  p(imu()) = -opt_.period_multiple * dperiod;
  return p;
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::phase_row(const Vec& ref) const {
  if (forced()) return forced_row(ref);
  Vec p = Vec::Zero(nv());
  const auto vr = nodes_of(ref);
  for (int j = 0; j < ntst(); ++j) {
    // h_j (1/h_j) cancels: sum_k w_k l_i(c_k) sum_r l_r'(c_k) v_ref,r
    const Eigen::MatrixXd dref = vr.middleCols(j * m_, m_ + 1) * tab_.lder.transpose();  // nn() x m
    for (int i = 0; i <= m_; ++i) {
      VecN acc = VecN::Zero(nn());
      for (int k = 0; k < m_; ++k) acc += tab_.gauss_weights(k) * tab_.lval(k, i) * dref.col(k);
      p.template segment<N>((j * m_ + i) * nn(), nn()) += acc;
    }
  }
  return p;
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::weighted(const Vec& t) const {
  Vec a(nv());
  for (int g = 0; g < nodes(); ++g) a.template segment<N>(g * nn(), nn()) = weights_(g) * t.template segment<N>(g * nn(), nn());
  a(it()) = t(it()) / (ts_ * ts_);
  a(imu()) = t(imu()) / (ms_ * ms_);
  a.tail(ns()).setZero();  // the anchors follow the orbit: no weight of their own
  return a;
}

template <int N>
inline bool CollocationProblem<N>::linearize(const Vec& x, const Vec& phase_in, const Vec& a, double b, Vec& res,
                                             Eigen::MatrixXd* /*unused*/) {
  if (!sync(x)) return false;
  // A forced field's period row is T - k T_f(mu): its gradient at this iterate.
  const Vec forced_phase = forced() ? forced_row(x) : Vec();
  const Vec& phase = forced() ? forced_phase : phase_in;
  const int n = nv(), nt = ntst();
  const int ni = (m_ - 1) * nn(), no = 2 * nn() + 2;
  res.resize(n);
  res.tail(ns()).setZero();  // the events' rows: border_segments
  const double period = x(it()), mu = x(imu());
  const auto v = nodes_of(x);
  qr_.resize(nt);
  ecoef_.resize(nt);
  phase_ = phase;
  arc_ = a;
  Eigen::MatrixXd ci(m_ * nn(), ni);
  Eigen::MatrixXd co(m_ * nn(), no);
  Eigen::MatrixXd reduced;
  VecN f(nn()), jmu(nn());
  MatN jv(nn(), nn());
  const int red = reduced_size();
  blocks_.resize(std::size_t(nt));
  if (ns() > 0) fstore_.resize(nn(), nt * m_);
  Vec rphase = Vec::Zero(red), rarc = Vec::Zero(red);
  for (int j = 0; j < nt; ++j) {
    const double h = mesh_[j + 1] - mesh_[j];
    const auto vj = v.middleCols(j * m_, m_ + 1);
    co.setZero();
    for (int k = 0; k < m_; ++k) {
      const VecN vk = vj * tab_.lval.row(k).transpose();
      const VecN dk = vj * tab_.lder.row(k).transpose();
      eval(vk, mu, f, jv, jmu);
      res.template segment<N>((j * m_ + k) * nn(), nn()) = dk - h * period * f;
      if (ns() > 0) fstore_.col(j * m_ + k) = f;
      for (int i = 0; i <= m_; ++i) {
        const MatN blk =
            tab_.lder(k, i) * MatN::Identity(nn(), nn()) -
            (h * period * tab_.lval(k, i)) * jv;
        if (i == 0)
          co.template block<N, N>(k * nn(), 0, nn(), nn()) = blk;
        else if (i == m_)
          co.template block<N, N>(k * nn(), nn(), nn(), nn()) = blk;
        else
          ci.template block<N, N>(k * nn(), (i - 1) * nn(), nn(), nn()) = blk;
      }
      co.col(2 * nn()).template segment<N>(k * nn(), nn()) = -h * f;
      co.col(2 * nn() + 1).template segment<N>(k * nn(), nn()) = -h * period * jmu;
    }
    // Interior nodes: dI = R^-1 (Q^T r)_top - E dO with E = R^-1 (Q^T C_O)_top; the condensed
    // rows of interval j, on the columns v_j, v_(j+1), T, mu (collocation.hpp).
    condense_interval(ci, co, qr_[j], ecoef_[j], reduced, scratch_);
    blocks_[std::size_t(j)] = reduced;
    const int cols[4] = {j * nn(), (j + 1) * nn(), red - 2, red - 1};
    // Phase and constraint rows: the interior part folded onto the outer unknowns.
    const Eigen::Matrix<double, kOuter, 1> pe = -(ecoef_[j].transpose() * phase.segment((j * m_ + 1) * nn(), ni));
    const Eigen::Matrix<double, kOuter, 1> ae = -(ecoef_[j].transpose() * a.segment((j * m_ + 1) * nn(), ni));
    for (int c = 0; c < 2 * nn(); ++c) {
      rphase(cols[c / nn()] + c % nn()) += pe(c);
      rarc(cols[c / nn()] + c % nn()) += ae(c);
    }
    rphase(red - 2) += pe(2 * nn());
    rphase(red - 1) += pe(2 * nn() + 1);
    rarc(red - 2) += ae(2 * nn());
    rarc(red - 1) += ae(2 * nn() + 1);
  }
  for (int jm = 0; jm <= nt; ++jm) {
    rphase.template segment<N>(jm * nn(), nn()) += phase.template segment<N>(jm * m_ * nn(), nn());
    rarc.template segment<N>(jm * nn(), nn()) += a.template segment<N>(jm * m_ * nn(), nn());
  }
  rphase(red - 2) += phase(it());
  rphase(red - 1) += phase(imu());
  rarc(red - 2) += a(it());
  rarc(red - 1) += a(imu());
  // Boundary conditions v(0) - v(1) = 0.
  boundary_rows(x, phase, a, b, res);
  if (!res.allFinite() || !rphase.allFinite() || !rarc.allFinite()) return false;
  typename Solver::Block closing = Solver::Block::Zero(nn(), 2 * nn() + 2);
  closing.template leftCols<N>(nn()).setIdentity();
  closing.template middleCols<N>(nn(), nn()) = -MatN::Identity(nn(), nn());
  // A forced field's time: t(0) = 0 in place of its periodicity (boundary_rows).
  if (forced()) closing(opt_.time_state, nn() + opt_.time_state) = 0;
  typename Solver::Border border(2, red);
  border.row(0) = rphase.transpose();
  border.row(1) = rarc.transpose();
  ++factorizations_;
  if (!solver_.factorize(blocks_, closing, border)) return false;
  return ns() == 0 || border_segments(x, res);
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::solve(const Vec& rhs) {
  if (ns() == 0) return solve_base(rhs);
  const Vec a0 = solve_base(rhs.head(nb()));
  const Eigen::VectorXd y = schur_lu_.solve(vrows_ * a0 - rhs.tail(ns()));
  Vec dx(nv());
  dx.head(nb()) = a0 - zcols_ * y;
  dx.tail(ns()) = y;
  return dx;
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::solve_base(const Eigen::Ref<const Vec>& rhs) {
  const int nt = ntst(), ni = (m_ - 1) * nn(), red = reduced_size();
  const int bc = nt * m_ * nn();
  Vec rr(red);
  std::vector<Eigen::VectorXd>& top = top_;  // reused: no allocation per call
  top.resize(static_cast<std::size_t>(nt));
  double phase_rhs = rhs(bc + nn()), arc_rhs = rhs(bc + nn() + 1);
  for (int j = 0; j < nt; ++j) {
    condense_rhs(qr_[j], rhs.segment(j * m_ * nn(), m_ * nn()), top[j], tail_, vscratch_);
    rr.template segment<N>(j * nn(), nn()) = tail_;
    phase_rhs -= phase_.segment((j * m_ + 1) * nn(), ni).dot(top[j]);
    arc_rhs -= arc_.segment((j * m_ + 1) * nn(), ni).dot(top[j]);
  }
  rr.template segment<N>(nt * nn(), nn()) = rhs.segment(bc, nn());
  rr(red - 2) = phase_rhs;
  rr(red - 1) = arc_rhs;
  const Vec d = solver_.solve(rr);
  Vec dx(nb());
  for (int jm = 0; jm <= nt; ++jm) dx.template segment<N>(jm * m_ * nn(), nn()) = d.template segment<N>(jm * nn(), nn());
  dx(it()) = d(red - 2);
  dx(imu()) = d(red - 1);
  Eigen::Matrix<double, kOuter, 1> outer(2 * nn() + 2);
  for (int j = 0; j < nt; ++j) {
    outer << d.template segment<N>(j * nn(), nn()), d.template segment<N>((j + 1) * nn(), nn()), d(red - 2), d(red - 1);
    dx.segment((j * m_ + 1) * nn(), ni) = top[j] - ecoef_[j] * outer;
  }
  return dx;
}

template <int N>
inline bool CollocationProblem<N>::residual(const Vec& x, const Vec& phase, const Vec& a, double b,
                                            Vec& res) const {
  if (!sync(x)) return false;
  const int nt = ntst();
  res.resize(nv());
  const double period = x(it()), mu = x(imu());
  const auto v = nodes_of(x);
  for (int j = 0; j < nt; ++j) {
    const double h = mesh_[j + 1] - mesh_[j];
    const auto vj = v.middleCols(j * m_, m_ + 1);
    for (int k = 0; k < m_; ++k) {
      const VecN vk = vj * tab_.lval.row(k).transpose();
      const VecN dk = vj * tab_.lder.row(k).transpose();
      VecN u(nn()), r(nn());
      for (int c = 0; c < nn(); ++c) u[c] = scale_[c] * vk(c);
      field_.value(u, mu, r);
      for (int c = 0; c < nn(); ++c)
        res((j * m_ + k) * nn() + c) = dk(c) - h * period * r[c] / scale_[c];
    }
  }
  boundary_rows(x, phase, a, b, res);
  for (int k = 0; k < ns(); ++k) {
    res(nb() + k) = switching_value(v.col(anchors_[k] * m_), mu, events_[k]);
  }
  return res.allFinite();
}

template <int N>
inline void CollocationProblem<N>::boundary_rows(const Vec& x, const Vec& phase, const Vec& a, double b,
                                                 Vec& res) const {
  const int bc = ntst() * m_ * nn();
  for (int c = 0; c < nn(); ++c) res(bc + c) = x(c) - x((nodes() - 1) * nn() + c);
  res(bc + nn()) = phase.dot(x);
  if (forced()) {
    // t(0) = 0 (the time's collocation makes t(1) = T), and the period fixed by the forcing.
    res(bc + opt_.time_state) = x(opt_.time_state);
    res(bc + nn()) = period_residual(x);
  }
  res(bc + nn() + 1) = a.dot(x) - b;
}

template <int N>
inline bool CollocationProblem<N>::newton(Vec& x, const Vec& phase, const Vec& a, double b, int& iterations,
                                          Vec* tangent) {
  Vec res;
  double previous = INFINITY;
  bool reuse = false;  // use the last factorisation for this iteration
  bool fresh = false;  // the factorisation is at the iterate before the last update
  for (iterations = 1; iterations <= opt_.continuation.newton.max_iterations; ++iterations) {
    if (reuse) {
      if (!residual(x, phase, a, b, res)) return false;
      fresh = false;
    } else {
      if (!linearize(x, phase, a, b, res, nullptr)) return false;
      fresh = true;
    }
    Vec dx = solve(res);
    if (!dx.allFinite()) return false;
    // An anchor may not move by more than half the distance to its neighbours (the pieces
    // keep their order): the update is shortened as a whole (damped Newton; at a shallow
    // crossing the anchor is ill-determined, |d t| = |d g| / |g'|, and the first updates can
    // overshoot).
    for (int k = 0; k < ns(); ++k) {
      const double lo = k == 0 ? 0.0 : x(nb() + k - 1), hi = k + 1 == ns() ? 1.0 : x(nb() + k + 1);
      const double room = 0.5 * std::min(x(nb() + k) - lo, hi - x(nb() + k));
      if (std::abs(dx(nb() + k)) > room) dx *= room / std::abs(dx(nb() + k));
    }
    x -= dx;
    const double size = std::max({dx.head(it()).template lpNorm<Eigen::Infinity>(),
                                  std::abs(dx(it())) / ts_, std::abs(dx(imu())) / ms_,
                                  ns() > 0 ? dx.tail(ns()).template lpNorm<Eigen::Infinity>() : 0.0});
    // Converged when the update, or the next one predicted from the observed contraction
    // rate (the test of SUNDIALS' Newton solvers), is below the tolerance.
    const double rate = std::isfinite(previous) ? size / previous : 1.0;
    if (size * std::min(1.0, rate) < opt_.continuation.newton.tolerance) {
      if (tangent) {
        if (!fresh && !linearize(x, phase, a, b, res, nullptr)) return false;
        Vec e = Vec::Zero(nv());
        e(nb() - 1) = 1;  // the arclength row
        *tangent = solve(e);
      }
      return x(it()) > 0 && sync(x);
    }
    if (iterations > 2 && size > 2 * previous) return false;  // diverging
    reuse = size < opt_.chord_below && size < 0.1 * previous;
    previous = size;
  }
  return false;
}

}  // namespace detail

}  // namespace stickslip
