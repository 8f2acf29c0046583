#include "stickslip/bifurcation/continuation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// The test function of one direction's march: its value at every point, and its zeros between
// consecutive points located at once (by the index of the later point in the march).
struct MarchTest {
  PlaneCurveTest* test = nullptr;
  double at_start = 0;  // the test at u0 (shared by both directions)
  std::vector<double> values;
  std::vector<std::pair<std::size_t, U>> zeros;
};

// One direction of a plane curve on the engine's march (dir = +1: along perp(grad F) =
// (-g_y, g_x); -1: the other way). pts starts with u0; the march ends on the window's edge, back
// at its start, at max_points or at a step collapse.
class PlaneMarch {
 public:
  PlaneMarch(const PlaneCurveProblem& p, const U& u0, const Eval& e0, double dir,
             const ContinuationParams& cp, std::vector<U>& pts, ContinuationStats& stats,
             MarchTest& test)
      : p_(p), cp_(cp), pts_(pts), stats_(stats), test_(test), u0_(u0), u_(u0), forward_(dir > 0) {
    add(u0, test_.at_start);
    const double g0 = std::hypot(e0.g[0], e0.g[1]);
    t_ = {-dir * e0.g[1] / g0, dir * e0.g[0] / g0};
  }

  bool trial(double h, int&) {
    uc_ = tangent_predictor(u_, t_, h);
    const U n{t_[1], -t_[0]};  // the corrector moves across the predicted direction
    Eval ec;
    if (!correct_along(p_, uc_, n, cp_.newton, stats_, ec)) return false;
    const double g = std::hypot(ec.g[0], ec.g[1]);
    // `!(g > 0)` also rejects a NaN gradient, whose tangent would pass the turn control.
    if (!(g > 0)) return false;
    tn_ = {-ec.g[1] / g, ec.g[0] / g};
    if (tn_[0] * t_[0] + tn_[1] * t_[1] < 0) tn_ = {-tn_[0], -tn_[1]};
    // A corrector that moved the point far from the prediction: the step was too long for the
    // curvature (as a turn sharper than acos(min_cos), which the engine tests).
    return std::hypot(uc_[0] - u_[0], uc_[1] - u_[1]) <= 2 * h;
  }
  double turn_cos() const { return tn_[0] * t_[0] + tn_[1] * t_[1]; }

  std::optional<CurveEnd> accept(double h, int) {
    if (!(uc_[0] >= 0 && uc_[0] <= 1 && uc_[1] >= 0 && uc_[1] <= 1)) {
      // The end on the window edge: the first crossing of the chord u -> uc, then onto F = 0
      // along the edge.
      double lam = 1;
      int fixed = 0;
      double edge = 0;
      for (int c = 0; c < 2; ++c) {
        const double d = uc_[std::size_t(c)] - u_[std::size_t(c)];
        if (d == 0) continue;
        for (double b : {0.0, 1.0}) {
          const double l = (b - u_[std::size_t(c)]) / d;
          if (l >= 0 && l < lam) {
            lam = l;
            fixed = c;
            edge = b;
          }
        }
      }
      U ue{u_[0] + lam * (uc_[0] - u_[0]), u_[1] + lam * (uc_[1] - u_[1])};
      ue[std::size_t(fixed)] = edge;
      onto_edge(p_, ue, fixed, cp_.newton, stats_);
      // A march that starts on the edge (a seed on the grid's border) leaves at once: its edge
      // point is the start itself, which must not be listed twice.
      if (std::hypot(ue[0] - u_[0], ue[1] - u_[1]) > 1e-12) add(ue);
      return CurveEnd::edge;
    }
    const double d0 = std::hypot(uc_[0] - u0_[0], uc_[1] - u0_[1]);
    farthest_ = std::max(farthest_, d0);
    if (farthest_ > 3 * cp_.max_step && d0 < 1.5 * h) {
      add(u0_, test_.at_start);
      return CurveEnd::closed;
    }
    add(uc_);
    u_ = uc_;
    t_ = tn_;
    return std::nullopt;
  }
  CurveEnd collapsed() const { return CurveEnd::step_collapse; }
  CurveEnd out_of_steps() const { return CurveEnd::max_points; }

 private:
  void add(const U& u) { add(u, test_.test ? test_.test->value(u) : 0.0); }
  // A point of the curve, its test value watched: a sign change against the point before it is
  // located on their chord, oriented along the curve as it is listed (the backward march is
  // listed reversed).
  void add(const U& u, double value) {
    pts_.push_back(u);
    if (!test_.test) return;
    test_.values.push_back(value);
    const std::size_t k = pts_.size() - 1;
    const auto change = watch_.update(value, k);
    if (!change || !change->adjacent) return;
    const U& ua = forward_ ? pts_[k - 1] : pts_[k];
    const U& ub = forward_ ? pts_[k] : pts_[k - 1];
    const double fa = forward_ ? test_.values[k - 1] : value, fb = forward_ ? value : test_.values[k - 1];
    U at{};
    if (locate_on_chord(p_, ua, ub, fa, fb, [this](const U& v) { return test_.test->value(v); },
                        test_.test->lambda_tol, cp_.newton, at, stats_))
      test_.zeros.emplace_back(k, at);
  }

  const PlaneCurveProblem& p_;
  const ContinuationParams& cp_;
  std::vector<U>& pts_;
  ContinuationStats& stats_;
  MarchTest& test_;
  TestFunctionWatch watch_;
  U u0_, u_, t_{0, 0}, uc_{0, 0}, tn_{0, 0};
  bool forward_;
  double farthest_ = 0;
};

CurveEnd march_one_way(const PlaneCurveProblem& p, const U& u0, const Eval& e0, double dir,
               const ContinuationParams& cp, std::vector<U>& pts, ContinuationStats& stats,
               MarchTest& test) {
  PlaneMarch m(p, u0, e0, dir, cp, pts, stats, test);
  return stickslip::march(m, cp, stats);
}

}  // namespace

bool correct_along(const PlaneCurveProblem& problem, WindowPoint& u, const WindowPoint& n,
                   const NewtonParams& newton, ContinuationStats& stats, Eval& at) {
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0; it < newton.max_iterations; ++it) {
    ++stats.newton_iterations;
    const Eval e = evaluate(problem, u, stats);
    const double gn = e.g[0] * n[0] + e.g[1] * n[1];
    if (gn == 0 || !std::isfinite(gn) || !std::isfinite(e.f)) return false;
    const double s = e.f / gn;
    u[0] -= s * n[0];
    u[1] -= s * n[1];
    // Converged, or stalled at F's rounding noise (NewtonParams::noise_tolerance).
    const bool stalled = std::abs(s) < newton.noise_tolerance && std::abs(s) >= 0.5 * last;
    last = std::abs(s);
    if (std::abs(s) < newton.tolerance || stalled) {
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
                                const ContinuationParams& params, PlaneCurveTest* test) {
  PlaneCurve c;
  const Eval e = evaluate(problem, seed, c.stats);
  if (!(std::hypot(e.g[0], e.g[1]) > 0)) {
    c.ends = {CurveEnd::bad_seed, CurveEnd::bad_seed};
    return c;
  }
  MarchTest ft{test, test ? test->value(seed) : 0.0, {}, {}};
  std::vector<U> fwd;
  const CurveEnd fwd_end = march_one_way(problem, seed, e, +1.0, params, fwd, c.stats, ft);
  // The zeros in the order of the listed points: the backward march reversed, then the forward
  // one after the shared start. A zero found between the march's points k - 1 and k lies on the
  // listed segment (nb - 1) + (k - 1) forward, (nb - 1) - k backward (nb: the backward points).
  auto forward_zeros = [&](std::size_t nb) {
    for (const auto& z : ft.zeros) c.zeros.push_back({nb - 1 + z.first - 1, z.second});
  };
  if (fwd_end == CurveEnd::closed) {
    c.points = std::move(fwd);
    c.tests = std::move(ft.values);
    forward_zeros(1);
    c.closed = true;
    c.ends = {CurveEnd::closed, CurveEnd::closed};
    return c;
  }
  MarchTest bt{test, ft.at_start, {}, {}};
  std::vector<U> bwd;
  const CurveEnd bwd_end = march_one_way(problem, seed, e, -1.0, params, bwd, c.stats, bt);
  c.points.assign(bwd.rbegin(), bwd.rend());
  c.points.insert(c.points.end(), fwd.begin() + 1, fwd.end());
  if (test) {
    c.tests.assign(bt.values.rbegin(), bt.values.rend());
    c.tests.insert(c.tests.end(), ft.values.begin() + 1, ft.values.end());
  }
  for (auto z = bt.zeros.rbegin(); z != bt.zeros.rend(); ++z)
    c.zeros.push_back({bwd.size() - 1 - z->first, z->second});
  forward_zeros(bwd.size());
  c.ends = {bwd_end, fwd_end};
  return c;
}

bool locate_on_chord(const PlaneCurveProblem& problem, const WindowPoint& ua, const WindowPoint& ub,
                     double fa, double fb, const std::function<double(const WindowPoint&)>& test,
                     double lambda_tol, const NewtonParams& newton, WindowPoint& out,
                     ContinuationStats& stats) {
  const U d{ub[0] - ua[0], ub[1] - ua[1]};
  const double len = std::hypot(d[0], d[1]);
  if (!(len > 0)) return false;
  const U n{-d[1] / len, d[0] / len};
  bool failed = false;
  auto trial = [&](double lam) -> std::optional<double> {
    U u{ua[0] + lam * d[0], ua[1] + lam * d[1]};
    Eval at;
    if (!correct_along(problem, u, n, newton, stats, at)) {
      failed = true;
      return std::nullopt;
    }
    out = u;
    const double v = test(u);
    if (!std::isfinite(v)) failed = true;
    return v;
  };
  LocatorParams lp;
  lp.max_iterations = 100;
  lp.width_tol = lambda_tol;
  const Located at = locate_zero(trial, 0.0, 1.0, fa, fb, lp);
  return !failed && at.trials > 0;
}

}  // namespace stickslip
