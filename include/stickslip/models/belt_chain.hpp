// belt_chain: N identical blocks on the belt, each pulled by the spring k to a fixed support,
// neighbours coupled by springs kc, free ends, each block with its own contact of the same law.
//
//   state (x_1, y_1, z_1, ..., x_N, y_N, z_N) (with q internal states per contact: (x_i, y_i,
//   z_i1 .. z_iq)); v_r,i = v_b - y_i
//   dx_i/dt = y_i,
//   dy_i/dt = (F(v_r,i, z_i) - k x_i - kc [(x_i - x_(i-1)) + (x_i - x_(i+1))]) / m
//             (the bracket without the terms of a missing neighbour: free ends)
//   dz_i/dt = rates(v_r,i, z_i)
//
// i.e. m x'' = F - k x - kc L x with L the free-free path Laplacian (diagonal 1, 2, ..., 2, 1,
// off-diagonal -1). Parameters: m, k, kc [N/m] >= 0, the law's main parameters, v_b, the law's
// shape parameters. Option blocks = N >= 1 (N = 1 is the paper's model: the coupling vanishes).
// Equilibrium: the uniform one, each block at the single block's (x = F_ss(v_b) / k, y = 0, z =
// z_ss(v_b)): the coupling forces vanish when all x_i are equal. Its linearisation splits into N
// modes, mode j that of the single block with k replaced by k + kc lambda_j, lambda_j = 2 - 2
// cos(pi j / N), j = 0..N-1, the eigenvalues of L (tests: every Hopf point of the chain is one of
// the single block's). Switching functions: v_r,i for each block, then each contact's kinks.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stickslip/model/parameters.hpp"
#include "stickslip/models/belt.hpp"

namespace stickslip::models {

/// The largest chain the registry builds (option blocks); a bound on memory and time, not on
/// the method.
inline constexpr int max_chain_blocks = 1000;

template <class L>
std::shared_ptr<const ModelInfo> belt_chain_info(int blocks);

template <class L>
class BeltChain {
 public:
  static constexpr int dim = Eigen::Dynamic;
  static constexpr int block_dim = 2 + L::states;
  static constexpr int num_params = 4 + L::main_count + L::shape_count;
  static constexpr int i_m = 0, i_k = 1, i_kc = 2, i_main = 3, i_vb = 3 + L::main_count,
                       i_shape = i_vb + 1;
  using Law = typename L::template At<i_main, i_shape>;
  static constexpr int per_block_switching = 1 + Law::kink_count;

  /// @throws InputError unless 1 <= blocks <= max_chain_blocks.
  explicit BeltChain(int blocks);

  int blocks() const { return blocks_; }
  int size() const { return blocks_ * block_dim; }
  const ModelInfo& info() const { return *info_; }
  const std::shared_ptr<const ModelInfo>& info_ptr() const { return info_; }

  template <class S, class T>
  void rhs(const S* p, const T* w, T* f) const {
    for (int b = 0; b < blocks_; ++b) {
      const T* wb = w + b * block_dim;
      T* fb = f + b * block_dim;
      const T vr = p[i_vb] - wb[1];
      std::array<T, L::states> dz;
      T force;
      Law::rates(p, vr, wb + 2, dz.data(), force);
      const T spring = spring_force(p, w, b);
      fb[0] = wb[1];
      fb[1] = (force - spring) / p[i_m];
      for (int i = 0; i < L::states; ++i) fb[2 + i] = dz[std::size_t(i)];
    }
  }

  template <class S, class T>
  void contact(const S* p, const T* w, int c, T& vr, T& force) const {
    const T* wb = w + c * block_dim;
    vr = p[i_vb] - wb[1];
    std::array<T, L::states> dz;
    Law::rates(p, vr, wb + 2, dz.data(), force);
  }

  // ---- set-valued contacts (L::set_valued: coulomb; model/contacts.hpp) --------------------
  static constexpr bool contact_directions_constant = true;  // b_j = e_(y_j) / m
  template <class S, class T>
  T relative_velocity(const S* p, const T* w, int c) const
    requires(set_valued_law<L>)
  {
    return p[i_vb] - w[c * block_dim + 1];
  }
  template <class S>
  S static_bound(const S* p, int /*contact*/) const
    requires(set_valued_law<L>)
  {
    return Law::static_bound(p);
  }
  template <class S, class T>
  T kinetic_force(const S* p, const T* w, int c, int s) const
    requires(set_valued_law<L>)
  {
    return Law::kinetic(p, relative_velocity(p, w, c), s);
  }
  /// The field with the friction forces F_b given (file comment, F_b in place of F(v_r,b, z_b)).
  template <class S, class T>
  void rhs_forces(const S* p, const T* w, const T* force, T* f) const
    requires(set_valued_law<L>)
  {
    for (int b = 0; b < blocks_; ++b) {
      const T* wb = w + b * block_dim;
      T* fb = f + b * block_dim;
      fb[0] = wb[1];
      fb[1] = (force[b] - spring_force(p, w, b)) / p[i_m];
    }
  }

  int switching_count() const { return blocks_ * per_block_switching; }
  int contact_count() const { return blocks_; }
  /// v_r,1 .. v_r,N, then the kinks of block 1, 2, ...
  template <class S, class T>
  void switching(const S* p, const T* w, T* g) const {
    for (int b = 0; b < blocks_; ++b) {
      const T* wb = w + b * block_dim;
      g[b] = p[i_vb] - wb[1];
      if constexpr (Law::kink_count > 0)
        Law::kink_values(p, g[b], wb + 2, g + blocks_ + b * Law::kink_count);
    }
  }
  void switching_scales(const double* p, double* s) const {
    double st[block_dim];
    block_scales(p, st);
    for (int b = 0; b < blocks_; ++b) s[b] = st[1];
    // The kinks' scale is the internal state's (a law without kinks, Coulomb, has no st[2]).
    if constexpr (Law::kink_count > 0)
      for (int i = blocks_; i < switching_count(); ++i) s[i] = st[2];
  }

  template <class S>
  bool equilibrium(const S* p, S* w) const {
    if (p[i_vb] == 0.0) return false;
    std::array<S, L::states> z;
    S force;
    Law::steady(p, p[i_vb], z.data(), force);
    const S x = force / p[i_k];
    for (int b = 0; b < blocks_; ++b) {
      S* wb = w + b * block_dim;
      wb[0] = x;
      wb[1] = S(0.0);
      for (int i = 0; i < L::states; ++i) wb[2 + i] = z[std::size_t(i)];
    }
    return true;
  }
  std::string equilibrium_obstacle(const double* p) const;

  void scales(const double* p, double* s) const {
    for (int b = 0; b < blocks_; ++b) block_scales(p, s + b * block_dim);
  }
  void continuation_scales(const double* p, double* s) const {
    const double fc = Law::coulomb_force(p);
    for (int b = 0; b < blocks_; ++b) {
      double* sb = s + b * block_dim;
      sb[0] = fc / p[i_k];
      sb[1] = fc / std::sqrt(p[i_k] * p[i_m]);
      Law::internal_continuation_scales(p, sb + 2);
    }
  }
  /// Every block at the paper's initial state (x0 = 0.01 m, y0 = v_b, z0 = 1.1e-5 m).
  void initial_state(const double* p, double* w) const {
    for (int b = 0; b < blocks_; ++b) {
      double* wb = w + b * block_dim;
      wb[0] = 0.01;
      wb[1] = p[i_vb];
      for (int i = 0; i < L::states; ++i) wb[2 + i] = i == 0 ? 1.1e-5 : 0.0;
    }
  }
  double stick_speed(const double* p) const { return std::abs(p[i_vb]); }

 private:
  /// k x_b + kc [(x_b - x_(b-1)) + (x_b - x_(b+1))], without the terms of a missing neighbour.
  template <class S, class T>
  T spring_force(const S* p, const T* w, int b) const {
    const T* wb = w + b * block_dim;
    T spring = p[i_k] * wb[0];
    if (b > 0) spring = spring + p[i_kc] * (wb[0] - w[(b - 1) * block_dim]);
    if (b + 1 < blocks_) spring = spring + p[i_kc] * (wb[0] - w[(b + 1) * block_dim]);
    return spring;
  }
  void block_scales(const double* p, double* s) const {
    s[0] = Law::force_scale(p) / p[i_k];
    s[1] = std::max(std::abs(p[i_vb]), Law::speed_scale(p));
    if (!(s[1] > 0)) s[1] = Law::force_scale(p) / std::sqrt(p[i_k] * p[i_m]);
    Law::internal_scales(p, s + 2);
  }

  int blocks_;
  std::shared_ptr<const ModelInfo> info_;
};

}  // namespace stickslip::models

namespace stickslip::models {

ParameterInfo coupling_parameter();
/// The options model belt_chain accepts (blocks, friction), as the registry lists them.
std::vector<ModelOption> belt_chain_options();

template <class L>
std::shared_ptr<const ModelInfo> belt_chain_info(int blocks) {
  auto info = std::make_shared<ModelInfo>();
  info->name = "belt_chain";
  info->description = std::string("a chain of identical blocks on the belt, coupled by springs "
                                  "kc, each with ") + L::name + " friction";
  info->options = {{"blocks", std::to_string(blocks)}, {"friction", L::name}};
  info->option_info = belt_chain_options();
  std::vector<ParameterInfo> params = block_parameters();
  params.push_back(coupling_parameter());
  for (auto& p : L::main_parameters()) params.push_back(p);
  params.push_back(belt_speed_parameter());
  for (auto& p : L::shape_parameters()) params.push_back(p);
  info->parameters = std::make_shared<const ParameterSet>(
      std::move(params), L::constraints(BeltChain<L>::i_main, BeltChain<L>::i_shape));
  constexpr int bd = BeltChain<L>::block_dim;
  for (int b = 1; b <= blocks; ++b) {
    const std::string s = "_" + std::to_string(b);
    const int x = (b - 1) * bd;
    info->states.push_back({"x" + s, "m", x + 1});
    info->states.push_back({"y" + s, "m/s", -1});
    for (auto& st : L::internal_states(s)) info->states.push_back(st);
  }
  for (int b = 1; b <= blocks; ++b)
    info->switching.push_back({"v_r_" + std::to_string(b), "m/s", SwitchingKind::contact,
                               (b - 1) * bd + 1});
  for (int b = 1; b <= blocks; ++b)
    for (auto& k : L::kinks("_" + std::to_string(b))) info->switching.push_back(k);
  return info;
}

template <class L>
BeltChain<L>::BeltChain(int blocks) : blocks_(blocks) {
  if (blocks < 1 || blocks > max_chain_blocks)
    throw InputError("model option blocks = " + std::to_string(blocks) +
                     " is out of range (allowed: an integer 1 .. " +
                     std::to_string(max_chain_blocks) + ")");
  info_ = belt_chain_info<L>(blocks);
}

template <class L>
std::string BeltChain<L>::equilibrium_obstacle(const double* p) const {
  return p[i_vb] == 0.0 ? belt_equilibrium_obstacle(p[i_vb]) : std::string();
}

}  // namespace stickslip::models
