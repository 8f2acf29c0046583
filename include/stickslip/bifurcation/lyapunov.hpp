// First Lyapunov coefficient l1 at a Hopf point: whether the cycles born there are stable
// (supercritical, l1 < 0) or unstable (subcritical, l1 > 0).
//
// Kuznetsov's invariant formula ("Elements of Applied Bifurcation Theory", 3rd ed., 2004,
// Sec. 3.5, Eq. (3.20), and its n-dimensional form, Sec. 5.4 / Eq. (5.39)):
//
//   l1 = 1/(2 omega) Re[ <p, C(q,q,qbar)> - 2 <p, B(q, A^{-1} B(q,qbar))>
//                        + <p, B(qbar, (2 i omega I - A)^{-1} B(q,q))> ]
//
// where A = df/dx at the equilibrium x0, B(u,v) = d^2 f(x0)[u,v] and C(u,v,w) = d^3 f(x0)[u,v,w]
// are the second and third derivatives of the vector field as symmetric multilinear forms, and
//
//   A q = i omega q,   A^T p = -i omega p,   <p, q> = pbar^T q = 1,   <q, q> = qbar^T q = 1.
//
// NORMALISATION. The value of l1 (not its sign) depends on the length of q: scaling q by c scales
// l1 by |c|^2. We use <q, q> = 1, as Kuznetsov's Sec. 3.5 / 5.4 and MatCont (nf_H.m) do; note that
// MatCont prints Re(g21)/2 = omega * l1 (it does not divide by omega). Then the
// Hopf normal form in real coordinates with linear part a rotation,
//   x' = -omega y + (a x - b y)(x^2 + y^2),   y' = omega x + (b x + a y)(x^2 + y^2),
// has l1 = 2 a / omega (see docs/lyapunov.md for the derivation). Texts that quote "a" itself (the
// radial coefficient of r' = a r^3, Guckenheimer & Holmes 1983 Eq. (3.4.11)) report omega l1 / 2:
// that is `radial_cubic` below. l1 carries the units of 1/(state unit)^2 (for the belt oscillator,
// a mixture of m, m/s and m: q is a unit vector in raw state coordinates, so only the sign and the
// ratio to `scale` are coordinate-free).
//
// DERIVATIVES. A, B and C come from the one vector field f by nested forward-mode automatic
// differentiation (linear/autodiff.hpp): B(u, v) = d^2/ds dt f(x0 + s u + t v) at s = t = 0 with
// Dual<Dual<double,1>,1>, C(u, v, w) likewise with Dual<Dual<Dual<double,1>,1>,1>, one seed
// direction per nesting level (mixed directional derivatives: polarization is not needed). Complex
// arguments are expanded by multilinearity into real ones. Nothing is differentiated by hand.
//
// f must be a callable accepting FieldVec<T, N> (std::array<T, N>, or std::vector<T> for a run-time
// dimension N = Eigen::Dynamic) for T = double, Dual<double, N>, Dual<Dual<double,1>,1> and
// Dual<Dual<Dual<double,1>,1>,1> (a generic lambda around a template), returning the same type.
// For a model (model/concept.hpp), first_lyapunov_of_model wraps its rhs so.
//
// The linear algebra (eigenvectors, the two solves, the formula) is one function per dimension,
// first_lyapunov_from, compiled once in the library; only the derivative evaluations are
// instantiated per vector field.
//
// Criticality: degenerate when |l1| <= degenerate_tol * scale, where scale = (|t1| + 2|t2| + |t3|)
// / (2 omega) is the size of the three terms of the formula (so a cancellation to rounding level,
// a generalized Hopf (Bautin) point, is recognised whatever the units).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// The sign of l1: supercritical (l1 < 0, stable cycles are born), subcritical (l1 > 0) or
/// degenerate (|l1| at the rounding level of its terms: the file comment).
enum class Criticality { supercritical, subcritical, degenerate };
/// "supercritical", "subcritical", "degenerate".
std::string to_string(Criticality c);

/// Whether l1 was computed, or why not.
enum class LyapunovStatus {
  ok,            ///< l1 computed
  no_hopf_pair,  ///< A has no eigenvalue with positive imaginary part
  singular,      ///< A (zero eigenvalue: fold-Hopf, Bogdanov-Takens) or 2 i omega - A is singular
  not_finite,    ///< a derivative or the result is not finite
  nonsmooth,     ///< the equilibrium lies on a kink of the vector field: no third derivative
};
/// "ok", "no_hopf_pair", "singular", "not_finite", "nonsmooth".
std::string to_string(LyapunovStatus s);

/// When l1 counts as zero (the file comment's criticality).
struct LyapunovOptions {
  double degenerate_tol = 1e-9;  ///< |l1| <= tol * scale -> degenerate
};

/// l1 at an equilibrium with its eigenvectors, the terms of the formula and the criticality (see
/// the file comment).
template <int N>
struct FirstLyapunov {
  using CVec = Eigen::Matrix<std::complex<double>, N, 1>;  ///< a complex state vector
  LyapunovStatus status = LyapunovStatus::not_finite;  ///< ok, or why l1 was not computed
  double l1 = std::numeric_limits<double>::quiet_NaN();  ///< Kuznetsov, <q,q> = 1, <p,q> = 1
  double omega = 0;           ///< Im of the critical eigenvalue [rad / time unit]
  double critical_real = 0;   ///< Re of the critical eigenvalue (0 at an exact Hopf point)
  double radial_cubic = 0;    ///< omega l1 / 2 (Guckenheimer-Holmes "a")
  double scale = 0;           ///< (|t1| + 2|t2| + |t3|) / (2 omega)
  std::complex<double> g21;   ///< t1 - 2 t2 + t3; l1 = Re(g21) / (2 omega)
  std::array<std::complex<double>, 3> terms{};  ///< t1 = <p,C(q,q,qbar)>, t2, t3 as in the formula
  Criticality criticality = Criticality::degenerate;  ///< from l1 and scale (classify_l1)
  /// @var FirstLyapunov::q
  /// The normalised eigenvectors: A q = i omega q, <q, q> = 1.
  /// @var FirstLyapunov::p
  /// A^T p = -i omega p, <p, q> = 1.
  CVec q, p;
};

/// The result with run-time-sized eigenvectors (what the type-erased model interface returns).
using LyapunovResult = FirstLyapunov<Eigen::Dynamic>;
/// r with run-time-sized eigenvectors.
template <int N>
LyapunovResult to_dynamic(const FirstLyapunov<N>& r) {
  LyapunovResult d;
  d.status = r.status;
  d.l1 = r.l1;
  d.omega = r.omega;
  d.critical_real = r.critical_real;
  d.radial_cubic = r.radial_cubic;
  d.scale = r.scale;
  d.g21 = r.g21;
  d.terms = r.terms;
  d.criticality = r.criticality;
  d.q = r.q;
  d.p = r.p;
  return d;
}

// ---- derivatives of a vector field by nested automatic differentiation ----------------------

/// A = df/dx at x for a field written on containers (FieldVec), by core/autodiff.hpp's
/// forward_jacobian, for any scalar of x.
template <int N, class F, class X>
Eigen::Matrix<typename X::value_type, N, N> ad_jacobian(F&& f, const X& x) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  return forward_jacobian<N>(
      [&](const auto* xd, auto* out) {
        using D = std::remove_cv_t<std::remove_pointer_t<decltype(xd)>>;
        auto in = detail::field_vec<D, N>(n);
        for (Eigen::Index i = 0; i < n; ++i) in[std::size_t(i)] = xd[i];
        const auto r = f(in);
        for (Eigen::Index i = 0; i < n; ++i) out[i] = r[std::size_t(i)];
      },
      x.data(), n);
}

/// B(u, v) = d^2/ds dt f(x + s u + t v) at 0 (second derivative, a symmetric bilinear form).
template <int N, class F>
Eigen::Matrix<double, N, 1> ad_second(F&& f, const FieldVec<double, N>& x,
                                     const Eigen::Matrix<double, N, 1>& u,
                                     const Eigen::Matrix<double, N, 1>& v) {
  using D1 = Dual<double, 1>;
  using D2 = Dual<D1, 1>;
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  auto xd = detail::field_vec<D2, N>(n);
  for (Eigen::Index i = 0; i < n; ++i) xd[i] = D2(D1(x[i], {u(i)}), {D1(v(i))});
  const auto r = f(xd);
  Eigen::Matrix<double, N, 1> out(n);
  for (Eigen::Index i = 0; i < n; ++i) out(i) = r[i].der[0].der[0];
  return out;
}

/// C(u, v, w) = d^3/ds dt dr f(x + s u + t v + r w) at 0 (a symmetric trilinear form).
template <int N, class F>
Eigen::Matrix<double, N, 1> ad_third(F&& f, const FieldVec<double, N>& x,
                                    const Eigen::Matrix<double, N, 1>& u,
                                    const Eigen::Matrix<double, N, 1>& v,
                                    const Eigen::Matrix<double, N, 1>& w) {
  using D1 = Dual<double, 1>;
  using D2 = Dual<D1, 1>;
  using D3 = Dual<D2, 1>;
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  auto xd = detail::field_vec<D3, N>(n);
  for (Eigen::Index i = 0; i < n; ++i)
    xd[i] = D3(D2(D1(x[i], {u(i)}), {D1(v(i))}), {D2(D1(w(i)))});
  const auto r = f(xd);
  Eigen::Matrix<double, N, 1> out(n);
  for (Eigen::Index i = 0; i < n; ++i) out(i) = r[i].der[0].der[0].der[0];
  return out;
}

namespace detail {

template <int N>
using CVecN = Eigen::Matrix<std::complex<double>, N, 1>;

// B on complex vectors by bilinearity: B(a1 + i b1, a2 + i b2) =
//   B(a1,a2) - B(b1,b2) + i (B(a1,b2) + B(b1,a2)); terms with a zero part are skipped.
template <int N, class F>
CVecN<N> complex_second(F&& f, const FieldVec<double, N>& x, const CVecN<N>& u,
                        const CVecN<N>& v) {
  const std::array<Eigen::Matrix<double, N, 1>, 2> us{u.real(), u.imag()}, vs{v.real(), v.imag()};
  CVecN<N> out = CVecN<N>::Zero(u.size());
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      if (us[a].isZero(0.0) || vs[b].isZero(0.0)) continue;
      const std::complex<double> factor = std::pow(std::complex<double>(0, 1), a + b);
      out += factor * ad_second<N>(f, x, us[a], vs[b]).template cast<std::complex<double>>();
    }
  return out;
}

// C on complex vectors by trilinearity (up to 8 real evaluations).
template <int N, class F>
CVecN<N> complex_third(F&& f, const FieldVec<double, N>& x, const CVecN<N>& u,
                       const CVecN<N>& v, const CVecN<N>& w) {
  const std::array<Eigen::Matrix<double, N, 1>, 2> us{u.real(), u.imag()}, vs{v.real(), v.imag()},
      ws{w.real(), w.imag()};
  CVecN<N> out = CVecN<N>::Zero(u.size());
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        if (us[a].isZero(0.0) || vs[b].isZero(0.0) || ws[c].isZero(0.0)) continue;
        const std::complex<double> factor = std::pow(std::complex<double>(0, 1), a + b + c);
        out += factor *
               ad_third<N>(f, x, us[a], vs[b], ws[c]).template cast<std::complex<double>>();
      }
  return out;
}

}  // namespace detail

/// Criticality from l1 and the scale of the terms (see the file comment).
inline Criticality classify_l1(double l1, double scale, double tol) {
  if (!(std::abs(l1) > tol * scale)) return Criticality::degenerate;
  return l1 < 0 ? Criticality::supercritical : Criticality::subcritical;
}

/// The second and third derivatives as complex multilinear forms (what the formula needs).
template <int N>
struct LyapunovForms {
  std::function<detail::CVecN<N>(const detail::CVecN<N>&, const detail::CVecN<N>&)> second;  ///< B(u, v)
  /// C(u, v, w).
  std::function<detail::CVecN<N>(const detail::CVecN<N>&, const detail::CVecN<N>&,
                                 const detail::CVecN<N>&)> third;
};

/// l1 from A = df/dx at the equilibrium and the forms B, C (Kuznetsov's formula; file comment).
/// Compiled once per dimension (N = 2, 3 and Eigen::Dynamic; other sizes go through the
/// run-time-sized one) in the library.
template <int N>
FirstLyapunov<N> first_lyapunov_from(const Eigen::Matrix<double, N, N>& a,
                                     const LyapunovForms<N>& forms, const LyapunovOptions& opt);

/// First Lyapunov coefficient of x' = f(x) at the equilibrium x0 (f(x0) = 0 is the caller's
/// business; the critical pair is the eigenvalue with positive imaginary part closest to the
/// imaginary axis). Numerical trouble is reported in `status`, never thrown.
template <int N, class F>
FirstLyapunov<N> first_lyapunov(F&& f, const FieldVec<double, N>& x0,
                                const LyapunovOptions& opt = {}) {
  static_assert(N >= 2 || N == Eigen::Dynamic, "a Hopf point needs at least two dimensions");
  const Eigen::Matrix<double, N, N> a = ad_jacobian<N>(f, x0);
  LyapunovForms<N> forms;
  forms.second = [&](const detail::CVecN<N>& u, const detail::CVecN<N>& v) {
    return detail::complex_second<N>(f, x0, u, v);
  };
  forms.third = [&](const detail::CVecN<N>& u, const detail::CVecN<N>& v,
                    const detail::CVecN<N>& w) { return detail::complex_third<N>(f, x0, u, v, w); };
  if constexpr (N == 2 || N == 3 || N == Eigen::Dynamic) {
    return first_lyapunov_from<N>(a, forms, opt);
  } else {
    // Other fixed sizes through the run-time-sized core (compiled once).
    using CV = detail::CVecN<Eigen::Dynamic>;
    LyapunovForms<Eigen::Dynamic> dyn;
    dyn.second = [&](const CV& u, const CV& v) { return CV(forms.second(u, v)); };
    dyn.third = [&](const CV& u, const CV& v, const CV& w) { return CV(forms.third(u, v, w)); };
    const LyapunovResult d = first_lyapunov_from<Eigen::Dynamic>(Eigen::MatrixXd(a), dyn, opt);
    FirstLyapunov<N> r;
    r.status = d.status;
    r.l1 = d.l1;
    r.omega = d.omega;
    r.critical_real = d.critical_real;
    r.radial_cubic = d.radial_cubic;
    r.scale = d.scale;
    r.g21 = d.g21;
    r.terms = d.terms;
    r.criticality = d.criticality;
    if (d.q.size() == a.rows()) {
      r.q = d.q;
      r.p = d.p;
    }
    return r;
  }
}

extern template FirstLyapunov<2> first_lyapunov_from<2>(const Eigen::Matrix<double, 2, 2>&,
                                                        const LyapunovForms<2>&,
                                                        const LyapunovOptions&);
extern template FirstLyapunov<3> first_lyapunov_from<3>(const Eigen::Matrix<double, 3, 3>&,
                                                        const LyapunovForms<3>&,
                                                        const LyapunovOptions&);
extern template FirstLyapunov<Eigen::Dynamic> first_lyapunov_from<Eigen::Dynamic>(
    const Eigen::MatrixXd&, const LyapunovForms<Eigen::Dynamic>&, const LyapunovOptions&);

namespace generic {

/// The model's vector field at fixed parameters as a callable on FieldVec<T, M::dim>.
template <class M, class S>
auto field_at(const M& model, const S* p) {
  return [&model, p](const auto& w) {
    using T = std::decay_t<decltype(w[0])>;
    auto out = detail::field_vec<T, M::dim>(static_cast<Eigen::Index>(w.size()));
    model.rhs(p, w.data(), out.data());
    return out;
  };
}

/// l1 of a model at the equilibrium w0 for parameters p. A kink of the field (a switching
/// function zero) at w0 means the third derivatives do not exist there: status nonsmooth.
template <class M>
FirstLyapunov<M::dim> first_lyapunov(const M& model, const double* p,
                                     const StateVec<double, M::dim>& w0,
                                     const LyapunovOptions& opt = {}) {
  auto x0 = detail::field_vec<double, M::dim>(w0.size());
  for (Eigen::Index i = 0; i < w0.size(); ++i) x0[i] = w0[i];
  FirstLyapunov<M::dim> r = stickslip::first_lyapunov<M::dim>(field_at(model, p), x0, opt);
  if (model.switching_count() > 0) {
    std::vector<double> g(model.switching_count()), s(model.switching_count());
    model.switching(p, w0.data(), g.data());
    model.switching_scales(p, s.data());
    for (std::size_t i = 0; i < g.size(); ++i)
      if (std::abs(g[i]) <= 1e-12 * s[i]) {
        r.status = LyapunovStatus::nonsmooth;
        r.criticality = Criticality::degenerate;
      }
  }
  return r;
}

// Compiled once per state size, on the erased field (src/bifurcation/lyapunov_2.cpp, _3, _dyn).
#define STICKSLIP_LYAPUNOV_EXTERN(N)                                                             \
  extern template FirstLyapunov<N> first_lyapunov<Field<N>>(const Field<N>&, const double*,       \
                                                            const StateVec<double, N>&,           \
                                                            const LyapunovOptions&);
STICKSLIP_LYAPUNOV_EXTERN(2)
STICKSLIP_LYAPUNOV_EXTERN(3)
STICKSLIP_LYAPUNOV_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_LYAPUNOV_EXTERN

}  // namespace generic

/// l1 of p's model at its equilibrium for parameters p. @throws InputError if the model has no
/// isolated equilibrium at p.
LyapunovResult first_lyapunov(const Parameters& p, const LyapunovOptions& opt = {});

}  // namespace stickslip
