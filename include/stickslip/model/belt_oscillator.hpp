// The belt oscillator with LuGre friction: the one vector field of stickslip (MODEL.md).
//
// State w = (x, y, z): displacement x [m], velocity y = dx/dt [m/s], mean bristle deflection z [m].
// Relative velocity v_r = v_b - y [m/s].
//
//   g(v)  = F_C + (F_S - F_C) exp(-|v / v_s|^delta)          Stribeck function [N]
//   dz/dt = v_r - sigma0 |v_r| z / g(v_r)                      LuGre bristles (paper Eq. 1)
//   F     = sigma0 z + sigma1 dz/dt + sigma2 v_r              friction force on the mass [N]
//   dx/dt = y,   dy/dt = (F - k x) / m                         (paper Eqs. 2, 3, 6)
//
// Everything else (Jacobians, characteristic polynomials, second and third derivatives, forces
// written to outputs) is derived from these templates, instantiated with double or with automatic
// differentiation types (Eigen::AutoDiffScalar). The parameter scalar S and the state scalar T may
// differ, so that derivatives with respect to parameters nest around derivatives with respect to
// the state.
//
// Smoothness: |v_r| and, for delta <= 1, |v_r / v_s|^delta have kinks at v_r = 0 (sticking). Near
// the sliding equilibrium (v_r = v_b > 0) the field is smooth.
#pragma once

#include <array>
#include <cmath>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

inline constexpr int state_dim = 3;

template <class T>
using State = std::array<T, state_dim>;

/// The Stribeck function of the ratio r = |v / v_s| >= 0: g = F_C + (F_S - F_C) exp(-r^delta) [N].
template <class S, class T>
T stribeck_of_ratio(const ParamArray<S>& p, const T& ratio) {
  using std::exp;
  using std::log;
  const S& delta = get(p, Param::delta);
  // r^delta; delta == 1 (the paper's case) is taken without pow: exact and cheaper.
  T shape;
  if (delta == 1.0)
    shape = ratio;
  else if (ratio == 0.0)
    shape = ratio * 0.0;  // 0^delta = 0 for delta > 0 (avoid log(0) in the general branch)
  else
    shape = exp(delta * log(ratio));
  return get(p, Param::Fc) + (get(p, Param::Fs) - get(p, Param::Fc)) * exp(-shape);
}

/// The scaled relative velocity u = v_r / v_s = (v_b - y) (1 / v_s) at velocity y, the argument
/// of the Stribeck function (|u| = |v_r / v_s|). It is affine in y, du/dy = -1 / v_s (the fused
/// stage chain of the integrator uses that).
template <class S, class T>
T scaled_relative_velocity_at(const ParamArray<S>& p, const T& y) {
  // (1/vs) rather than / vs: the reciprocal depends on the parameters only, so a division
  // leaves the chain from v to g (f is a latency chain in the Runge-Kutta stages; see belt_rhs).
  return (get(p, Param::vb) - y) * (1.0 / get(p, Param::vs));
}

/// u at the state w.
template <class S, class T>
T scaled_relative_velocity(const ParamArray<S>& p, const State<T>& w) {
  return scaled_relative_velocity_at(p, w[1]);
}

/// The Stribeck function g(v) [N] (MODEL.md).
template <class S, class T>
T stribeck(const ParamArray<S>& p, const T& v) {
  using std::abs;
  // |v (1/vs)| is |v| (1/vs) bit for bit (rounding is symmetric in the sign).
  return stribeck_of_ratio(p, abs(v * (1.0 / get(p, Param::vs))));
}

/// Relative velocity v_r = v_b - y [m/s].
template <class S, class T>
T relative_velocity(const ParamArray<S>& p, const State<T>& w) {
  return get(p, Param::vb) - w[1];
}

/// The contact terms at state w, each computed once: relative velocity, bristle rate dz/dt
/// (paper Eq. 1) and friction force F (paper Eq. 3).
template <class T>
struct ContactTerms {
  T relative_velocity;  ///< v_r [m/s]
  T bristle_rate;       ///< dz/dt = v_r - sigma0 |v_r| z / g(v_r) [m/s]
  T friction_force;     ///< F = sigma0 z + sigma1 dz/dt + sigma2 v_r [N]
};

/// The pieces of the LuGre law (paper Eq. 1) that the contact terms and the vector field share:
/// v_r, the bristle load sigma0 |v_r| z [N m/s] and the Stribeck force g(v_r) [N], so that
/// dz/dt = v_r - load / g.
template <class T>
struct BristleLaw {
  T relative_velocity;  ///< v_r [m/s]
  T load;               ///< sigma0 |v_r| z [N m/s]
  T stribeck;           ///< g(v_r) [N]
};

/// The bristle law at w with the Stribeck function taken at the scaled relative velocity u, which
/// the caller has computed (u = scaled_relative_velocity(p, w) up to rounding; see
/// belt_rhs_stage_form for why a caller computes it).
template <class S, class T>
BristleLaw<T> bristle_law(const ParamArray<S>& p, const State<T>& w, const T& u) {
  using std::abs;
  const T vr = relative_velocity(p, w);
  return {vr, get(p, Param::sigma0) * abs(vr) * w[2], stribeck_of_ratio(p, abs(u))};
}

template <class S, class T>
BristleLaw<T> bristle_law(const ParamArray<S>& p, const State<T>& w) {
  return bristle_law(p, w, scaled_relative_velocity(p, w));
}

template <class S, class T>
ContactTerms<T> contact_terms(const ParamArray<S>& p, const State<T>& w) {
  const BristleLaw<T> b = bristle_law(p, w);
  const T zdot = b.relative_velocity - b.load / b.stribeck;
  const T force = get(p, Param::sigma0) * w[2] + get(p, Param::sigma1) * zdot +
                  get(p, Param::sigma2) * b.relative_velocity;
  return {b.relative_velocity, zdot, force};
}

/// The vector field split for a fused Runge-Kutta stage chain: f = smooth - late e_y, where
/// `late` is the one term of dy/dt that waits for the Stribeck function:
///   smooth = (y, [sigma0 z + (sigma1 + sigma2) v_r - k x] / m, v_r - load / g),
///   late   = (sigma1 / m) load / g,
/// with load = sigma0 |v_r| z and g = g(v_r) taken at the scaled relative velocity u that the
/// caller passes (u = (v_b - y) / v_s up to rounding).
template <class T>
struct BeltStageForm {
  State<T> smooth;
  T late;
  /// f itself: smooth with late taken off its y component.
  State<T> value() const {
    State<T> f = smooth;
    f[1] = smooth[1] - late;
    return f;
  }
};

/// f in stage form at w, with the Stribeck function evaluated at |u|.
/// Why a caller passes u: in an explicit Runge-Kutta step the next stage's argument has
/// y_next = base + c dy/dt, and the chain of dependent operations from one exp to the next is
/// the step's cost. A stepper that forms u_next = (v_b - base - c smooth_y) / v_s + (c / v_s) late
/// puts only one multiply and one add between the division that ends `late` and the next
/// exp, instead of a subtraction, a multiply, an add, a subtraction and a multiply
/// (bench/README.md, "Fused stage chain"). belt_rhs is this function with u from w.
template <class S, class T>
BeltStageForm<T> belt_rhs_stage_form(const ParamArray<S>& p, const State<T>& w, const T& u) {
  const BristleLaw<T> b = bristle_law(p, w, u);
  const S inv_m = 1.0 / get(p, Param::m);
  const T smooth = (get(p, Param::sigma0) * w[2] +
                    (get(p, Param::sigma1) + get(p, Param::sigma2)) * b.relative_velocity -
                    get(p, Param::k) * w[0]) * inv_m;
  const T damped_load = (get(p, Param::sigma1) * inv_m) * b.load;
  return {{w[1], smooth, b.relative_velocity - b.load / b.stribeck}, damped_load / b.stribeck};
}

/// The vector field f(w) = (dx/dt, dy/dt, dz/dt) (paper Eq. 6).
///
/// dy/dt = (F - k x) / m with F from contact_terms, written out with dz/dt inserted (Eq. 3 with
/// Eq. 1):
///   dy/dt = [sigma0 z + (sigma1 + sigma2) v_r - k x] / m - (sigma1 / m) load / g.
/// The same expression, associated so that g(v_r) (the exp) is followed by one division and one
/// subtraction only, and every other division is by a parameter. Why: the stages of a
/// Runge-Kutta step are a chain in which each f waits for the previous one, so f's latency is the
/// integrator's cost. This form takes it from 31.5 to 21 ns (`BM_RhsLatency`; bench/README.md,
/// "Latency of f and of the controller").
/// It agrees with (F - k x) / m to rounding (test `Model.VectorFieldMatchesTheContactTerms`).
template <class S, class T>
State<T> belt_rhs(const ParamArray<S>& p, const State<T>& w) {
  return belt_rhs_stage_form(p, w, scaled_relative_velocity(p, w)).value();
}

}  // namespace stickslip
