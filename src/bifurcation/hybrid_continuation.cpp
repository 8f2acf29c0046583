// The branch of hybrid periodic orbits on the engine's PALC march (palc.hpp): the problem
// (corrector, sequence changes, events, mesh adaptation) and continue_hybrid
// (include/stickslip/bifurcation/hybrid_cycles.hpp has the method; hybrid_system.hpp the system).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>

#include "hybrid_system.hpp"
#include "stickslip/bifurcation/hybrid_cycles.hpp"
#include "stickslip/bifurcation/palc.hpp"

namespace stickslip {

using namespace hybrid_detail;

namespace {

/// The hybrid branch as a problem of the engine's PALC march (palc.hpp).
class HybridPalc {
 public:
  using End = CycleStatus;
  HybridPalc(HybridSystem& sys, const HybridSetup& su, const CycleOptions& opt, HybridBranch& out, int ncol)
      : sys_(sys), su_(su), opt_(opt), out_(out), ncol_(ncol) {}

  bool correct(const Vec& x, const Vec& t, double h, bool, Vec& y, Vec& ty, int& its) {
    const Vec extra = (t.array() * sys_.weights().array()).matrix();
    Vec tn;
    if (!sys_.newton(y, extra, x, h, its, &tn)) return false;
    if (sys_.weighted(tn, t) < 0) tn = -tn;
    ty = tn;
    return true;
  }
  bool retry(Vec&, Vec&, int&) { return false; }
  double norm(const Vec& t) const { return std::sqrt(sys_.weighted(t, t)); }
  double cosine(const Vec& a, const Vec& b) const { return sys_.weighted(a, b) / (norm(a) * norm(b)); }
  CyclePoint point(const Vec& y, const Vec& ty, double h, int its) {
    CyclePoint p = measure(sys_, su_, sys_.unpack(y, ncol_));
    p.param_rate = ty(sys_.imu());
    p.ds = h;
    p.newton_iterations = its;
    return p;
  }
  // The fold test, then the product of (m - 1) over the multipliers that are neither trivial nor
  // exactly 0: its sign changes where one passes +1, at a fold (the first test's) or where
  // another branch crosses this one and the march goes straight on (a branch point: the
  // symmetric two-stop responses of Den Hartog's oscillator where the asymmetric ones cross
  // them). Not evaluated where the product is rounding: a multiplier above 1e6, or an autonomous
  // cycle's trivial multiplier farther than trivial_tol from 1 (the canard next to grazing).
  std::array<double, 2> tests(const CyclePoint& p) const { return {p.param_rate, branch_test(p)}; }
  std::array<double, 2> noise() const { return {opt_.fold_noise, 0}; }
  double branch_test(const CyclePoint& p) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (p.multipliers.empty() || (p.trivial >= 0 && !(p.trivial_error <= opt_.trivial_tol))) return nan;
    std::complex<double> product = 1.0;
    for (std::size_t i = 0; i < p.multipliers.size(); ++i) {
      if (int(i) == p.trivial || p.multipliers[i] == 0.0) continue;
      if (std::abs(p.multipliers[i]) > 1e6) return nan;
      product *= p.multipliers[i] - 1.0;
    }
    return product.real();
  }
  bool detect() const { return opt_.detect; }
  LocatorParams locator(double h) const { return step_locator(opt_.refine_max_iter, opt_.refine_tol, h); }
  bool watch_before_finalise(const Vec&) const { return false; }
  void finalise(Vec&, Vec&, Vec&, Vec&) {}
  CyclePoint measured(const Vec& y, const Vec& ty, double h, int its) { return point(y, ty, h, its); }

  // The parameter's end and the sequence checks between the current point x and the new y.
  std::optional<End> boundary(const Vec& x, const Vec& y, const Vec& ty, double h, bool) {
    (void)ty;
    const double ms = opt_.param_scale > 0 ? opt_.param_scale : 1.0;
    const double mu0 = x(sys_.imu()) * ms, mu1 = y(sys_.imu()) * ms;
    const HybridOrbit oy = sys_.unpack(y, ncol_);
    const SequenceCheck cy = check_sequence(su_, oy);
    if (cy.value < 0) return sequence_change(x, y, cy, h);
    auto crossed = [&](double v) { return std::isfinite(v) && (mu0 - v) * (mu1 - v) < 0; };
    std::optional<std::pair<double, End>> end;
    if (crossed(opt_.param_end)) end = {{opt_.param_end, CycleStatus::reached_end}};
    for (double b : {opt_.param_min, opt_.param_max})
      if (crossed(b) && (!end || std::abs(b - mu0) < std::abs(end->first - mu0))) end = {{b, CycleStatus::parameter_bound}};
    if (!end) return std::nullopt;
    // The last point exactly at the end: the hybrid system at fixed mu from the chord's point.
    const double f = (end->first - mu0) / (mu1 - mu0);
    HybridOrbit guess = sys_.unpack(x + f * (y - x), ncol_);
    const HybridSolve s = solve_hybrid_at(su_, guess, end->first, opt_, 0);
    if (s.converged) {
      record(s.point, sys_.pack(s.orbit));
      out_.last_orbit = s.orbit;
    }
    out_.branch.status = end->second;
    out_.branch.message = end->second == CycleStatus::reached_end ? "" : "the parameter's valid set ends there";
    return end->second;
  }
  void record(const CyclePoint& p, const Vec& y) {
    out_.branch.points.push_back(p);
    if (opt_.on_point) opt_.on_point(p);
    if (opt_.keep_orbits) out_.branch.orbits.push_back(sys_.unpack(y, ncol_).joined());
    out_.last_orbit = sys_.unpack(y, ncol_);
  }
  const CyclePoint& recorded(std::size_t q) const { return out_.branch.points[q]; }
  std::optional<End> accepted(Vec& x, Vec& t, const CyclePoint& p) {
    if (p.period > opt_.period_max) return finish(CycleStatus::period_limit, "period above period_max");
    if (opt_.adapt_every > 0 && ++since_adapt_ >= opt_.adapt_every) {
      since_adapt_ = 0;
      sys_.adapt(x, {&t});
      t /= norm(t);
    }
    tangent_ = t;
    return std::nullopt;
  }
  // A fold located past a change of the sequence (on the same step) is a point of the algebraic
  // system continued beyond its physical range (a negative duration, a slip against its sign):
  // no orbit, so no special point; the change ends the branch there (boundary()).
  // A fold where a segment's duration is 0 (within the instant of 1e-6 of the period) is the
  // change itself: a duration that vanishes like the square root of the parameter's distance (a
  // stick phase born at a graze where the static level equals the kinetic one) continues
  // algebraically through 0 to negative values, so the algebraic system turns there (Den
  // Hartog's oscillator at eta = 0.2: the 'fold' 4e-12 from the grazing-sliding point).
  void event(std::size_t e, CyclePoint best, const Vec& best_y, std::size_t segment, bool refined) {
    if (best_y.size() > 0 ? check_sequence(su_, sys_.unpack(best_y, ncol_)).value < 0
                          : std::any_of(best.segments.begin(), best.segments.end(),
                                        [](const CycleSegment& g) { return g.duration < 0; }))
      return;
    if (e == 0 && std::any_of(best.segments.begin(), best.segments.end(), [&](const CycleSegment& g) {
          return g.duration < 1e-6 * best.period;
        }))
      return;
    if (e == 1) {
      // A fold on the same step is that multiplier through +1.
      const auto& sp = out_.branch.special;
      if (!sp.empty() && sp.back().type == CycleEvent::fold && sp.back().after == segment) return;
      out_.branch.special.push_back({CycleEvent::branch_point, std::move(best), segment, refined});
      return;
    }
    out_.branch.special.push_back({CycleEvent::fold, std::move(best), segment, refined});
  }
  End collapsed(const Vec& x, bool have_point) {
    if (!have_point) return finish(CycleStatus::start_failed, "no first hybrid cycle converged");
    return finish(CycleStatus::step_too_small,
                  "continuation step below ds_min at param " + format_double(x(sys_.imu()) * opt_.param_scale));
  }
  End out_of_steps(const Vec&) { return finish(CycleStatus::max_steps, "max_steps reached"); }

 private:
  End finish(CycleStatus s, std::string msg) {
    out_.branch.status = s;
    out_.branch.message = std::move(msg);
    return s;
  }

  // Where the sequence first fails on the step from x (holds) to y. A secant on the position c
  // along the chord of the measure that fails at y, each trial corrected on the arclength
  // hyperplane; then, where another measure is already negative at the located point (it failed
  // first: on the two-block chain a duration and a velocity inside another segment both fail on
  // one step, and at the velocity's zero the duration is -5e-4 s, no orbit), again on that one,
  // between x and there. Not a secant on the smallest of all measures: that minimum can sit at
  // 3e-7 for most of the step (a slip's tangential start next to a vanishing stick phase on the
  // paper's canard) and the secant crawls.
  // The check's measure q as the one the change is about (its worst, what and kind).
  static void focus(SequenceCheck& c, std::size_t q) {
    c.worst = q;
    c.what = c.whats[q];
    c.kind = c.kinds[q];
  }
  struct Located {
    bool have = false;
    double c = 0, value = std::numeric_limits<double>::infinity();
    HybridOrbit orbit;
    CyclePoint point;
    SequenceCheck check;
    bool switched = false;  // located on another measure than the one that failed at the step's end
  };
  Located locate(const Vec& x, const Vec& y, std::size_t q, double a, double b, double fa, double fb,
                 const SequenceCheck& cx) {
    Located best;
    auto value_of = [&](const SequenceCheck& c) {
      return q < c.values.size() ? c.values[q] : std::numeric_limits<double>::quiet_NaN();
    };
    // Where the hybrid system turns singular at the change (a stick segment of duration 0 at a
    // tangency with v_r = 0), the trials next to it may not converge: the point before the step
    // is the change when its test is already at 1e-6.
    if (a == 0 && std::abs(fa) < 1e-6) {
      best.have = true;
      best.orbit = sys_.unpack(x, ncol_);
      best.point = measure(sys_, su_, best.orbit);
      best.check = cx;
      best.value = std::abs(fa);
    }
    const double chord = norm(y - x);
    const Vec extra = ((y - x).array() * sys_.weights().array()).matrix() / chord;
    int side = 0;
    Vec za = x;
    for (int it = 0; it < 60 && fa > 0 && fb < 0; ++it) {
      double c = b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      // The trial: the point at arclength c L along the chord from x, corrected under that
      // arclength condition (a fixed-parameter solve would be singular where the branch is
      // vertical in mu, as on the canard next to the paper's grazing point).
      Vec z;
      int its = 0;
      bool ok = false;
      for (int shrink = 0; shrink < 8 && !ok; ++shrink) {
        z = x + c * (y - x);
        ok = sys_.newton(z, extra, x, c * chord, its, nullptr);
        if (!ok) {
          z = za;
          ok = sys_.newton(z, extra, x, c * chord, its, nullptr);
        }
        if (!ok) c = a + 0.5 * (c - a);
      }
      if (!ok) break;
      const HybridOrbit oz = sys_.unpack(z, ncol_);
      const SequenceCheck cc = check_sequence(su_, oz);
      const double fc = value_of(cc);
      if (!std::isfinite(fc)) break;
      if (std::abs(fc) < best.value) {
        best.have = true;
        best.value = std::abs(fc);
        best.c = c;
        best.orbit = oz;
        best.point = measure(sys_, su_, oz);
        best.point.newton_iterations = its;
        best.check = cc;
      }
      // Converged in the test, or in the position along the step (not in mu alone: on a canard the
      // parameter hardly moves while the orbit, and the test, change by O(1)).
      if (std::abs(fc) < 1e-12 || std::abs(b - a) < 1e-12) break;
      // Illinois: halve the kept end's value when the same end is replaced twice running.
      if (fc > 0) {
        a = c;
        fa = fc;
        za = z;
        if (side == 1) fb *= 0.5;
        side = 1;
      } else {
        b = c;
        fb = fc;
        if (side == -1) fa *= 0.5;
        side = -1;
      }
    }
    if (best.have) focus(best.check, q);
    return best;
  }

  // The change on the step from x to y: located on the measure that fails at y, then again on
  // any measure already negative at the located point (it failed first).
  Located locate_change(const Vec& x, const Vec& y, const SequenceCheck& cy) {
    const SequenceCheck cx = check_sequence(su_, sys_.unpack(x, ncol_));
    std::size_t q = cy.worst;
    double b = 1, fb = cy.value;
    Located best;
    for (int round = 0; round < 4; ++round) {
      const double fa = q < cx.values.size() ? cx.values[q] : std::numeric_limits<double>::quiet_NaN();
      Located l = locate(x, y, q, 0.0, b, fa, fb, cx);
      if (!l.have) break;
      best = std::move(l);
      // Another measure negative there, by more than the located one's own residual: it failed
      // first.
      std::size_t r = q;
      for (std::size_t k = 0; k < best.check.values.size(); ++k)
        if (best.check.values[k] < -std::max(1e-10, 10 * best.value) &&
            (r == q || best.check.values[k] < best.check.values[r]))
          r = k;
      if (r == q || best.c <= 0) break;
      q = r;
      best.switched = true;
      b = best.c;
      fb = best.check.values[r];
    }
    return best;
  }

  // Where segment k's duration vanishes, from x (the sequence holds there): the hybrid system
  // solved at fixed durations of segment k with the parameter free (natural continuation in the
  // duration, halving from x's down to d0 = 1e-3 of the period, then d0 / 2, d0 / 4, d0 / 8),
  // every unknown extrapolated to duration 0 by the cubic through those four (Neville). Not a
  // solve at duration 0: there the system is singular where the duration vanishes like the
  // square root of the parameter's distance (a slip excursion inside a stick phase with the
  // static level equal to the kinetic one), since a segment of length 0 whose end condition its
  // start already meets (v_r = 0 at both ends) solves the system at every parameter, a second
  // family through the change. The branch is smooth in the duration on either kind, so the
  // cubic's error is of order d0^4 (1e-12 in F on Den Hartog's oscillator). Empty: a solve failed.
  std::optional<Located> vanish(const Vec& x, int k) {
    const int i = sys_.itheta(k);
    if (!(x(i) > 0)) return std::nullopt;
    const HybridOrbit ox = sys_.unpack(x, ncol_);
    // d0 in the unknown's units (the durations are scaled by the system's time scale).
    const double d0 = 1e-3 * ox.period() * x(i) / ox.segments[std::size_t(k)].duration;
    Vec z = x, extra = Vec::Zero(x.size());
    extra(i) = 1.0;
    const Vec origin = Vec::Zero(x.size());
    int its = 0;
    auto solve_at = [&](double d) { return sys_.newton(z, extra, origin, d, its, nullptr); };
    for (double d = 0.5 * x(i); d > d0; d *= 0.5)
      if (!solve_at(d)) return std::nullopt;
    constexpr int n = 4;
    std::array<double, n> ds{};
    std::array<Vec, n> zs;
    for (int j = 0; j < n; ++j) {
      ds[std::size_t(j)] = d0 / double(1 << j);
      if (!solve_at(ds[std::size_t(j)])) return std::nullopt;
      zs[std::size_t(j)] = z;
    }
    // Neville's scheme at 0 on the nodes ds.
    for (int m = 1; m < n; ++m)
      for (int j = 0; j + m < n; ++j)
        zs[std::size_t(j)] = (ds[std::size_t(j + m)] * zs[std::size_t(j)] - ds[std::size_t(j)] * zs[std::size_t(j + 1)]) /
                             (ds[std::size_t(j + m)] - ds[std::size_t(j)]);
    Located l;
    Vec at = zs[0];
    at(i) = 0.0;
    l.have = true;
    l.orbit = sys_.unpack(at, ncol_);
    l.point = measure(sys_, su_, l.orbit);
    l.check = check_sequence(su_, l.orbit);
    std::size_t q = 0;
    while (q < l.check.duration_of.size() && l.check.duration_of[q] != k) ++q;
    if (q == l.check.duration_of.size()) return std::nullopt;
    l.value = std::abs(l.check.values[q]);
    focus(l.check, q);
    return l;
  }

  End sequence_change(const Vec& x, const Vec& y, const SequenceCheck& cy, double h) {
    const double ms = opt_.param_scale > 0 ? opt_.param_scale : 1.0;
    Located best = locate_change(x, y, cy);
    // Not located (the trials do not converge, or jump between solutions), or located on another
    // measure than the one that failed at y: the step went too far past the change for the chord
    // to follow the branch. Where a segment's duration vanishes like the square root of the
    // parameter's distance (a slip excursion inside a stick phase with the static level equal to
    // the kinetic one: Den Hartog's oscillator at eta = 0.2 along F; the stick duration at a
    // grazing with a continuous kinetic curve), the branch curves sharply into it, and a long
    // step lands on another solution of the algebraic system (there a stick phase's duration
    // failed, and the chord's trials crossed the slip's zero 1.4e-5 away from the point). Then
    // shorter steps from x along its tangent: each one where the sequence still holds is a point
    // of the branch (recorded; the march's events are not watched on them), the first that
    // fails is located from the last that held.
    Vec xc = x, tc = tangent_;
    double step = 0.25 * h;
    bool done = best.have && best.value <= 1e-6 && !best.switched;
    for (int tries = 0; !done && tc.size() == xc.size() && tries < 24 && step > opt_.continuation.min_step;
         ++tries) {
      Vec yc = xc + step * tc, tyc;
      int its = 0;
      if (!correct(xc, tc, step, false, yc, tyc, its)) {
        step *= 0.5;
        continue;
      }
      tyc /= norm(tyc);
      const SequenceCheck cc = check_sequence(su_, sys_.unpack(yc, ncol_));
      if (cc.value >= 0) {
        record(point(yc, tyc, step, its), yc);
        xc = yc;
        tc = tyc;
        continue;
      }
      // A duration that fails: where it vanishes, from xc, if that is within this step (a
      // duration failing at a point off the branch vanishes elsewhere along it, if at all).
      const int k = cc.duration_of[cc.worst];
      if (k >= 0) {
        if (auto v = vanish(xc, k); v && norm(sys_.pack(v->orbit) - xc) <= 1.5 * step) {
          best = std::move(*v);
          done = true;
          break;
        }
      }
      Located l = locate_change(xc, yc, cc);
      done = l.have && l.value <= 1e-6;
      if (l.have && (done || !best.have || l.value < best.value)) best = std::move(l);
      step *= 0.5;
    }
    const double mu1 = y(sys_.imu()) * ms;
    if (best.have) {
      best.point.param_rate = 0;
      out_.branch.points.push_back(best.point);
      if (opt_.on_point) opt_.on_point(best.point);
      if (opt_.keep_orbits) out_.branch.orbits.push_back(best.orbit.joined());
      out_.last_orbit = best.orbit;
      out_.branch.special.push_back({best.check.kind, best.point, out_.branch.points.size() - 1, true});
      out_.change = best.check;
    }
    return finish(CycleStatus::sequence_change,
                  fmt::format("the segment sequence changes near param {} ({} reaches 0)",
                              format_double(best.have ? best.orbit.param : mu1),
                              best.have ? best.check.what : cy.what));
  }

  HybridSystem& sys_;
  const HybridSetup& su_;
  const CycleOptions& opt_;
  HybridBranch& out_;
  int ncol_;
  int since_adapt_ = 0;
  Vec tangent_;  // the unit tangent at the current point (the march's)
 public:
  void start_tangent(const Vec& t) { tangent_ = t / norm(t); }
};

}  // namespace

HybridBranch continue_hybrid(const HybridSetup& su, const HybridOrbit& start, const CycleOptions& opt,
                             double direction) {
  const auto t0 = std::chrono::steady_clock::now();
  HybridBranch out;
  const HybridSolve first = solve_hybrid_at(su, start, start.param, opt);
  if (!first.converged) {
    out.branch.status = CycleStatus::start_failed;
    out.branch.message = "the hybrid cycle did not converge at its parameter (" + first.message + ")";
    return out;
  }
  out.branch.points.push_back(first.point);
  if (opt.on_point) opt.on_point(first.point);
  if (opt.keep_orbits) out.branch.orbits.push_back(first.orbit.joined());
  out.last_orbit = first.orbit;
  HybridSystem sys(su, first.orbit, opt);
  Vec x = sys.pack(first.orbit);
  // The first tangent: the solve's tangent with the parameter's row, oriented towards param_end.
  Vec extra = Vec::Zero(sys.nv());
  extra(sys.imu()) = 1.0;
  Vec t;
  int its = 0;
  Vec xc = x;
  if (!sys.newton(xc, extra, xc, 0.0, its, &t)) {
    out.branch.status = CycleStatus::start_failed;
    out.branch.message = "no tangent at the first hybrid cycle";
    return out;
  }
  if (direction == 0) direction = !std::isnan(opt.param_end) && opt.param_end < start.param ? -1.0 : 1.0;
  if (t(sys.imu()) * direction < 0) t = -t;
  HybridPalc problem(sys, su, opt, out, start.ncol);
  problem.start_tangent(t);
  // The start is recorded: the march's first recorded point is the first step's.
  ContinuationStats stats;
  palc_continuation(problem, x, t, opt.continuation, stats);
  out.branch.steps = int(stats.steps);
  out.branch.rejected = int(stats.rejected);
  out.branch.newton_iterations = int(stats.newton_iterations);
  out.branch.last = out.last_orbit.joined();
  out.branch.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace stickslip
