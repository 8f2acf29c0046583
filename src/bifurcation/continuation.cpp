#include "stickslip/bifurcation/continuation.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>

namespace stickslip {

const char* to_string(CurveEnd e) {
  switch (e) {
    case CurveEnd::edge: return "edge";
    case CurveEnd::closed: return "closed";
    case CurveEnd::max_points: return "max_points";
    case CurveEnd::step_collapse: return "step size collapse";
    case CurveEnd::bad_seed: return "bad seed";
    case CurveEnd::split: return "split at a change of Liu's side conditions";
  }
  return "unknown";
}

std::string to_string(const CurveEnds& e) {
  if (e.backward == e.forward) return to_string(e.forward);
  return std::string(to_string(e.backward)) + "/" + to_string(e.forward);
}

namespace {

using U = WindowPoint;
using Eval = PlaneCurveProblem::Eval;

Eval evaluate(const PlaneCurveProblem& p, const U& u, ContinuationStats& stats) {
  ++stats.evaluations;
  return p.eval(u);
}

// F = 0 on the window edge through u, coordinate `fixed` held: Newton in the free coordinate,
// clamped to the window.
void onto_edge(const PlaneCurveProblem& p, U& u, int fixed, const NewtonParams& newton,
               ContinuationStats& stats) {
  const int free = 1 - fixed;
  for (int it = 0; it < newton.max_iterations; ++it) {
    ++stats.newton_iterations;
    const Eval e = evaluate(p, u, stats);
    if (e.g[std::size_t(free)] == 0 || !std::isfinite(e.f)) return;
    const double s = e.f / e.g[std::size_t(free)];
    u[std::size_t(free)] = std::clamp(u[std::size_t(free)] - s, 0.0, 1.0);
    if (std::abs(s) < newton.tolerance) return;
  }
}

// One direction of the march (dir = +1: along perp(grad F) = (-g_y, g_x); -1: the other way).
// pts starts with u0; returns why it stopped.
CurveEnd march(const PlaneCurveProblem& p, const U& u0, const Eval& e0, double dir,
               const ContinuationParams& cp, std::vector<U>& pts, ContinuationStats& stats) {
  pts.push_back(u0);
  U u = u0;
  const double g0 = std::hypot(e0.g[0], e0.g[1]);
  U t{-dir * e0.g[1] / g0, dir * e0.g[0] / g0};
  double h = cp.max_step * cp.first_step, farthest = 0;
  while (true) {
    if (pts.size() >= cp.max_points) return CurveEnd::max_points;
    U uc{u[0] + h * t[0], u[1] + h * t[1]};
    const U n{t[1], -t[0]};  // the corrector moves across the predicted direction
    Eval ec;
    bool ok = correct_along(p, uc, n, cp.newton, stats, ec);
    U tn{0, 0};
    if (ok) {
      const double g = std::hypot(ec.g[0], ec.g[1]);
      tn = {-ec.g[1] / g, ec.g[0] / g};
      if (tn[0] * t[0] + tn[1] * t[1] < 0) tn = {-tn[0], -tn[1]};
      const double moved = std::hypot(uc[0] - u[0], uc[1] - u[1]);
      // Turn control: a turn sharper than acos(min_cos) per step, or a corrector that moved the
      // point far from the prediction, means the step was too long for the curvature. `!(g > 0)`
      // also rejects a NaN gradient, whose tangent would pass the comparisons.
      if (!(g > 0) || !(tn[0] * t[0] + tn[1] * t[1] >= cp.min_cos) || moved > 2 * h) ok = false;
    }
    if (!ok) {
      ++stats.rejected;
      h *= 0.5;
      if (h < cp.min_step) return CurveEnd::step_collapse;
      continue;
    }
    if (!(uc[0] >= 0 && uc[0] <= 1 && uc[1] >= 0 && uc[1] <= 1)) {
      // The end on the window edge: the first crossing of the chord u -> uc, then onto F = 0
      // along the edge.
      double lam = 1;
      int fixed = 0;
      double edge = 0;
      for (int c = 0; c < 2; ++c) {
        const double d = uc[std::size_t(c)] - u[std::size_t(c)];
        if (d == 0) continue;
        for (double b : {0.0, 1.0}) {
          const double l = (b - u[std::size_t(c)]) / d;
          if (l >= 0 && l < lam) {
            lam = l;
            fixed = c;
            edge = b;
          }
        }
      }
      U ue{u[0] + lam * (uc[0] - u[0]), u[1] + lam * (uc[1] - u[1])};
      ue[std::size_t(fixed)] = edge;
      onto_edge(p, ue, fixed, cp.newton, stats);
      // A march that starts on the edge (a seed on the grid's border) leaves at once: its edge
      // point is the start itself, which must not be listed twice.
      if (std::hypot(ue[0] - u[0], ue[1] - u[1]) > 1e-12) pts.push_back(ue);
      ++stats.steps;
      return CurveEnd::edge;
    }
    const double d0 = std::hypot(uc[0] - u0[0], uc[1] - u0[1]);
    farthest = std::max(farthest, d0);
    if (farthest > 3 * cp.max_step && d0 < 1.5 * h) {
      pts.push_back(u0);
      ++stats.steps;
      return CurveEnd::closed;
    }
    pts.push_back(uc);
    ++stats.steps;
    u = uc;
    t = tn;
    h = std::min(h * cp.growth, cp.max_step);
  }
}

}  // namespace

bool correct_along(const PlaneCurveProblem& problem, WindowPoint& u, const WindowPoint& n,
                   const NewtonParams& newton, ContinuationStats& stats, Eval& at) {
  for (int it = 0; it < newton.max_iterations; ++it) {
    ++stats.newton_iterations;
    const Eval e = evaluate(problem, u, stats);
    const double gn = e.g[0] * n[0] + e.g[1] * n[1];
    if (gn == 0 || !std::isfinite(gn) || !std::isfinite(e.f)) return false;
    const double s = e.f / gn;
    u[0] -= s * n[0];
    u[1] -= s * n[1];
    if (std::abs(s) < newton.tolerance) {
      at = evaluate(problem, u, stats);
      return std::isfinite(at.f);
    }
    if (std::abs(s) > newton.max_update) return false;
  }
  return false;
}

bool correct_seed(const PlaneCurveProblem& problem, WindowPoint& u, const NewtonParams& newton,
                  ContinuationStats& stats) {
  const Eval e = evaluate(problem, u, stats);
  const double g = std::hypot(e.g[0], e.g[1]);
  if (!(g > 0)) return false;
  Eval at;
  return correct_along(problem, u, U{e.g[0] / g, e.g[1] / g}, newton, stats, at);
}

PlaneCurve continue_plane_curve(const PlaneCurveProblem& problem, const WindowPoint& seed,
                                const ContinuationParams& params) {
  PlaneCurve c;
  const Eval e = evaluate(problem, seed, c.stats);
  if (!(std::hypot(e.g[0], e.g[1]) > 0)) {
    c.ends = {CurveEnd::bad_seed, CurveEnd::bad_seed};
    return c;
  }
  std::vector<U> fwd;
  const CurveEnd fwd_end = march(problem, seed, e, +1.0, params, fwd, c.stats);
  if (fwd_end == CurveEnd::closed) {
    c.points = std::move(fwd);
    c.closed = true;
    c.ends = {CurveEnd::closed, CurveEnd::closed};
    return c;
  }
  std::vector<U> bwd;
  const CurveEnd bwd_end = march(problem, seed, e, -1.0, params, bwd, c.stats);
  c.points.assign(bwd.rbegin(), bwd.rend());
  c.points.insert(c.points.end(), fwd.begin() + 1, fwd.end());
  c.ends = {bwd_end, fwd_end};
  return c;
}

bool locate_on_chord(const PlaneCurveProblem& problem, const WindowPoint& ua, const WindowPoint& ub,
                     double fa, double fb, const std::function<double(const WindowPoint&)>& test,
                     double lambda_tol, const NewtonParams& newton, WindowPoint& out) {
  const U d{ub[0] - ua[0], ub[1] - ua[1]};
  const double len = std::hypot(d[0], d[1]);
  if (!(len > 0)) return false;
  const U n{-d[1] / len, d[0] / len};
  bool ok = true;
  ContinuationStats stats;
  auto on_curve = [&](double lam) {
    U u{ua[0] + lam * d[0], ua[1] + lam * d[1]};
    Eval at;
    if (!correct_along(problem, u, n, newton, stats, at)) ok = false;
    return u;
  };
  auto test_at = [&](double lam) {
    const double v = test(on_curve(lam));
    if (!std::isfinite(v)) ok = false;
    return v;
  };
  std::uintmax_t iters = 200;
  const int bits = std::clamp(static_cast<int>(-std::log2(lambda_tol)), 8, 52);
  double lam = 0;
  try {
    const auto [lo, hi] = boost::math::tools::toms748_solve(
        test_at, 0.0, 1.0, fa, fb, boost::math::tools::eps_tolerance<double>(bits), iters);
    lam = 0.5 * (lo + hi);
  } catch (const std::exception&) {
    return false;  // a NaN test value inside the bracket: numerical trouble, not an error
  }
  if (!ok) return false;
  out = on_curve(lam);
  return ok;
}

}  // namespace stickslip
