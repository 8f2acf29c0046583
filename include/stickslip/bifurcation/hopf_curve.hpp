// Hopf curves in a plane of two parameters, with omega and the first Lyapunov coefficient l1 along
// them, and the generalized Hopf (Bautin) points where l1 changes sign.
//
// Defining system: with the equilibrium x_e(p) eliminated (it is known as a function of the
// parameters: in closed form, Eq. 5 for the belt oscillator, or by Newton with the implicit
// function theorem for its derivatives, model/concept.hpp), the Hopf curve is the zero set of the scalar
//   Delta(p1, p2) = Delta_(n-1)( J(x_e(p), p) )
// (Hurwitz determinant, polynomial.hpp; Liu's condition (Z), liu.hpp), a curve in the plane. It is
// followed by the continuation engine of continuation.hpp in window coordinates u in [0,1]^2
// (linear or logarithmic per axis), the same engine that traces the stability chart's boundaries,
// so folds of the curve (turning points in p1 or p2) are followed. Gradients of Delta come from
// automatic differentiation through x_e(p) and J (nested Dual).
//
// l1 (lyapunov.hpp) is the march's test function (continuation.hpp, PlaneCurveTest): computed at
// every accepted point, and where it changes sign between two consecutive points the Bautin point
// is refined on the chord between them as soon as the march has both: u(lambda) = u_a +
// lambda (u_b - u_a), corrected onto Delta = 0 along the chord's normal, and l1(u(lambda)) = 0 is
// solved by the engine's locator (locate_zero, Illinois) to |d lambda| <= 1e-12 (so the point is
// located to ~1e-14 in window units;
// its distance to the curve is the corrector's, |Delta / grad Delta| <= 1e-13).
//
// Points of the curve where the critical pair is not complex (a neutral saddle, Delta = 0 with a real
// pair) have l1 = NaN and are skipped by the sign-change test.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/polynomial.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// The step limits of a Hopf curve's march, the Bautin points' tolerance and l1's options.
struct HopfCurveOptions {
  double max_step = 0.01;           ///< largest continuation step [window units]
  double min_step = 1e-9;           ///< smallest step before the curve is given up
  std::size_t max_points = 20000;   ///< per direction
  double bautin_lambda_tol = 1e-12; ///< relative chord tolerance of a refined Bautin point
  LyapunovOptions lyapunov;         ///< the computation of l1 along the curve
};

/// A generalized Hopf (Bautin) point on a Hopf curve: where l1 changes sign.
struct BautinPoint {
  std::array<double, 2> param{};  ///< (p1, p2) of the generalized Hopf point
  double omega = 0;               ///< [rad / time unit]
  double l1 = 0;                  ///< residual l1 at the refined point (~0)
  double l1_scale = 0;            ///< scale of the terms of l1 there (l1 / l1_scale ~ rounding)
  std::size_t segment = 0;        ///< l1 changes sign between points[segment] and points[segment+1]
};

/// A traced Hopf curve with omega, l1 and the criticality at each point, and its Bautin points.
struct HopfCurve {
  std::vector<std::array<double, 2>> points;  ///< (p1, p2) along the curve, in order
  std::vector<double> omega;                  ///< aligned with points (NaN: no complex pair)
  std::vector<double> first_lyapunov;         ///< aligned with points (NaN: not computable)
  std::vector<Criticality> criticality;       ///< aligned with points
  std::vector<BautinPoint> bautin;            ///< sign changes of l1, refined
  bool closed = false;     ///< the curve came back to its start
  CurveEnds ends;          ///< why each end stopped (to_string(ends): "edge", "edge/max_points", ...)
  ContinuationStats stats; ///< evaluations of Delta, Newton iterations, accepted steps, rejections
};

/// What the tracer needs of a system x' = f(x, p) in a window: Delta and its gradient in window
/// coordinates, and l1 at a point (window coordinates u). The tracer is compiled once, in the
/// library, against this interface; FieldCurveKernel adapts templated callables.
class HopfCurveKernel : public PlaneCurveProblem {
 public:
  /// l1 (lyapunov.hpp) at window point u; eval(u) (PlaneCurveProblem) is Delta and its gradient.
  virtual LyapunovResult lyapunov(const std::array<double, 2>& u) const = 0;
};

/// x' = f(x, p) with equilibrium x_e(p), p in a window, as a HopfCurveKernel. f(x, p): generic
/// callable on FieldVec<T, N> x (model/concept.hpp) and std::array<S, 2> p; eq(p): the
/// equilibrium as a generic callable on std::array<S, 2>, returning FieldVec<S, N>.
template <int N, class F, class E>
class FieldCurveKernel final : public HopfCurveKernel {
 public:
  /// The kernel of f and eq (kept by reference) in the window ax x ay, with l1's options of o.
  FieldCurveKernel(const F& f, const E& eq, const CurveAxis& ax, const CurveAxis& ay,
                   const HopfCurveOptions& o)
      : f_(f), eq_(eq), ax_(ax), ay_(ay), opt_(o) {}
  /// Delta and its gradient in window coordinates: parameters as Dual<double, 2>, the state
  /// Jacobian by ad_jacobian over that scalar (lyapunov.hpp), so it carries d/dp.
  Eval eval(const std::array<double, 2>& u) const override {
    using D2 = Dual<double, 2>;
    const std::array<D2, 2> p{D2(ax_.value(u[0]), {ax_.dvalue(u[0]), 0.0}),
                              D2(ay_.value(u[1]), {0.0, ay_.dvalue(u[1])})};
    const FieldVec<D2, N> xe = eq_(p);
    const Eigen::Matrix<D2, N, N> jac =
        ad_jacobian<N>([&](const auto& x) { return f_(x, p); }, xe);
    const auto c = characteristic_polynomial(jac);
    const D2 d = hurwitz_determinants(c)(c.size() - 3);
    return {d.val, {d.der[0], d.der[1]}};
  }
  LyapunovResult lyapunov(const std::array<double, 2>& u) const override {
    const std::array<double, 2> p{ax_.value(u[0]), ay_.value(u[1])};
    const FieldVec<double, N> xe = eq_(p);
    return to_dynamic(first_lyapunov<N>([&](const auto& x) { return f_(x, p); }, xe, opt_.lyapunov));
  }

 private:
  const F& f_;
  const E& eq_;
  CurveAxis ax_, ay_;
  HopfCurveOptions opt_;
};

/// Continue the Hopf curve of a kernel's system through (or near) `seed` inside the window ax x
/// ay, both ways until it leaves the window or closes. Numerical trouble ends the curve with a
/// status; nothing is thrown.
HopfCurve continue_hopf_curve(const HopfCurveKernel& kernel, const CurveAxis& ax,
                              const CurveAxis& ay, const std::array<double, 2>& seed,
                              const HopfCurveOptions& opt = {});

/// l1 along given points of a Hopf curve (already on Delta = 0, e.g. a chart's boundary branch),
/// with the Bautin points between sign changes refined. Returns a HopfCurve whose `points` are
/// the input points.
HopfCurve annotate_hopf_curve(const HopfCurveKernel& kernel, const CurveAxis& ax,
                              const CurveAxis& ay, const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt = {});

/// Continue the Hopf curve of x' = f(x, p), p = (p1, p2) (FieldCurveKernel says what f and eq
/// are) through (or near) `seed`.
template <int N, class F, class E>
HopfCurve continue_hopf_curve(F&& f, E&& eq, const CurveAxis& ax, const CurveAxis& ay,
                              const std::array<double, 2>& seed, const HopfCurveOptions& opt = {}) {
  const FieldCurveKernel<N, std::remove_reference_t<F>, std::remove_reference_t<E>> k(f, eq, ax,
                                                                                     ay, opt);
  return continue_hopf_curve(k, ax, ay, seed, opt);
}

/// annotate_hopf_curve for x' = f(x, p).
template <int N, class F, class E>
HopfCurve annotate_hopf_curve(F&& f, E&& eq, const CurveAxis& ax, const CurveAxis& ay,
                              const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt = {}) {
  const FieldCurveKernel<N, std::remove_reference_t<F>, std::remove_reference_t<E>> k(f, eq, ax,
                                                                                     ay, opt);
  return annotate_hopf_curve(k, ax, ay, points, opt);
}

/// The axis of a ParamRange (its window: from, to, log).
inline CurveAxis curve_axis(const ParamRange& r) {
  return {r.from, r.to, r.spacing == Spacing::logarithmic};
}

/// A model in the plane of two of its parameters (ix, iy): the field f(x, (p1, p2)) and the
/// equilibrium eq((p1, p2)) that continue_hopf_curve takes.
template <class M>
struct ModelPlane {
  const M& model;      ///< the model
  const double* base;  ///< every parameter's value; ix and iy are replaced by the point's
  /// @var ModelPlane::ix
  /// The index of the plane's first parameter p1.
  /// @var ModelPlane::iy
  /// The index of the plane's second parameter p2.
  std::size_t ix, iy;
  /// The model's parameters as scalar S, with (p1, p2) = p at (ix, iy).
  template <class S>
  auto params(const std::array<S, 2>& p) const {
    auto out = promote(model, base, ix, p[0]);
    out[iy] = p[1];
    return out;
  }
  /// f(w, (p1, p2)), a generic callable.
  auto field() const {
    return [this](const auto& w, const auto& p) {
      using T = std::decay_t<decltype(w[0])>;
      const auto ps = params(p);
      auto out = detail::field_vec<T, M::dim>(static_cast<Eigen::Index>(w.size()));
      model.rhs(ps.data(), w.data(), out.data());
      return out;
    };
  }
  /// The equilibrium at (p1, p2), a generic callable (equilibrium_of: the model's closed form, or
  /// Newton with derivatives through the implicit function theorem).
  auto equilibrium() const {
    return [this](const auto& p) {
      using S = std::decay_t<decltype(p[0])>;
      const auto ps = params(p);
      auto w = detail::field_vec<S, M::dim>(model.size());
      equilibrium_of(model, ps.data(), w.data());
      return w;
    };
  }
};

/// The most cells of a plane's grid (a region map of 1e8 cells holds 400 MB of labels).
inline constexpr std::size_t max_plane_cells = 100'000'000;

/// The two axes of a Hopf curve or chart checked (different parameters, valid ranges with an
/// equilibrium at the ends); returns their indices. @throws InputError.
std::array<std::size_t, 2> validate_plane(const Parameters& base, const ParamRange& x,
                                          const ParamRange& y, std::string_view what);

/// The Hopf curve of p's model in the plane (x.param, y.param) through `seed`.
/// @throws InputError for bad ranges or equal axes.
HopfCurve hopf_curve(const Parameters& base, const ParamRange& x, const ParamRange& y,
                     const std::array<double, 2>& seed, const HopfCurveOptions& opt = {});

/// l1 and Bautin points along points of a Hopf boundary (chart.hpp).
HopfCurve annotate_hopf_curve(const Parameters& base, const ParamRange& x, const ParamRange& y,
                              const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt = {});

namespace generic {
template <class M>
HopfCurve hopf_curve(const M& model, const Parameters& base, const ParamRange& x,
                     const ParamRange& y, const std::array<double, 2>& seed,
                     const HopfCurveOptions& opt) {
  const auto ix = validate_plane(base, x, y, "Hopf curve");
  const ModelPlane<M> plane{model, base.data(), ix[0], ix[1]};
  return continue_hopf_curve<M::dim>(plane.field(), plane.equilibrium(), curve_axis(x),
                                     curve_axis(y), seed, opt);
}
template <class M>
HopfCurve annotate_hopf_curve(const M& model, const Parameters& base, const ParamRange& x,
                              const ParamRange& y, const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt) {
  const auto ix = validate_plane(base, x, y, "Hopf curve");
  const ModelPlane<M> plane{model, base.data(), ix[0], ix[1]};
  return stickslip::annotate_hopf_curve<M::dim>(plane.field(), plane.equilibrium(), curve_axis(x),
                                                curve_axis(y), points, opt);
}

// Compiled once per state size, on the erased field (src/bifurcation/hopf_curve_2.cpp, _3, _dyn).
#define STICKSLIP_HOPF_CURVE_EXTERN(N)                                                           \
  extern template HopfCurve hopf_curve<Field<N>>(const Field<N>&, const Parameters&,              \
                                                 const ParamRange&, const ParamRange&,            \
                                                 const std::array<double, 2>&,                    \
                                                 const HopfCurveOptions&);                        \
  extern template HopfCurve annotate_hopf_curve<Field<N>>(                                        \
      const Field<N>&, const Parameters&, const ParamRange&, const ParamRange&,                   \
      const std::vector<std::array<double, 2>>&, const HopfCurveOptions&);
STICKSLIP_HOPF_CURVE_EXTERN(2)
STICKSLIP_HOPF_CURVE_EXTERN(3)
STICKSLIP_HOPF_CURVE_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_HOPF_CURVE_EXTERN
}  // namespace generic

}  // namespace stickslip
