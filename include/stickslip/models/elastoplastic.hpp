// elastoplastic: the single-state elasto-plastic friction model of Dupont, Hayward, Armstrong and
// Altpeter, with a true stick (presliding) region:
//
//   dz/dt = v_r (1 - alpha(z, v_r) z / z_ss(v_r)),   z_ss(v) = sgn(v) g(v) / sigma0
//   F     = sigma0 z + sigma1 dz/dt + sigma2 v_r
//   alpha(z, v) = 0                                               |z| <= z_ba   (elastic: stick)
//               = (1 + sin(pi (|z| - (z_max + z_ba)/2) / (z_max - z_ba))) / 2   z_ba < |z| < z_max
//               = 1                                               |z| >= z_max  (plastic: slip)
//     when sgn(v) = sgn(z); alpha = 0 when the signs differ (unloading is elastic),
//
// with g the Stribeck curve of lugre.hpp and z_max = |z_ss(v)| = g(v) / sigma0 (P. Dupont, V.
// Hayward, B. Armstrong, F. Altpeter, "Single state elastoplastic friction models", IEEE TAC 47
// (2002) 787-792, Eqs. (9)-(11)). Why z_max = |z_ss(v)|: alpha must be 1 at the steady state for the
// steady-state friction to be F_ss(v) = sgn(v) g(v) + sigma2 v (as in LuGre); the paper requires
// 0 < z_ba < |z_ss(v)| <= z_max for all v, and the largest admissible z_max, |z_ss|, is the one that
// keeps it. For |z| <= z_ba, dz/dt = v_r exactly: no drift under small oscillating forces, the fact
// that separates it from LuGre (tests).
//
// Parameters: lugre's sigma0, sigma1, sigma2, F_C, F_S, v_s; shape: delta and the breakaway
// displacement z_ba [m], 0 < z_ba < F_C / sigma0 (so z_ba < |z_ss(v)| for every v). alpha is only
// C^1 at |z| = z_ba and |z| = z_max: both are declared kinks (switching functions). The steady state
// lies on the second, so the equilibrium is on a kink: the Jacobian is LuGre's (alpha' = 0 on both
// sides), but the third derivatives of the first Lyapunov coefficient do not exist there, which the
// Hopf analysis reports.
#pragma once

#include <cmath>
#include <numbers>

#include "stickslip/models/lugre.hpp"

namespace stickslip::models {

/// The single-state elasto-plastic friction law (see the file comment), a friction law in the
/// sense of friction_law.hpp.
struct ElastoPlastic {
  static constexpr const char* name = "elastoplastic";  ///< registry name
  /// One line, for listings.
  static constexpr const char* description =
      "single-state elasto-plastic model with a stick region |z| <= zba (Dupont et al. 2002)";
  /// The citation of the law.
  static constexpr const char* source =
      "Dupont, Hayward, Armstrong, Altpeter, IEEE TAC 47 (2002) 787-792";
  /// @var ElastoPlastic::states
  /// Internal states: the bristle deflection z.
  /// @var ElastoPlastic::main_count
  /// Main parameters: sigma0, sigma1, sigma2, F_C, F_S, v_s (lugre's).
  /// @var ElastoPlastic::shape_count
  /// Shape parameters: delta, z_ba.
  static constexpr int states = 1, main_count = 6, shape_count = 2;
  static constexpr bool has_stage_form = false;  ///< no fused stage form (belt.hpp): the generic rhs

  /// sigma0, sigma1, sigma2, Fc, Fs, vs (lugre_main_parameters).
  static std::vector<ParameterInfo> main_parameters() { return lugre_main_parameters(); }
  /// delta, the Stribeck exponent, and zba [m], the breakaway displacement.
  static std::vector<ParameterInfo> shape_parameters();
  /// Fs >= Fc and zba < Fc / sigma0, for main parameters from index `main`, shape from `shape`.
  static std::vector<ParameterConstraint> constraints(std::size_t main, std::size_t shape);
  /// The bristle deflection z, its name suffixed (e.g. "_3").
  static std::vector<StateInfo> internal_states(const std::string& suffix) {
    return {bristle_state(suffix)};
  }
  /// The edges of the stick region: |z| = z_ba ("stick_edge") and |z| = z_max ("slip_edge"),
  /// suffixed.
  static std::vector<SwitchingInfo> kinks(const std::string& suffix) {
    return {{"stick_edge" + suffix, "m", SwitchingKind::kink},
            {"slip_edge" + suffix, "m", SwitchingKind::kink}};
  }

  /// The law with its main parameters from index Main and its shape parameters from index Shape
  /// of the model's parameter array: LuGre's At with its own rates and kinks.
  template <int Main, int Shape>
  struct At : LuGre::At<Main, Shape> {
    using Base = LuGre::At<Main, Shape>;  ///< LuGre's law at the same indices
    static constexpr int zba = Shape + 1;  ///< index of z_ba [m] in p
    static constexpr int kink_count = 2;   ///< |z| = z_ba and |z| = z_max
    /// alpha(z, v) (see the file comment) with z_max = g / sigma0.
    template <class S, class T>
    static T alpha(const S* p, const T& vr, const T& z, const T& zmax) {
      using std::abs;
      using std::sin;
      if ((vr > 0) != (z > 0) || vr == 0.0) return T(0.0);
      const T a = abs(z);
      if (a <= p[zba]) return T(0.0);
      if (a >= zmax) return T(1.0);
      return 0.5 * sin(std::numbers::pi * (a - 0.5 * (zmax + p[zba])) / (zmax - p[zba])) + 0.5;
    }
    /// dz/dt = v_r - alpha sigma0 |v_r| z / g and F = sigma0 z + sigma1 dz/dt + sigma2 v_r [N] at
    /// relative velocity v_r [m/s] and deflection z [m].
    template <class S, class T>
    static void rates(const S* p, const T& vr, const T* z, T* dz, T& force) {
      const auto b = Base::bristle(p, vr, Base::scaled(p, vr), z[0]);
      const T zmax = b.g / p[Base::sigma0];
      // v (1 - alpha z / z_ss) = v - alpha |v| z sigma0 / g (z_ss = sgn(v) g / sigma0).
      dz[0] = b.vr - alpha(p, vr, z[0], zmax) * (b.load / b.g);
      force = p[Base::sigma0] * z[0] + p[Base::sigma1] * dz[0] + p[Base::sigma2] * b.vr;
    }
    /// |z| - z_ba and |z| - z_max [m], zero on the two edges.
    template <class S, class T>
    static void kink_values(const S* p, const T& vr, const T* z, T* g) {
      using std::abs;
      const auto b = Base::bristle(p, vr, Base::scaled(p, vr), z[0]);
      g[0] = abs(z[0]) - p[zba];
      g[1] = abs(z[0]) - b.g / p[Base::sigma0];
    }
    /// LuGre's steady state (Eq. 4) with these rates; the scales are LuGre's (inherited).
    template <class S>
    static void steady(const S* p, const S& v, S* z, S& force) {
      Base::template steady_of<At>(p, v, z, force);
    }
  };
};

}  // namespace stickslip::models
