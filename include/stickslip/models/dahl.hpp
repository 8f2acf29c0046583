// dahl: the Dahl model of solid friction, with an optional viscous term,
//
//   dz/dt = v_r phi(1 - sigma0 z sgn(v_r) / F_C),   phi(q) = sgn(q) |q|^alpha
//   F     = sigma0 z + sigma2 v_r
//
// i.e. dF_b/dx = sigma0 |1 - (F_b / F_C) sgn(v)|^alpha sgn(1 - (F_b / F_C) sgn(v)) for the
// bristle force F_b = sigma0 z (P. R. Dahl, "A solid friction model", Aerospace Corp. TOR-0158
// (1968); "Solid friction damping of mechanical vibrations", AIAA J. 14 (1976) 1675-1682, Eq. (1);
// alpha is Dahl's exponent i). No Stribeck effect: the steady state is Coulomb's, F_ss(v) = sgn(v)
// F_C + sigma2 v, z_ss = sgn(v) F_C / sigma0. Facts the tests check: that steady state, the
// presliding stiffness dF/dx = sigma0 at F_b = 0, and for alpha = 1 the transient at constant v > 0
// from z = 0, F_b(x) = F_C (1 - exp(-sigma0 x / F_C)) with x = v t (Dahl 1976, Eq. (2)).
//
// Parameters: sigma0 [N/m] > 0, F_C [N] > 0, sigma2 [N s/m] >= 0; shape: alpha > 0 (default 1).
// For alpha != 1, q = 0 (the steady state itself) is a kink of phi, declared as a switching
// function; there the equilibrium is not hyperbolic (phi'(0) = 0 for alpha > 1, infinite for
// alpha < 1), which the linear analysis reports.
#pragma once

#include <cmath>

#include "stickslip/models/friction_law.hpp"

namespace stickslip::models {

/// The Dahl model of solid friction (see the file comment), a friction law in the sense of
/// friction_law.hpp.
struct Dahl {
  static constexpr const char* name = "dahl";  ///< registry name
  /// One line, for listings.
  static constexpr const char* description =
      "Dahl solid friction dz/dt = v_r sgn(q)|q|^alpha, q = 1 - sigma0 z sgn(v_r)/Fc, with viscous "
      "damping sigma2";
  /// The citation of the law.
  static constexpr const char* source =
      "Dahl, Aerospace Corp. TOR-0158 (1968); AIAA J. 14 (1976) 1675-1682";
  /// @var Dahl::states
  /// Internal states: the bristle deflection z.
  /// @var Dahl::main_count
  /// Main parameters: sigma0, F_C, sigma2.
  /// @var Dahl::shape_count
  /// Shape parameters: alpha.
  static constexpr int states = 1, main_count = 3, shape_count = 1;
  static constexpr bool has_stage_form = false;  ///< no fused stage form (belt.hpp): the generic rhs

  /// sigma0 [N/m], Fc [N], sigma2 [N s/m].
  static std::vector<ParameterInfo> main_parameters();
  /// alpha, Dahl's exponent (1: the classical model).
  static std::vector<ParameterInfo> shape_parameters();
  /// None.
  static std::vector<ParameterConstraint> constraints(std::size_t, std::size_t) { return {}; }
  /// The bristle deflection z, its name suffixed (e.g. "_3").
  static std::vector<StateInfo> internal_states(const std::string& suffix) {
    return {bristle_state(suffix)};
  }
  /// q = 0, the kink of phi ("dahl_q", suffixed).
  static std::vector<SwitchingInfo> kinks(const std::string& suffix) {
    return {{"dahl_q" + suffix, "1", SwitchingKind::kink}};
  }

  /// The law with its main parameters from index Main and its shape parameter at index Shape of
  /// the model's parameter array.
  template <int Main, int Shape>
  struct At {
    /// @var At::sigma0
    /// Index of sigma0 [N/m] in p.
    /// @var At::fc
    /// Index of F_C [N] in p.
    /// @var At::sigma2
    /// Index of sigma2 [N s/m] in p.
    /// @var At::alpha
    /// Index of Dahl's exponent alpha in p.
    static constexpr int sigma0 = Main, fc = Main + 1, sigma2 = Main + 2, alpha = Shape;
    static constexpr int kink_count = 1;  ///< the kink q = 0 of phi
    /// q = 1 - sigma0 z sgn(v_r) / F_C, the argument of phi.
    template <class S, class T>
    static T q_of(const S* p, const T& vr, const T& z) {
      const double sgn = vr > 0 ? 1.0 : (vr < 0 ? -1.0 : 0.0);
      return 1.0 - p[sigma0] * z * sgn / p[fc];
    }
    /// dz/dt = v_r phi(q) and F = sigma0 z + sigma2 v_r [N] at relative velocity v_r [m/s] and
    /// deflection z [m].
    template <class S, class T>
    static void rates(const S* p, const T& vr, const T* z, T* dz, T& force) {
      using std::abs;
      using std::exp;
      using std::log;
      const T q = q_of(p, vr, z[0]);
      T phi;
      if (p[alpha] == 1.0) {
        phi = q;
      } else if (q == 0.0) {
        phi = q * 0.0;
      } else {
        const T mag = exp(p[alpha] * log(abs(q)));
        phi = q > 0 ? mag : -mag;
      }
      dz[0] = vr * phi;
      force = p[sigma0] * z[0] + p[sigma2] * vr;
    }
    /// q, where phi has its kink; for alpha = 1 phi is linear and there is none (a constant).
    template <class S, class T>
    static void kink_values(const S* p, const T& vr, const T* z, T* g) {
      g[0] = p[alpha] == 1.0 ? T(1.0) : q_of(p, vr, z[0]);
    }
    /// Steady sliding at v != 0: z = sgn(v) F_C / sigma0, F = sgn(v) F_C + sigma2 v.
    template <class S>
    static void steady(const S* p, const S& v, S* z, S& force) {
      z[0] = v > 0 ? p[fc] / p[sigma0] : -(p[fc] / p[sigma0]);
      S dz[1];
      rates(p, v, z, dz, force);
    }
    /// Typical size of z: F_C / sigma0 [m].
    static void internal_scales(const double* p, double* s) { s[0] = p[fc] / p[sigma0]; }
    /// Scale of z in the collocation: F_C / sigma0 [m].
    static void internal_continuation_scales(const double* p, double* s) { s[0] = p[fc] / p[sigma0]; }
    static double force_scale(const double* p) { return p[fc]; }  ///< the force scale F_C [N]
    static double coulomb_force(const double* p) { return p[fc]; }  ///< the Coulomb level F_C [N]
    static double speed_scale(const double*) { return 0.0; }  ///< none: no Stribeck velocity
  };
};

}  // namespace stickslip::models
