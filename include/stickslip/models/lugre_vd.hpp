// lugre_vd: LuGre with velocity-dependent bristle damping,
//
//   sigma1(v_r) = sigma1 exp(-(v_r / v_d)^2)
//   dz/dt = v_r - sigma0 |v_r| z / g(v_r),   F = sigma0 z + sigma1(v_r) dz/dt + sigma2 v_r,
//
// with g the Stribeck curve of lugre.hpp. The bristle damping acts at low velocity and fades in
// sliding, which keeps the model passive (Canudas de Wit, Olsson, Astrom & Lischinsky, IEEE TAC 40
// (1995) 419-425, Sec. II, the remark after Eq. (4); Olsson, Astrom, Canudas de Wit, Gafvert,
// Lischinsky, "Friction models and friction compensation", Eur. J. Control 4 (1998) 176-195,
// Eq. (21)). New parameter v_d [m/s] > 0 (default 1e-3 = v_s). Steady state as lugre's (dz/dt = 0
// there, so sigma1(v) does not enter); the linearisation differs through sigma1(v_b).
#pragma once

#include <cmath>

#include "stickslip/models/lugre.hpp"

namespace stickslip::models {

/// LuGre with velocity-dependent bristle damping (see the file comment), a friction law in the
/// sense of friction_law.hpp.
struct LuGreVd {
  static constexpr const char* name = "lugre_vd";  ///< registry name
  /// One line, for listings.
  static constexpr const char* description =
      "LuGre with velocity-dependent bristle damping sigma1(v_r) = sigma1 exp(-(v_r/vd)^2)";
  /// The citation of the law.
  static constexpr const char* source =
      "Canudas de Wit et al., IEEE TAC 40 (1995) 419-425; Olsson et al., Eur. J. Control 4 (1998) "
      "176-195, Eq. (21)";
  /// @var LuGreVd::states
  /// Internal states: the bristle deflection z.
  /// @var LuGreVd::main_count
  /// Main parameters: sigma0, sigma1, sigma2, F_C, F_S, v_s (lugre's).
  /// @var LuGreVd::shape_count
  /// Shape parameters: delta, v_d.
  static constexpr int states = 1, main_count = 6, shape_count = 2;
  static constexpr bool has_stage_form = false;  ///< no fused stage form (belt.hpp): the generic rhs

  /// sigma0, sigma1, sigma2, Fc, Fs, vs (lugre_main_parameters).
  static std::vector<ParameterInfo> main_parameters() { return lugre_main_parameters(); }
  /// delta, the Stribeck exponent, and vd [m/s], the velocity scale of the bristle damping.
  static std::vector<ParameterInfo> shape_parameters() {
    ParameterInfo vd;
    vd.name = "vd";
    vd.unit = "m/s";
    vd.description = "velocity scale of the bristle damping";
    vd.default_value = 1e-3;
    vd.min = 0.0;
    vd.min_open = true;
    vd.aliases = {"v_d"};
    return {stribeck_exponent_parameter(), vd};
  }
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

  /// The law with its main parameters from index Main and its shape parameters from index Shape
  /// of the model's parameter array: LuGre's At with its own rates.
  template <int Main, int Shape>
  struct At : LuGre::At<Main, Shape> {
    using Base = LuGre::At<Main, Shape>;  ///< LuGre's law at the same indices
    static constexpr int vd = Shape + 1;  ///< index of v_d [m/s] in p
    static constexpr int kink_count = 0;  ///< switching functions of the law besides v_r = 0
    /// dz/dt (Eq. 1) and F = sigma0 z + sigma1(v_r) dz/dt + sigma2 v_r [N] at relative velocity
    /// v_r [m/s] and deflection z [m].
    template <class S, class T>
    static void rates(const S* p, const T& vr, const T* z, T* dz, T& force) {
      using std::exp;
      const auto b = Base::bristle(p, vr, Base::scaled(p, vr), z[0]);
      dz[0] = b.vr - b.load / b.g;
      const T q = vr * (1.0 / p[vd]);
      force = p[Base::sigma0] * z[0] + p[Base::sigma1] * exp(-(q * q)) * dz[0] + p[Base::sigma2] * vr;
    }
    /// LuGre's steady state (Eq. 4) with these rates; the scales are LuGre's (inherited).
    template <class S>
    static void steady(const S* p, const S& v, S* z, S& force) {
      Base::template steady_of<At>(p, v, z, force);
    }
  };
};

}  // namespace stickslip::models
