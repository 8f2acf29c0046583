// belt: the paper's single block on a moving belt, with any friction law of the library.
//
//   state w = (x, y, z_1 .. z_q): displacement x [m], velocity y = dx/dt [m/s], the law's internal
//   states (q = 1: the bristle deflection z [m])
//   v_r   = v_b - y                                   relative velocity of belt and block [m/s]
//   dx/dt = y,   dy/dt = (F(v_r, z) - k x) / m,   dz/dt = rates(v_r, z)     (paper Eqs. 2, 3, 6)
//
// Parameters: m [kg] > 0, k [N/m] > 0, the law's main parameters, v_b [m/s] (finite), the law's
// shape parameters: with friction=lugre exactly the paper's Table 1 in its order (docs/model.md).
// Switching functions: v_r (the contact), then the law's own kinks. Equilibrium in closed form
// for v_b != 0: y = 0, z = z_ss(v_b), x = F_ss(v_b) / k (paper Eqs. 4, 5; for v_b < 0 the mirror
// image); at v_b = 0 every point with k x = sigma0 z, y = 0 is at rest (a continuum, no isolated
// equilibrium). Physical scales (tolerances, distances): (F_S / k, max(|v_b|, v_s), the law's scale
// of z, e.g. F_S / sigma0).
//
// With friction=lugre the vector field is evaluated in the stage form of the fused Runge-Kutta
// chain (the integrator's fast path, docs/integration.md "Fused stage chain"):
//   dy/dt = [sigma0 z + (sigma1 + sigma2) v_r - k x] / m - (sigma1 / m) load / g,
// load = sigma0 |v_r| z, g = g(v_r): (F - k x) / m with Eq. 1 inserted, associated so that the exp
// in g is followed by one division and one subtraction only. It agrees with the generic (F - k x)
// / m to rounding (test Model.VectorFieldMatchesTheContactTerms).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"
#include "stickslip/models/friction_law.hpp"

namespace stickslip::models {

/// The parameter, state and switching descriptions of a belt model of law L.
template <class L>
std::shared_ptr<const ModelInfo> belt_info();

/// The paper's single block on a moving belt with friction law L (see the file comment): a model
/// in the sense of model/concept.hpp.
template <class L>
class Belt {
 public:
  static constexpr int dim = 2 + L::states;  ///< the state dimension: x, y, the law's states
  static constexpr int num_params = 3 + L::main_count + L::shape_count;  ///< m, k, v_b and the law's
  // Parameter indices: m, k, the law's main parameters, v_b, the law's shape parameters.
  /// @var Belt::i_m
  /// Index of the mass m [kg] in p.
  /// @var Belt::i_k
  /// Index of the spring stiffness k [N/m] in p.
  /// @var Belt::i_main
  /// Index of the law's first main parameter in p.
  /// @var Belt::i_vb
  /// Index of the belt speed v_b [m/s] in p.
  /// @var Belt::i_shape
  /// Index of the law's first shape parameter in p.
  static constexpr int i_m = 0, i_k = 1, i_main = 2, i_vb = 2 + L::main_count, i_shape = i_vb + 1;
  using Law = typename L::template At<i_main, i_shape>;  ///< the law at this model's indices
  static constexpr int switching_total = 1 + Law::kink_count;  ///< v_r and the law's kinks

  Belt() : info_(belt_info<L>()) {}

  int size() const { return dim; }  ///< the state dimension n (= dim)
  const ModelInfo& info() const { return *info_; }  ///< names, units, parameters (parameters.hpp)
  const std::shared_ptr<const ModelInfo>& info_ptr() const { return info_; }  ///< info(), shared

  /// f(w) = dw/dt (see the file comment).
  template <class S, class T>
  void rhs(const S* p, const T* w, T* f) const {
    if constexpr (L::has_stage_form) {
      const StageForm<T> s = stage_form(p, w, Law::scaled(p, relative_velocity(p, w)));
      f[0] = s.smooth[0];
      f[1] = s.smooth[1] - s.late;
      f[2] = s.smooth[2];
    } else {
      const T vr = relative_velocity(p, w);
      std::array<T, L::states> dz;
      T force;
      Law::rates(p, vr, w + 2, dz.data(), force);
      f[0] = w[1];
      f[1] = (force - p[i_k] * w[0]) / p[i_m];
      for (int i = 0; i < L::states; ++i) f[2 + i] = dz[std::size_t(i)];
    }
  }

  /// v_r = v_b - y [m/s].
  template <class S, class T>
  static T relative_velocity(const S* p, const T* w) {
    return p[i_vb] - w[1];
  }

  /// The contact: its relative velocity, its friction force F and bristle rates, from the law
  /// (for outputs: the friction force column of simulate).
  template <class S, class T>
  void contact(const S* p, const T* w, int /*contact*/, T& vr, T& force) const {
    vr = relative_velocity(p, w);
    std::array<T, L::states> dz;
    Law::rates(p, vr, w + 2, dz.data(), force);
  }

  // ---- a set-valued contact (L::set_valued: coulomb; model/contacts.hpp) -------------------
  static constexpr bool contact_directions_constant = true;  ///< b = e_y / m, the same for every w
  /// v_r = v_b - y [m/s] of the one contact.
  template <class S, class T>
  static T relative_velocity(const S* p, const T* w, int /*contact*/)
    requires(set_valued_law<L>)
  {
    return relative_velocity(p, w);
  }
  /// F_S [N], the bound of the stuck contact's force.
  template <class S>
  static S static_bound(const S* p, int /*contact*/)
    requires(set_valued_law<L>)
  {
    return Law::static_bound(p);
  }
  /// The friction force [N] of the contact slipping in direction s = +-1: s g(s v_r) + sigma2 v_r.
  template <class S, class T>
  static T kinetic_force(const S* p, const T* w, int /*contact*/, int s)
    requires(set_valued_law<L>)
  {
    return Law::kinetic(p, relative_velocity(p, w), s);
  }
  /// dx/dt = y, dy/dt = (F - k x) / m with the friction force F given.
  template <class S, class T>
  static void rhs_forces(const S* p, const T* w, const T* force, T* f)
    requires(set_valued_law<L>)
  {
    f[0] = w[1];
    f[1] = (force[0] - p[i_k] * w[0]) / p[i_m];
  }

  int switching_count() const { return switching_total; }  ///< v_r and the law's kinks
  int contact_count() const { return 1; }  ///< one contact, block and belt
  /// v_r, then the law's kinks.
  template <class S, class T>
  void switching(const S* p, const T* w, T* g) const {
    g[0] = relative_velocity(p, w);
    if constexpr (Law::kink_count > 0) Law::kink_values(p, g[0], w + 2, g + 1);
  }
  /// The scale of y for v_r, the internal state's for the kinks.
  void switching_scales(const double* p, double* s) const {
    double st[dim];
    scales(p, st);
    s[0] = st[1];
    // The kinks' scale is the internal state's (a law without kinks, Coulomb, has no st[2]).
    if constexpr (Law::kink_count > 0)
      for (int i = 1; i < switching_total; ++i) s[i] = st[2];
  }

  /// The sliding equilibrium in closed form (file comment); false at v_b = 0.
  template <class S>
  bool equilibrium(const S* p, S* w) const {
    if (p[i_vb] == 0.0) return false;
    std::array<S, L::states> z;
    S force;
    Law::steady(p, p[i_vb], z.data(), force);
    w[1] = S(0.0);
    for (int i = 0; i < L::states; ++i) w[2 + i] = z[std::size_t(i)];
    w[0] = force / p[i_k];
    return true;
  }
  /// At v_b = 0, why there is no isolated equilibrium; "" otherwise.
  std::string equilibrium_obstacle(const double* p) const;

  /// The physical scales (file comment): x by the law's force scale / k, y by max(|v_b|, v_s), z
  /// by the law's.
  void scales(const double* p, double* s) const {
    s[0] = Law::force_scale(p) / p[i_k];
    s[1] = std::max(std::abs(p[i_vb]), Law::speed_scale(p));
    if (!(s[1] > 0)) s[1] = Law::force_scale(p) / std::sqrt(p[i_k] * p[i_m]);
    Law::internal_scales(p, s + 2);
  }
  /// Scales of the collocation unknowns: x by F_C / k (the spring stretch of one Coulomb force),
  /// y by F_C / sqrt(k m) (that stretch times the natural frequency), z by the law's (F_C /
  /// sigma0): each O(1) on the whole cycle branch for the paper's parameters.
  void continuation_scales(const double* p, double* s) const {
    const double fc = Law::coulomb_force(p);
    s[0] = fc / p[i_k];
    s[1] = fc / std::sqrt(p[i_k] * p[i_m]);
    Law::internal_continuation_scales(p, s + 2);
  }
  /// The paper's initial state of Figs. 5-7: x0 = 0.01 m, y0 = v_b, z0 = 1.1e-5 m (other internal
  /// states 0).
  void initial_state(const double* p, double* w) const {
    w[0] = 0.01;
    w[1] = p[i_vb];
    for (int i = 0; i < L::states; ++i) w[2 + i] = i == 0 ? 1.1e-5 : 0.0;
  }
  /// |v_b| [m/s]; the default stick threshold is 1e-2 of it.
  double stick_speed(const double* p) const { return std::abs(p[i_vb]); }

  // ---- the fused stage form (L::has_stage_form; the integrator's fast path) ----------------
  /// f = smooth - late e_y, where `late` = (sigma1 / m) load / g is the one term of dy/dt that
  /// waits for the Stribeck function g, taken at the scaled relative velocity u the caller passes
  /// (u = (v_b - y) / v_s up to rounding). Why a caller passes u: in an explicit Runge-Kutta step
  /// the next stage's argument has y_next = base + c dy/dt, and the chain of dependent operations
  /// from one exp to the next is the step's cost. A stepper that forms u_next = u(base - c smooth_y)
  /// + (c / v_s) late puts only one multiply and one add between the division that ends `late` and
  /// the next exp.
  template <class T>
  struct StageForm {
    T smooth[dim];  ///< f without the late term
    T late;         ///< (sigma1 / m) load / g, subtracted from dy/dt
  };
  /// f at w in the stage form, g taken at the scaled relative velocity u (StageForm).
  template <class S, class T>
  StageForm<T> stage_form(const S* p, const T* w, const T& u) const
    requires(L::has_stage_form)
  {
    const auto b = Law::bristle(p, relative_velocity(p, w), u, w[2]);
    const S inv_m = 1.0 / p[i_m];
    const T smooth = (p[Law::sigma0] * w[2] + (p[Law::sigma1] + p[Law::sigma2]) * b.vr -
                      p[i_k] * w[0]) * inv_m;
    const T damped_load = (p[Law::sigma1] * inv_m) * b.load;
    return {{w[1], smooth, b.vr - b.load / b.g}, damped_load / b.g};
  }
  /// u at velocity y: affine in y, du/dy = -1 / v_s (the stepper forms the next stage's u from
  /// it and du_dlate = 1 / v_s).
  double scaled_vr(const double* p, double y) const
    requires(L::has_stage_form)
  {
    return Law::scaled(p, p[i_vb] - y);
  }
  /// 1 / v_s [s/m]: the next stage's u changes by c / v_s times `late` (StageForm).
  double du_dlate(const double* p) const
    requires(L::has_stage_form)
  {
    return 1.0 / p[Law::vs];
  }

 private:
  std::shared_ptr<const ModelInfo> info_;
};

}  // namespace stickslip::models

namespace stickslip::models {

/// m and k of a block, v_b of the belt (the structures' own parameters; docs/model.md).
std::vector<ParameterInfo> block_parameters();
/// v_b, the belt velocity [m/s] (aliases v_belt, v_b).
ParameterInfo belt_speed_parameter();
/// "parameter vb = 0 has no isolated sliding equilibrium ..." (the structures' obstacle).
std::string belt_equilibrium_obstacle(double vb);
/// The options model belt accepts (friction), as the registry lists them (src/model/registry.cpp).
std::vector<ModelOption> belt_options();

template <class L>
std::shared_ptr<const ModelInfo> belt_info() {
  auto info = std::make_shared<ModelInfo>();
  info->name = "belt";
  // Appended in place: GCC 12 at -O1 warns (a false -Warray-bounds) on string + literal + ...
  info->description = "a mass on a spring on a moving belt (the paper's model), with ";
  info->description += L::name;
  info->description += " friction";
  info->options = {{"friction", L::name}};
  info->option_info = belt_options();
  std::vector<ParameterInfo> params = block_parameters();
  for (auto& p : L::main_parameters()) params.push_back(p);
  params.push_back(belt_speed_parameter());
  for (auto& p : L::shape_parameters()) params.push_back(p);
  info->parameters = std::make_shared<const ParameterSet>(
      std::move(params), L::constraints(Belt<L>::i_main, Belt<L>::i_shape));
  info->states = {{"x", "m", 1}, {"y", "m/s", -1}};
  for (auto& s : L::internal_states("")) info->states.push_back(s);
  info->switching = {{"v_r", "m/s", SwitchingKind::contact, 1}};
  for (auto& k : L::kinks("")) info->switching.push_back(k);
  return info;
}

template <class L>
std::string Belt<L>::equilibrium_obstacle(const double* p) const {
  return p[i_vb] == 0.0 ? belt_equilibrium_obstacle(p[i_vb]) : std::string();
}

}  // namespace stickslip::models
