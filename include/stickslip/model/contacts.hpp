// Set-valued contacts: what a model says about each contact whose friction sticks (the coulomb
// law, models/coulomb.hpp), so that the integrator can run it in modes (integrate/
// contact_modes.hpp) and any analysis can ask for the forces a stuck contact needs.
//
// A model with such contacts provides, besides what model/concept.hpp lists,
//
//   int contact_count() const;                          the contacts c = 0 .. nc-1
//   template <class S, class T> T relative_velocity(const S* p, const T* w, int c) const;
//                         v_r,c(w) [m/s], affine in the state (its gradient is taken once)
//   template <class S> S static_bound(const S* p, int c) const;       F_S,c [N] > 0
//   template <class S, class T> T kinetic_force(const S* p, const T* w, int c, int s) const;
//                         the friction force of contact c slipping in direction s = +-1 (the sign
//                         v_r has in that slip), smooth in w for fixed s: s g(s v_r) + sigma2 v_r
//   template <class S, class T> void rhs_forces(const S* p, const T* w, const T* F, T* f) const;
//                         the vector field with the friction forces F_0 .. F_(nc-1) given,
//                         affine in them: f(w, F) = f0(w) + sum_j b_j(w) F_j
//   static constexpr bool contact_directions_constant;   (optional, default false)
//                         b_j does not depend on w (the built-in structures: b_j = e_(y_j) / m)
//
// The model's own rhs(p, w, f) is rhs_forces with F_c = kinetic_force(p, w, c, sgn(v_r,c)) (the
// pointwise field of the analyses at the sliding equilibrium, where no contact is at rest).
//
// Stuck contacts. For the set S of stuck contacts (the others slipping with their kinetic
// forces), the required forces F_S keep dv_r,i/dt = 0 for every i in S:
//
//   dv_r,i/dt = grad v_r,i . f(w, F) = q_i + sum_(j in S) W_ij F_j = 0,
//   W_ij = grad v_r,i . b_j,   q_i = grad v_r,i . f(w, F_slip, F_S = 0)
//
// (Pfeiffer & Glocker 1996, ch. 6: the constraint accelerations of the stuck set). grad v_r and
// b_j come from automatic differentiation of the templated relative velocity and rhs_forces, not
// from hand-written copies. For the belt block W = -1/m and F_req = k x; for a chain W = -I/m
// (each force acts on its own block) and F_req,i = k x_i + kc [(x_i - x_(i-1)) + (x_i -
// x_(i+1))]: the blocks couple through their positions. Contacts that act on the same body (a
// block on a block) couple through W itself, and a transition of several of them at one instant
// is a linear complementarity problem (integrate/contact_modes.hpp).
#pragma once

#include <concepts>

namespace stickslip::detail {

/// A model with set-valued (sticking) contacts, described as in the file comment.
template <class M>
concept HasSetValuedContacts = requires(const M& m, const double* p, const double* w, double* f) {
  { m.contact_count() } -> std::convertible_to<int>;
  { m.relative_velocity(p, w, 0) } -> std::convertible_to<double>;
  { m.static_bound(p, 0) } -> std::convertible_to<double>;
  { m.kinetic_force(p, w, 0, 1) } -> std::convertible_to<double>;
  m.rhs_forces(p, w, w, f);
};

template <class M>
constexpr bool contact_directions_constant() {
  if constexpr (requires { M::contact_directions_constant; })
    return M::contact_directions_constant;
  else
    return false;
}

}  // namespace stickslip::detail
