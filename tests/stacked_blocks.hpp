// Test model with two set-valued contacts that act on the same body, so that the modes of both
// at one instant are coupled (a linear complementarity problem): block 1 (mass m1, spring k1 to
// the ground) on the belt, block 2 (mass m2, spring k2 to the ground) on block 1.
//
//   state (x1, y1, x2, y2);   v_r1 = v_b - y1 (belt on block 1),   v_r2 = y1 - y2 (block 1 on 2)
//   m1 dy1/dt = F1 - F2 - k1 x1,   m2 dy2/dt = F2 - k2 x2
//   F_i slipping = s_i Fc_i (constant kinetic levels), |F_i| <= Fs_i stuck
//
// W_ij = grad v_r,i . b_j = [[-1/m1, 1/m1], [1/m1, -(1/m1 + 1/m2)]]; both stuck: F2 = k2 x2, F1 =
// k1 x1 + k2 x2. The template flag says whether the model declares its force directions constant
// (the integrator then forms W once per mode set) or not (W by AD at every evaluation): the two
// must give the same trajectory. A sign of -1 (the constructor's argument) turns block 1's friction
// around (its force then drives its own relative velocity: W_11 > 0), a model with no consistent
// modes; it is a value, not a template argument, so that the test compiles the model's code (the
// integrator with its contact modes, ~30 s) once per direction rule only.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip::testing_models {

template <bool Constant>
class StackedBlocks {
 public:
  static constexpr int dim = 4;
  static constexpr int num_params = 9;
  static constexpr bool contact_directions_constant = Constant;
  enum : int { m1, m2, k1, k2, fs1, fc1, fs2, fc2, vb };

  explicit StackedBlocks(int sign = 1) : sign_(sign), info_(make_info()) {}
  int size() const { return dim; }
  const ModelInfo& info() const { return *info_; }

  int contact_count() const { return 2; }
  template <class S, class T>
  T relative_velocity(const S* p, const T* w, int c) const {
    return c == 0 ? p[vb] - w[1] : w[1] - w[3];
  }
  template <class S>
  S static_bound(const S* p, int c) const {
    return c == 0 ? p[fs1] : p[fs2];
  }
  template <class S, class T>
  T kinetic_force(const S* p, const T* w, int c, int s) const {
    return T(0.0) * w[0] + (c == 0 ? p[fc1] : p[fc2]) * double(s);
  }
  template <class S, class T>
  void rhs_forces(const S* p, const T* w, const T* force, T* f) const {
    f[0] = w[1];
    f[1] = (double(sign_) * force[0] - force[1] - p[k1] * w[0]) / p[m1];
    f[2] = w[3];
    f[3] = (force[1] - p[k2] * w[2]) / p[m2];
  }
  template <class S, class T>
  void rhs(const S* p, const T* w, T* f) const {
    T force[2];
    for (int c = 0; c < 2; ++c) {
      const T v = relative_velocity(p, w, c);
      force[c] = v > 0.0 ? kinetic_force(p, w, c, 1) : (v < 0.0 ? kinetic_force(p, w, c, -1) : T(0.0));
    }
    rhs_forces(p, w, force, f);
  }
  int switching_count() const { return 2; }
  template <class S, class T>
  void switching(const S* p, const T* w, T* g) const {
    g[0] = relative_velocity(p, w, 0);
    g[1] = relative_velocity(p, w, 1);
  }
  void switching_scales(const double* p, double* s) const { s[0] = s[1] = std::abs(p[vb]); }
  // No isolated sliding equilibrium with both contacts slipping (block 2 rests on block 1).
  template <class S>
  bool equilibrium(const S*, S*) const {
    return false;
  }
  std::string equilibrium_obstacle(const double*) const { return "contact 2 sticks at rest"; }
  void scales(const double* p, double* s) const {
    s[0] = p[fs1] / p[k1];
    s[1] = std::abs(p[vb]);
    s[2] = p[fs2] / p[k2];
    s[3] = std::abs(p[vb]);
  }
  void initial_state(const double* p, double* w) const {
    w[0] = 0.0;
    w[1] = p[vb];
    w[2] = 0.0;
    w[3] = p[vb];
  }
  double stick_speed(const double* p) const { return std::abs(p[vb]); }

 private:
  static ParameterInfo vb_info() {
    ParameterInfo p;
    p.name = "vb";
    p.unit = "m/s";
    p.default_value = 0.01;
    return p;
  }
  static std::shared_ptr<const ModelInfo> make_info() {
    auto pos = [](std::string n, std::string u, double v) {
      ParameterInfo p;
      p.name = std::move(n);
      p.unit = std::move(u);
      p.default_value = v;
      p.min = 0.0;
      p.min_open = true;
      return p;
    };
    auto info = std::make_shared<ModelInfo>();
    info->name = "stacked_blocks";
    info->description = "block 2 on block 1 on the belt, Coulomb friction at both contacts";
    info->parameters = std::make_shared<const ParameterSet>(std::vector<ParameterInfo>{
        pos("m1", "kg", 1.0), pos("m2", "kg", 0.5), pos("k1", "N/m", 100.0), pos("k2", "N/m", 50.0),
        pos("Fs1", "N", 1.5), pos("Fc1", "N", 1.0), pos("Fs2", "N", 0.5), pos("Fc2", "N", 0.3),
        vb_info()});
    info->states = {{"x1", "m", 1}, {"y1", "m/s", -1}, {"x2", "m", 3}, {"y2", "m/s", -1}};
    info->switching = {{"v_r_1", "m/s", SwitchingKind::contact, -1},
                       {"v_r_2", "m/s", SwitchingKind::contact, -1}};
    return info;
  }
  int sign_;
  std::shared_ptr<const ModelInfo> info_;
};

}  // namespace stickslip::testing_models
