// What a model is, and the one adapter between a model and every algorithm: evaluation of the
// vector field, its derivatives by automatic differentiation, switching functions, the
// equilibrium, scales.
//
// A model is a small class M (models/belt.hpp is the library's example; examples/cpp/
// user_model.cpp one written outside the library) with
//
//   static constexpr int dim;          the state dimension, or Eigen::Dynamic if set at run time
//   static constexpr int num_params;   the number of parameters, or Eigen::Dynamic
//   int size() const;                  the state dimension n
//   const ModelInfo& info() const;     names, units, parameters (parameters.hpp)
//   template <class S, class T> void rhs(const S* p, const T* w, T* dwdt) const;
//                                      the vector field, written once for any scalar types:
//                                      S (parameters) and T (state) are double, Dual numbers
//                                      (core/autodiff.hpp) or the traced scalar of the region
//                                      map (sweep/staged.hpp)
//   int switching_count() const;       the kinks of the field, each a switching function g_i(w)
//   template <class S, class T> void switching(const S* p, const T* w, T* g) const;
//                                      (contacts' relative velocities first; ModelInfo::switching
//                                      names them): the integrator lands on g_i = 0
//   void switching_scales(const double* p, double* s) const;   typical size of each g_i
//   template <class S> bool equilibrium(const S* p, S* w) const;   closed form; false: none
//   std::string equilibrium_obstacle(const double* p) const;       why none ("" if one exists)
//   void scales(const double* p, double* s) const;      physical scale of each state
//   void initial_state(const double* p, double* w) const;
//   double stick_speed(const double* p) const;          sets the default stick threshold
//
// and optionally
//   void continuation_scales(const double* p, double* s) const;   (default: scales)
//   static constexpr bool closed_form_equilibrium = false;  with
//   void equilibrium_guess(const double* p, double* w) const;     Newton from there instead
//   template <class S, class T> void contact(const S* p, const T* w, int c, T& vr, T& F) const;
//                                      relative velocity and friction force of contact c
//   the fused stage form of the integrator (models/belt.hpp, stage_form / scaled_vr / du_dlate).
//
// Derivatives are never typed by hand: state_jacobian seeds the state with Dual<S, n> (one pass;
// for a run-time dimension, passes of `ad_chunk` seeds each, the chunked forward mode of
// ForwardDiff.jl), so a nested S gives derivatives of the Jacobian with respect to parameters.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <concepts>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// A state of scalar T and dimension Dim (Eigen::Dynamic: set at run time).
template <class T, int Dim>
using StateVec = Eigen::Matrix<T, Dim, 1>;
/// A Jacobian of scalar T, Dim x Dim.
template <class T, int Dim>
using StateMat = Eigen::Matrix<T, Dim, Dim>;

/// The state container a field of dimension N takes: std::array<T, N>, or std::vector<T> for
/// N = Eigen::Dynamic.
template <class T, int N>
using FieldVec = std::conditional_t<N == Eigen::Dynamic, std::vector<T>, std::array<T, std::size_t(N > 0 ? N : 1)>>;

namespace detail {
template <class T, int N>
FieldVec<T, N> field_vec(Eigen::Index n) {
  if constexpr (N == Eigen::Dynamic)
    return FieldVec<T, N>(static_cast<std::size_t>(n));
  else
    return FieldVec<T, N>{};
}
}  // namespace detail

/// Storage for a model's parameters with scalar type S: a fixed array when the count is known at
/// compile time, else a vector that keeps up to 16 values in place (every library model's count):
/// the analyses on the erased field (model/field.hpp) promote its parameters at every evaluation,
/// and an allocation there cost the collocation 3-5 % of a cycle branch.
template <class S, int NP>
using ParamStore = std::conditional_t<NP == Eigen::Dynamic, boost::container::small_vector<S, 16>,
                                      std::array<S, std::size_t(NP > 0 ? NP : 1)>>;

namespace detail {
/// A model type that is forced at compile time (models/harmonic.hpp: `static constexpr bool
/// forced = true`): it has no equilibrium, so its equilibrium solve, characteristic coefficients
/// and staged region map are not compiled (a file model is forced or not at run time).
template <class M>
concept ForcedType = requires { requires M::forced; };
template <class M>
concept HasContinuationScales = requires(const M& m, const double* p, double* s) {
  m.continuation_scales(p, s);
};
template <class M>
concept HasGuess = requires(const M& m, const double* p, double* w) { m.equilibrium_guess(p, w); };
template <class M>
concept HasStageForm = requires(const M& m, const double* p, const double* w) {
  m.stage_form(p, w, 0.0);
  m.scaled_vr(p, 0.0);
  m.du_dlate(p);
};
template <class M>
concept HasContact = requires(const M& m, const double* p, const double* w, double& a) {
  m.contact(p, w, 0, a, a);
};
/// A model that knows at run time whether its equilibrium guess is exact (a model file with
/// exact_equilibrium = true, interpreted: models/file_model.hpp).
template <class M>
concept HasRuntimeExactEquilibrium = requires(const M& m, const double* p, double* w) {
  { m.has_exact_equilibrium() } -> std::convertible_to<bool>;
  { m.exact_equilibrium(p, w) } -> std::convertible_to<bool>;
};
template <class M>
constexpr bool closed_form() {
  if constexpr (requires { M::closed_form_equilibrium; })
    return M::closed_form_equilibrium;
  else
    return true;
}
}  // namespace detail

/// True when the model gives its equilibrium in closed form (else Newton from a guess).
template <class M>
inline constexpr bool closed_form_equilibrium = detail::closed_form<M>();

/// The model's parameters as scalar type S, with parameter `which` replaced by `value` (so that
/// one parameter carries derivatives). which >= size: none replaced.
template <class S, class M>
ParamStore<S, M::num_params> promote(const M& model, const double* p, std::size_t which,
                                     const S& value) {
  ParamStore<S, M::num_params> out;
  const std::size_t np = model.info().parameters->size();
  if constexpr (M::num_params == Eigen::Dynamic) out.resize(np);
  for (std::size_t i = 0; i < np; ++i) out[i] = S(p[i]);
  if (which < np) out[which] = value;
  return out;
}

/// The parameters as scalar type S (no derivative seeded).
template <class S, class M>
ParamStore<S, M::num_params> promote(const M& model, const double* p) {
  return promote<S>(model, p, std::size_t(-1), S(0.0));
}

/// f(w) as a fixed-size (or dynamic) vector.
template <class M, class S, class T>
StateVec<T, M::dim> evaluate(const M& model, const S* p, const StateVec<T, M::dim>& w) {
  StateVec<T, M::dim> f(model.size());
  model.rhs(p, w.data(), f.data());
  return f;
}

/// df/dw at w (row i, column j: d(dw_i/dt)/dw_j) for any scalar S of parameters and state.
/// Fixed dimension: one pass with Dual<S, n>; run-time dimension: passes of ad_chunk seeds.
template <class M, class S>
StateMat<S, M::dim> state_jacobian(const M& model, const S* p, const S* w) {
  return forward_jacobian<M::dim>([&](const auto* wd, auto* fd) { model.rhs(p, wd, fd); }, w,
                                  model.size());
}

/// f, df/dw and df/dmu at (w, mu), where mu is parameter `which` (one evaluation with n + 1 seeds
/// for a fixed dimension; chunked otherwise). State and outputs in units scaled by `scale`
/// (u = scale .* v): f and its derivatives are those of v' = f(scale .* v) ./ scale.
template <class M>
void field_and_jacobians(const M& model, const double* p, std::size_t which, const double* v,
                         double mu, const double* scale, double* f, double* jv, double* jmu) {
  const int n = model.size();
  if constexpr (M::dim != Eigen::Dynamic) {
    constexpr int N = M::dim;
    using D = Dual<double, N + 1>;
    const auto pd = promote(model, p, which, seed<double, N + 1>(mu, N));
    std::array<D, N> u, r;
    for (int c = 0; c < N; ++c) u[c] = scale[c] * seed<double, N + 1>(v[c], c);
    model.rhs(pd.data(), u.data(), r.data());
    for (int c = 0; c < N; ++c) {
      const double inv = 1.0 / scale[c];
      f[c] = r[c].val * inv;
      for (int q = 0; q < N; ++q) jv[c + q * N] = r[c].der[q] * inv;  // column major
      jmu[c] = r[c].der[N] * inv;
    }
  } else {
    using D = Dual<double, ad_chunk>;
    std::vector<D> u(n), r(n);
    for (int c0 = 0; c0 < n + 1; c0 += ad_chunk) {
      const D mud = (n >= c0 && n < c0 + ad_chunk) ? seed<double, ad_chunk>(mu, n - c0) : D(mu);
      const auto pd = promote(model, p, which, mud);
      for (int c = 0; c < n; ++c) {
        D vd(v[c]);
        if (c >= c0 && c < c0 + ad_chunk) vd.der[c - c0] = 1.0;
        u[c] = scale[c] * vd;
      }
      model.rhs(pd.data(), u.data(), r.data());
      const int nc = std::min(ad_chunk, n + 1 - c0);
      for (int c = 0; c < n; ++c) {
        const double inv = 1.0 / scale[c];
        if (c0 == 0) f[c] = r[c].val * inv;
        for (int j = 0; j < nc; ++j) {
          const int q = c0 + j;
          if (q < n)
            jv[c + q * n] = r[c].der[j] * inv;
          else
            jmu[c] = r[c].der[j] * inv;
        }
      }
    }
  }
}

/// The physical scales of the states (tolerances, distances).
template <class M>
StateVec<double, M::dim> state_scales(const M& model, const double* p) {
  StateVec<double, M::dim> s(model.size());
  model.scales(p, s.data());
  return s;
}

/// The scales of the collocation unknowns (the model's continuation_scales, else its scales).
template <class M>
StateVec<double, M::dim> continuation_scales(const M& model, const double* p) {
  StateVec<double, M::dim> s(model.size());
  if constexpr (detail::HasContinuationScales<M>)
    model.continuation_scales(p, s.data());
  else
    model.scales(p, s.data());
  return s;
}

/// The model's initial state.
template <class M>
StateVec<double, M::dim> initial_state(const M& model, const double* p) {
  StateVec<double, M::dim> w(model.size());
  model.initial_state(p, w.data());
  return w;
}

/// Outcome of an equilibrium solve.
struct EquilibriumSolve {
  bool found = false;        ///< whether an equilibrium was found (scaled residual below 1e-8)
  int iterations = 0;        ///< Newton iterations (0 for a closed form)
  double residual = 0;       ///< max_i |f_i(w)| / scale_i at the result
  std::string message;       ///< why none, when not found
};

/// Newton for f(w, p) = 0 from w (double), in the model's scales; stops when the scaled update
/// is below 1e-14 or after 50 iterations. Returns whether it converged.
template <class M>
EquilibriumSolve newton_equilibrium(const M& model, const double* p, StateVec<double, M::dim>& w) {
  EquilibriumSolve out;
  const StateVec<double, M::dim> s = state_scales(model, p);
  for (out.iterations = 1; out.iterations <= 50; ++out.iterations) {
    const StateVec<double, M::dim> f = evaluate(model, p, w);
    const StateMat<double, M::dim> jac = state_jacobian(model, p, w.data());
    if (!f.allFinite() || !jac.allFinite()) {
      out.message = "the vector field is not finite at a Newton iterate";
      return out;
    }
    const Eigen::FullPivLU<StateMat<double, M::dim>> lu(jac);
    if (!lu.isInvertible()) {
      out.message = "the Jacobian is singular at a Newton iterate";
      return out;
    }
    const StateVec<double, M::dim> dw = lu.solve(f);
    w -= dw;
    if (!w.allFinite()) {
      out.message = "Newton diverged";
      return out;
    }
    if ((dw.array() / s.array()).abs().maxCoeff() < 1e-14) break;
  }
  const StateVec<double, M::dim> f = evaluate(model, p, w);
  out.residual = (f.array() / s.array()).abs().maxCoeff();
  out.found = out.residual < 1e-8 && out.iterations <= 50;
  if (!out.found) out.message = "Newton did not converge to an equilibrium";
  return out;
}

/// The equilibrium at parameters p of scalar type S. Closed form: the model's. Otherwise Newton at
/// the plain values from `guess` (the model's equilibrium_guess if null), then, for S carrying
/// derivatives, one step of the implicit function theorem in S arithmetic, w_S = w - J^-1 f(w,
/// p_S), which is exact to first order in the derivatives (f(w, p) = 0 at the converged w).
template <class M, class S>
bool equilibrium_of(const M& model, const S* p, S* w, const double* guess = nullptr,
                    EquilibriumSolve* report = nullptr) {
  if constexpr (closed_form_equilibrium<M>) {
    (void)guess;
    const bool ok = model.equilibrium(p, w);
    if (report) {
      report->found = ok;
      if (!ok) {
        std::vector<double> pv(model.info().parameters->size());
        for (std::size_t i = 0; i < pv.size(); ++i) pv[i] = value_of(p[i]);
        report->message = model.equilibrium_obstacle(pv.data());
      }
    }
    return ok;
  } else {
    const int n = model.size();
    const std::size_t np = model.info().parameters->size();
    auto plain = [&] {
      std::vector<double> v(np);
      for (std::size_t i = 0; i < np; ++i) v[i] = value_of(p[i]);
      return v;
    };
    if constexpr (detail::HasRuntimeExactEquilibrium<M>) {
      // The model's guess is its equilibrium in closed form: taken in S arithmetic, so the
      // derivatives S carries are exact, without Newton (as a closed form above). No plain copy
      // of the parameters unless it fails (the inner loop of a Hopf scan).
      if (model.has_exact_equilibrium()) {
        const bool ok = model.exact_equilibrium(p, w);
        if (report) {
          report->found = ok;
          if (!ok) report->message = model.equilibrium_obstacle(plain().data());
        }
        return ok;
      }
    }
    const std::vector<double> pv = plain();
    StateVec<double, M::dim> w0(n);
    if (guess)
      for (int i = 0; i < n; ++i) w0[i] = guess[i];
    else
      model.equilibrium_guess(pv.data(), w0.data());
    const EquilibriumSolve r = newton_equilibrium(model, pv.data(), w0);
    if (report) *report = r;
    if (!r.found) return false;
    if constexpr (std::is_same_v<S, double>) {
      for (int i = 0; i < n; ++i) w[i] = w0[i];
    } else {
      const StateMat<double, M::dim> jac = state_jacobian(model, pv.data(), w0.data());
      const Eigen::FullPivLU<StateMat<double, M::dim>> lu(jac);
      std::vector<S> ws(n), fs(n);
      for (int i = 0; i < n; ++i) ws[i] = S(w0[i]);
      model.rhs(p, ws.data(), fs.data());
      // w_S = w0 - J^-1 f_S, applied to each scalar component through the LU's inverse.
      // (solve of the identity: what inverse() evaluates to, without the copy of the LU that
      // GCC flags as reading an unset threshold)
      const StateMat<double, M::dim> jinv = lu.solve(StateMat<double, M::dim>::Identity(n, n));
      for (int i = 0; i < n; ++i) {
        S acc = S(w0[i]);
        for (int j = 0; j < n; ++j) acc = acc - jinv(i, j) * fs[j];
        w[i] = acc;
      }
    }
    return true;
  }
}

}  // namespace stickslip
