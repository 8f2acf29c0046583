// Jacobian, characteristic polynomial, Hurwitz determinants, Routh-Hurwitz verdict and Liu's
// criterion (model/concept.hpp, polynomial.hpp, analysis.hpp, liu.hpp).
// Oracles: central finite differences of the belt's vector field (models/belt.hpp); docs/model.md Eqs. 9 and 12 (closed forms);
// Eigen's eigenvalues (det(lambda I - A) = prod (lambda - lambda_i)); direct determinants of the
// Hurwitz matrix; polynomials built from known roots; a hand-derived fourth-order Hopf example.
#include <gtest/gtest.h>

#include "closed_form.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <random>

#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/liu.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

using namespace stickslip;

namespace {

// Closed forms of docs/model.md Eq. 12 (delta = 1): tests/closed_form.hpp.
using testing_oracle::ClosedForm;
using testing_oracle::closed_form;

// The default model's type (the paper's belt with LuGre friction) and its field, equilibrium and
// AD Jacobian on raw parameter arrays (in the model's order, as Parameters().values()).
using BeltLuGre = models::Belt<models::LuGre>;
const BeltLuGre& belt() {
  static const BeltLuGre m;
  return m;
}
Eigen::Vector3d belt_rhs(const std::vector<double>& p, const Eigen::Vector3d& w) {
  Eigen::Vector3d f;
  belt().rhs(p.data(), w.data(), f.data());
  return f;
}
Eigen::Vector3d equilibrium_unchecked(const std::vector<double>& p) {
  Eigen::Vector3d w;
  belt().equilibrium(p.data(), w.data());
  return w;
}
Eigen::Matrix3d belt_jacobian(const std::vector<double>& p, const Eigen::Vector3d& w) {
  return state_jacobian(belt(), p.data(), w.data());
}

// Log-uniform sample in [a, b].
double log_uniform(std::mt19937_64& rng, double a, double b) {
  return std::exp(std::uniform_real_distribution<double>(std::log(a), std::log(b))(rng));
}
// Random parameters around Table 1 (each a decade or so either side), vb > 0, delta = 1.
std::vector<double> random_params(std::mt19937_64& rng) {
  std::vector<double> p = Parameters().values();
  p[0] = log_uniform(rng, 0.1, 10);       // m
  p[1] = log_uniform(rng, 10, 1000);      // k
  p[2] = log_uniform(rng, 1e4, 1e6);      // sigma0
  p[3] = log_uniform(rng, 30, 3000);      // sigma1
  p[4] = log_uniform(rng, 0.01, 1000);    // sigma2
  p[5] = log_uniform(rng, 0.1, 10);       // Fc
  p[6] = p[5] * (1 + log_uniform(rng, 0.01, 3));  // Fs > Fc
  p[7] = log_uniform(rng, 1e-4, 1e-2);    // vs
  p[8] = log_uniform(rng, 1e-5, 1e-1);    // vb
  p[9] = 1.0;
  return p;
}

Eigen::MatrixXd random_matrix(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> nd;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = nd(rng);
  return a;
}

// Coefficients of prod (lambda - r_i), highest power first.
Eigen::VectorXd poly_from_roots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> n(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      n[i] += c[i];
      n[i + 1] -= r * c[i];
    }
    c = n;
  }
  Eigen::VectorXd out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out(i) = c[i].real();
  return out;
}

// Hurwitz matrix H_ij = a_(2j - i) (1-based) and its leading minors by LU (Eigen).
Eigen::VectorXd direct_hurwitz(const Eigen::VectorXd& a) {
  const int n = static_cast<int>(a.size()) - 1;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) {
      const int idx = 2 * j - i;
      if (idx >= 0 && idx <= n) h(i - 1, j - 1) = a(idx);
    }
  Eigen::VectorXd d(n);
  for (int k = 1; k <= n; ++k) d(k - 1) = h.topLeftCorner(k, k).determinant();
  return d;
}

double rel_err(double got, double want, double scale) {
  return std::abs(got - want) / std::max(std::abs(want), scale);
}

}  // namespace

TEST(Jacobian, MatchesCentralFiniteDifferencesOfTheField) {
  std::mt19937_64 rng(20240601);
  for (int s = 0; s < 50; ++s) {
    std::vector<double> p = random_params(rng);
    p[9] = (s % 2 == 0) ? 1.0 : 2.0;  // both Stribeck shapes
    // At the equilibrium and at a nearby state with v_r > 0 (the field is smooth there).
    Eigen::Vector3d w = equilibrium_unchecked(p);
    if (s % 3 == 1) w = Eigen::Vector3d(w[0] * 1.1, 0.2 * p[8], w[2] * 0.9);  // p[8] = vb
    const Eigen::Matrix3d jac = belt_jacobian(p, w);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * std::max(std::abs(w[j]), j == 1 ? p[8] : 1e-12);
      Eigen::Vector3d wp = w, wm = w;
      wp[j] += h;
      wm[j] -= h;
      const Eigen::Vector3d fp = belt_rhs(p, wp), fm = belt_rhs(p, wm);
      for (int i = 0; i < 3; ++i) {
        const double fd = (fp[i] - fm[i]) / (2 * h);
        // Scale: the row's largest entry (cancellation in a small entry is not an error).
        const double scale = jac.row(i).cwiseAbs().maxCoeff();
        EXPECT_LT(rel_err(jac(i, j), fd, scale), 1e-7) << "sample " << s << " J(" << i << "," << j << ")";
      }
    }
  }
}

TEST(Jacobian, MatchesEq9Entries) {
  // docs/model.md Eq. 9 at the equilibrium: j21 = -k/m, j22 = (sigma1 j32 - sigma2)/m,
  // j23 = (sigma0 + sigma1 j33)/m, j32 = -vb g'(vb)/g(vb), j33 = -sigma0 vb / g(vb)
  std::mt19937_64 rng(7);
  for (int s = 0; s < 200; ++s) {
    const std::vector<double> p = random_params(rng);
    const double m = p[0], k = p[1], s0 = p[2], s1 = p[3], s2 = p[4], fc = p[5], fs = p[6],
                 vs = p[7], vb = p[8];
    const double e = std::exp(-vb / vs), g = fc + (fs - fc) * e, dg = -(fs - fc) * e / vs;
    const double j32 = -vb * dg / g, j33 = -s0 * vb / g;
    Eigen::Matrix3d want;
    want << 0, 1, 0, -k / m, (s1 * j32 - s2) / m, (s0 + s1 * j33) / m, 0, j32, j33;
    const Eigen::Matrix3d jac = belt_jacobian(p, equilibrium_unchecked(p));
    // Scale of the terms that cancel in each entry: dQ3/dy = -1 + sigma0 z_e/g + ... has terms of
    // size 1 (sigma0 z_e / g = 1 at the equilibrium), so j32 carries an absolute rounding error of
    // ~1e-16 however small it is; j22 inherits sigma1/m times that.
    Eigen::Matrix3d scale;
    scale << 0, 1, 0, k / m, (s1 + s2) / m, (s0 + s1 * std::abs(j33)) / m, 0, 1, std::abs(j33);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_LE(std::abs(jac(i, j) - want(i, j)), 1e-10 * std::abs(want(i, j)) + 1e-14 * scale(i, j))
            << "sample " << s << " J(" << i << "," << j << ") = " << jac(i, j) << " vs "
            << want(i, j);
  }
}

TEST(Characteristic, CoefficientsMatchEq12ClosedFormsOnRandomSamples) {
  // docs/model.md Eq. 12 (delta = 1), 2000 log-uniform samples around Table 1. The scale of each
  // comparison is the largest term of its closed form (l2 and l1 are differences of terms that
  // can cancel).
  std::mt19937_64 rng(1234567);
  int compared = 0;
  for (int s = 0; s < 2000; ++s) {
    const std::vector<double> p = random_params(rng);
    const ClosedForm cf = closed_form(p);
    const auto c = generic::model_coefficients(belt(), p.data());
    const double m = p[0], vb = p[8], g = p[5] * (1 + (p[6] - p[5]) / p[5] * std::exp(-vb / p[7]));
    const double s2 = p[4];
    // dl2/dj32 = -sigma1/m and dl1/dj32 = -sigma0/m (Eq. 11 with Eq. 9): j32 carries an absolute
    // rounding error ~1e-16 (see Jacobian.MatchesEq9Entries), which these scales account for.
    const double scale2 = std::max({std::abs(s2 / m), vb / g * p[2], p[3] / m,
                                    vb / g * p[3] * (p[6] - p[5]) / (m * p[7])});
    // l1 = j22 j33 - j23 j32 - j21 (Eq. 11): the sigma1 j32 j33 / m terms cancel exactly in
    // exact arithmetic but not in rounding, so they belong to the scale.
    const double j33 = p[2] * vb / g, j32 = vb * (p[6] - p[5]) * std::exp(-vb / p[7]) / (p[7] * g);
    const double scale1 = std::max({p[1] / m, p[2] * vb / (m * g) * s2,
                                    p[2] * vb / (m * g) * (p[6] - p[5]) / p[7],
                                    p[3] * j32 * j33 / m, p[2] / m});
    EXPECT_EQ(c(0), 1.0);
    EXPECT_LT(std::abs(c(1) - cf.l2) / scale2, 1e-12) << "sample " << s;
    EXPECT_LT(std::abs(c(2) - cf.l1) / scale1, 1e-12) << "sample " << s;
    EXPECT_LT(rel_err(c(3), cf.l0, 0), 1e-12) << "sample " << s;
    // Plain relative error where no cancellation happens: 1e-10, the bound of the Jacobian's
    // entries (Jacobian.MatchesEq9Entries).
    if (std::abs(cf.l2) > 1e-3 * scale2 && std::abs(cf.l1) > 1e-3 * scale1) {
      EXPECT_LT(rel_err(c(1), cf.l2, 0), 1e-10) << "sample " << s;
      EXPECT_LT(rel_err(c(2), cf.l1, 0), 1e-10) << "sample " << s;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(Characteristic, FixedSizePathEqualsFaddeevLeVerrier) {
  // The n = 3 invariants path (fixed-size matrix) vs the recursion (dynamic-size matrix).
  std::mt19937_64 rng(99);
  for (int s = 0; s < 500; ++s) {
    const Eigen::MatrixXd a = random_matrix(rng, 3);
    const Eigen::Matrix3d a3 = a;
    const Eigen::Vector4d fixed = characteristic_polynomial(a3);
    const Eigen::VectorXd dyn = characteristic_polynomial(a);
    ASSERT_EQ(dyn.size(), 4);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(fixed(i), dyn(i), 1e-12 * (1 + std::abs(dyn(i))));
  }
}

TEST(Characteristic, FaddeevMatchesProductOverEigenvalues) {
  // det(lambda I - A) = prod (lambda - lambda_i), lambda_i from Eigen::EigenSolver.
  std::mt19937_64 rng(4242);
  for (int n : {2, 4, 5, 6}) {
    for (int s = 0; s < 100; ++s) {
      const Eigen::MatrixXd a = random_matrix(rng, n);
      const Eigen::VectorXd c = characteristic_polynomial(a);
      Eigen::EigenSolver<Eigen::MatrixXd> es(a);
      std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + n);
      const Eigen::VectorXd want = poly_from_roots(ev);
      const double scale = want.cwiseAbs().maxCoeff();
      for (int i = 0; i <= n; ++i)
        EXPECT_NEAR(c(i), want(i), 1e-10 * scale) << "n " << n << " sample " << s << " a_" << i;
    }
  }
}

TEST(Hurwitz, DeterminantsMatchDirectDeterminants) {
  std::mt19937_64 rng(31337);
  std::normal_distribution<double> nd;
  for (int n = 3; n <= 6; ++n)
    for (int s = 0; s < 200; ++s) {
      Eigen::VectorXd a(n + 1);
      a(0) = 1.0;
      for (int i = 1; i <= n; ++i) a(i) = nd(rng) + (s % 2 ? 1.5 : 0.0);
      const Eigen::VectorXd d = hurwitz_determinants(a);
      const Eigen::VectorXd want = direct_hurwitz(a);
      ASSERT_EQ(d.size(), n);
      for (int k = 0; k < n; ++k) {
        const double scale = std::pow(a.cwiseAbs().maxCoeff(), k + 1);
        EXPECT_NEAR(d(k), want(k), 1e-12 * scale) << "n " << n << " Delta_" << k + 1;
      }
    }
  // Textbook n = 3: Delta_2 = a1 a2 - a0 a3, Delta_3 = a3 Delta_2 (e.g. Gantmacher Vol. 2 XV.6)
  Eigen::Vector4d a(1.0, 6.0, 11.0, 6.0);  // (l+1)(l+2)(l+3)
  const auto d = hurwitz_determinants(a);
  EXPECT_DOUBLE_EQ(d(0), 6.0);
  EXPECT_DOUBLE_EQ(d(1), 60.0);
  EXPECT_DOUBLE_EQ(d(2), 360.0);
}

TEST(RouthHurwitz, VerdictMatchesEigenvalueSignsOnTheModel) {
  std::mt19937_64 rng(555);
  int stable = 0, unstable = 0;
  for (int s = 0; s < 3000; ++s) {
    std::vector<double> p = random_params(rng);
    p[9] = (s % 4 == 0) ? 2.0 : 1.0;
    const Eigen::Matrix3d jac = belt_jacobian(p, equilibrium_unchecked(p));
    const auto c = characteristic_polynomial(jac);
    const auto d = hurwitz_determinants(c);
    const bool rh_stable = first_failed_condition(c, d) < 0;
    Eigen::EigenSolver<Eigen::Matrix3d> es(jac);
    const double max_re = es.eigenvalues().real().maxCoeff();
    const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
    if (std::abs(max_re) < 1e-9 * scale) continue;  // too close to the boundary to judge
    EXPECT_EQ(rh_stable, max_re < 0) << "sample " << s << " max Re = " << max_re;
    (rh_stable ? stable : unstable)++;
  }
  // Both verdicts occur (the test would be empty otherwise).
  EXPECT_GT(stable, 100);
  EXPECT_GT(unstable, 100);
}

TEST(RouthHurwitz, VerdictMatchesKnownRootsOfRandomPolynomials) {
  std::mt19937_64 rng(8080);
  std::uniform_real_distribution<double> u(-3, 3);
  int stable = 0, unstable = 0;
  for (int n = 3; n <= 6; ++n)
    for (int s = 0; s < 500; ++s) {
      std::vector<std::complex<double>> roots;
      while (static_cast<int>(roots.size()) < n) {
        const double re = u(rng);
        if (static_cast<int>(roots.size()) + 2 <= n && s % 2 == 0) {
          const double im = std::abs(u(rng)) + 0.1;
          roots.push_back({re, im});
          roots.push_back({re, -im});
        } else {
          roots.push_back({re, 0});
        }
      }
      // Most samples stable: shift all real parts negative in half of them.
      if (s % 3 != 0)
        for (auto& r : roots) r = {-std::abs(r.real()) - 0.05, r.imag()};
      double max_re = -INFINITY;
      for (const auto& r : roots) max_re = std::max(max_re, r.real());
      if (std::abs(max_re) < 0.02) continue;
      const Eigen::VectorXd c = poly_from_roots(roots);
      const Eigen::VectorXd d = hurwitz_determinants(c);
      const bool rh_stable = first_failed_condition(c, d) < 0;
      EXPECT_EQ(rh_stable, max_re < 0) << "n " << n << " sample " << s;
      (rh_stable ? stable : unstable)++;
      // polynomial_roots recovers the roots (largest real part first)
      const auto pr = polynomial_roots(c);
      EXPECT_NEAR(pr.front().real(), max_re, 1e-6);
    }
  EXPECT_GT(stable, 300);
  EXPECT_GT(unstable, 300);
}

TEST(RouthHurwitz, ConditionNamesAndFailingIndex) {
  // (l+1)(l+2)(l-3): a3 = -6 < 0 -> "l0 > 0" fails first (index 0).
  const Eigen::Vector4d a = poly_from_roots({-1.0, -2.0, 3.0});
  EXPECT_EQ(first_failed_condition(a, hurwitz_determinants(a)), 0);
  EXPECT_EQ(condition_name(0, 3), "l0 > 0");
  EXPECT_EQ(condition_name(3, 3), "Delta_2 > 0");
  // l^3 + l^2 + l + 2: all coefficients > 0, Delta_2 = 1 - 2 < 0 -> index n + 2 - 2 = 3.
  const Eigen::Vector4d b(1.0, 1.0, 1.0, 2.0);
  EXPECT_EQ(first_failed_condition(b, hurwitz_determinants(b)), 3);
  const auto conds = routh_hurwitz_conditions(b, hurwitz_determinants(b));
  ASSERT_EQ(conds.size(), 4u);
  EXPECT_EQ(conds[3].name, "Delta_2 > 0");
  EXPECT_FALSE(conds[3].holds);
  EXPECT_DOUBLE_EQ(conds[3].value, -1.0);
}

namespace {
// (l^2 + mu l + w^2)(l^2 + 2 l + 3), w^2 = 5: coefficients highest power first.
//   a1 = mu + 2, a2 = 3 + 2 mu + w^2, a3 = 3 mu + 2 w^2, a4 = 3 w^2.
template <class T>
Eigen::Matrix<T, 5, 1> quartic(const T& mu) {
  const double w2 = 5.0;
  Eigen::Matrix<T, 5, 1> c;
  c << T(1.0), mu + 2.0, 2.0 * mu + (3.0 + w2), 3.0 * mu + 2.0 * w2, T(3.0 * w2);
  return c;
}
}  // namespace

TEST(Liu, FourthOrderExampleWithKnownHopfPoint) {
  // At mu = 0 the roots are +-i sqrt(5) and -1 +- i sqrt(2): a simple Hopf point.
  // Delta_3 = a1 a2 a3 - a1^2 a4 - a3^2 (a0 = 1). By hand, with w2 = 5:
  //   Delta_3(mu) = (mu+2)(2mu+8)(3mu+10) - 15 (mu+2)^2 - (3mu+10)^2
  //   Delta_3(0)  = 160 - 60 - 100 = 0
  //   Delta_3'(0) = (2*8*10 ... ) product rule: 8*10 + 2*2*10 + 2*8*3 - 60 - 60 = 80 + 40 + 48 - 120 = 48
  const LiuResult r = liu_criterion([](const auto& mu) { return quartic(mu); }, 0.0);
  EXPECT_TRUE(r.hopf) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_NEAR(r.delta_n1, 0.0, 1e-12);
  EXPECT_NEAR(r.transversality, 48.0, 1e-12);  // hand-derived above
  // Conditions: l0..l3 > 0, Delta_1, Delta_2 > 0, Delta_3 = 0, transversality: 8 in all.
  ASSERT_EQ(r.conditions.size(), 8u);
  for (const auto& c : r.conditions) EXPECT_TRUE(c.holds) << c.name;
  // Delta_2 = a1 a2 - a3 = 2*8 - 10 = 6 at mu = 0 (by hand)
  EXPECT_EQ(r.conditions[5].name, "Delta_2 > 0");
  EXPECT_NEAR(r.conditions[5].value, 6.0, 1e-12);
  // Away from mu = 0 (Delta_3(0.1) != 0) the zero condition fails.
  const LiuResult off = liu_criterion([](const auto& mu) { return quartic(mu); }, 0.1);
  EXPECT_FALSE(off.hopf);
  EXPECT_NE(off.reason.find("Delta_3 = 0"), std::string::npos) << off.reason;
}

TEST(Liu, ZeroOfDeltaWhereAnotherConditionFailsIsRejected) {
  // (l^2 + mu l + 5)(l^2 - 2 l + 3): at mu = 0, +-i sqrt(5) are roots, so Delta_3 = 0 (Orlando's
  // formula: Delta_(n-1) vanishes iff two roots sum to zero), but the other pair 1 +- i sqrt(2)
  // is unstable and some coefficients are negative. Coefficients (expanded by hand):
  //   a1 = mu - 2, a2 = 3 - 2 mu + 5, a3 = 3 mu - 10, a4 = 15.
  // At mu = 0: a1 = -2 < 0 ("l3 > 0" fails), a3 = -10 < 0 ("l1 > 0" fails), Delta_1 = a1 < 0.
  // Delta_3 = a1 a2 a3 - a1^2 a4 - a3^2 = 160 - 60 - 100 = 0 (by hand).
  auto coeffs = [](const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    Eigen::Matrix<T, 5, 1> c;
    c << T(1.0), mu - 2.0, 8.0 - 2.0 * mu, 3.0 * mu - 10.0, T(15.0);
    return c;
  };
  const LiuResult r = liu_criterion(coeffs, 0.0);
  EXPECT_NEAR(r.delta_n1, 0.0, 1e-12);
  EXPECT_FALSE(r.hopf);
  EXPECT_NE(r.reason.find("l3 > 0"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("l1 > 0"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("Delta_1 > 0"), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.find("Delta_3 = 0"), std::string::npos) << "the zero itself holds: " << r.reason;

  // Delta_3 = 0 with Delta_2 < 0. For n = 4, Delta_3 = a3 Delta_2 - a1^2 a4 (expanding the
  // Hurwitz determinant by hand), so with all coefficients positive Delta_3 = 0 forces
  // Delta_2 > 0; a zero with Delta_2 < 0 needs a4 < 0. Take a = (1, 1, 1, 2, mu - 2): at mu = 0,
  // Delta_2 = a1 a2 - a3 = -1 and Delta_3 = 2 (-1) - (-2) = 0; both "l0 > 0" and "Delta_2 > 0" fail.
  auto coeffs2 = [](const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    Eigen::Matrix<T, 5, 1> c;
    c << T(1.0), T(1.0), T(1.0), T(2.0), mu - 2.0;
    return c;
  };
  const LiuResult r2 = liu_criterion(coeffs2, 0.0);
  EXPECT_NEAR(r2.delta_n1, 0.0, 1e-12);
  EXPECT_NEAR(r2.transversality, -1.0, 1e-12);  // dDelta_3/da4 = -a1^2 = -1
  EXPECT_FALSE(r2.hopf);
  EXPECT_NE(r2.reason.find("Delta_2 > 0"), std::string::npos) << r2.reason;
  EXPECT_NE(r2.reason.find("l0 > 0"), std::string::npos) << r2.reason;

  // Transversality fails: Delta_3 independent of mu at a zero (the quartic with mu entering
  // nowhere): Delta_3 = 0 but dDelta_3/dmu = 0.
  auto coeffs3 = [](const auto& mu) {
    using T = std::decay_t<decltype(mu)>;
    Eigen::Matrix<T, 5, 1> c = quartic(T(0.0));
    c(0) = c(0) + 0.0 * mu;
    return c;
  };
  const LiuResult r3 = liu_criterion(coeffs3, 0.0);
  EXPECT_FALSE(r3.hopf);
  EXPECT_NE(r3.reason.find("dDelta_3/dmu != 0"), std::string::npos) << r3.reason;
}

TEST(Analyze, AgreesWithItsParts) {
  const Parameters p = Parameters().with("sigma2", 50.0);
  const LinearAnalysis a = analyze(p);
  const ClosedForm cf = closed_form(p.values());
  EXPECT_NEAR(a.coefficients(1), cf.l2, 1e-10 * std::abs(cf.l2));
  EXPECT_NEAR(a.coefficients(2), cf.l1, 1e-10 * std::abs(cf.l1));
  EXPECT_NEAR(a.coefficients(3), cf.l0, 1e-10 * std::abs(cf.l0));
  EXPECT_NEAR(a.hurwitz(1), cf.l1 * cf.l2 - cf.l0, 1e-9 * std::abs(cf.l1 * cf.l2));
  // Paper Sec. 4.2: S3 (sigma2 = 50, vb = 1.75e-3) is unstable. The closed form says l1 < 0
  // there (sigma2 < Fc alpha e^-beta / vs = 86.9), so "l1 > 0" is the first condition to fail.
  EXPECT_LT(cf.l1, 0);
  EXPECT_FALSE(a.stable);
  EXPECT_EQ(a.conditions[a.failed_condition].name, "l1 > 0");
  EXPECT_GT(a.eigenvalues.front().real(), 0.0);
  EXPECT_THROW(analyze(p.with("vb", 0.0)), InputError);
}
