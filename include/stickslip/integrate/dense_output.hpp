// The dense output of one accepted step on [t0, t0 + h] (Hairer's form):
//
//   w(t0 + theta h) = r0 + theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) (r4
//                     + theta (r5 + (1 - theta) (r6 + theta r7))))))
//
// dop853: order 7; dopri5: order 4 with r5 = r6 = r7 = 0; rodas4: order 3 with r4 = ... = r7 =
// 0; rodas5p: order 4 with r5 = r6 = r7 = 0. Dim is the state dimension (Eigen::Dynamic: set at
// run time).
#pragma once

#include <Eigen/Core>
#include <array>

namespace stickslip {

/// The dense output of one step (see the file comment).
template <int Dim>
struct DenseOutput {
  using State = Eigen::Matrix<double, Dim, 1>;  ///< the state vector
  double t0 = 0.0;  ///< the step's start [s]
  double h = 0.0;   ///< the step's length [s]
  std::array<State, 8> r{};  ///< the coefficients r0 .. r7 (r0: the state at t0)

  /// Coefficients of n components, zero.
  void resize(Eigen::Index n) {
    for (State& c : r) c.setZero(n);
  }
  /// The state at theta into out (no allocation).
  void at_theta(double th, State& out) const {
    const double th1 = 1.0 - th;
    const Eigen::Index n = r[0].size();
    if constexpr (Dim == Eigen::Dynamic) out.resize(n);
    for (Eigen::Index i = 0; i < n; ++i)
      out[i] = r[0][i] +
               th * (r[1][i] +
                     th1 * (r[2][i] +
                            th * (r[3][i] +
                                  th1 * (r[4][i] + th * (r[5][i] + th1 * (r[6][i] + th * r[7][i]))))));
  }
  /// The state at theta (theta = 0: t0, 1: t0 + h).
  State at_theta(double th) const {
    State w(r[0].size());
    at_theta(th, w);
    return w;
  }
  /// One component at theta.
  double component(double th, Eigen::Index i) const {
    const double th1 = 1.0 - th;
    return r[0][i] +
           th * (r[1][i] +
                 th1 * (r[2][i] +
                        th * (r[3][i] +
                              th1 * (r[4][i] + th * (r[5][i] + th1 * (r[6][i] + th * r[7][i]))))));
  }
  /// d/dtheta of one component at theta (the time derivative is this / h): the nested form
  /// Q_k = r_k + g_k Q_(k+1), g_k = theta (k even) or 1 - theta (k odd), differentiated from
  /// the inside out.
  double component_derivative(double th, Eigen::Index i) const {
    double q = r[7][i], dq = 0.0;
    for (int k = 6; k >= 0; --k) {
      const bool even = k % 2 == 0;
      const double g = even ? th : 1.0 - th;
      dq = (even ? q : -q) + g * dq;
      q = r[std::size_t(k)][i] + g * q;
    }
    return dq;
  }
  /// component_derivative at theta = 0 and 1 in closed form: r1 + r2 and r1 - r2 - r3.
  double component_derivative_at_start(Eigen::Index i) const { return r[1][i] + r[2][i]; }
  /// component_derivative at theta = 1 (see component_derivative_at_start).
  double component_derivative_at_end(Eigen::Index i) const { return r[1][i] - r[2][i] - r[3][i]; }
  State operator()(double t) const { return at_theta((t - t0) / h); }  ///< the state at time t [s]
  double t1() const { return t0 + h; }  ///< the step's end [s]
};

/// The dense output of [t0, t0 + th_end h] (0 < th_end <= 1) in the same form: the polynomial
/// P(theta) = sum_k r_k phi_k(theta) in Hairer's basis phi_0 = 1, phi_1 = theta, phi_2 = theta (1
/// - theta), ..., phi_7 = theta^4 (1 - theta)^3 goes to monomials (phi_k has the terms theta^ceil(k/2)
/// .. theta^k, so the change of basis is triangular), theta = th_end phi scales the monomial
/// coefficient of theta^j by th_end^j, and back substitution returns to Hairer's basis. r_0 (the
/// state at t0) is kept as it is. A step that ends early on a contact's mode event (integrate/
/// contact_modes.hpp) hands this to every consumer of the step's dense output.
template <int Dim>
void restrict_dense(const DenseOutput<Dim>& in, double th_end, DenseOutput<Dim>& out) {
  // c[j][k]: the coefficient of theta^j in phi_k.
  static const std::array<std::array<double, 8>, 8> c = [] {
    std::array<std::array<double, 8>, 8> m{};
    for (int k = 0; k < 8; ++k) {
      std::array<double, 9> poly{};
      poly[0] = 1.0;
      const int ups = (k + 1) / 2, downs = k / 2;  // theta^ceil(k/2) (1 - theta)^floor(k/2)
      for (int u = 0; u < ups; ++u) {
        for (std::size_t j = 8; j >= 1; --j) poly[j] = poly[j - 1];
        poly[0] = 0.0;
      }
      for (int d = 0; d < downs; ++d)
        for (std::size_t j = 8; j >= 1; --j) poly[j] -= poly[j - 1];
      for (int j = 0; j < 8; ++j) m[std::size_t(j)][std::size_t(k)] = poly[std::size_t(j)];
    }
    return m;
  }();
  const Eigen::Index n = in.r[0].size();
  out.t0 = in.t0;
  out.h = th_end * in.h;
  for (auto& r : out.r) r.resize(n);
  std::array<double, 8> scale{};
  scale[0] = 1.0;
  for (int j = 1; j < 8; ++j) scale[std::size_t(j)] = scale[std::size_t(j - 1)] * th_end;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::array<double, 8> mono{};
    for (int j = 0; j < 8; ++j) {
      double acc = 0.0;
      for (int k = j; k < 8; ++k) acc += c[std::size_t(j)][std::size_t(k)] * in.r[std::size_t(k)][i];
      mono[std::size_t(j)] = acc * scale[std::size_t(j)];
    }
    out.r[0][i] = in.r[0][i];
    for (int k = 7; k >= 1; --k) {
      double acc = mono[std::size_t(k)];
      for (int q = k + 1; q < 8; ++q) acc -= c[std::size_t(k)][std::size_t(q)] * out.r[std::size_t(q)][i];
      out.r[std::size_t(k)][i] = acc / c[std::size_t(k)][std::size_t(k)];
    }
  }
}

/// The public dense output (run-time dimension).
using DenseStep = DenseOutput<Eigen::Dynamic>;

}  // namespace stickslip
