// The monodromy matrix of the collocation problem (collocation_problem.hpp): the product of the
// intervals' transfer matrices, with the saltation matrix (floquet.hpp) at each anchored crossing.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
inline Eigen::MatrixXd CollocationProblem<N>::monodromy(const Vec& x, double* log_det,
                                                        double* det_sign) const {
  sync(x);
  double ld = 0, sg = 1;
  int next_anchor = 0;
  const double period = x(it()), mu = x(imu());
  const auto v = nodes_of(x);
  MatN mono = MatN::Identity(nn(), nn());
  Eigen::MatrixXd block(m_ * nn(), (m_ + 1) * nn());
  VecN f(nn()), jmu(nn());
  MatN jv(nn(), nn());
  for (int j = 0; j < ntst(); ++j) {
    const double h = mesh_[j + 1] - mesh_[j];
    const auto vj = v.middleCols(j * m_, m_ + 1);
    if (next_anchor < ns() && anchors_[next_anchor] == j) {
      const MatN salt = saltation_at(x, next_anchor++);
      const double ds = salt.determinant();
      ld += std::log(std::abs(ds));
      if (ds < 0) sg = -sg;
      mono = salt * mono;
    }
    for (int k = 0; k < m_; ++k) {
      const VecN vk = vj * tab_.lval.row(k).transpose();
      eval(vk, mu, f, jv, jmu);
      for (int i = 0; i <= m_; ++i)
        block.template block<N, N>(k * nn(), i * nn(), nn(), nn()) =
            tab_.lder(k, i) * MatN::Identity(nn(), nn()) -
            (h * period * tab_.lval(k, i)) * jv;
    }
    const MatN gj = interval_transfer(block, nn());
    const double dj = gj.determinant();
    ld += std::log(std::abs(dj));
    if (dj < 0) sg = -sg;
    mono = gj * mono;
  }
  if (log_det) *log_det = ld;
  if (det_sign) *det_sign = sg;
  return mono;
}

template <int N>
inline void CollocationProblem<N>::value_scaled(const VecN& v, double mu, VecN& r) const {
  VecN u(nn());
  for (int c = 0; c < nn(); ++c) u[c] = scale_[c] * v(c);
  field_.value(u, mu, r);
  for (int c = 0; c < nn(); ++c) r[c] /= scale_[c];
}

template <int N>
inline typename CollocationProblem<N>::MatN CollocationProblem<N>::saltation_at(const Vec& x, int k) const {
  const int q = anchors_[k];
  const double mu = x(imu());
  const auto v = nodes_of(x);
  constexpr double eps = 1e-8;
  auto field_at = [&](int j, double tau) {
    const VecN vt = v.middleCols(j * m_, m_ + 1) * lagrange_values(m_, tau);
    VecN r(nn());
    value_scaled(vt, mu, r);
    return r;
  };
  const VecN fm = field_at(q - 1, 1 - eps), fp = field_at(q, eps);
  if ((fp - fm).norm() <= 1e-5 * (fm.norm() + fp.norm())) return MatN::Identity(nn(), nn());
  VecN grad(nn());
  switching_gradient(v.col(q * m_), mu, events_[k], grad, nullptr);
  return saltation_matrix(fm, fp, grad);
}

}  // namespace detail

}  // namespace stickslip
