// Continuation of periodic orbits in one parameter by orthogonal collocation (the AUTO-07p
// formulation: Doedel, Keller & Kernevez, Int. J. Bifurcation and Chaos 1 (1991) 745-772), with
// Floquet multipliers, detection and refinement of folds of cycles, period doublings, torus
// bifurcations and of a user "grazing" test function (the onset of sticking for the belt).
//
// Problem. A T-periodic solution of w' = f(w, mu), time rescaled to t in [0, 1]:
//     u'(t) = T f(u(t), mu),   u(0) = u(1),                                    (BVP)
//     integral_0^1 <u(t), u_ref'(t)> dt = 0                                     (phase)
//     <u - u_0, u_0'>_w + (T - T_0) T_0' / T_s^2 + (mu - mu_0) mu_0' / mu_s^2 = ds  (arclength)
// where (u_0, T_0, mu_0) is the previous point, (u_0', T_0', mu_0') its unit tangent, u_ref the
// previous orbit (the phase condition removes the time-shift invariance: it is the minimum over
// shifts of ||u(. + s) - u_ref||_2, Doedel 1981), <a, b>_w = integral_0^1 a(t).b(t) dt, and T_s,
// mu_s are scales (options). The state is scaled componentwise, u = s v, so that all unknowns are
// O(1): v' = T f(s v, mu) / s.
//
// Discretisation: piecewise polynomials of degree m (ncol) on N (ntst) mesh intervals, collocated at
// the Gauss-Legendre points (collocation.hpp). Unknowns: the (N m + 1) node values, T and mu.
// Equations: N m dim collocation equations (each multiplied by h_j), dim boundary conditions, the
// phase and the arclength condition. Newton's method; the Jacobian of f with respect to (w, mu)
// comes from one evaluation of the templated vector field with Dual<double, dim + 1> (autodiff.hpp).
// The condensed bordered system (cyclic block-bidiagonal in the mesh values, plus T and mu) is
// solved by sequential Householder elimination (cyclic_solver.hpp), in O(N dim^3).
//
// Floquet multipliers: AUTO's condensation. With T and mu fixed, the linearised collocation
// equations of interval j relate its m + 1 node values; eliminating the m interior-and-end nodes
// gives v_j = G_j v_(j-1) at mesh points, and the monodromy matrix of the discretised variational
// equation is M = G_N ... G_1. Its eigenvalues are the multipliers, accurate to the order of the
// collocation (they converge like the orbit); one of them is the trivial multiplier 1, whose
// computed distance from 1 is reported as an accuracy indicator. (Collocation at Gauss points is
// A-stable, so stiff decaying modes give small, if inaccurate, multipliers: they never masquerade as
// critical ones unless h |lambda| >> 100 on every interval.)
//
// Special points, from sign changes of test functions between consecutive points, refined by the
// continuation engine's locator (continuation.hpp: locate_zero, the Illinois method) on the
// arclength step from the earlier point:
//   fold            mu' (the parameter component of the tangent)
//   period doubling prod over nontrivial multipliers of (mult + 1)          (real)
//   torus           prod over pairs of nontrivial multipliers (m_i m_j - 1), reported only if the
//                   pair at the refined point is complex (otherwise a neutral saddle)
//   grazing         the user function CycleOptions::grazing (e.g. min over the cycle of v_r)
//
// Step control (the engine's, continuation.hpp; CycleOptions::continuation): halve ds when Newton
// fails or when the tangent turns by more than acos(min_cos); grow it by 1.5 after fast convergence.
// The mesh is adapted every `adapt_every` steps.
//
// Start at a Hopf point (hopf_start): u = w_e + ds Re(q exp(2 pi i t)) with q the critical
// eigenvector, T = 2 pi / omega, the first tangent (Re(q e^(2 pi i t)), 0, 0) and the first phase
// reference that same function (the equilibrium has no derivative to refer to).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/bifurcation/floquet.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/periodic_types.hpp"
#include "stickslip/core/autodiff.hpp"
#include "stickslip/integrate/contact_mode.hpp"
#include "stickslip/linear/spectrum.hpp"
#include "stickslip/model/concept.hpp"

namespace stickslip {

// The types (CycleStatus, CycleEvent, PeriodicOrbit, HopfStart, CycleSegment, CycleOptions,
// CyclePoint, CycleSpecialPoint, CycleBranch, CycleSolve, CycleSectionSolve) and validate():
// periodic_types.hpp.

/// classify_multipliers and the test functions of the special points: floquet.hpp.

/// df/dw at (w, mu) by automatic differentiation of the templated field (field(u, mu) on
/// FieldVec<T, N>).
template <int N, class F>
Eigen::Matrix<double, N, N> field_jacobian(const F& field, const Eigen::VectorXd& w, double mu) {
  auto x = detail::field_vec<double, N>(w.size());
  for (Eigen::Index c = 0; c < w.size(); ++c) x[std::size_t(c)] = w(c);
  return ad_jacobian<N>([&](const auto& u) {
    using T = std::decay_t<decltype(u[0])>;
    return field(u, T(mu));
  }, x);
}

/// The Hopf start at an equilibrium w_e of field(., mu): the eigenvalue pair with positive
/// imaginary part closest to the imaginary axis.
template <int N, class F>
HopfStart hopf_start(const F& field, const Eigen::VectorXd& equilibrium, double mu) {
  const Eigen::Matrix<double, N, N> j = field_jacobian<N>(field, equilibrium, mu);
  const EigenDecomposition<N> es = eigen_decomposition<N>(j, true);
  const long best = es.ok ? critical_pair_index(es.values) : -1;
  if (best < 0) throw InputError("hopf_start: the Jacobian has no complex eigenvalue pair");
  HopfStart h;
  h.equilibrium = equilibrium;
  h.eigenvector = es.vectors.col(best);
  h.omega = es.values(best).imag();
  h.param = mu;
  return h;
}

/// The vector field as the collocation needs it: f and its derivatives with respect to the
/// (scaled) state and the parameter, and the plain value. The collocation code is compiled once
/// per dimension against this interface (src/bifurcation/collocation_problem.hpp); FieldKernel adapts a templated
/// field.
template <int N>
class CollocationKernel {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;  ///< a state
  using MatN = Eigen::Matrix<double, N, N>;  ///< a Jacobian
  virtual ~CollocationKernel() = default;
  /// f(s v, mu) / s, its derivative with respect to v and to mu, at the scaled state v.
  virtual void eval(const VecN& v, double mu, const VecN& scale, VecN& f, MatN& jv,
                    VecN& jmu) const = 0;
  /// f(u, mu) at the unscaled state u.
  virtual void value(const VecN& u, double mu, VecN& f) const = 0;
};

/// A templated field(u, mu) (FieldVec<T, N> and T, generic in T) as a CollocationKernel: one
/// evaluation with n + 1 seeds for a fixed dimension, passes of ad_chunk seeds for a run-time one.
template <int N, class F>
class FieldKernel final : public CollocationKernel<N> {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;  ///< a state
  using MatN = Eigen::Matrix<double, N, N>;  ///< a Jacobian
  /// The kernel of `field` (kept by reference).
  explicit FieldKernel(const F& field) : field_(field) {}
  void eval(const VecN& v, double mu, const VecN& scale, VecN& f, MatN& jv,
            VecN& jmu) const override {
    if constexpr (N != Eigen::Dynamic) {
      using D = Dual<double, N + 1>;
      std::array<D, N> u;
      for (int c = 0; c < N; ++c) u[c] = scale[c] * seed<double, N + 1>(v(c), c);
      const D mud = seed<double, N + 1>(mu, N);
      const std::array<D, N> r = field_(u, mud);
      for (int c = 0; c < N; ++c) {
        const double inv = 1.0 / scale[c];
        f(c) = r[c].val * inv;
        for (int q = 0; q < N; ++q) jv(c, q) = r[c].der[q] * inv;
        jmu(c) = r[c].der[N] * inv;
      }
    } else {
      using D = Dual<double, ad_chunk>;
      const int n = static_cast<int>(v.size());
      f.resize(n);
      jmu.resize(n);
      jv.resize(n, n);
      std::vector<D> u(static_cast<std::size_t>(n));
      for (int c0 = 0; c0 < n + 1; c0 += ad_chunk) {
        for (int c = 0; c < n; ++c) {
          D vd(v(c));
          if (c >= c0 && c < c0 + ad_chunk) vd.der[c - c0] = 1.0;
          u[std::size_t(c)] = scale[c] * vd;
        }
        const D mud = (n >= c0 && n < c0 + ad_chunk) ? seed<double, ad_chunk>(mu, n - c0) : D(mu);
        const std::vector<D> r = field_(u, mud);
        const int nc = std::min(ad_chunk, n + 1 - c0);
        for (int c = 0; c < n; ++c) {
          const double inv = 1.0 / scale[c];
          if (c0 == 0) f(c) = r[std::size_t(c)].val * inv;
          for (int j = 0; j < nc; ++j) {
            const int q = c0 + j;
            if (q < n)
              jv(c, q) = r[std::size_t(c)].der[j] * inv;
            else
              jmu(c) = r[std::size_t(c)].der[j] * inv;
          }
        }
      }
    }
  }
  void value(const VecN& u, double mu, VecN& f) const override {
    auto x = detail::field_vec<double, N>(u.size());
    for (Eigen::Index c = 0; c < u.size(); ++c) x[std::size_t(c)] = u[c];
    const auto r = field_(x, mu);
    f.resize(u.size());
    for (Eigen::Index c = 0; c < u.size(); ++c) f[c] = r[std::size_t(c)];
  }

 private:
  const F& field_;
};

/// The cores of the functions below (src/bifurcation/cycle_driver.hpp), compiled for N = 2, 3 and Eigen::Dynamic
/// in the library; other fixed sizes go through the run-time-sized core (AsDynamicField).
template <int N>
CycleBranch continue_cycles_kernel(const CollocationKernel<N>& field, const HopfStart& start,
                                   const CycleOptions& opt);
/// The core of continue_cycles from an orbit.
template <int N>
CycleBranch continue_cycles_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& orbit,
                                   double direction, const CycleOptions& opt);
/// The core of solve_cycle_at.
template <int N>
CycleSolve solve_cycle_at_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& guess,
                                 double param, const CycleOptions& opt);
/// The core of solve_cycle_section.
template <int N>
CycleSectionSolve solve_cycle_section_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& base,
                                             const PeriodicOrbit& direction, double s,
                                             const CycleOptions& opt, int adapt_passes,
                                             const PeriodicOrbit* guess);
/// The cores' explicit instantiation declarations for state size N (compiled in the library).
#define STICKSLIP_PERIODIC_EXTERN(N)                                                             \
  extern template CycleSectionSolve solve_cycle_section_kernel<N>(                                \
      const CollocationKernel<N>&, const PeriodicOrbit&, const PeriodicOrbit&, double,            \
      const CycleOptions&, int, const PeriodicOrbit*);                                            \
  extern template CycleBranch continue_cycles_kernel<N>(const CollocationKernel<N>&,              \
                                                        const HopfStart&, const CycleOptions&);   \
  extern template CycleBranch continue_cycles_kernel<N>(const CollocationKernel<N>&,              \
                                                        const PeriodicOrbit&, double,             \
                                                        const CycleOptions&);                     \
  extern template CycleSolve solve_cycle_at_kernel<N>(const CollocationKernel<N>&,                \
                                                      const PeriodicOrbit&, double,               \
                                                      const CycleOptions&);
STICKSLIP_PERIODIC_EXTERN(2)
STICKSLIP_PERIODIC_EXTERN(3)
STICKSLIP_PERIODIC_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_PERIODIC_EXTERN

/// A fixed-size field as a run-time-sized one (for the sizes the library does not compile).
template <int N, class F>
struct AsDynamicField {
  const F& field;  ///< the fixed-size field(std::array<T, N>, mu)
  /// field(u, mu) with u and the result as vectors of N values.
  template <class T, class M>
  std::vector<T> operator()(const std::vector<T>& u, const M& mu) const {
    std::array<T, N> x;
    for (int i = 0; i < N; ++i) x[std::size_t(i)] = u[std::size_t(i)];
    const std::array<T, N> r = field(x, mu);
    return std::vector<T>(r.begin(), r.end());
  }
};
namespace detail {
template <int N>
constexpr bool periodic_compiled = N == 2 || N == 3 || N == Eigen::Dynamic;
}

/// Continue the branch of cycles born at a Hopf point. `field(u, mu)` takes FieldVec<T, N>
/// (std::array<T, N>, or std::vector<T> for N = Eigen::Dynamic) and T (generic in T: it is called
/// with Dual numbers) and returns the same container. The direction is the one in which the
/// Newton corrector lands (AUTO's convention: the branch leaves the Hopf point on the side where
/// the cycles exist). @throws InputError for bad options.
template <int N, class F>
CycleBranch continue_cycles(const F& field, const HopfStart& start, const CycleOptions& opt) {
  if constexpr (detail::periodic_compiled<N>) {
    const FieldKernel<N, F> kernel(field);
    return continue_cycles_kernel<N>(kernel, start, opt);
  } else {
    const AsDynamicField<N, F> dyn{field};
    const FieldKernel<Eigen::Dynamic, AsDynamicField<N, F>> kernel(dyn);
    return continue_cycles_kernel<Eigen::Dynamic>(kernel, start, opt);
  }
}

/// Continue from a converged (or nearly converged) orbit; the first tangent is the parameter
/// direction `direction` (+1 or -1), which the first corrector step replaces by the true tangent.
template <int N, class F>
CycleBranch continue_cycles(const F& field, const PeriodicOrbit& orbit, double direction,
                            const CycleOptions& opt) {
  if constexpr (detail::periodic_compiled<N>) {
    const FieldKernel<N, F> kernel(field);
    return continue_cycles_kernel<N>(kernel, orbit, direction, opt);
  } else {
    const AsDynamicField<N, F> dyn{field};
    const FieldKernel<Eigen::Dynamic, AsDynamicField<N, F>> kernel(dyn);
    return continue_cycles_kernel<Eigen::Dynamic>(kernel, orbit, direction, opt);
  }
}

/// Solve for the cycle at a fixed parameter value from a guess (e.g. a branch orbit), on the
/// guess's mesh or, if ntst differs from the guess's, on an adapted mesh of ntst intervals.
/// When Newton does not converge from the guess directly (a guess far from `param` where the
/// orbit changes fast), the guess is solved at its own parameter and walked to `param` by
/// natural continuation (secant predictor, steps halved on failure).
template <int N, class F>
CycleSolve solve_cycle_at(const F& field, const PeriodicOrbit& guess, double param,
                          const CycleOptions& opt) {
  if constexpr (detail::periodic_compiled<N>) {
    const FieldKernel<N, F> kernel(field);
    return solve_cycle_at_kernel<N>(kernel, guess, param, opt);
  } else {
    const AsDynamicField<N, F> dyn{field};
    const FieldKernel<Eigen::Dynamic, AsDynamicField<N, F>> kernel(dyn);
    return solve_cycle_at_kernel<Eigen::Dynamic>(kernel, guess, param, opt);
  }
}

/// The cycle on the hyperplane <z - base, d>_w = s across the branch through `base` (z = (nodes,
/// period, mu) in the collocation's scaled arclength norm, d = direction / |direction|_w, the
/// direction on any mesh: resampled onto base's), the other parameters fixed: Newton from
/// base + s d with base as the phase reference. A section of the branch instead of a fixed mu:
/// well posed through a fold in mu, where the branch's points at fixed mu merge. Used to locate a
/// special point of the branch as a zero of its test function in s (cycle_curve.hpp). The
/// switching functions are not followed (no segments: the orbits of a fold, a period doubling
/// or a torus point do not cross v_r = 0, a grazing orbit touches it). `adapt_passes`: the mesh
/// adapted to the solution and solved again this many times. (No error estimates: they re-solve at
/// fixed mu, which on a canard's plateau is ill-posed.) `guess`: Newton's first iterate (a solution
/// on the same section at a nearby s: a warm start), else base + s d.
template <int N, class F>
CycleSectionSolve solve_cycle_section(const F& field, const PeriodicOrbit& base,
                                      const PeriodicOrbit& direction, double s,
                                      const CycleOptions& opt, int adapt_passes = 0,
                                      const PeriodicOrbit* guess = nullptr) {
  if constexpr (detail::periodic_compiled<N>) {
    const FieldKernel<N, F> kernel(field);
    return solve_cycle_section_kernel<N>(kernel, base, direction, s, opt, adapt_passes, guess);
  } else {
    const AsDynamicField<N, F> dyn{field};
    const FieldKernel<Eigen::Dynamic, AsDynamicField<N, F>> kernel(dyn);
    return solve_cycle_section_kernel<Eigen::Dynamic>(kernel, base, direction, s, opt, adapt_passes, guess);
  }
}

}  // namespace stickslip
