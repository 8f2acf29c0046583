// coulomb: set-valued Coulomb friction with a static level above a kinetic (Stribeck) curve, the
// law of a contact that sticks.
//
//   slipping (v_r != 0):  F = sgn(v_r) g(|v_r|) + sigma2 v_r,
//                         g(v) = F_C + (F_S - F_C) exp(-(v / v_s)^delta)           [N]
//                         (v_s = 0: g = F_C, the constant kinetic level; the force then jumps
//                         from F_S to F_C when slip starts)
//   stuck (v_r = 0):      F is the force that keeps v_r = 0 (the required force, computed from
//                         the rest of the system), as long as |F| <= F_S
//
// The law has no internal state: a structure's states are its displacements and velocities only.
// g is the steady-state curve of the LuGre law (lugre.hpp; Canudas de Wit, Olsson, Astrom,
// Lischinsky, IEEE TAC 40 (1995) 419-425, Eq. (4)); the set-valued form is the classical one of
// B. Armstrong-Helouvry, P. Dupont, C. Canudas de Wit, "A survey of models, analysis tools and
// compensation methods for the control of machines with friction", Automatica 30 (1994)
// 1083-1138, Sec. 2 (static friction, Coulomb and Stribeck levels), and of F. Pfeiffer, C.
// Glocker, "Multibody Dynamics with Unilateral Contacts", Wiley (1996), ch. 6 (stick as a mode,
// the required force, the transitions). The integrator treats each contact as slipping (either
// direction) or stuck (integrate/contact_modes.hpp, docs/integration.md "Contact modes").
//
// Parameters (main, in the LuGre order without the bristle ones): sigma2 [N s/m] >= 0, F_C [N] >
// 0, F_S [N] >= F_C, v_s [m/s] >= 0; shape: delta > 0. F_S >= F_C: a static level below the
// kinetic one makes breakaway inconsistent for v_s = 0 (the kinetic force right after breakaway
// would exceed the force that broke the contact loose, so it would stick again at once) and, for
// v_s > 0, a velocity-strengthening curve, which the LuGre laws refuse too (docs/decisions.md).
//
// For a fixed slip direction s = +-1 the kinetic force s g(s v_r) + sigma2 v_r is smooth in v_r
// (for delta = 1 it is analytic through v_r = 0; otherwise |s v_r|^delta extends it
// continuously): the integrator's field of a slip mode uses the mode's s, not sgn(v_r), so that a
// step across v_r = 0 sees no kink and the crossing is located on its dense output. The pointwise
// field (the structure's rhs, used by the analyses of the sliding equilibrium, where v_r = v_b !=
// 0) takes s = sgn(v_r), and F = 0 at v_r = 0.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/models/friction_law.hpp"
#include "stickslip/models/stribeck.hpp"

namespace stickslip::models {

/// Set-valued Coulomb friction that sticks (see the file comment), a friction law in the sense
/// of friction_law.hpp.
struct Coulomb {
  static constexpr const char* name = "coulomb";  ///< registry name
  /// One line, for listings.
  static constexpr const char* description =
      "set-valued Coulomb friction that sticks: |F| <= Fs at rest, F = sgn(v_r) g(|v_r|) + sigma2 "
      "v_r in slip, g(v) = Fc + (Fs - Fc) exp(-(v/vs)^delta) (vs = 0: g = Fc)";
  /// The citation of the law.
  static constexpr const char* source =
      "Armstrong-Helouvry, Dupont, Canudas de Wit, Automatica 30 (1994) 1083-1138; Pfeiffer, "
      "Glocker, Multibody Dynamics with Unilateral Contacts (1996)";
  /// @var Coulomb::states
  /// Internal states: none.
  /// @var Coulomb::main_count
  /// Main parameters: sigma2, F_C, F_S, v_s.
  /// @var Coulomb::shape_count
  /// Shape parameters: delta.
  static constexpr int states = 0, main_count = 4, shape_count = 1;
  static constexpr bool has_stage_form = false;  ///< no fused stage form (belt.hpp): the generic rhs
  /// The contact is set-valued: the structure describes it to the integrator's modes
  /// (model/contacts.hpp) instead of giving a force from internal states.
  static constexpr bool set_valued = true;

  /// sigma2 [N s/m], Fc [N], Fs [N], vs [m/s] (the LuGre defaults' kinetic curve and static
  /// level).
  static std::vector<ParameterInfo> main_parameters();
  /// delta, the Stribeck exponent.
  static std::vector<ParameterInfo> shape_parameters() { return {stribeck_exponent_parameter()}; }
  /// Fs >= Fc, for main parameters starting at index `main`.
  static std::vector<ParameterConstraint> constraints(std::size_t main, std::size_t shape);
  /// None: the law has no internal state.
  static std::vector<StateInfo> internal_states(const std::string&) { return {}; }
  /// None besides v_r = 0 (the structure's contact).
  static std::vector<SwitchingInfo> kinks(const std::string&) { return {}; }

  /// The law with its main parameters from index Main and its shape parameter at index Shape of
  /// the model's parameter array.
  template <int Main, int Shape>
  struct At {
    /// @var At::sigma2
    /// Index of sigma2 [N s/m] in p.
    /// @var At::fc
    /// Index of F_C [N] in p.
    /// @var At::fs
    /// Index of F_S [N] in p.
    /// @var At::vs
    /// Index of v_s [m/s] in p.
    /// @var At::delta
    /// Index of the Stribeck exponent delta in p.
    static constexpr int sigma2 = Main, fc = Main + 1, fs = Main + 2, vs = Main + 3, delta = Shape;
    static constexpr int kink_count = 0;  ///< switching functions of the law besides v_r = 0

    /// g at the slip speed u = s v_r (>= 0 in the mode; below 0 the smooth extension of the file
    /// comment).
    template <class S, class T>
    static T kinetic_level(const S* p, const T& u) {
      using std::abs;
      using std::exp;
      if (p[vs] == 0.0) return T(p[fc]);
      const T r = u * (1.0 / p[vs]);
      if (p[delta] == 1.0 && stickslip::is_constant(p[delta])) return p[fc] + (p[fs] - p[fc]) * exp(-r);
      return stribeck_of_ratio(p[fc], p[fs], p[delta], abs(r));
    }
    /// The kinetic force of slip direction s = +-1 at relative velocity v_r: s g(s v_r) + sigma2
    /// v_r (smooth in v_r for fixed s).
    template <class S, class T>
    static T kinetic(const S* p, const T& vr, int s) {
      const T g = kinetic_level(p, s > 0 ? vr : -vr);
      return (s > 0 ? g : -g) + p[sigma2] * vr;
    }
    /// The pointwise force (s = sgn(v_r); 0 at v_r = 0, where the law is set-valued).
    template <class S, class T>
    static void rates(const S* p, const T& vr, const T*, T*, T& force) {
      if (vr > 0.0)
        force = kinetic(p, vr, 1);
      else if (vr < 0.0)
        force = kinetic(p, vr, -1);
      else
        force = p[sigma2] * vr;
    }
    /// No kinks to evaluate (kink_count = 0).
    template <class S, class T>
    static void kink_values(const S*, const T&, const T*, T*) {}
    /// Steady sliding at v != 0: F = sgn(v) g(|v|) + sigma2 v.
    template <class S>
    static void steady(const S* p, const S& v, S*, S& force) {
      force = kinetic(p, v, v > 0 ? 1 : -1);
    }
    /// The bound F_S [N] of a stuck contact's force.
    template <class S>
    static S static_bound(const S* p) {
      return p[fs];
    }
    static void internal_scales(const double*, double*) {}  ///< none: no internal state
    static void internal_continuation_scales(const double*, double*) {}  ///< none: no internal state
    static double force_scale(const double* p) { return p[fs]; }  ///< the force scale F_S [N]
    static double coulomb_force(const double* p) { return p[fc]; }  ///< the Coulomb level F_C [N]
    static double speed_scale(const double* p) { return p[vs]; }  ///< the Stribeck velocity v_s [m/s]
  };
};

}  // namespace stickslip::models
