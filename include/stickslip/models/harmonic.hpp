// forcing=harmonic: a structure of the library (belt, belt_chain) driven by a harmonic force on
// its first block, a forced friction oscillator (docs/models.md "Forcing"):
//
//   m dy_1/dt = (the structure's forces on block 1) + F0 cos(eta t)
//
// Parameters: the structure's, then F0 [N] (the force's amplitude, any finite value) and eta
// [rad/s] > 0 (its frequency). The model is forced (ForcingInfo, model/parameters.hpp): its
// field is periodic in t with period T = 2 pi / eta, and it is the autonomous field of (w, t),
// the time its last state t [s] (dt/dt = 1, initial value the start time, scale T). It has no
// equilibrium; v_b = 0 is a block on a fixed ground (with friction=coulomb, Den Hartog's forced
// oscillator, Trans. ASME 53 (1931) APM-53-9). Everything else (the friction law, its contacts
// that stick, the switching functions, the scales) is the structure's.
#pragma once

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include "stickslip/model/concept.hpp"
#include "stickslip/model/contacts.hpp"
#include "stickslip/model/parameters.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/belt_chain.hpp"

namespace stickslip::models {

/// T = 2 pi / eta, p[i_eta] = eta; with which == i_eta also dT/deta = -T / eta into *derivative
/// (0 for another which).
inline double harmonic_period(const double* p, std::size_t i_eta, std::size_t which = std::size_t(-1),
                              double* derivative = nullptr) {
  const double period = 2 * std::numbers::pi / p[i_eta];
  if (derivative) *derivative = which == i_eta ? -period / p[i_eta] : 0.0;
  return period;
}

/// The ModelInfo of S with the forcing (file comment): F0 and eta after S's parameters, the time
/// after its states, the option forcing = harmonic.
std::shared_ptr<const ModelInfo> harmonic_info(const ModelInfo& structure, std::size_t i_eta);

/// The structure S driven by F0 cos(eta t) on its first block (see the file comment): a forced
/// model in the sense of model/concept.hpp.
template <class S>
class Harmonic {
 public:
  /// The state dimension: S's states and the time t.
  static constexpr int dim = S::dim == Eigen::Dynamic ? Eigen::Dynamic : S::dim + 1;
  static constexpr int num_params = S::num_params + 2;  ///< S's parameters, F0, eta
  /// @var Harmonic::i_m
  /// Index of the mass m [kg] in p (S's).
  /// @var Harmonic::i_F0
  /// Index of the force amplitude F0 [N] in p.
  /// @var Harmonic::i_eta
  /// Index of the forcing frequency eta [rad/s] in p.
  static constexpr int i_m = S::i_m, i_F0 = S::num_params, i_eta = S::num_params + 1;
  /// S's (model/contacts.hpp): the forcing does not change the contact directions.
  static constexpr bool contact_directions_constant = stickslip::detail::contact_directions_constant<S>();
  static constexpr bool forced = true;  ///< forced at compile time (model/concept.hpp, detail::ForcedType)

  /// The structure built from `a` (e.g. the block count of a chain), with the forcing.
  template <class... A>
    requires std::is_constructible_v<S, A...>
  explicit Harmonic(A&&... a)
      : inner_(std::forward<A>(a)...), info_(harmonic_info(inner_.info(), std::size_t(i_eta))) {}

  int size() const { return inner_.size() + 1; }  ///< the state dimension n: S's and t
  const ModelInfo& info() const { return *info_; }  ///< names, units, parameters (parameters.hpp)
  const std::shared_ptr<const ModelInfo>& info_ptr() const { return info_; }  ///< info(), shared

  /// The structure's field, plus F0 cos(eta t) / m on block 1's velocity, and dt/dt = 1.
  template <class P, class T>
  void rhs(const P* p, const T* w, T* f) const {
    inner_.rhs(p, w, f);
    add_forcing(p, w, f);
  }
  /// S's contact c: its relative velocity [m/s] and friction force [N].
  template <class P, class T>
  void contact(const P* p, const T* w, int c, T& vr, T& force) const
    requires stickslip::detail::HasContact<S>
  {
    inner_.contact(p, w, c, vr, force);
  }

  // ---- set-valued contacts: the structure's, with the forcing in the field -------------------
  /// S's contacts.
  int contact_count() const
    requires stickslip::detail::HasSetValuedContacts<S>
  {
    return inner_.contact_count();
  }
  /// S's v_r,c [m/s].
  template <class P, class T>
  T relative_velocity(const P* p, const T* w, int c) const
    requires stickslip::detail::HasSetValuedContacts<S>
  {
    return inner_.relative_velocity(p, w, c);
  }
  /// S's F_S,c [N].
  template <class P>
  P static_bound(const P* p, int c) const
    requires stickslip::detail::HasSetValuedContacts<S>
  {
    return inner_.static_bound(p, c);
  }
  /// S's friction force [N] of contact c slipping in direction s = +-1.
  template <class P, class T>
  T kinetic_force(const P* p, const T* w, int c, int s) const
    requires stickslip::detail::HasSetValuedContacts<S>
  {
    return inner_.kinetic_force(p, w, c, s);
  }
  /// S's field with the friction forces given, plus the forcing and dt/dt = 1.
  template <class P, class T>
  void rhs_forces(const P* p, const T* w, const T* force, T* f) const
    requires stickslip::detail::HasSetValuedContacts<S>
  {
    inner_.rhs_forces(p, w, force, f);
    add_forcing(p, w, f);
  }

  int switching_count() const { return inner_.switching_count(); }  ///< S's
  /// S's switching functions.
  template <class P, class T>
  void switching(const P* p, const T* w, T* g) const {
    inner_.switching(p, w, g);
  }
  void switching_scales(const double* p, double* s) const { inner_.switching_scales(p, s); }  ///< S's

  /// None: the field depends on time (ModelImpl reports ForcingInfo's reason).
  template <class P>
  bool equilibrium(const P*, P*) const {
    return false;
  }
  /// Why a forced model has none (forced_equilibrium_obstacle).
  std::string equilibrium_obstacle(const double*) const { return forced_equilibrium_obstacle(*info_); }

  /// S's scales, and the period T for t.
  void scales(const double* p, double* s) const {
    inner_.scales(p, s);
    s[inner_.size()] = period(p);
  }
  /// S's continuation scales (else its scales), and the period T for t.
  void continuation_scales(const double* p, double* s) const {
    if constexpr (stickslip::detail::HasContinuationScales<S>)
      inner_.continuation_scales(p, s);
    else
      inner_.scales(p, s);
    s[inner_.size()] = period(p);
  }
  /// S's initial state at t = 0.
  void initial_state(const double* p, double* w) const {
    inner_.initial_state(p, w);
    w[inner_.size()] = 0.0;
  }
  double stick_speed(const double* p) const { return inner_.stick_speed(p); }  ///< S's

  /// The forcing period T = 2 pi / eta [s].
  static double period(const double* p) { return harmonic_period(p, std::size_t(i_eta)); }

 private:
  template <class P, class T>
  void add_forcing(const P* p, const T* w, T* f) const {
    using std::cos;
    const int n = inner_.size();
    f[1] = f[1] + p[i_F0] * cos(p[i_eta] * w[n]) / p[i_m];  // block 1's velocity y_1 is state 1
    f[n] = T(1.0);
  }
  S inner_;
  std::shared_ptr<const ModelInfo> info_;
};

/// The forced structures of the registry's forcing=harmonic (src/CMakeLists.txt compiles one per
/// friction law).
template <class L>
using HarmonicBelt = Harmonic<Belt<L>>;
/// The forced chain of law L (see HarmonicBelt).
template <class L>
using HarmonicChain = Harmonic<BeltChain<L>>;

}  // namespace stickslip::models
