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

#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/liu.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// |Re lambda| <= crossing_tol * max(1, spectral radius): the pair is on the imaginary axis.
inline constexpr double crossing_tol = 1e-7;
/// |Re lambda| <= neutral_tol * max(1, spectral radius): the pair's real part is rounding noise
/// (the eigenvalues' backward error is ~1e-16 times the matrix norm; a crossing moves Re through
/// this band within one sample on any usable grid). Three such samples in a row: a neutral
/// interval (file comment).
inline constexpr double neutral_tol = 1e-12;

/// How a neutral interval ends (NeutralInterval).
enum class NeutralEnd {
  range_end,     ///< the end of the scanned range
  coalescence,   ///< two pairs on the axis meet and leave it as +-a +- i b (Krein collision)
  zero_frequency,  ///< the pair's frequency reaches zero (it becomes a real pair)
  leaves_axis    ///< the pair leaves the axis without meeting another
};
/// "range end", "coalescence of two eigenvalue pairs", "zero frequency", "leaves the axis".
const char* to_string(NeutralEnd e);

/// A stretch of the parameter over which eigenvalue pairs stay on the imaginary axis (file
/// comment). Pairs on the axis over the same stretch are one interval.
struct NeutralInterval {
  double from = 0, to = 0;     ///< the parameter at the ends
  NeutralEnd from_end = NeutralEnd::range_end, to_end = NeutralEnd::range_end;
  int pairs = 1;               ///< pairs on the axis over the interval
  /// Frequency of each pair at the two ends [rad/s] (at a coalescence the common frequency).
  std::vector<double> omega_from, omega_to;
};

struct HopfOptions {
  double rel_tol = 1e-12;  ///< relative tolerance of the refined parameter value
};

struct HopfPoint {
  std::size_t param = 0;      ///< index of the parameter in the model's set
  std::string param_name;     ///< its name
  double value = 0;           ///< the parameter at the Hopf point
  double omega = 0;           ///< frequency of the critical pair [rad/s]
  double transversality = 0;  ///< dDelta_(n-1)/dmu [units of Delta_(n-1) per unit of mu]
  /// d Re(lambda)/dmu of the critical pair [1/s per unit of mu], from the left and right
  /// eigenvectors and the AD derivative of the Jacobian (well-conditioned for any n). NaN if
  /// there is no crossing.
  double eigen_transversality = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::complex<double>> eigenvalues;
  LiuResult liu;
  bool crossing = false;      ///< a complex pair is on the imaginary axis here
  bool simple = false;        ///< crossing, and every other eigenvalue has Re < 0
  int unstable_others = 0;    ///< eigenvalues besides the pair with Re > 0
  bool liu_trusted = true;    ///< the polynomial's roots agree with the eigenvalues here
  bool liu_agrees = true;     ///< Liu's verdict == simple
  std::string detected_by;    ///< "liu", "eigenvalues" or "both"
  /// First Lyapunov coefficient at the point (lyapunov.hpp: Kuznetsov's formula, <q,q> = 1, raw
  /// state units), NaN when it could not be computed (lyapunov_status says why).
  double first_lyapunov = std::numeric_limits<double>::quiet_NaN();
  double lyapunov_scale = 0;  ///< size of the terms of the formula (degeneracy is judged against it)
  Criticality criticality = Criticality::degenerate;
  LyapunovStatus lyapunov_status = LyapunovStatus::not_finite;
};

struct HopfScan {
  std::vector<HopfPoint> points;    ///< crossings of a complex pair, increasing in value
  std::vector<HopfPoint> rejected;  ///< zeros of Delta_(n-1) that are no crossing (liu.reason)
  std::vector<NeutralInterval> neutral;  ///< stretches with pairs on the axis (file comment)
  std::size_t evaluations = 0;      ///< evaluations of Delta_(n-1)
  std::size_t eigen_evaluations = 0;  ///< eigenvalue decompositions of the scan and refinement
  bool eigen_scan = false;          ///< the eigenvalues were scanned too (n > 3)
  std::size_t failed_samples = 0;   ///< samples without an equilibrium or with non-finite values
  /// Liu's scan of Delta_(n-1) ran: always for n <= 3; for n > 3 only where the polynomial's
  /// roots match the eigenvalues at the ends and the middle of the range (else its zeros would
  /// be rounding noise, and the eigenvalue scan alone is used).
  bool liu_scan = true;
};

/// Hopf points of p's model on range. @throws InputError for a bad range (validate_range).
HopfScan hopf_points(const Parameters& base, const ParamRange& range, const HopfOptions& opt = {});

/// Delta_(n-1) at parameter `param` = value (other parameters from base).
double hopf_function(const Parameters& base, const std::string& param, double value);

/// Liu's criterion, the spectrum and l1 at one parameter value.
HopfPoint evaluate_hopf_candidate(const Parameters& base, const std::string& param, double value);

/// Finish a candidate from its eigenvalues (crossing, simple, omega). Shared by every model.
void classify_candidate(HopfPoint& h);

/// Match `next` to `prev` by nearest distance (greedy over all pairs, closest first): next
/// reordered so that next[i] continues prev[i].
std::vector<std::complex<double>> match_eigenvalues(const std::vector<std::complex<double>>& prev,
                                                    std::vector<std::complex<double>> next);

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

/// The eigenvalue scan of the file comment: brackets [mu_a, mu_b] of a complex pair whose real
/// part changes sign, refined; returns the parameter values of the crossings. Stretches where a
/// pair stays on the axis go to out.neutral instead (file comment).
template <class M>
std::vector<double> eigenvalue_crossings(const M& model, const double* base, std::size_t which,
                                         const ParamRange& range, int bits, HopfScan& out) {
  using C = std::complex<double>;
  auto spectrum = [&](double mu, bool& ok) {
    ++out.eigen_evaluations;
    const auto p = promote(model, base, which, mu);
    StateVec<double, M::dim> we(model.size());
    ok = equilibrium_of(model, p.data(), we.data());
    if (!ok) return std::vector<C>{};
    const StateMat<double, M::dim> jac = state_jacobian(model, p.data(), we.data());
    if (!jac.allFinite()) {
      ok = false;
      return std::vector<C>{};
    }
    auto ev = eigenvalues(jac);
    for (const auto& e : ev)
      if (!std::isfinite(e.real()) || !std::isfinite(e.imag())) ok = false;
    return ev;
  };
  auto radius = [](const std::vector<C>& ev) {
    double r = 1.0;
    for (const C& e : ev) r = std::max(r, std::abs(e));
    return r;
  };
  // The eigenvalue at mu nearest the chord's prediction from a (at mu_a) to b (at mu_b); the
  // whole spectrum into `all`.
  auto follow = [&](double mu, double mu_a, double mu_b, C a, C b, bool& ok, std::vector<C>& all) {
    all = spectrum(mu, ok);
    C best_e(std::numeric_limits<double>::quiet_NaN(), 0.0);
    if (!ok) return best_e;
    const C guess = a + ((mu - mu_a) / (mu_b - mu_a)) * (b - a);
    double best = INFINITY;
    for (const C& e : all)
      if (std::abs(e - guess) < best) {
        best = std::abs(e - guess);
        best_e = e;
      }
    return best_e;
  };
  auto on_axis = [](C e, double rho) { return e.imag() > 0 && std::abs(e.real()) <= neutral_tol * rho; };
  std::vector<double> roots;
  // A crossing in [xa, xb] (Re of opposite signs at the ends, a and b), refined by TOMS 748 on
  // the real part of the followed eigenvalue.
  auto refine_crossing = [&](double xa, double xb, C a, C b) {
    std::vector<C> all;
    auto g = [&](double mu) {
      bool ok = false;
      const C e = follow(mu, xa, xb, a, b, ok, all);
      return ok ? e.real() : std::numeric_limits<double>::quiet_NaN();
    };
    try {
      std::uintmax_t max_iter = 200;
      const auto [lo, hi] = boost::math::tools::toms748_solve(
          g, xa, xb, a.real(), b.real(), boost::math::tools::eps_tolerance<double>(bits), max_iter);
      roots.push_back(0.5 * (lo + hi));
    } catch (const std::exception&) {
      // A NaN inside the bracket (no equilibrium there): numerical trouble, not an error.
      ++out.failed_samples;
    }
  };
  struct EndOf {
    double value;
    NeutralEnd kind;
    double omega;
  };
  // One end of a neutral stretch between x_on (the pair e_on on the axis) and x_off (e_off off
  // it): bisection on "on the axis", then the end named from the spectrum just off the axis.
  auto locate_end = [&](double x_on, C e_on, double x_off, C e_off) -> EndOf {
    double lo = x_on, hi = x_off;
    C e_lo = e_on, e_hi = e_off;
    std::vector<C> all_hi;
    const double tol = std::ldexp(1.0, -bits);
    for (int it = 0; it < 200 && std::abs(hi - lo) > tol * std::max({std::abs(lo), std::abs(hi), 1e-300}); ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      bool ok = false;
      std::vector<C> all;
      const C e = follow(mid, lo, hi, e_lo, e_hi, ok, all);
      if (ok && on_axis(e, radius(all))) {
        lo = mid;
        e_lo = e;
      } else if (ok) {
        hi = mid;
        e_hi = e;
        all_hi = std::move(all);
      } else {
        break;
      }
    }
    if (all_hi.empty()) {
      bool ok = false;
      e_hi = follow(hi, lo, hi, e_lo, e_hi, ok, all_hi);
      if (!ok) return {lo, NeutralEnd::leaves_axis, e_lo.imag()};
    }
    const double rho = radius(all_hi);
    if (!(e_hi.imag() > 1e-6 * rho)) return {0.5 * (lo + hi), NeutralEnd::zero_frequency, 0.0};
    // A Krein collision: another pair within 1e-3 rho where the pair leaves the axis (on the axis
    // side the two frequencies approach as sqrt(mu_c - mu); the eigenvalues there are defective
    // and their real parts leave the noise band before mu_c, up to ~sqrt(eps) away).
    double nearest = INFINITY;
    for (const C& e : all_hi)
      if (e != e_hi && e.imag() > 0) nearest = std::min(nearest, std::abs(e - e_hi));
    if (!(nearest <= 1e-3 * rho)) return {0.5 * (lo + hi), NeutralEnd::leaves_axis, e_lo.imag()};
    // The squared gap of the two frequencies and their mean on the axis side are smooth, and the
    // gap has a simple zero at the collision (for x'' + (K + mu N) x = 0 with k = (1, 2) the gap
    // squared is 3 - 2 sqrt(2 + mu^2)): both extrapolated linearly from two points a distance d
    // apart (error ~ d^2 times their curvature).
    struct Gap {
      bool ok = false;
      double gap2 = 0, mean = 0;
    };
    auto gap_at = [&](double mu) {
      Gap g;
      std::vector<C> all;
      const C e = follow(mu, x_on, lo, e_on, e_lo, g.ok, all);
      if (!g.ok) return g;
      double best = INFINITY;
      C other;
      for (const C& f : all)
        if (f != e && f.imag() > 0 && std::abs(f - e) < best) {
          best = std::abs(f - e);
          other = f;
        }
      g.ok = std::isfinite(best);
      g.gap2 = (other.imag() - e.imag()) * (other.imag() - e.imag());
      g.mean = 0.5 * (other.imag() + e.imag());
      return g;
    };
    const double span = std::abs(lo - x_on);
    const double d = std::min(1e-6 * std::max(1.0, std::abs(lo)), 0.1 * span);
    const double dir = x_on < lo ? -1.0 : 1.0;  // towards the axis side
    const double m1 = lo + dir * d, m2 = lo + 2 * dir * d;
    const Gap g1 = gap_at(m1), g2 = gap_at(m2);
    if (!(d > 0 && g1.ok && g2.ok && g1.gap2 != g2.gap2))
      return {0.5 * (lo + hi), NeutralEnd::coalescence, e_hi.imag()};
    const double c = m1 - g1.gap2 * (m1 - m2) / (g1.gap2 - g2.gap2);
    if (!(std::abs(c - lo) <= 4 * d)) return {0.5 * (lo + hi), NeutralEnd::coalescence, e_hi.imag()};
    const double omega = g1.mean + (c - m1) * (g1.mean - g2.mean) / (m1 - m2);
    return {c, NeutralEnd::coalescence, omega};
  };

  // Per pair (an index of the matched spectrum): the last sample off the axis and the run of
  // samples on it since.
  struct Track {
    bool off = false;
    double off_x = 0;
    C off_e;
    bool real = false;  ///< the last sample before the run had this eigenvalue real (Im <= 0)
    double real_x = 0;
    C real_e;
    std::size_t run = 0, run_i0 = 0, run_i1 = 0;
    double run_x0 = 0, run_x1 = 0;
    C run_e0, run_e1;
  };
  struct Stretch {
    std::size_t i0, i1;
    NeutralInterval interval;
  };
  std::vector<Stretch> stretches;
  std::vector<Track> track;
  // A run of three or more samples on the axis is a neutral stretch; `x_off`, `e_off`: the sample
  // after it, or NaN when the run ends at the range's end (or at a failed sample).
  auto close_run = [&](Track& tr, double x_off, C e_off, NeutralEnd end_without_off) {
    NeutralInterval ni;
    if (tr.off) {
      const EndOf a = locate_end(tr.run_x0, tr.run_e0, tr.off_x, tr.off_e);
      ni.from = a.value;
      ni.from_end = a.kind;
      ni.omega_from = {a.omega};
    } else if (tr.real) {
      const EndOf a = locate_end(tr.run_x0, tr.run_e0, tr.real_x, tr.real_e);
      ni.from = a.value;
      ni.from_end = a.kind;
      ni.omega_from = {a.omega};
    } else {
      ni.from = tr.run_x0;
      ni.from_end = tr.run_i0 == 0 ? NeutralEnd::range_end : NeutralEnd::leaves_axis;
      ni.omega_from = {tr.run_e0.imag()};
    }
    if (std::isfinite(x_off)) {
      const EndOf b = locate_end(tr.run_x1, tr.run_e1, x_off, e_off);
      ni.to = b.value;
      ni.to_end = b.kind;
      ni.omega_to = {b.omega};
    } else {
      ni.to = tr.run_x1;
      ni.to_end = end_without_off;
      ni.omega_to = {tr.run_e1.imag()};
    }
    if (ni.from > ni.to) {
      std::swap(ni.from, ni.to);
      std::swap(ni.from_end, ni.to_end);
      std::swap(ni.omega_from, ni.omega_to);
    }
    stretches.push_back({tr.run_i0, tr.run_i1, ni});
  };
  auto visit = [&](Track& tr, std::size_t i, double x, C e, double rho, double x_prev) {
    if (on_axis(e, rho)) {
      if (tr.run == 0) {
        tr.run_i0 = i;
        tr.run_x0 = x;
        tr.run_e0 = e;
      }
      ++tr.run;
      tr.run_i1 = i;
      tr.run_x1 = x;
      tr.run_e1 = e;
      return;
    }
    if (!(e.imag() > 0)) {
      if (tr.run >= 3) close_run(tr, x, e, NeutralEnd::zero_frequency);
      tr = Track{};
      tr.real = true;
      tr.real_x = x;
      tr.real_e = e;
      return;
    }
    if (tr.run >= 3) {
      close_run(tr, x, e, NeutralEnd::leaves_axis);
    } else if (tr.off && std::signbit(tr.off_e.real()) != std::signbit(e.real()) &&
               (tr.run > 0 || tr.off_x == x_prev)) {
      // A crossing: through a sample or two on the axis, or between two samples.
      refine_crossing(tr.off_x, x, tr.off_e, e);
    }
    tr.run = 0;
    tr.off = true;
    tr.off_x = x;
    tr.off_e = e;
  };

  bool ok0 = false;
  double x0 = range.at(0);
  std::vector<C> e0 = spectrum(x0, ok0);
  if (ok0) {
    track.assign(e0.size(), Track{});
    const double rho = radius(e0);
    for (std::size_t k = 0; k < e0.size(); ++k) visit(track[k], 0, x0, e0[k], rho, x0);
  } else {
    ++out.failed_samples;
  }
  for (std::size_t i = 1; i < range.n; ++i) {
    const double x1 = range.at(i);
    bool ok1 = false;
    std::vector<C> e1 = spectrum(x1, ok1);
    if (ok1) {
      if (ok0) e1 = match_eigenvalues(e0, std::move(e1));
      if (!ok0 || track.size() != e1.size()) track.assign(e1.size(), Track{});
      const double rho = radius(e1);
      for (std::size_t k = 0; k < e1.size(); ++k) visit(track[k], i, x1, e1[k], rho, x0);
    } else {
      ++out.failed_samples;
      for (Track& tr : track)
        if (tr.run >= 3) close_run(tr, std::numeric_limits<double>::quiet_NaN(), C{}, NeutralEnd::leaves_axis);
      track.clear();
    }
    x0 = x1;
    e0 = std::move(e1);
    ok0 = ok1;
  }
  for (Track& tr : track)
    if (tr.run >= 3) close_run(tr, std::numeric_limits<double>::quiet_NaN(), C{}, NeutralEnd::range_end);

  // Pairs on the axis over the same samples are one interval; each pair is counted once (its
  // conjugate is not tracked: Im > 0 only).
  std::sort(stretches.begin(), stretches.end(), [](const Stretch& a, const Stretch& b) {
    return a.i0 != b.i0 ? a.i0 < b.i0 : a.i1 < b.i1;
  });
  for (std::size_t s = 0; s < stretches.size(); ++s) {
    if (s > 0 && stretches[s].i0 == stretches[s - 1].i0 && stretches[s].i1 == stretches[s - 1].i1) {
      NeutralInterval& last = out.neutral.back();
      ++last.pairs;
      last.omega_from.push_back(stretches[s].interval.omega_from.front());
      last.omega_to.push_back(stretches[s].interval.omega_to.front());
      continue;
    }
    out.neutral.push_back(stretches[s].interval);
  }
  return roots;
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
