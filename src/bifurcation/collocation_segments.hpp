// The hybrid segments' rows of the collocation problem (collocation_problem.hpp's file comment):
// the event conditions g_(c_k)(u(a_k), mu) = 0, the anchors' columns U and the Schur complement
// V Z of the extended Newton system.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
inline bool CollocationProblem<N>::border_segments(const Vec& x, Vec& res) {
  const int S = ns(), n0 = nb();
  const double period = x(it()), mu = x(imu());
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n0, S);
  for (int p = 0; p <= S; ++p)
    for (int j = piece_start(p); j < piece_end(p); ++j) {
      // h_j = (a_R - a_L) (xi_(j+1) - xi_j): d h_j / d a_R = dxi, d h_j / d a_L = -dxi; the
      // collocation rows dk - h_j T f have d/dh_j = -T f.
      // (xi_ of a piece's last point is 0, the start of the next piece: its own fraction is 1.)
      const double dxi = (j + 1 == piece_end(p) ? 1.0 : xi_[std::size_t(j + 1)]) - xi_[std::size_t(j)];
      for (int k = 0; k < m_; ++k) {
        const VecN col = -period * dxi * fstore_.col(j * m_ + k);
        if (p > 0) u.col(p - 1).template segment<N>((j * m_ + k) * nn(), nn()) -= col;
        if (p < S) u.col(p).template segment<N>((j * m_ + k) * nn(), nn()) += col;
      }
    }
  zcols_.resize(n0, S);
  for (int k = 0; k < S; ++k) zcols_.col(k) = solve_base(u.col(k));
  vrows_ = Eigen::MatrixXd::Zero(S, n0);
  const auto v = nodes_of(x);
  VecN grad(nn());
  for (int k = 0; k < S; ++k) {
    const int q = anchors_[k] * m_;
    double dmu = 0;
    res(n0 + k) = switching_gradient(v.col(q), mu, events_[k], grad, &dmu);
    vrows_.row(k).template segment<N>(q * nn(), nn()) = grad.transpose();
    vrows_(k, imu()) = dmu;
  }
  const Eigen::MatrixXd schur = vrows_ * zcols_;
  if (!schur.allFinite() || !res.tail(S).allFinite()) return false;
  schur_lu_.compute(schur);
  return schur_lu_.isInvertible();
}

template <int N>
inline double CollocationProblem<N>::switching_gradient(const VecN& v, double mu, int c, VecN& grad,
                                                        double* dmu) const {
  auto g = [&](const VecN& vv, double m) { return switching_value(vv, m, c); };
  VecN vp = v;
  for (int i = 0; i < nn(); ++i) {
    const double d = 1e-6 * std::max(1.0, std::abs(v[i]));
    vp[i] = v[i] + d;
    const double gp = g(vp, mu);
    vp[i] = v[i] - d;
    const double gm = g(vp, mu);
    vp[i] = v[i];
    grad[i] = (gp - gm) / (2 * d);
  }
  if (dmu) {
    const double d = 1e-6 * std::max(1.0, std::abs(mu));
    *dmu = (g(v, mu + d) - g(v, mu - d)) / (2 * d);
  }
  return g(v, mu);
}

template <int N>
inline double CollocationProblem<N>::switching_value(const VecN& v, double mu, int c) const {
  Eigen::VectorXd w(nn());
  for (int i = 0; i < nn(); ++i) w[i] = scale_[i] * v[i];
  opt_.switching(w, mu, gbuf_);
  return gbuf_(c);
}

}  // namespace detail

}  // namespace stickslip
