// lugre: the LuGre friction law with the Stribeck effect, the paper's law and the default.
//
//   g(v)   = F_C + (F_S - F_C) exp(-|v / v_s|^delta)             Stribeck curve [N] (stribeck.hpp)
//   dz/dt  = v_r - sigma0 |v_r| z / g(v_r)                        bristle deflection z [m] (Eq. 1)
//   F      = sigma0 z + sigma1 dz/dt + sigma2 v_r                 friction force [N] (Eq. 3)
//
// Source: C. Canudas de Wit, H. Olsson, K. J. Astrom, P. Lischinsky, "A new model for control of
// systems with friction", IEEE TAC 40 (1995) 419-425, Eqs. (1)-(4); the paper's Eqs. 1-3 with
// delta = 1 (docs/model.md). Facts the tests check: the steady-state friction F_ss(v) = sgn(v) g(v)
// + sigma2 v (z_ss = sgn(v) g(v) / sigma0), the presliding stiffness dF/dx = sigma0 at z = 0,
// v -> 0, and the transient at constant v > 0 from z = 0, z(t) = (g / sigma0)(1 - exp(-sigma0 v t
// / g)).
//
// Parameters (in the order of the paper's Table 1): sigma0 [N/m] > 0, sigma1 [N s/m] >= 0, sigma2
// [N s/m] >= 0, F_C [N] > 0, F_S [N] >= F_C, v_s [m/s] > 0; shape: delta > 0.
// |v_r| has a kink at v_r = 0 (sticking), which every orbit that sticks crosses; the structure
// declares v_r as its contact's switching function.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "stickslip/models/friction_law.hpp"
#include "stickslip/models/stribeck.hpp"

namespace stickslip::models {

/// The LuGre friction law with the Stribeck effect (see the file comment), a friction law in the
/// sense of friction_law.hpp.
struct LuGre {
  static constexpr const char* name = "lugre";  ///< registry name
  /// One line, for listings.
  static constexpr const char* description =
      "LuGre bristle model with the Stribeck curve g(v) = Fc + (Fs - Fc) exp(-|v/vs|^delta) (the "
      "paper's law)";
  /// The citation of the law.
  static constexpr const char* source =
      "Canudas de Wit, Olsson, Astrom, Lischinsky, IEEE TAC 40 (1995) 419-425";
  /// @var LuGre::states
  /// Internal states: the bristle deflection z.
  /// @var LuGre::main_count
  /// Main parameters: sigma0, sigma1, sigma2, F_C, F_S, v_s.
  /// @var LuGre::shape_count
  /// Shape parameters: delta.
  static constexpr int states = 1, main_count = 6, shape_count = 1;
  /// The fused stage form of the belt oscillator (belt.hpp) is exact for this law.
  static constexpr bool has_stage_form = true;

  /// sigma0, sigma1, sigma2, Fc, Fs, vs (lugre_main_parameters).
  static std::vector<ParameterInfo> main_parameters() { return lugre_main_parameters(); }
  /// delta, the Stribeck exponent.
  static std::vector<ParameterInfo> shape_parameters() { return {stribeck_exponent_parameter()}; }
  /// Fs >= Fc, for main parameters starting at index `main`.
  static std::vector<ParameterConstraint> constraints(std::size_t main, std::size_t) {
    return {static_above_coulomb(main)};
  }
  /// The bristle deflection z, its name suffixed (e.g. "_3").
  static std::vector<StateInfo> internal_states(const std::string& suffix) {
    return {bristle_state(suffix)};
  }
  /// None besides v_r = 0 (the structure's contact).
  static std::vector<SwitchingInfo> kinks(const std::string&) { return {}; }

  /// The law with its main parameters from index Main and its shape parameter at index Shape of
  /// the model's parameter array.
  template <int Main, int Shape>
  struct At {
    /// @var At::sigma0
    /// Index of sigma0 [N/m] in p.
    /// @var At::sigma1
    /// Index of sigma1 [N s/m] in p.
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
    static constexpr int sigma0 = Main, sigma1 = Main + 1, sigma2 = Main + 2, fc = Main + 3,
                         fs = Main + 4, vs = Main + 5, delta = Shape;
    static constexpr int kink_count = 0;  ///< switching functions of the law besides v_r = 0

    /// The pieces of Eq. 1 that the rates and the belt's stage form share: v_r, the bristle load
    /// sigma0 |v_r| z [N m/s] and g(v_r) [N], so that dz/dt = v_r - load / g.
    template <class T>
    struct Bristle {
      /// @var Bristle::vr
      /// The relative velocity v_r [m/s].
      /// @var Bristle::load
      /// sigma0 |v_r| z [N m/s].
      /// @var Bristle::g
      /// g(v_r) [N].
      T vr, load, g;
    };
    /// The scaled relative velocity u = v_r / v_s (as v_r (1 / v_s): the reciprocal depends on
    /// the parameters only, so no division lies on the path from v_r to g).
    template <class S, class T>
    static T scaled(const S* p, const T& vr) {
      return vr * (1.0 / p[vs]);
    }
    /// The bristle pieces with g taken at |u| for a u the caller has (u = scaled(p, vr) up to
    /// rounding; belt.hpp says why a caller may form it itself).
    template <class S, class T>
    static Bristle<T> bristle(const S* p, const T& vr, const T& u, const T& z) {
      using std::abs;
      return {vr, p[sigma0] * abs(vr) * z, stribeck_of_ratio(p[fc], p[fs], p[delta], abs(u))};
    }
    /// dz/dt (Eq. 1) and the friction force F [N] (Eq. 3) at relative velocity v_r [m/s] and
    /// deflection z [m].
    template <class S, class T>
    static void rates(const S* p, const T& vr, const T* z, T* dz, T& force) {
      const Bristle<T> b = bristle(p, vr, scaled(p, vr), z[0]);
      dz[0] = b.vr - b.load / b.g;
      force = p[sigma0] * z[0] + p[sigma1] * dz[0] + p[sigma2] * b.vr;
    }
    /// No kinks to evaluate (kink_count = 0).
    template <class S, class T>
    static void kink_values(const S*, const T&, const T*, T*) {}
    /// Steady sliding at v != 0: z = sgn(v) g(v) / sigma0 (Eq. 4), F from Law's rates there. The
    /// variants (lugre_vd.hpp, elastoplastic.hpp) derive from this At and share its bristle
    /// state, scales and steady state, with their own rates.
    template <class Law, class S>
    static void steady_of(const S* p, const S& v, S* z, S& force) {
      using std::abs;
      const S g = stribeck_of_ratio(p[fc], p[fs], p[delta], abs(v * (1.0 / p[vs])));
      z[0] = v > 0 ? g / p[sigma0] : -(g / p[sigma0]);
      S dz[1];
      Law::rates(p, v, z, dz, force);
    }
    /// Steady sliding at v != 0 (Eq. 4): z = sgn(v) g(v) / sigma0 and its force.
    template <class S>
    static void steady(const S* p, const S& v, S* z, S& force) {
      steady_of<At>(p, v, z, force);
    }
    /// Typical size of z: F_S / sigma0 [m].
    static void internal_scales(const double* p, double* s) { s[0] = p[fs] / p[sigma0]; }
    /// Scale of z in the collocation: F_C / sigma0 [m].
    static void internal_continuation_scales(const double* p, double* s) { s[0] = p[fc] / p[sigma0]; }
    static double force_scale(const double* p) { return p[fs]; }  ///< the force scale F_S [N]
    static double coulomb_force(const double* p) { return p[fc]; }  ///< the Coulomb level F_C [N]
    static double speed_scale(const double* p) { return p[vs]; }  ///< the Stribeck velocity v_s [m/s]
  };
};

}  // namespace stickslip::models
