// Forward-mode automatic differentiation: Dual<S, N> carries a value and N partial derivatives.
//
// Every derivative in stickslip comes from the templated vector field through this type; none is
// typed by hand. S may itself be a Dual, which nests derivatives: Dual<Dual<double, 1>, 3> gives the
// state Jacobian together with its derivative with respect to one parameter (Liu's transversality),
// and deeper nesting gives the second and third derivatives that Lyapunov coefficients need.
//
// Why not Eigen::AutoDiffScalar: with Eigen 3.4 it does not nest (its abs/exp/log overloads build
// expressions mixing `double` with the nested scalar and fail to compile), and its dynamic-size form
// allocates. This type is small, fixed-size and allocation-free; tests/test_autodiff.cpp checks it
// against closed-form derivatives and finite differences. Eigen matrices of Dual work through the
// NumTraits specialisation at the end.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace stickslip {

/// A value of scalar type S with N partial derivatives (see the file comment); S may be a Dual.
template <class S, int N>
struct Dual {
  S val{};                  ///< the value
  std::array<S, N> der{};   ///< the partial derivatives

  Dual() = default;
  /// A constant: value v, derivatives 0 (implicit, like a scalar).
  Dual(double v) : val(v) {}  // NOLINT: implicit from constants, like a scalar
  /// A constant of the inner scalar type (S not double): value v, derivatives 0.
  template <class U = S, class = std::enable_if_t<!std::is_same_v<U, double>>>
  Dual(const S& v) : val(v) {}  // NOLINT
  /// Value v with derivatives d.
  Dual(const S& v, const std::array<S, N>& d) : val(v), der(d) {}

  const S& value() const { return val; }  ///< the value
  const std::array<S, N>& derivatives() const { return der; }  ///< the partial derivatives

  /// Sum rule, in place.
  Dual& operator+=(const Dual& o) {
    val += o.val;
    for (int i = 0; i < N; ++i) der[i] += o.der[i];
    return *this;
  }
  /// Difference, in place.
  Dual& operator-=(const Dual& o) {
    val -= o.val;
    for (int i = 0; i < N; ++i) der[i] -= o.der[i];
    return *this;
  }
  /// Product rule, in place.
  Dual& operator*=(const Dual& o) {
    for (int i = 0; i < N; ++i) der[i] = der[i] * o.val + val * o.der[i];
    val *= o.val;
    return *this;
  }
  /// Quotient rule, in place.
  Dual& operator/=(const Dual& o) {
    const S inv = S(1.0) / o.val;
    val *= inv;
    for (int i = 0; i < N; ++i) der[i] = (der[i] - val * o.der[i]) * inv;
    return *this;
  }
};

// Binary operations build their result in place (no copy through a compound assignment): this
// keeps the Jacobian of the belt oscillator at a few nanoseconds (bench/bench_core.cpp).
/// a + b (sum rule).
template <class S, int N>
Dual<S, N> operator+(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.val + b.val);
  for (int i = 0; i < N; ++i) r.der[i] = a.der[i] + b.der[i];
  return r;
}
/// a - b.
template <class S, int N>
Dual<S, N> operator-(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.val - b.val);
  for (int i = 0; i < N; ++i) r.der[i] = a.der[i] - b.der[i];
  return r;
}
/// a b (product rule).
template <class S, int N>
Dual<S, N> operator*(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.val * b.val);
  for (int i = 0; i < N; ++i) r.der[i] = a.der[i] * b.val + a.val * b.der[i];
  return r;
}
/// a / b (quotient rule).
template <class S, int N>
Dual<S, N> operator/(const Dual<S, N>& a, const Dual<S, N>& b) {
  const S inv = S(1.0) / b.val;
  Dual<S, N> r(a.val * inv);
  for (int i = 0; i < N; ++i) r.der[i] = (a.der[i] - r.val * b.der[i]) * inv;
  return r;
}
/// -a.
template <class S, int N>
Dual<S, N> operator-(const Dual<S, N>& a) {
  Dual<S, N> r(-a.val);
  for (int i = 0; i < N; ++i) r.der[i] = -a.der[i];
  return r;
}
/// +a.
template <class S, int N>
Dual<S, N> operator+(const Dual<S, N>& a) { return a; }

/// Mixed operations with the inner scalar S and with double (constants), without promotion cost.
#define STICKSLIP_DUAL_MIXED(T)                                                              \
  template <class S, int N>                                                                  \
  Dual<S, N> operator+(Dual<S, N> a, const T& b) { a.val += b; return a; }                   \
  template <class S, int N>                                                                  \
  Dual<S, N> operator+(const T& b, Dual<S, N> a) { a.val += b; return a; }                   \
  template <class S, int N>                                                                  \
  Dual<S, N> operator-(Dual<S, N> a, const T& b) { a.val -= b; return a; }                   \
  template <class S, int N>                                                                  \
  Dual<S, N> operator-(const T& b, const Dual<S, N>& a) { return -a + b; }                   \
  template <class S, int N>                                                                  \
  Dual<S, N> operator*(Dual<S, N> a, const T& b) {                                           \
    a.val *= b; for (auto& d : a.der) d *= b; return a;                                      \
  }                                                                                          \
  template <class S, int N>                                                                  \
  Dual<S, N> operator*(const T& b, Dual<S, N> a) { return a * b; }                           \
  template <class S, int N>                                                                  \
  Dual<S, N> operator/(Dual<S, N> a, const T& b) {                                           \
    const T inv = 1.0 / b; a.val *= inv; for (auto& d : a.der) d *= inv; return a;           \
  }                                                                                          \
  template <class S, int N>                                                                  \
  Dual<S, N> operator/(const T& b, const Dual<S, N>& a) { return Dual<S, N>(S(b)) / a; }
/// @fn template <class S, int N> Dual<S, N> operator+(Dual<S, N> a, const double& b)
/// a + b with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator+(const double& b, Dual<S, N> a)
/// b + a with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator-(Dual<S, N> a, const double& b)
/// a - b with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator-(const double& b, const Dual<S, N>& a)
/// b - a with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator*(Dual<S, N> a, const double& b)
/// a b with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator*(const double& b, Dual<S, N> a)
/// b a with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator/(Dual<S, N> a, const double& b)
/// a / b with a constant b.
/// @fn template <class S, int N> Dual<S, N> operator/(const double& b, const Dual<S, N>& a)
/// b / a with a constant b.
STICKSLIP_DUAL_MIXED(double)
#undef STICKSLIP_DUAL_MIXED

namespace detail {
template <class T>
struct is_dual : std::false_type {};
template <class S, int N>
struct is_dual<Dual<S, N>> : std::true_type {};

// A class-type inner scalar: a nested Dual, or a traced scalar (sweep/staged.hpp).
template <class T>
struct is_scalar_class : std::bool_constant<!std::is_arithmetic_v<T>> {};
}  // namespace detail

/// x == 0 with every derivative zero, through nested Duals.
template <class T>
bool is_zero(const T& x) {
  if constexpr (detail::is_dual<T>::value) {
    if (!is_zero(x.val)) return false;
    for (const auto& d : x.der)
      if (!is_zero(d)) return false;
    return true;
  } else {
    return x == 0.0;
  }
}

/// x carries no derivative: a plain number (or another scalar class), or a Dual whose derivatives
/// are all zero, through nested Duals. Lets a shortcut taken at a special value (delta == 1 in
/// stribeck.hpp) keep the derivatives it would drop.
template <class T>
bool is_constant(const T& x) {
  if constexpr (detail::is_dual<T>::value) {
    for (const auto& d : x.der)
      if (!is_zero(d)) return false;
    return is_constant(x.val);
  } else {
    return true;
  }
}

// Operations with the inner scalar when it is a class (a nested Dual or a traced scalar), so
// that e.g. sigma0 * |v_r| works whatever the parameter scalar is.
/// a + b with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator+(Dual<S, N> a, const S& b) { a.val += b; return a; }
/// b + a with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator+(const S& b, Dual<S, N> a) { a.val += b; return a; }
/// a - b with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator-(Dual<S, N> a, const S& b) { a.val -= b; return a; }
/// b - a with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator-(const S& b, const Dual<S, N>& a) { return -a + b; }
/// a b with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator*(Dual<S, N> a, const S& b) {
  a.val *= b;
  for (auto& d : a.der) d *= b;
  return a;
}
/// b a with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator*(const S& b, Dual<S, N> a) { return a * b; }
/// a / b with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator/(Dual<S, N> a, const S& b) {
  const S inv = S(1.0) / b;
  return a * inv;
}
/// b / a with b of the inner scalar type (a class).
template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>
Dual<S, N> operator/(const S& b, const Dual<S, N>& a) { return Dual<S, N>(b) / a; }

/// Comparisons look at values only (branches of the model, pivoting).
#define STICKSLIP_DUAL_CMP(OP)                                                               \
  template <class S, int N>                                                                  \
  bool operator OP(const Dual<S, N>& a, const Dual<S, N>& b) { return a.val OP b.val; }      \
  template <class S, int N>                                                                  \
  bool operator OP(const Dual<S, N>& a, double b) { return a.val OP b; }                     \
  template <class S, int N>                                                                  \
  bool operator OP(double b, const Dual<S, N>& a) { return b OP a.val; }
/// A nested Dual against its inner scalar when that is a class (a Dual, or the traced scalar of
/// sweep/staged.hpp): a state value against a parameter of the parameters' scalar type.
#define STICKSLIP_DUAL_CMP_INNER(OP)                                                         \
  template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>   \
  bool operator OP(const Dual<S, N>& a, const S& b) { return a.val OP b; }                  \
  template <class S, int N, class = std::enable_if_t<detail::is_scalar_class<S>::value>>   \
  bool operator OP(const S& b, const Dual<S, N>& a) { return b OP a.val; }
/// @fn template <class S, int N, class> bool operator<(const Dual<S, N>& a, const S& b)
/// a.val < b, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator<(const S& b, const Dual<S, N>& a)
/// b < a.val, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator>(const Dual<S, N>& a, const S& b)
/// a.val > b, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator>(const S& b, const Dual<S, N>& a)
/// b > a.val, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator<=(const Dual<S, N>& a, const S& b)
/// a.val <= b, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator<=(const S& b, const Dual<S, N>& a)
/// b <= a.val, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator>=(const Dual<S, N>& a, const S& b)
/// a.val >= b, b of the inner scalar type (a class).
/// @fn template <class S, int N, class> bool operator>=(const S& b, const Dual<S, N>& a)
/// b >= a.val, b of the inner scalar type (a class).
STICKSLIP_DUAL_CMP_INNER(<)
STICKSLIP_DUAL_CMP_INNER(>)
STICKSLIP_DUAL_CMP_INNER(<=)
STICKSLIP_DUAL_CMP_INNER(>=)
#undef STICKSLIP_DUAL_CMP_INNER
/// @fn template <class S, int N> bool operator<(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val < b.val (values only).
/// @fn template <class S, int N> bool operator<(const Dual<S, N>& a, double b)
/// a.val < b (values only).
/// @fn template <class S, int N> bool operator<(double b, const Dual<S, N>& a)
/// b < a.val (values only).
/// @fn template <class S, int N> bool operator>(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val > b.val (values only).
/// @fn template <class S, int N> bool operator>(const Dual<S, N>& a, double b)
/// a.val > b (values only).
/// @fn template <class S, int N> bool operator>(double b, const Dual<S, N>& a)
/// b > a.val (values only).
/// @fn template <class S, int N> bool operator<=(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val <= b.val (values only).
/// @fn template <class S, int N> bool operator<=(const Dual<S, N>& a, double b)
/// a.val <= b (values only).
/// @fn template <class S, int N> bool operator<=(double b, const Dual<S, N>& a)
/// b <= a.val (values only).
/// @fn template <class S, int N> bool operator>=(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val >= b.val (values only).
/// @fn template <class S, int N> bool operator>=(const Dual<S, N>& a, double b)
/// a.val >= b (values only).
/// @fn template <class S, int N> bool operator>=(double b, const Dual<S, N>& a)
/// b >= a.val (values only).
/// @fn template <class S, int N> bool operator==(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val == b.val (values only).
/// @fn template <class S, int N> bool operator==(const Dual<S, N>& a, double b)
/// a.val == b (values only).
/// @fn template <class S, int N> bool operator==(double b, const Dual<S, N>& a)
/// b == a.val (values only).
/// @fn template <class S, int N> bool operator!=(const Dual<S, N>& a, const Dual<S, N>& b)
/// a.val != b.val (values only).
/// @fn template <class S, int N> bool operator!=(const Dual<S, N>& a, double b)
/// a.val != b (values only).
/// @fn template <class S, int N> bool operator!=(double b, const Dual<S, N>& a)
/// b != a.val (values only).
STICKSLIP_DUAL_CMP(<)
STICKSLIP_DUAL_CMP(>)
STICKSLIP_DUAL_CMP(<=)
STICKSLIP_DUAL_CMP(>=)
STICKSLIP_DUAL_CMP(==)
STICKSLIP_DUAL_CMP(!=)
#undef STICKSLIP_DUAL_CMP

/// Chain rule: f(a) with f(a.val) = fv and f'(a.val) = dfv.
template <class S, int N>
Dual<S, N> chain(const Dual<S, N>& a, const S& fv, const S& dfv) {
  Dual<S, N> r(fv);
  for (int i = 0; i < N; ++i) r.der[i] = dfv * a.der[i];
  return r;
}

/// exp(a).
template <class S, int N>
Dual<S, N> exp(const Dual<S, N>& a) {
  using std::exp;
  const S e = exp(a.val);
  return chain(a, e, e);
}
/// log(a) (a > 0).
template <class S, int N>
Dual<S, N> log(const Dual<S, N>& a) {
  using std::log;
  return chain(a, S(log(a.val)), S(1.0) / a.val);
}
/// sqrt(a) (a > 0 for a finite derivative).
template <class S, int N>
Dual<S, N> sqrt(const Dual<S, N>& a) {
  using std::sqrt;
  const S s = sqrt(a.val);
  return chain(a, s, S(0.5) / s);
}
/// |a|: derivative sign(a) (the kink at 0 takes the derivative of the branch a >= 0).
template <class S, int N>
Dual<S, N> abs(const Dual<S, N>& a) {
  return a.val < 0 ? -a : a;
}
/// a^e with a constant exponent e.
template <class S, int N>
Dual<S, N> pow(const Dual<S, N>& a, double e) {
  using std::pow;
  return chain(a, S(pow(a.val, e)), S(e * pow(a.val, e - 1.0)));
}
/// a^b with a Dual exponent: exp(b log a) (a > 0).
template <class S, int N>
Dual<S, N> pow(const Dual<S, N>& a, const Dual<S, N>& b) {
  return exp(b * log(a));
}
/// sin(a).
template <class S, int N>
Dual<S, N> sin(const Dual<S, N>& a) {
  using std::cos;
  using std::sin;
  return chain(a, S(sin(a.val)), S(cos(a.val)));
}
/// cos(a).
template <class S, int N>
Dual<S, N> cos(const Dual<S, N>& a) {
  using std::cos;
  using std::sin;
  return chain(a, S(cos(a.val)), S(-sin(a.val)));
}
/// tan(a).
template <class S, int N>
Dual<S, N> tan(const Dual<S, N>& a) {
  using std::tan;
  const S t = tan(a.val);
  return chain(a, t, S(1.0) + t * t);
}
/// tanh(a).
template <class S, int N>
Dual<S, N> tanh(const Dual<S, N>& a) {
  using std::tanh;
  const S t = tanh(a.val);
  return chain(a, t, S(1.0) - t * t);
}
/// atan(a).
template <class S, int N>
Dual<S, N> atan(const Dual<S, N>& a) {
  using std::atan;
  return chain(a, S(atan(a.val)), S(1.0) / (S(1.0) + a.val * a.val));
}
/// The value and every derivative finite.
template <class S, int N>
bool isfinite(const Dual<S, N>& a) {
  using std::isfinite;
  if (!isfinite(a.val)) return false;
  for (const auto& d : a.der)
    if (!isfinite(d)) return false;
  return true;
}

/// x seeded as the i-th of N independent variables.
template <class S, int N>
Dual<S, N> seed(const S& x, int i) {
  Dual<S, N> d(x);
  d.der[static_cast<std::size_t>(i)] = S(1.0);
  return d;
}

/// Seeds per pass of the chunked forward mode (run-time dimensions).
inline constexpr int ad_chunk = 8;

/// J = df/dx at x (n x n; row i, column j: d f_i / d x_j) by forward-mode automatic
/// differentiation, for any scalar S of x (a nested Dual gives the derivatives of J with respect
/// to whatever S carries, e.g. parameters). The one Jacobian of the library: the state Jacobian of
/// a model (model/concept.hpp), of a field in lyapunov.hpp, periodic.hpp and the Hopf curves.
/// eval(in, out) evaluates the function at the n seeded inputs `in` into the n outputs `out`
/// (pointers to Dual<S, N> for a fixed N: one pass; to Dual<S, ad_chunk> for N = Eigen::Dynamic:
/// passes of ad_chunk seeds).
template <int N, class S, class Eval>
Eigen::Matrix<S, N, N> forward_jacobian(Eval&& eval, const S* x, Eigen::Index n) {
  Eigen::Matrix<S, N, N> jac(n, n);
  if constexpr (N != Eigen::Dynamic) {
    using D = Dual<S, N>;
    // The seeds built in one initialiser (not assigned into default-constructed Duals): GCC then
    // keeps them in registers instead of storing scalars and reloading them as vectors (a
    // store-forwarding stall per seed, visible in the Hopf scan's benchmark, docs/decisions.md).
    const std::array<D, N> xd = [&]<std::size_t... I>(std::index_sequence<I...>) {
      return std::array<D, N>{seed<S, N>(x[I], int(I))...};
    }(std::make_index_sequence<N>{});
    std::array<D, N> fd;
    eval(xd.data(), fd.data());
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) jac(i, j) = fd[std::size_t(i)].der[j];
  } else {
    using D = Dual<S, ad_chunk>;
    std::vector<D> xd(static_cast<std::size_t>(n)), fd(static_cast<std::size_t>(n));
    for (Eigen::Index c0 = 0; c0 < n; c0 += ad_chunk) {
      for (Eigen::Index i = 0; i < n; ++i) {
        xd[std::size_t(i)] = D(x[i]);
        if (i >= c0 && i < c0 + ad_chunk) xd[std::size_t(i)].der[i - c0] = S(1.0);
      }
      eval(xd.data(), fd.data());
      const Eigen::Index nc = std::min<Eigen::Index>(ad_chunk, n - c0);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < nc; ++j) jac(i, c0 + j) = fd[std::size_t(i)].der[j];
    }
  }
  return jac;
}

/// The plain value of a possibly nested Dual.
inline double value_of(double x) { return x; }
/// The plain value of a (possibly nested) Dual: value_of(x.val).
template <class S, int N>
double value_of(const Dual<S, N>& x) {
  return value_of(x.val);
}

}  // namespace stickslip

namespace Eigen {
/// Eigen's traits of a Dual: a real, signed, non-integer scalar whose reads and sums cost N + 1
/// doubles' and products 2N + 1 (so that Eigen matrices of Dual work).
template <class S, int N>
struct NumTraits<stickslip::Dual<S, N>> : NumTraits<double> {
  using Real = stickslip::Dual<S, N>;        ///< its real type: itself
  using NonInteger = stickslip::Dual<S, N>;  ///< its non-integer type: itself
  using Nested = stickslip::Dual<S, N>;      ///< held by value in expressions
  using Literal = double;                    ///< literals are doubles
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
         ReadCost = 1 + N, AddCost = 1 + N, MulCost = 1 + 2 * N };
};
/// A Dual with a double in an Eigen expression gives a Dual.
template <class S, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<stickslip::Dual<S, N>, double, BinaryOp> {
  using ReturnType = stickslip::Dual<S, N>;  ///< the result's scalar
};
/// A double with a Dual in an Eigen expression gives a Dual.
template <class S, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, stickslip::Dual<S, N>, BinaryOp> {
  using ReturnType = stickslip::Dual<S, N>;  ///< the result's scalar
};
}  // namespace Eigen
