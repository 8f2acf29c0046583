// The modes of set-valued contacts (model/contacts.hpp; the coulomb law, models/coulomb.hpp) in
// the integrator: each contact slips in direction s = +-1 or is stuck; per mode set the field is
// smooth, and its events are where a contact's mode may change (docs/integration.md, "Contact
// modes").
//
//   slip s:  F_c = kinetic_force(w, c, s)   (the mode's s, not sgn(v_r): smooth through v_r = 0)
//            event v_r,c = 0 (the function's sign is s while the mode lasts)
//   stuck:   F_S = the required forces, W_SS F_S = -q_S (model/contacts.hpp), so that dv_r/dt = 0:
//            v_r is a linear invariant of the mode's field, which every Runge-Kutta and
//            Rosenbrock method keeps to rounding (Hairer, Lubich, Wanner, Geometric Numerical
//            Integration, Thm. IV.1.5); event F_S,c - |F_req,c| = 0
//
// At an event (and at the start) the contacts at rest Z (the stuck ones, those whose v_r reached
// 0, and any other at v_r = 0 to rounding) are projected onto v_r = 0 (the least-squares step in
// the state's scales) and choose their modes together, the others keeping theirs:
//   one contact:  stick if |F_req| <= F_S, else slip in the direction sgn(F_req) (the slip then
//                 continues through zero with the other sign, or starts from rest);
//   several:      friction at rest as a linear complementarity problem with the static bounds
//                 (integrate/lcp.hpp, Siconos' Lemke): a_i != 0 slips in the sign of a_i. Where
//                 the kinetic force at rest is below the static bound (v_s = 0: F_C < F_S), the
//                 slipping contacts' forces drop to it and the rest is solved again, until no
//                 contact starts to slip (static friction holds wherever it can).
// A stuck contact whose required force reached its bound counts as beyond it (its bound is taken
// 1e-8 smaller at that instant: ties break towards slip, so that an event cannot repeat at the
// same instant). A slipping contact's acceleration
// that does not agree with its direction, or an LCP without solution, is a mode conflict.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/integrate/contact_mode.hpp"
#include "stickslip/integrate/dense_output.hpp"
#include "stickslip/integrate/events.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/integrate/lcp.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/contacts.hpp"

namespace stickslip::integration {

/// The set-valued contacts of a model bound to its parameters: the mode set, the field of each
/// mode, the required forces, the mode events and the choice of the modes (file comment).
template <class M>
class ContactModes {
 public:
  static constexpr int dim = M::dim;  ///< the model's state dimension
  using State = Eigen::Matrix<double, dim, 1>;  ///< the state vector
  /// The force directions b_j do not depend on w (model/contacts.hpp): taken once.
  static constexpr bool constant_directions = stickslip::detail::contact_directions_constant<M>();

  /// p: the model's parameters; scales: the states' physical scales (the projection's metric).
  ContactModes(const M& model, const double* p, const State& scales)
      : model_(&model), p_(p, p + model.info().parameters->size()), n_(model.size()),
        nc_(model.contact_count()), scale2_(scales.array().square()),
        modes_(std::size_t(nc_), ContactMode::slip_positive), force_(static_cast<std::size_t>(nc_)),
        f_(n_) {
    // grad v_r,c: v_r is affine in the state, so one AD pass (chunks of seeds) at the origin gives
    // it everywhere.
    grad_.resize(static_cast<std::size_t>(nc_));
    bound_.resize(static_cast<std::size_t>(nc_));
    for (Eigen::Index c0 = 0; c0 < n_; c0 += ad_chunk) {
      using D = Dual<double, ad_chunk>;
      std::vector<D> wd(static_cast<std::size_t>(n_));
      for (Eigen::Index i = 0; i < n_; ++i) {
        wd[std::size_t(i)] = D(0.0);
        if (i >= c0 && i < c0 + ad_chunk) wd[std::size_t(i)].der[std::size_t(i - c0)] = 1.0;
      }
      for (int c = 0; c < nc_; ++c) {
        const D v = model.relative_velocity(p_.data(), wd.data(), c);
        for (int j = 0; j < ad_chunk && c0 + j < n_; ++j)
          if (v.der[std::size_t(j)] != 0.0) grad_[std::size_t(c)].push_back({int(c0 + j), v.der[std::size_t(j)]});
      }
    }
    for (int c = 0; c < nc_; ++c) bound_[std::size_t(c)] = model.static_bound(p_.data(), c);
    if constexpr (constant_directions) {
      State w0 = State::Zero(n_);
      dir_ = force_directions(w0.data());
    }
  }

  int count() const { return nc_; }  ///< the number of contacts nc
  const std::vector<ContactMode>& modes() const { return modes_; }  ///< the current modes
  const ContactMode* mode_data() const { return modes_.data(); }  ///< the same, as an array
  ContactMode mode(int c) const { return modes_[std::size_t(c)]; }  ///< contact c's mode
  double bound(int c) const { return bound_[std::size_t(c)]; }  ///< contact c's F_S [N]
  bool any_stuck() const { return !stuck_.empty(); }  ///< some contact is stuck

  /// v_r,c(w) [m/s].
  double relative_velocity(const State& w, int c) const {
    return model_->relative_velocity(p_.data(), w.data(), c);
  }

  /// The field of the current modes at w (double: the integrator's stages).
  void field(const State& w, State& f) const {
    if constexpr (constant_directions)
      field_impl(w.data(), f.data(), force_.data());
    else
      field_out_of_line(w, f);
  }
  /// The same for any scalar type (the AD Jacobian of the mode's field).
  template <class T>
  void field_t(const T* w, T* f) const {
    if constexpr (std::is_same_v<T, double>) {
      field_impl(w, f, force_.data());
    } else {
      std::vector<T> force(static_cast<std::size_t>(nc_));
      field_impl(w, f, force.data());
    }
  }
  /// The friction force of every contact at w in the current modes (stuck: the required force).
  void forces(const State& w, double* out) const {
    State f(n_);
    field_impl(w.data(), f.data(), out);
  }
  /// The event function of each contact in its mode: slip: v_r; stuck: F_S - |F_req|.
  void event_values(const State& w, double* g) const {
    if (!stuck_.empty()) {
      State& f = f_;
      field_impl(w.data(), f.data(), force_.data());
    }
    for (int c = 0; c < nc_; ++c)
      g[c] = modes_[std::size_t(c)] == ContactMode::stick
                 ? bound_[std::size_t(c)] - std::abs(force_[std::size_t(c)])
                 : relative_velocity(w, c);
  }
  /// The sign each event function has while its mode lasts (slip s: s; stuck: +1).
  int event_sign(int c) const {
    const ContactMode m = modes_[std::size_t(c)];
    return m == ContactMode::stick ? 1 : static_cast<int>(m);
  }

  /// The outcome of a choice of modes.
  struct Choice {
    bool ok = true;             ///< a consistent mode set was found
    std::vector<int> conflict;  ///< the contacts of a mode conflict
    std::string why;            ///< what the conflict is (when not ok)
  };

  /// Choose the modes of the contacts at rest (file comment): `at_rest` are projected onto v_r = 0
  /// in w and choose stick or slip; `breaking[c]` marks stuck contacts whose required force
  /// reached the bound. The current modes become the chosen ones (when ok).
  Choice choose(State& w, const std::vector<int>& at_rest, const std::vector<char>& breaking) {
    Choice out;
    project(w, at_rest);
    std::vector<ContactMode> next = modes_;
    for (int c : at_rest) next[std::size_t(c)] = ContactMode::stick;
    for (std::size_t round = 0; round <= at_rest.size(); ++round) {
      std::vector<int> undecided;
      for (int c : at_rest)
        if (next[std::size_t(c)] == ContactMode::stick) undecided.push_back(c);
      if (undecided.empty()) break;
      set_modes(next);
      // q_U and W_UU of the undecided contacts, the others slipping with their kinetic forces.
      const Eigen::Index nu = Eigen::Index(undecided.size());
      Eigen::VectorXd q(nu), b(nu);
      Eigen::MatrixXd wm(nu, nu);
      free_accelerations(w, undecided, q, wm);
      for (Eigen::Index i = 0; i < nu; ++i) {
        const int c = undecided[std::size_t(i)];
        b[i] = bound_[std::size_t(c)] * (breaking[std::size_t(c)] ? 1.0 - breaking_margin : 1.0);
      }
      std::vector<int> started;
      if (nu == 1) {
        if (!(wm(0, 0) < 0)) {
          out = conflict({undecided[0]}, fmt::format("its force does not oppose its relative "
                                                     "acceleration (dv_r/dt / dF = {} >= 0)",
                                                     wm(0, 0)));
          return out;
        }
        const double required = -q[0] / wm(0, 0);
        if (std::abs(required) > b[0]) {
          next[std::size_t(undecided[0])] = required > 0 ? ContactMode::slip_positive : ContactMode::slip_negative;
          started.push_back(undecided[0]);
        }
      } else {
        const BoxFriction r = solve_box_friction(-wm, q, b);
        if (!r.solved) {
          const std::string missing = lcp_solver_error();
          out = conflict(undecided, missing.empty() ? "friction at rest has no solution (the LCP of "
                                                      "the contacts at rest is not solvable)"
                                                    : missing);
          return out;
        }
        for (Eigen::Index i = 0; i < nu; ++i) {
          const double tol = 1e-10 * (std::abs(q[i]) + wm.row(i).cwiseAbs().dot(b) + 1e-300);
          if (std::abs(r.accel[i]) > tol) {
            const int c = undecided[std::size_t(i)];
            next[std::size_t(c)] = r.accel[i] > 0 ? ContactMode::slip_positive : ContactMode::slip_negative;
            started.push_back(c);
          }
        }
      }
      if (started.empty()) break;
      // Where a contact that starts to slip has a kinetic force at rest below its bound, the
      // others' required forces change: solve again for those still at rest.
      bool drops = false;
      for (int c : started) {
        const double k = std::abs(model_->kinetic_force(p_.data(), w.data(), c,
                                                        event_sign_of(next[std::size_t(c)])));
        drops = drops || k < bound_[std::size_t(c)] * (1 - 1e-12);
      }
      if (!drops) break;
    }
    set_modes(next);
    // Every contact at rest that slips must accelerate in its direction with the final forces, to
    // within 1e-7 of the acceleration its static bound alone gives (|W_cc| F_S; above the
    // breaking margin: a breakaway at the bound starts with a = 0 to rounding).
    State f(n_);
    field_impl(w.data(), f.data(), force_.data());
    const std::vector<Sparse> dirs = constant_directions ? dir_ : force_directions(w.data());
    std::vector<int> bad;
    for (int c : at_rest) {
      const ContactMode m = modes_[std::size_t(c)];
      if (m == ContactMode::stick) continue;
      const double a = dot_grad(c, f.data());
      const double size = std::abs(sparse_dot(grad_[std::size_t(c)], dirs[std::size_t(c)])) * bound_[std::size_t(c)];
      if (static_cast<int>(m) * a < -1e-7 * (size + 1e-300)) bad.push_back(c);
    }
    if (!bad.empty()) out = conflict(bad, "no slip direction agrees with the contact's acceleration");
    return out;
  }

  /// The modes of the contacts at rest at the start: those with |v_r| within rounding of 0
  /// (`zero_tol[c]`) choose (choose()); the others slip in the sign of v_r.
  Choice start(State& w, const std::vector<double>& zero_tol) {
    std::vector<int> at_rest;
    std::vector<ContactMode> m(static_cast<std::size_t>(nc_));
    for (int c = 0; c < nc_; ++c) {
      const double v = relative_velocity(w, c);
      if (std::abs(v) <= zero_tol[std::size_t(c)]) {
        at_rest.push_back(c);
        m[std::size_t(c)] = ContactMode::stick;
      } else {
        m[std::size_t(c)] = v > 0 ? ContactMode::slip_positive : ContactMode::slip_negative;
      }
    }
    set_modes(m);
    return choose(w, at_rest, std::vector<char>(std::size_t(nc_), 0));
  }

  /// Set the modes (the stuck set's W and its inverse are formed here, once per mode set, when
  /// the force directions do not depend on the state).
  void set_modes(const std::vector<ContactMode>& m) {
    modes_ = m;
    stuck_.clear();
    for (int c = 0; c < nc_; ++c)
      if (m[std::size_t(c)] == ContactMode::stick) stuck_.push_back(c);
    if constexpr (constant_directions) {
      const Eigen::Index ns = Eigen::Index(stuck_.size());
      Eigen::MatrixXd wm(ns, ns);
      for (Eigen::Index i = 0; i < ns; ++i)
        for (Eigen::Index j = 0; j < ns; ++j)
          wm(i, j) = sparse_dot(grad_[std::size_t(stuck_[std::size_t(i)])], dir_[std::size_t(stuck_[std::size_t(j)])]);
      diagonal_ = wm.isDiagonal(0.0);
      winv_ = diagonal_ ? Eigen::MatrixXd(wm.diagonal().cwiseInverse().asDiagonal())
                        : Eigen::MatrixXd(wm.fullPivLu().inverse());
    }
  }

 private:
  static constexpr double eps = std::numeric_limits<double>::epsilon();
  /// A breaking contact's bound is taken this much smaller (relative) at its event: above the
  /// resolution 1e-10 of the LCP's accelerations, so that the tie |F_req| = F_S at the located
  /// event (the far side of the crossing by a few ulp) is decided as slip.
  static constexpr double breaking_margin = 1e-8;
  using Sparse = std::vector<std::pair<int, double>>;

  static int event_sign_of(ContactMode m) { return m == ContactMode::stick ? 1 : static_cast<int>(m); }

  static double sparse_dot(const Sparse& a, const Sparse& b) {
    double s = 0.0;
    for (const auto& [i, x] : a)
      for (const auto& [j, y] : b)
        if (i == j) s += x * y;
    return s;
  }
  template <class T>
  T dot_grad(int c, const T* f) const {
    T s = T(0.0);
    for (const auto& [k, g] : grad_[std::size_t(c)]) s = s + g * f[k];
    return s;
  }

  /// b_j(w) = df/dF_j (f is affine in F: AD at F = 0, chunks of seeds), as sparse columns.
  std::vector<Sparse> force_directions(const double* w) const {
    using D = Dual<double, ad_chunk>;
    std::vector<Sparse> out(static_cast<std::size_t>(nc_));
    std::vector<D> wd(static_cast<std::size_t>(n_)), fd(static_cast<std::size_t>(n_)), force(static_cast<std::size_t>(nc_));
    for (Eigen::Index i = 0; i < n_; ++i) wd[std::size_t(i)] = D(w[i]);
    for (int c0 = 0; c0 < nc_; c0 += ad_chunk) {
      for (int c = 0; c < nc_; ++c) {
        force[std::size_t(c)] = D(0.0);
        if (c >= c0 && c < c0 + ad_chunk) force[std::size_t(c)].der[std::size_t(c - c0)] = 1.0;
      }
      model_->rhs_forces(p_.data(), wd.data(), force.data(), fd.data());
      for (Eigen::Index i = 0; i < n_; ++i)
        for (int j = 0; j < ad_chunk && c0 + j < nc_; ++j)
          if (fd[std::size_t(i)].der[std::size_t(j)] != 0.0)
            out[std::size_t(c0 + j)].push_back({int(i), fd[std::size_t(i)].der[std::size_t(j)]});
    }
    return out;
  }

  /// With directions that depend on the state, the field (their AD, an LU of the stuck set) is
  /// one function called by every stage: inlined into each of dop853's 13 stages it made its
  /// step 380 kB of code and the file contact model's translation unit 90 s of GCC's time.
  [[gnu::noinline]] void field_out_of_line(const State& w, State& f) const {
    field_impl(w.data(), f.data(), force_.data());
  }

  /// f with the slipping contacts' kinetic forces and the stuck ones' required forces; `force`
  /// receives every contact's force.
  template <class T>
  void field_impl(const T* w, T* f, T* force) const {
    for (int c = 0; c < nc_; ++c) {
      const ContactMode m = modes_[std::size_t(c)];
      force[c] = m == ContactMode::stick ? T(0.0) : model_->kinetic_force(p_.data(), w, c, static_cast<int>(m));
    }
    model_->rhs_forces(p_.data(), w, force, f);
    const std::size_t ns = stuck_.size();
    if (ns == 0) return;
    if constexpr (constant_directions) {
      // q_i = grad v_r,i . f(w, F_slip, F_S = 0); F_S = -W^-1 q; f += sum_j b_j F_j.
      if (diagonal_) {
        for (std::size_t i = 0; i < ns; ++i) {
          const int c = stuck_[i];
          force[c] = -(winv_(Eigen::Index(i), Eigen::Index(i)) * dot_grad(c, f));
        }
      } else {
        std::vector<T> q(ns);
        for (std::size_t i = 0; i < ns; ++i) q[i] = dot_grad(stuck_[i], f);
        for (std::size_t i = 0; i < ns; ++i) {
          T acc = T(0.0);
          for (std::size_t j = 0; j < ns; ++j) acc = acc - winv_(Eigen::Index(i), Eigen::Index(j)) * q[j];
          force[stuck_[i]] = acc;
        }
      }
      for (std::size_t j = 0; j < ns; ++j) {
        const int c = stuck_[j];
        for (const auto& [k, b] : dir_[std::size_t(c)]) f[k] = f[k] + b * force[c];
      }
    } else {
      // b_j depends on the state: the directions by AD of rhs_forces in the forces at this w
      // (in T arithmetic, so that the Jacobian of the mode's field sees their derivatives too).
      using D = Dual<T, 1>;
      std::vector<D> wd(static_cast<std::size_t>(n_)), fd(static_cast<std::size_t>(n_)), fdd(static_cast<std::size_t>(n_));
      for (Eigen::Index i = 0; i < n_; ++i) wd[std::size_t(i)] = D(w[i]);
      std::vector<std::vector<T>> dirs(ns, std::vector<T>(static_cast<std::size_t>(n_)));
      for (std::size_t j = 0; j < ns; ++j) {
        for (int c = 0; c < nc_; ++c) fd[std::size_t(c)] = D(force[c]);
        fd[std::size_t(stuck_[j])].der[0] = T(1.0);
        model_->rhs_forces(p_.data(), wd.data(), fd.data(), fdd.data());
        for (Eigen::Index i = 0; i < n_; ++i) dirs[j][std::size_t(i)] = fdd[std::size_t(i)].der[0];
      }
      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> wm(ns, ns);
      Eigen::Matrix<T, Eigen::Dynamic, 1> q(ns);
      for (std::size_t i = 0; i < ns; ++i) {
        q[Eigen::Index(i)] = dot_grad(stuck_[i], f);
        for (std::size_t j = 0; j < ns; ++j) wm(Eigen::Index(i), Eigen::Index(j)) = dot_grad(stuck_[i], dirs[j].data());
      }
      const Eigen::Matrix<T, Eigen::Dynamic, 1> fs = wm.partialPivLu().solve(-q);
      for (std::size_t j = 0; j < ns; ++j) {
        force[stuck_[j]] = fs[Eigen::Index(j)];
        for (Eigen::Index k = 0; k < n_; ++k) f[k] = f[k] + dirs[j][std::size_t(k)] * fs[Eigen::Index(j)];
      }
    }
  }

  /// q_U = grad v_r,U . f(w, F_slip, F_U = 0) and W_UU (the undecided contacts stuck, their
  /// forces 0; the others as in the current modes).
  void free_accelerations(const State& w, const std::vector<int>& u, Eigen::VectorXd& q,
                          Eigen::MatrixXd& wm) const {
    std::vector<double> force(static_cast<std::size_t>(nc_));
    State f(n_);
    for (int c = 0; c < nc_; ++c) {
      const ContactMode m = modes_[std::size_t(c)];
      force[std::size_t(c)] = m == ContactMode::stick ? 0.0 : model_->kinetic_force(p_.data(), w.data(), c, static_cast<int>(m));
    }
    model_->rhs_forces(p_.data(), w.data(), force.data(), f.data());
    const std::vector<Sparse> dirs = constant_directions ? dir_ : force_directions(w.data());
    for (std::size_t i = 0; i < u.size(); ++i) {
      q[Eigen::Index(i)] = dot_grad(u[i], f.data());
      for (std::size_t j = 0; j < u.size(); ++j)
        wm(Eigen::Index(i), Eigen::Index(j)) = sparse_dot(grad_[std::size_t(u[i])], dirs[std::size_t(u[j])]);
    }
  }

  /// w -= D G^T (G D G^T)^-1 v_r (G: the rows grad v_r,c of the contacts in `set`, D =
  /// diag(scale^2)): the nearest state in the scales with v_r = 0 on those contacts.
  void project(State& w, const std::vector<int>& set) const {
    const Eigen::Index k = Eigen::Index(set.size());
    if (k == 0) return;
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(k, n_);
    Eigen::VectorXd v(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      for (const auto& [j, x] : grad_[std::size_t(set[std::size_t(i)])]) g(i, j) = x;
      v[i] = relative_velocity(w, set[std::size_t(i)]);
    }
    const Eigen::MatrixXd gd = g * scale2_.matrix().asDiagonal();
    const Eigen::VectorXd y = (gd * g.transpose()).ldlt().solve(v);
    w -= gd.transpose() * y;
    // An affine v_r is now 0 to rounding; the contacts' own velocity components exactly so
    // where the gradient has one entry (the built-in structures: y_c = v_b).
    for (Eigen::Index i = 0; i < k; ++i) {
      const Sparse& gr = grad_[std::size_t(set[std::size_t(i)])];
      if (gr.size() != 1) continue;
      const auto [j, x] = gr.front();
      const double r = relative_velocity(w, set[std::size_t(i)]);
      w[j] -= r / x;
    }
  }

  Choice conflict(std::vector<int> contacts, std::string why) const {
    Choice c;
    c.ok = false;
    c.conflict = std::move(contacts);
    c.why = std::move(why);
    return c;
  }

  const M* model_;
  std::vector<double> p_;
  Eigen::Index n_;
  int nc_;
  Eigen::Array<double, dim, 1> scale2_;
  std::vector<ContactMode> modes_;
  std::vector<int> stuck_;
  std::vector<Sparse> grad_;  ///< grad v_r,c (constant)
  std::vector<Sparse> dir_;   ///< b_c (constant_directions)
  std::vector<double> bound_;
  Eigen::MatrixXd winv_;      ///< W_SS^-1 of the stuck set (constant_directions)
  bool diagonal_ = true;
  mutable std::vector<double> force_;
  mutable State f_;
};

}  // namespace stickslip::integration
