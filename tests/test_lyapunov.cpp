// First Lyapunov coefficient (bifurcation/lyapunov.hpp) against independent oracles: the Hopf
// normal form (closed form), the same form in other linear coordinates (closed-form scaling law),
// the Brusselator (closed form) and the Lorenz system (exact value and the literature's sign), each
// computed symbolically by tools/lyapunov_oracles.py (SymPy, exact arithmetic), and the belt
// oscillator against finite differences of plain double evaluations of its vector field
// (models/belt.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip {
namespace {

using cd = std::complex<double>;

// The belt oscillator's vector field in plain doubles (the default model's type).
Eigen::Vector3d belt_rhs(const std::vector<double>& p, const Eigen::Vector3d& w) {
  Eigen::Vector3d f;
  models::Belt<models::LuGre>().rhs(p.data(), w.data(), f.data());
  return f;
}

// x' = mu x - w y + (a x - b y) r^2,  y' = w x + mu y + (b x + a y) r^2.
struct NormalForm {
  double mu = 0, w = 1, a = -1, b = 0;
  template <class T>
  std::array<T, 2> operator()(const std::array<T, 2>& v) const {
    const T r2 = v[0] * v[0] + v[1] * v[1];
    return {mu * v[0] - w * v[1] + (a * v[0] - b * v[1]) * r2,
            w * v[0] + mu * v[1] + (b * v[0] + a * v[1]) * r2};
  }
};

TEST(AdDerivatives, PolynomialClosedForms) {
  // f(x, y) = (x^2 y + 3 y^3, x y): B and C are read off the monomials by hand (test oracle).
  auto f = [](const auto& v) {
    using T = std::decay_t<decltype(v[0])>;
    return std::array<T, 2>{v[0] * v[0] * v[1] + 3.0 * v[1] * v[1] * v[1], v[0] * v[1]};
  };
  const std::array<double, 2> x{0.7, -1.3};
  const Eigen::Vector2d u(0.4, 2.0), v(-1.1, 0.5), w(0.3, 0.9);
  // f1 second derivative: [2y, 2x; 2x, 18y]; f2: [0, 1; 1, 0].
  const Eigen::Matrix2d h1{{2 * x[1], 2 * x[0]}, {2 * x[0], 18 * x[1]}};
  const Eigen::Matrix2d h2{{0, 1}, {1, 0}};
  const Eigen::Vector2d b = ad_second<2>(f, x, u, v);
  EXPECT_NEAR(b(0), u.dot(h1 * v), 1e-14);
  EXPECT_NEAR(b(1), u.dot(h2 * v), 1e-14);
  // f1 third derivative: d3/dx2dy = 2 (all permutations), d3/dy3 = 18; f2: 0.
  const double c1 = 2 * (u(0) * v(0) * w(1) + u(0) * v(1) * w(0) + u(1) * v(0) * w(0)) +
                    18 * u(1) * v(1) * w(1);
  const Eigen::Vector2d c = ad_third<2>(f, x, u, v, w);
  EXPECT_NEAR(c(0), c1, 1e-13);
  EXPECT_NEAR(c(1), 0.0, 1e-15);
}

TEST(FirstLyapunov, HopfNormalFormClosedForm) {
  // Closed form (docs/lyapunov.md): with <q,q> = 1, l1 = 2 a / omega and radial_cubic = a.
  for (const auto& [a, b, w] : {std::array<double, 3>{-0.7, 0.3, 1.9}, {0.45, -2.0, 0.6},
                                std::array<double, 3>{-3.0, 0.0, 1.0}}) {
    const NormalForm nf{0.0, w, a, b};
    const FirstLyapunov<2> r = first_lyapunov<2>(nf, {0.0, 0.0});
    ASSERT_EQ(r.status, LyapunovStatus::ok);
    EXPECT_NEAR(r.omega, w, 1e-15);
    EXPECT_NEAR(r.l1, 2 * a / w, 1e-13 * std::abs(2 * a / w));
    EXPECT_NEAR(r.radial_cubic, a, 1e-13 * std::abs(a));
    EXPECT_EQ(r.criticality, a < 0 ? Criticality::supercritical : Criticality::subcritical);
    // The normalisations the formula assumes.
    EXPECT_NEAR(r.q.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::abs(cd(r.p.adjoint() * r.q) - 1.0), 0.0, 1e-14);
  }
}

TEST(FirstLyapunov, LinearCoordinateChange) {
  // y = T^{-1} x turns the normal form f into g(y) = T^{-1} f(T y). The unit eigenvector in y is
  // q_y = T^{-1} q_x / |T^{-1} q_x| with q_x = (1, -i)/sqrt(2), and l1 scales as |q|^2, so
  //   l1_y = (2 a / w) / |T^{-1} q_x|^2      (closed form; = 2 a / w when T is orthogonal).
  const NormalForm nf{0.0, 1.3, -0.8, 0.25};
  const double l1x = 2 * nf.a / nf.w;
  auto check = [&](const Eigen::Matrix2d& t) -> double {
    const Eigen::Matrix2d ti = t.inverse();
    auto g = [&](const auto& y) {
      using T = std::decay_t<decltype(y[0])>;
      const std::array<T, 2> x{t(0, 0) * y[0] + t(0, 1) * y[1], t(1, 0) * y[0] + t(1, 1) * y[1]};
      const std::array<T, 2> fx = nf(x);
      return std::array<T, 2>{ti(0, 0) * fx[0] + ti(0, 1) * fx[1],
                              ti(1, 0) * fx[0] + ti(1, 1) * fx[1]};
    };
    const Eigen::Vector2cd qx = Eigen::Vector2cd(cd(1, 0), cd(0, -1)) / std::sqrt(2.0);
    const double expected = l1x / (ti.cast<cd>() * qx).squaredNorm();
    const FirstLyapunov<2> r = first_lyapunov<2>(g, {0.0, 0.0});
    EXPECT_EQ(r.status, LyapunovStatus::ok);
    EXPECT_NEAR(r.l1, expected, 1e-12 * std::abs(expected));
    EXPECT_EQ(r.criticality, Criticality::supercritical);  // the sign is invariant
    return r.l1;
  };
  const double th = 0.7;
  EXPECT_NEAR(check(Eigen::Matrix2d{{std::cos(th), -std::sin(th)}, {std::sin(th), std::cos(th)}}),
              l1x, 1e-13);
  check(Eigen::Matrix2d{{2.0, 0.5}, {-0.3, 0.1}});
  check(Eigen::Matrix2d{{1e-3, 0.0}, {0.2, 50.0}});  // badly scaled coordinates
}

TEST(FirstLyapunov, BrusselatorClosedForm) {
  // x' = A - (B+1) x + x^2 y, y' = B x - x^2 y; Hopf at B = 1 + A^2, omega = A, equilibrium
  // (A, B/A). Supercritical for every A > 0 (the worked example "Hopf bifurcation analysis" on
  // Mathematica Stack Exchange, question 159731, reaches the same sign), with the exact value
  // (tools/lyapunov_oracles.py, SymPy):
  //   l1(A) = -(A^2 + 2) / (2 A (2 A^2 + 1)).
  for (double a : {1.0, 2.0, 0.5, 3.7}) {
    const double b = 1 + a * a;
    auto f = [&](const auto& v) {
      using T = std::decay_t<decltype(v[0])>;
      return std::array<T, 2>{a - (b + 1) * v[0] + v[0] * v[0] * v[1], b * v[0] - v[0] * v[0] * v[1]};
    };
    const FirstLyapunov<2> r = first_lyapunov<2>(f, {a, b / a});
    ASSERT_EQ(r.status, LyapunovStatus::ok);
    const double expected = -(a * a + 2) / (2 * a * (2 * a * a + 1));
    EXPECT_NEAR(r.omega, a, 1e-14 * a);
    EXPECT_NEAR(r.l1, expected, 1e-12 * std::abs(expected)) << "A = " << a;
    EXPECT_EQ(r.criticality, Criticality::supercritical);
  }
}

TEST(FirstLyapunov, LorenzSubcritical) {
  // Lorenz, sigma = 10, b = 8/3: the Hopf bifurcation of C+ at r_H = sigma (sigma + b + 3) /
  // (sigma - b - 1) = 470/19 is subcritical (Marsden & McCracken, "The Hopf Bifurcation and its
  // Applications", 1976, Sec. 4B; Sparrow, "The Lorenz Equations", 1982, Sec. 2.2), omega^2 =
  // b (sigma + r_H). Exact l1 with <q,q> = 1 from tools/lyapunov_oracles.py (SymPy):
  //   l1 = 2.6551897258367142884e-4, omega = 4 sqrt(2090)/19 = 9.6245300637157563535.
  const double s = 10, bb = 8.0 / 3.0, r = 470.0 / 19.0;
  auto f = [&](const auto& v) {
    using T = std::decay_t<decltype(v[0])>;
    return std::array<T, 3>{s * (v[1] - v[0]), r * v[0] - v[1] - v[0] * v[2],
                            -bb * v[2] + v[0] * v[1]};
  };
  const double xe = std::sqrt(bb * (r - 1));
  const FirstLyapunov<3> l = first_lyapunov<3>(f, {xe, xe, r - 1});
  ASSERT_EQ(l.status, LyapunovStatus::ok);
  EXPECT_NEAR(l.omega, 9.6245300637157563535, 1e-13);
  EXPECT_NEAR(l.critical_real, 0.0, 1e-12);
  EXPECT_NEAR(l.l1, 2.6551897258367142884e-4, 1e-10 * 2.6551897258367142884e-4);
  EXPECT_EQ(l.criticality, Criticality::subcritical);
}

TEST(FirstLyapunov, StatusesAndDegeneracy) {
  // Linear rotation: l1 = 0 exactly -> degenerate (the scale is 0 too).
  const FirstLyapunov<2> lin = first_lyapunov<2>(NormalForm{0, 1, 0, 0}, {0.0, 0.0});
  ASSERT_EQ(lin.status, LyapunovStatus::ok);
  EXPECT_EQ(lin.criticality, Criticality::degenerate);
  // a = 0 with b != 0: the terms are O(b) but cancel in the real part -> degenerate.
  const FirstLyapunov<2> bau = first_lyapunov<2>(NormalForm{0, 1, 0, 5.0}, {0.0, 0.0});
  EXPECT_GT(bau.scale, 1.0);
  EXPECT_EQ(bau.criticality, Criticality::degenerate);
  // A node has no complex pair.
  auto node = [](const auto& v) {
    using T = std::decay_t<decltype(v[0])>;
    return std::array<T, 2>{-v[0] + v[1] * v[1], -2.0 * v[1]};
  };
  EXPECT_EQ(first_lyapunov<2>(node, {0.0, 0.0}).status, LyapunovStatus::no_hopf_pair);
  // A zero eigenvalue next to the pair (fold-Hopf): A is singular.
  auto zh = [](const auto& v) {
    using T = std::decay_t<decltype(v[0])>;
    return std::array<T, 3>{-v[1] + v[0] * v[2], v[0], v[0] * v[0]};
  };
  EXPECT_EQ(first_lyapunov<3>(zh, {0.0, 0.0, 0.0}).status, LyapunovStatus::singular);
}

// ---- belt oscillator against a finite-difference oracle ----------------------------------------

// B and C of the belt's field by central differences of double evaluations (test-only oracle): with
// g(s, t, r) = f(x0 + s u + t v + r w), B(u, v) ~ [g(h,h) - g(h,-h) - g(-h,h) + g(-h,-h)] / (4 h^2),
// C(u, v, w) ~ sum over signs of (s_1 s_2 s_3) g(s_1 h, s_2 h, s_3 h) / (8 h^3), each O(h^2),
// extrapolated once (Richardson, h and h/2) to O(h^4).
struct FiniteDifferenceOracle {
  std::vector<double> p;
  Eigen::Vector3d x0;
  using V = Eigen::Vector3d;
  V f(const V& x) const { return belt_rhs(p, x); }
  V x() const { return x0; }
  V b_raw(const V& u, const V& v, double h) const {
    return (f(x() + h * u + h * v) - f(x() + h * u - h * v) - f(x() - h * u + h * v) +
            f(x() - h * u - h * v)) / (4 * h * h);
  }
  V c_raw(const V& u, const V& v, const V& w, double h) const {
    V s = V::Zero();
    for (int a : {-1, 1})
      for (int b : {-1, 1})
        for (int c : {-1, 1}) s += double(a * b * c) * f(x() + h * (a * u + b * v + c * w));
    return s / (8 * h * h * h);
  }
  V b(const V& u, const V& v, double h) const { return (4 * b_raw(u, v, h / 2) - b_raw(u, v, h)) / 3; }
  V c(const V& u, const V& v, const V& w, double h) const {
    return (4 * c_raw(u, v, w, h / 2) - c_raw(u, v, w, h)) / 3;
  }
  Eigen::Matrix3d jac(double h) const {
    Eigen::Matrix3d j;
    for (int k = 0; k < 3; ++k) {
      V e = V::Zero();
      e(k) = h;
      j.col(k) = (f(x() + e) - f(x() - e)) / (2 * h);
    }
    return j;
  }
};

// Kuznetsov's formula written a second time, on the oracle's derivatives, with p from the
// eigen-decomposition of A^T (the library takes the left eigenvector from V^{-1}).
double l1_from_oracle(const FiniteDifferenceOracle& o, const Eigen::Vector3d& scales) {
  using CV = Eigen::Vector3cd;
  // Differences are taken in directions scaled to each coordinate's own size, so one step h
  // (relative) suits x [m], y [m/s] and z [m] alike.
  const Eigen::Matrix3d a = o.jac(1e-6 * scales.norm());
  Eigen::EigenSolver<Eigen::Matrix3d> es(a);
  int k = 0;
  for (int i = 0; i < 3; ++i)
    if (es.eigenvalues()(i).imag() > 0) k = i;
  const double w = es.eigenvalues()(k).imag();
  CV q = es.eigenvectors().col(k);
  q /= q.norm();
  Eigen::EigenSolver<Eigen::Matrix3d> est(a.transpose());
  int kt = 0;
  for (int i = 0; i < 3; ++i)
    if (est.eigenvalues()(i).imag() < 0) kt = i;
  CV p = est.eigenvectors().col(kt);
  p /= std::conj(cd(p.adjoint() * q));  // <p, q> = 1
  // Complex multilinear forms from the real oracle. Each argument is split into real and
  // imaginary parts; directions are normalised to unit length in the scaled coordinates.
  auto split = [](const CV& z) { return std::array<Eigen::Vector3d, 2>{z.real(), z.imag()}; };
  const double h = 1e-2;  // relative to the coordinate scales
  auto bform = [&](const CV& u, const CV& v) {
    CV out = CV::Zero();
    const auto us = split(u), vs = split(v);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const double nu = us[i].cwiseQuotient(scales).norm(), nv = vs[j].cwiseQuotient(scales).norm();
        if (nu == 0 || nv == 0) continue;
        out += std::pow(cd(0, 1), i + j) * nu * nv *
               o.b(us[i] / nu, vs[j] / nv, h).cast<cd>();
      }
    return out;
  };
  auto cform = [&](const CV& u, const CV& v, const CV& z) {
    CV out = CV::Zero();
    const auto us = split(u), vs = split(v), zs = split(z);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) {
          const double nu = us[i].cwiseQuotient(scales).norm(),
                       nv = vs[j].cwiseQuotient(scales).norm(),
                       nz = zs[l].cwiseQuotient(scales).norm();
          if (nu == 0 || nv == 0 || nz == 0) continue;
          out += std::pow(cd(0, 1), i + j + l) * nu * nv * nz *
                 o.c(us[i] / nu, vs[j] / nv, zs[l] / nz, h).cast<cd>();
        }
    return out;
  };
  // The directions above are unit vectors in scaled coordinates, i.e. of size `scales` in raw
  // units; the finite-difference step h multiplies them.
  const CV qb = q.conjugate();
  const CV h11 = a.cast<cd>().fullPivLu().solve(bform(q, qb));
  const CV h20 = (cd(0, 2 * w) * Eigen::Matrix3cd::Identity() - a.cast<cd>()).fullPivLu().solve(bform(q, q));
  const cd g = cd(p.adjoint() * cform(q, q, qb)) - 2.0 * cd(p.adjoint() * bform(q, h11)) +
               cd(p.adjoint() * bform(qb, h20));
  return g.real() / (2 * w);
}

TEST(FirstLyapunov, BeltOscillatorMatchesFiniteDifferences) {
  // Default parameters (paper Table 1, docs/model.md), v_b = 1.75e-3 m/s, at the Hopf point S2 found
  // by the Hopf scan (sigma2 ~ 86.76, paper Sec. 4) and at two other points of the Hopf curve.
  // delta = 2 (Gaussian Stribeck curve, docs/model.md) takes the exp(delta log|v/vs|) branch of the
  // model through the nested duals.
  for (const auto& [vb, delta] : {std::array<double, 2>{1.75e-3, 1.0}, {1.2e-3, 1.0}, {2.6e-3, 1.0},
                                  std::array<double, 2>{1.75e-3, 2.0}}) {
    const Parameters base = Parameters().with("vb", vb).with("delta", delta);
    const HopfScan scan = hopf_points(base, ParamRange{"sigma2", 1.0, 400.0, 400});
    ASSERT_EQ(scan.points.size(), 1u) << "vb = " << vb;
    const Parameters at = base.with("sigma2", scan.points[0].value);
    const LyapunovResult ad = first_lyapunov(at);
    ASSERT_EQ(ad.status, LyapunovStatus::ok);
    FiniteDifferenceOracle o{at.values(), equilibrium(at)};
    // Coordinate scales on which f varies: y ~ v_s (the Stribeck velocity), z ~ F_C / sigma0, and
    // x ~ v_s [m] (f is linear in x; a small x scale would shrink the steps in y and z and leave
    // rounding dominant). With h = 1e-2 the oracle agrees to ~3e-7 (h = 3e-3..3e-2 tried).
    const Eigen::Vector3d scales(1e-3, 1e-3, 1e-5);
    const double fd = l1_from_oracle(o, scales);
    EXPECT_NEAR(ad.l1, fd, 1e-5 * std::abs(ad.l1)) << "vb = " << vb;
    EXPECT_NEAR(ad.critical_real, 0.0, 1e-9 * ad.omega);
    EXPECT_NEAR(ad.omega, scan.points[0].omega, 1e-12 * ad.omega);
  }
}


// Time-domain oracle, independent of the formula: at the critical parameter the amplitude of an
// oscillation on the centre manifold obeys d rho/dt = omega l1 rho^3 + O(rho^4) in the normalised
// coordinate z = <p, x - x0> (Kuznetsov's normal form z' = i omega z + c1 z|z|^2, l1 = Re c1 /
// omega), so over one revolution rho grows by 2 pi l1 rho^3 (1 + O(rho)). We integrate the field
// (plain doubles, classical RK4 with T/4000 steps: its error is far below the O(rho^2) growth),
// start on the linear centre eigenspace, skip the first revolution (the O(rho^2) approach to the
// centre manifold decays with the real eigenvalue ~ -200/s within it), measure rho at successive
// crossings of the section Im z = 0, Re z > 0, and extrapolate the ratio (Richardson in rho).
double growth_ratio(const Parameters& at, const LyapunovResult& l, double rho) {
  using V = Eigen::Vector3d;
  const std::vector<double> p = at.values();
  const V x0 = equilibrium(at);
  auto f = [&](const V& x) { return belt_rhs(p, x); };
  auto z_of = [&](const V& x) { return cd(l.p.adjoint() * (x - x0).cast<cd>()); };
  const double period = 2 * M_PI / l.omega;
  const int n = 4000;
  const double dt = period / n;
  V x = x0 + 2 * (rho * l.q).real();
  cd zp = z_of(x);
  std::vector<double> rhos;
  for (int k = 0; k < 5 * n && rhos.size() < 3; ++k) {
    const V k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const cd z = z_of(x);
    if (zp.imag() < 0 && z.imag() >= 0 && z.real() > 0) {
      const double s = -zp.imag() / (z.imag() - zp.imag());
      rhos.push_back(std::abs(zp + s * (z - zp)));
    }
    zp = z;
  }
  if (rhos.size() < 3) return NAN;
  const double r0 = rhos[1], r1 = rhos[2];  // the second revolution
  return (r1 - r0) / (2 * M_PI * l.l1 * r0 * r0 * r0);
}

TEST(FirstLyapunov, BeltOscillatorReturnMapAtS2) {
  // S2: the Hopf point at v_b = 1.75e-3 (paper: sigma2 = 86.76). The growth of small oscillations
  // at the critical sigma2 must match l1 in value and sign (observed: ratios 1.0059 at rho = 1e-5,
  // 1.0016 at 5e-6, i.e. 1 + O(rho^2) from the symmetric quadratic terms; extrapolated 1.0001).
  const Parameters base;
  const HopfScan scan = hopf_points(base, ParamRange{"sigma2", 1.0, 200.0, 200});
  ASSERT_EQ(scan.points.size(), 1u);
  const Parameters at = base.with("sigma2", scan.points[0].value);
  const LyapunovResult l = first_lyapunov(at);
  ASSERT_EQ(l.status, LyapunovStatus::ok);
  const double ra = growth_ratio(at, l, 1e-5), rb = growth_ratio(at, l, 5e-6);
  EXPECT_NEAR(ra, 1.0, 1e-2);
  EXPECT_NEAR(rb, 1.0, 3e-3);
  EXPECT_NEAR((4 * rb - ra) / 3, 1.0, 1e-3);  // Richardson, error O(rho^2)
  // Hence the sign, found two ways: the oscillation grows at the critical point (subcritical).
  EXPECT_EQ(l.criticality, Criticality::subcritical);
  EXPECT_EQ(scan.points[0].criticality, Criticality::subcritical);
}

}  // namespace
}  // namespace stickslip
