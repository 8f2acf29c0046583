// The eigenvalue scan of the Hopf scan (hopf.hpp's file comment): every complex pair whose real
// part changes sign between samples brackets a crossing, refined by TOMS 748 on that pair's real
// part; stretches where a pair stays on the imaginary axis become neutral intervals, their ends
// located and named. Templated on the model, compiled with hopf.hpp's templates.
#pragma once

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "stickslip/bifurcation/hopf_types.hpp"
#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// Match `next` to `prev` by nearest distance (greedy over all pairs, closest first): next
/// reordered so that next[i] continues prev[i].
std::vector<std::complex<double>> match_eigenvalues(const std::vector<std::complex<double>>& prev,
                                                    std::vector<std::complex<double>> next);

namespace generic {

/// The eigenvalue scan of hopf.hpp's file comment: brackets [mu_a, mu_b] of a complex pair whose real
/// part changes sign, refined; returns the parameter values of the crossings. Stretches where a
/// pair stays on the axis go to out.neutral instead (hopf.hpp).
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

}  // namespace generic
}  // namespace stickslip
