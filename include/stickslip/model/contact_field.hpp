// The fields of the contact modes of a model with set-valued contacts (model/contacts.hpp, the
// coulomb law), behind a virtual interface: what the hybrid cycles (bifurcation/hybrid_cycles.hpp)
// are compiled against once, instead of once per model (docs/architecture.md, "the instantiation
// rule").
//
// For a choice of modes (each contact slipping in direction s = +-1 or stuck) the field is
// smooth (integrate/contact_modes.hpp):
//   slip s:  F_c = kinetic_force(w, c, s)           (the mode's s, smooth through v_r = 0)
//   stuck:   F_S = the required forces, W_SS F_S = -q_S, so that dv_r,c/dt = 0
// and the interface gives its value f(w), its Jacobian df/dw (forward-mode automatic
// differentiation of the model's templated rhs_forces and kinetic_force, through the stuck set's
// solve), each contact's relative velocity v_r,c(w) [m/s] and force F_c(w) [N] (stuck: the
// required force) and its static bound F_S,c [N]. ContactFieldImpl<M> (model/model_impl.hpp)
// implements it on integration::ContactModes<M>, the integrator's own modes, so a hybrid cycle and
// a simulation evaluate the same arithmetic.
#pragma once

#include <vector>

#include "stickslip/integrate/contact_mode.hpp"

namespace stickslip {

/// The field of a model's contact modes (see the file comment): value, Jacobian, each contact's
/// relative velocity, force and static bound in the modes set last.
class ContactField {
 public:
  virtual ~ContactField() = default;
  virtual int size() const = 0;      ///< the state size n
  virtual int contacts() const = 0;  ///< the contacts nc
  /// All parameter values (the model's order); the modes are kept.
  virtual void set_parameters(const std::vector<double>& p) = 0;
  /// One mode per contact.
  virtual void set_modes(const std::vector<ContactMode>& modes) = 0;
  /// f(w) of the current modes (n values).
  virtual void field(const double* w, double* f) const = 0;
  /// f(w) and df/dw (column-major n x n) of the current modes.
  virtual void jacobian(const double* w, double* f, double* jac) const = 0;
  /// v_r,c(w) [m/s].
  virtual double relative_velocity(const double* w, int c) const = 0;
  /// Every contact's force at w in the current modes (stuck: the required force) [N].
  virtual void forces(const double* w, double* out) const = 0;
  /// F_S,c [N].
  virtual double bound(int c) const = 0;
};

}  // namespace stickslip
