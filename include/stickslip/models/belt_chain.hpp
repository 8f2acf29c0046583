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

/// The parameter, state and switching descriptions of a chain of `blocks` blocks of law L.
template <class L>
std::shared_ptr<const ModelInfo> belt_chain_info(int blocks);

/// N blocks on the belt coupled by springs, each with a contact of law L (see the file comment): a
/// model in the sense of model/concept.hpp.
template <class L>
class BeltChain {
 public:
  static constexpr int dim = Eigen::Dynamic;  ///< the state dimension, N block_dim, set at run time
  static constexpr int block_dim = 2 + L::states;  ///< states per block: x, y, the law's states
  static constexpr int num_params = 4 + L::main_count + L::shape_count;  ///< m, k, kc, v_b, the law's
  /// @var BeltChain::i_m
  /// Index of the mass m [kg] of a block in p.
  /// @var BeltChain::i_k
  /// Index of the stiffness k [N/m] of a block's spring to the support in p.
  /// @var BeltChain::i_kc
  /// Index of the coupling stiffness kc [N/m] in p.
  /// @var BeltChain::i_main
  /// Index of the law's first main parameter in p.
  /// @var BeltChain::i_vb
  /// Index of the belt speed v_b [m/s] in p.
  /// @var BeltChain::i_shape
  /// Index of the law's first shape parameter in p.
  static constexpr int i_m = 0, i_k = 1, i_kc = 2, i_main = 3, i_vb = 3 + L::main_count,
                       i_shape = i_vb + 1;
  using Law = typename L::template At<i_main, i_shape>;  ///< the law at this model's indices
  static constexpr int per_block_switching = 1 + Law::kink_count;  ///< v_r and the law's kinks

  /// @throws InputError unless 1 <= blocks <= max_chain_blocks.
  explicit BeltChain(int blocks);

  int blocks() const { return blocks_; }  ///< the number of blocks N
  int size() const { return blocks_ * block_dim; }  ///< the state dimension n = N block_dim
  const ModelInfo& info() const { return *info_; }  ///< names, units, parameters (parameters.hpp)
  const std::shared_ptr<const ModelInfo>& info_ptr() const { return info_; }  ///< info(), shared

  /// f(w) = dw/dt (see the file comment).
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

  /// Contact c (block c + 1): its relative velocity [m/s] and friction force [N], from the law
  /// (for outputs).
  template <class S, class T>
  void contact(const S* p, const T* w, int c, T& vr, T& force) const {
    const T* wb = w + c * block_dim;
    vr = p[i_vb] - wb[1];
    std::array<T, L::states> dz;
    Law::rates(p, vr, wb + 2, dz.data(), force);
  }

  // ---- set-valued contacts (L::set_valued: coulomb; model/contacts.hpp) --------------------
  static constexpr bool contact_directions_constant = true;  ///< b_j = e_(y_j) / m, for every w
  /// v_r,c = v_b - y_c [m/s] of contact c.
  template <class S, class T>
  T relative_velocity(const S* p, const T* w, int c) const
    requires(set_valued_law<L>)
  {
    return p[i_vb] - w[c * block_dim + 1];
  }
  /// F_S [N], the bound of a stuck contact's force (the same for every contact).
  template <class S>
  S static_bound(const S* p, int /*contact*/) const
    requires(set_valued_law<L>)
  {
    return Law::static_bound(p);
  }
  /// The friction force [N] of contact c slipping in direction s = +-1: s g(s v_r,c) + sigma2
  /// v_r,c.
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

  int switching_count() const { return blocks_ * per_block_switching; }  ///< N per_block_switching
  int contact_count() const { return blocks_; }  ///< one contact per block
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
  /// The scale of y for each v_r,i, the internal state's for the kinks.
  void switching_scales(const double* p, double* s) const {
    double st[block_dim];
    block_scales(p, st);
    for (int b = 0; b < blocks_; ++b) s[b] = st[1];
    // The kinks' scale is the internal state's (a law without kinks, Coulomb, has no st[2]).
    if constexpr (Law::kink_count > 0)
      for (int i = blocks_; i < switching_count(); ++i) s[i] = st[2];
  }

  /// The uniform sliding equilibrium in closed form (file comment); false at v_b = 0.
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
  /// At v_b = 0, why there is no isolated equilibrium; "" otherwise.
  std::string equilibrium_obstacle(const double* p) const;

  /// The physical scales, each block's those of the single block (belt.hpp).
  void scales(const double* p, double* s) const {
    for (int b = 0; b < blocks_; ++b) block_scales(p, s + b * block_dim);
  }
  /// Scales of the collocation unknowns, each block's those of the single block (belt.hpp):
  /// F_C / k, F_C / sqrt(k m), the law's.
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
  /// |v_b| [m/s]; the default stick threshold is 1e-2 of it.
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

/// kc, the coupling stiffness between neighbouring blocks [N/m], >= 0.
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
