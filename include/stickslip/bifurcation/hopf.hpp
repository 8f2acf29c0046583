// Every Hopf point of the equilibrium of a model in one parameter on an interval, by two methods.
//
// Liu's criterion (liu.hpp): Delta_(n-1)(mu), the Hurwitz determinant (for the belt oscillator
// Delta_2 = l1 l2 - l0, paper Eq. 13), is sampled on the range; every sign change (and every sample
// that is exactly zero) brackets a zero, refined by TOMS 748 (Boost.Math) to about 1e-12
// relative in mu; Liu's conditions are evaluated there, the transversality dDelta_(n-1)/dmu by
// automatic differentiation.
//
// Eigenvalues: Delta_(n-1) = (-1)^(n(n-1)/2) prod_{i<j} (lambda_i + lambda_j) (Orlando's formula)
// vanishes wherever a complex pair crosses the imaginary axis, and also at neutral saddles
// (lambda_i = -lambda_j real). At each zero the eigenvalues of the Jacobian decide which it is:
// a crossing has a pair +-i omega (|Re| <= crossing_tol times the spectral radius). For n > 3
// several pairs can cross close together (within one sample interval Delta_(n-1) then has two
// zeros and no sign change) and the polynomial's coefficients are ill-conditioned for n in the
// tens, so the eigenvalues are also scanned directly: at every sample, matched to the previous
// sample's by nearest distance, every complex pair whose real part changes sign brackets a
// crossing, refined by TOMS 748 on the real part of that pair. For n <= 3 there is at most one
// complex pair and the zeros of Delta_(n-1) already separate its crossings.
//
// Every crossing of a complex pair is a Hopf point in `points`, with `simple` saying whether the
// rest of the spectrum is stable there (Liu's "simple Hopf" case, where his criterion applies) and
// `liu_agrees` whether Liu's verdict (from the coefficients) says the same; `liu_trusted` is false
// where the polynomial's roots do not match the eigenvalues (then Liu's numbers are not to be
// believed). Zeros of Delta_(n-1) that are not crossings are `rejected`, with Liu's reason. At
// every Hopf point the first Lyapunov coefficient l1 (lyapunov.hpp) gives the criticality: l1 < 0
// supercritical (stable cycles are born), l1 > 0 subcritical.
//
// Neutral intervals: a pair that stays on the imaginary axis over a stretch of the parameter (an
// undamped, conservative system: Re lambda = 0 identically, seen as rounding noise of either sign)
// has no crossings there. Where a pair's real part is below the eigenvalues' noise floor,
// neutral_tol times the spectral radius, at three or more successive samples, the stretch is one
// NeutralInterval rather than a crossing per noisy sign change; each end is the range's end or is
// located (bisection on "the pair is on the axis") and named: the coalescence of two pairs on the
// axis (a Krein collision, where a conservative system starts to flutter: the pair splits into
// lambda = +-a +- i b; located by extrapolating the squared gap of the two frequencies, which is
// smooth and vanishes linearly there), the pair's frequency reaching zero, or the pair leaving
// the axis. Zeros of Delta_(n-1) inside a neutral interval are dropped: Delta_(n-1) vanishes
// identically there. For n <= 3 the eigenvalue scan runs as well when Delta_(n-1) is exactly zero
// at several successive samples.
#pragma once

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "stickslip/bifurcation/hopf_eigen_scan.hpp"
#include "stickslip/bifurcation/hopf_types.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/liu.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// Hopf points of p's model on range. @throws InputError for a bad range (validate_range).
HopfScan hopf_points(const Parameters& base, const ParamRange& range, const HopfOptions& opt = {});

/// Delta_(n-1) at parameter `param` = value (other parameters from base).
double hopf_function(const Parameters& base, const std::string& param, double value);

/// Liu's criterion, the spectrum and l1 at one parameter value.
HopfPoint evaluate_hopf_candidate(const Parameters& base, const std::string& param, double value);

/// Finish a candidate from its eigenvalues (crossing, simple, omega). Shared by every model.
void classify_candidate(HopfPoint& h);

namespace generic {

/// Delta_(n-1) of a monic polynomial (highest power first). Coefficients of magnitude within
/// [1e-100, 1e100] are used as they are. Outside, the products in Delta under- or overflow (m =
/// 1e300 would give Delta = 0 exactly at every sample, 1,999 false zeros), so Delta
/// is taken of the balanced polynomial q(mu) = p(s mu) / s^n, coefficients c_k s^-k with s =
/// max_k |c_k|^(1/k) (a bound of the roots' size): Delta_j(q) = s^-(j(j+1)/2) Delta_j(p), the
/// same sign and the same zeros. NaN for a non-finite coefficient (a failed sample).
template <class Derived>
double hopf_determinant(const Eigen::MatrixBase<Derived>& c) {
  const Eigen::Index n = c.size() - 1;
  bool balanced = true;
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double a = std::abs(c(k));
    if (!std::isfinite(a)) return std::numeric_limits<double>::quiet_NaN();
    if (a != 0 && (a < 1e-100 || a > 1e100)) balanced = false;
  }
  if (balanced) return hurwitz_determinants(c)(n - 2);
  double log_s = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 1; k <= n; ++k)
    if (c(k) != 0) log_s = std::max(log_s, std::log(std::abs(c(k))) / double(k));
  Eigen::Matrix<double, Derived::RowsAtCompileTime, 1> b = c;
  for (Eigen::Index k = 1; k <= n; ++k) b(k) = c(k) == 0 ? 0.0 : std::copysign(
      std::exp(std::log(std::abs(c(k))) - double(k) * log_s), c(k));
  return hurwitz_determinants(b)(n - 2);
}

template <class M>
[[gnu::flatten]] double hopf_function(const M& model, const double* p, std::size_t which, double mu) {
  return hopf_determinant(model_coefficients_at(model, p, which, mu));
}

template <class M>
HopfPoint evaluate_hopf_candidate(const M& model, const double* base, std::size_t which,
                                  double value) {
  HopfPoint h;
  h.param = which;
  h.param_name = model.info().parameters->info(which).name;
  h.value = value;
  h.liu = liu_criterion(
      [&](const auto& mu) { return model_coefficients_at(model, base, which, mu); }, value);
  h.transversality = h.liu.transversality;
  const auto p = promote(model, base, which, value);
  StateVec<double, M::dim> we(model.size());
  equilibrium_of(model, p.data(), we.data());
  const StateMat<double, M::dim> jac = state_jacobian(model, p.data(), we.data());
  h.eigenvalues = eigenvalues(jac);
  // Liu's coefficients are trusted where their roots are the eigenvalues.
  h.liu_trusted =
      polynomial_root_error(characteristic_polynomial(jac), h.eigenvalues) <= polynomial_tol;
  classify_candidate(h);
  if (h.crossing) {
    // d lambda / dmu = (v^T dJ/dmu u) / (v^T u) for the critical pair (right u, left v).
    using D1 = Dual<double, 1>;
    const auto pd = promote(model, base, which, seed<double, 1>(value, 0));
    StateVec<D1, M::dim> wd(model.size());
    equilibrium_of(model, pd.data(), wd.data());
    const StateMat<D1, M::dim> jd = state_jacobian(model, pd.data(), wd.data());
    Eigen::MatrixXd dj(jd.rows(), jd.cols());
    for (Eigen::Index i = 0; i < jd.rows(); ++i)
      for (Eigen::Index j = 0; j < jd.cols(); ++j) dj(i, j) = jd(i, j).der[0];
    h.eigen_transversality = eigenvalue_derivative(Eigen::MatrixXd(jac), dj, {0.0, h.omega}).real();
  }
  // Criticality: l1 by Kuznetsov's formula from the AD derivatives at the equilibrium.
  const auto l = generic::first_lyapunov(model, p.data(), we);
  h.lyapunov_status = l.status;
  if (l.status == LyapunovStatus::ok) {
    h.first_lyapunov = l.l1;
    h.lyapunov_scale = l.scale;
    h.criticality = l.criticality;
  }
  return h;
}

/// |Re| of the eigenvalue pair nearest the imaginary axis at a candidate (infinity if none).
inline double critical_real(const HopfPoint& h) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& l : h.eigenvalues)
    if (l.imag() != 0) best = std::min(best, std::abs(l.real()));
  return best;
}

/// The eigenvalue scan merged into Liu's points (file comment), sorted, split into points and
/// rejected.
template <class M>
HopfScan finish_scan(const M& model, const double* p, std::size_t which, const ParamRange& range,
                     int bits, HopfScan& out, std::vector<HopfPoint> found,
                     bool delta_vanishes = false) {
  if (model.size() > 3 || delta_vanishes) {
    out.eigen_scan = true;
    for (double r : eigenvalue_crossings(model, p, which, range, bits, out)) {
      // The same crossing found by Liu's scan: within the refinement tolerance of a zero.
      const double tol = 1e-9 * std::max(std::abs(r), 1.0);
      bool merged = false;
      for (HopfPoint& h : found)
        if (h.crossing && std::abs(h.value - r) <= tol) {
          // Keep the better of the two roots: Liu's Delta_(n-1) loses digits to cancellation when
          // the spectrum spans many decades (a property draw of belt_chain had Re = 5e-4 at
          // omega = 107 at Liu's root, 1e-9 away from the eigenvalue root in v_b = -5.6e-4).
          if (r != h.value) {
            HopfPoint e = generic::evaluate_hopf_candidate(model, p, which, r);
            if (e.crossing && critical_real(e) < critical_real(h)) {
              h = std::move(e);
            }
          }
          h.detected_by = "both";
          merged = true;
        }
      if (merged) continue;
      HopfPoint h = generic::evaluate_hopf_candidate(model, p, which, r);
      h.detected_by = "eigenvalues";
      found.push_back(std::move(h));
    }
  }
  // Delta_(n-1) vanishes identically over a neutral interval: its zeros there are noise.
  std::erase_if(found, [&out](const HopfPoint& h) {
    for (const NeutralInterval& ni : out.neutral)
      if (h.value >= ni.from && h.value <= ni.to) return true;
    return false;
  });
  std::sort(found.begin(), found.end(),
            [](const HopfPoint& a, const HopfPoint& b) { return a.value < b.value; });
  for (HopfPoint& h : found) (h.crossing ? out.points : out.rejected).push_back(std::move(h));
  return out;
}

template <class M>
HopfScan scan_eigenvalues_only(const M& model, const double* p, std::size_t which,
                               const ParamRange& range, int bits, HopfScan& out) {
  return finish_scan(model, p, which, range, bits, out, {});
}

template <class M>
HopfScan hopf_points(const M& model, const Parameters& base, const ParamRange& range,
                     const HopfOptions& opt) {
  const std::size_t which = validate_range(range, base, "hopf range", /*needs_equilibrium=*/true);
  HopfScan out;
  const double* p = base.data();
  auto f = [&](double mu) {
    ++out.evaluations;
    return generic::hopf_function(model, p, which, mu);
  };
  const int bits = std::clamp(static_cast<int>(-std::log2(opt.rel_tol)), 8, 52);
  if (model.size() > 3)
    for (double mu : {range.from, range.at(range.n / 2), range.to}) {
      const auto pm = promote(model, p, which, mu);
      StateVec<double, M::dim> we(model.size());
      if (!equilibrium_of(model, pm.data(), we.data())) continue;
      const StateMat<double, M::dim> jac = state_jacobian(model, pm.data(), we.data());
      if (!(polynomial_root_error(characteristic_polynomial(jac), eigenvalues(jac)) <= polynomial_tol))
        out.liu_scan = false;
    }
  std::vector<double> roots;
  if (!out.liu_scan) return scan_eigenvalues_only(model, p, which, range, bits, out);
  // An exact zero of Delta is a root when it is isolated; a run of exact zeros is Delta below the
  // smallest double (the pair's damping squared, ~1e-600 at m = 1e300), not resolved: failed
  // samples.
  double x0 = range.at(0), f0 = f(x0);
  std::size_t zero_run = f0 == 0 ? 1 : 0;
  bool delta_vanishes = false;  // a run of exact zeros: the eigenvalue scan decides (file comment)
  const auto end_zero_run = [&](double last) {
    if (zero_run == 1) {
      roots.push_back(last);
    } else {
      out.failed_samples += zero_run;
      delta_vanishes = true;
    }
    zero_run = 0;
  };
  double last_zero = x0;
  for (std::size_t i = 1; i < range.n; ++i) {
    const double x1 = range.at(i), f1 = f(x1);
    if (f1 == 0) {
      ++zero_run;
      last_zero = x1;
    } else {
      if (zero_run > 0) end_zero_run(last_zero);
      if (f0 != 0 && std::signbit(f0) != std::signbit(f1) && std::isfinite(f0) &&
          std::isfinite(f1)) {
        std::uintmax_t max_iter = 200;
        try {
          const auto [a, b] = boost::math::tools::toms748_solve(
              f, x0, x1, f0, f1, boost::math::tools::eps_tolerance<double>(bits), max_iter);
          roots.push_back(0.5 * (a + b));
        } catch (const std::exception&) {
          ++out.failed_samples;
        }
      } else if (!std::isfinite(f1)) {
        ++out.failed_samples;
      }
    }
    x0 = x1;
    f0 = f1;
  }
  if (zero_run > 0) end_zero_run(last_zero);
  std::vector<HopfPoint> found;
  for (double r : roots) {
    HopfPoint h = generic::evaluate_hopf_candidate(model, p, which, r);
    h.detected_by = "liu";
    found.push_back(std::move(h));
  }
  return finish_scan(model, p, which, range, bits, out, std::move(found), delta_vanishes);
}

// Compiled once per state size, on the erased field (src/bifurcation/hopf_2.cpp, _3, _dyn).
#define STICKSLIP_HOPF_EXTERN(N)                                                                 \
  extern template double hopf_function<Field<N>>(const Field<N>&, const double*, std::size_t,     \
                                                 double);                                         \
  extern template HopfPoint evaluate_hopf_candidate<Field<N>>(const Field<N>&, const double*,     \
                                                              std::size_t, double);               \
  extern template HopfScan hopf_points<Field<N>>(const Field<N>&, const Parameters&,              \
                                                 const ParamRange&, const HopfOptions&);
STICKSLIP_HOPF_EXTERN(2)
STICKSLIP_HOPF_EXTERN(3)
STICKSLIP_HOPF_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_HOPF_EXTERN

}  // namespace generic
}  // namespace stickslip
