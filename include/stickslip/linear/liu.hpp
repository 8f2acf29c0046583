// Liu's criterion for a simple Hopf bifurcation from the coefficients of the characteristic
// polynomial, without eigenvalues (W. M. Liu, "Criterion of Hopf bifurcations without using
// eigenvalues", J. Math. Anal. Appl. 182 (1994) 250-256; paper Eq. 14; docs/model.md).
//
// For a_0 lambda^n + a_1 lambda^(n-1) + ... + a_n with coefficients depending on mu, a simple Hopf
// bifurcation occurs at mu0 iff
//   (C) all coefficients a_1 .. a_n > 0 (the paper's l_j > 0),
//   (D) Delta_1 .. Delta_(n-2) > 0,
//   (Z) Delta_(n-1)(mu0) = 0,
//   (T) d Delta_(n-1) / d mu (mu0) != 0 (transversality).
// (Z) is judged by the Newton distance to the zero: |Delta_(n-1) / Delta_(n-1)'| <= zero_tol * max(|mu0|, 1).
// The derivative in (T) is computed by automatic differentiation through the coefficient function.
#pragma once

#include <cmath>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/linear/polynomial.hpp"

namespace stickslip {

/// Outcome of Liu's criterion at one mu0: whether (C), (D), (Z) and (T) hold, and their values.
struct LiuResult {
  bool hopf = false;                  ///< every condition holds
  std::vector<Condition> conditions;  ///< each with its value
  double delta_n1 = 0;                ///< Delta_(n-1)(mu0)
  double transversality = 0;          ///< d Delta_(n-1) / d mu at mu0
  std::string reason;                 ///< empty if hopf, else the conditions that fail
};

/// Liu's side conditions (C) and (D) on the coefficients c of a polynomial (highest power first,
/// a_0 = 1): every a_1 .. a_n > 0 and Delta_1 .. Delta_(n-2) > 0. Where they hold, a zero of
/// Delta_(n-1) is a Hopf point (the chart's hopf branches); where they fail, a neutral saddle.
template <class V>
bool liu_side_conditions(const V& c) {
  const Eigen::Index n = c.size() - 1;
  for (Eigen::Index j = 1; j <= n; ++j)
    if (!(c(j) > 0)) return false;
  const auto d = hurwitz_determinants(c);
  for (Eigen::Index k = 1; k <= n - 2; ++k)
    if (!(d(k - 1) > 0)) return false;
  return true;
}

/// Evaluate Liu's conditions at mu0. `coeffs(mu)` must accept double and Dual<double, 1> and return
/// an Eigen vector of the polynomial's coefficients, highest power first (a_0 = 1).
template <class CoeffFn>
LiuResult liu_criterion(CoeffFn&& coeffs, double mu0, double zero_tol = 1e-8) {
  using D1 = Dual<double, 1>;
  const auto cd = coeffs(seed<double, 1>(mu0, 0));
  const auto hd = hurwitz_determinants(cd);
  const Eigen::Index n = cd.size() - 1;
  LiuResult r;
  if (n < 2) {
    r.reason = "Liu's criterion needs a polynomial of degree >= 2";
    return r;
  }
  const D1 dn1 = hd(n - 2);
  r.delta_n1 = dn1.val;
  r.transversality = dn1.der[0];
  for (Eigen::Index j = 0; j < n; ++j) {
    const double v = cd(n - j).val;
    r.conditions.push_back({fmt::format("l{} > 0", j), v, v > 0});
  }
  for (Eigen::Index k = 1; k <= n - 2; ++k) {
    const double v = hd(k - 1).val;
    r.conditions.push_back({fmt::format("Delta_{} > 0", k), v, v > 0});
  }
  const double newton = (r.transversality != 0) ? std::abs(r.delta_n1 / r.transversality)
                                                 : std::abs(r.delta_n1) > 0 ? INFINITY : 0.0;
  r.conditions.push_back({fmt::format("Delta_{} = 0", n - 1), r.delta_n1,
                          newton <= zero_tol * std::max(std::abs(mu0), 1.0)});
  r.conditions.push_back({fmt::format("dDelta_{}/dmu != 0", n - 1), r.transversality,
                          std::isfinite(r.transversality) && r.transversality != 0});
  r.hopf = true;
  for (const auto& c : r.conditions) {
    if (!c.holds) {
      r.hopf = false;
      r.reason += (r.reason.empty() ? "fails: " : ", ") + c.name + " (value " +
                  fmt::format("{:.6g}", c.value) + ")";
    }
  }
  return r;
}

}  // namespace stickslip
