// One continuation engine for every curve stickslip traces: the stability chart's boundaries
// (chart.hpp: Delta_(n-1) = 0 and l0 = 0), the Hopf curves (hopf_curve.hpp: Delta_(n-1) = 0 with
// l1 along it) and the cycle branches (periodic.hpp). The shape is BifurcationKit.jl's
// continuation(problem, PALC() | Natural(), ContinuationPar{NewtonPar}, events): the engine owns
// the loop, the predictors, the step control and the location of events; a problem supplies its
// residual and Jacobian as its corrector (a Newton solve, bordered for the cycles), its tangent
// and its test functions.
//
//   march           the loop (template below): a trial step of size h from the current point
//                   (predict, correct), the turn control cos(t_k, t_(k+1)) >= min_cos, on failure
//                   h halved (ContinuationParams::rejected) down to min_step, on success the
//                   problem's accept (its events and ends) and the next h
//                   (ContinuationParams::accepted: fixed growth, or by the corrector's iterations)
//   predictors      tangent_predictor, x + h t along the unit tangent (PALC: pseudo-arclength);
//                   secant_predictor, the secant through the last two points extended in the
//                   parameter (natural continuation: natural_continuation runs it on the march)
//   settings        ContinuationParams with its NewtonParams, one struct for every problem
//   events          test functions watched for sign changes at every accepted point, against the
//                   last value above their noise floor (TestFunctionWatch); each zero located
//                   when the watch sees it, by one locator: locate_zero, an Illinois iteration on
//                   the step length (or the chord), every trial corrected onto the curve
//
// Plane curves (continue_plane_curve): a scalar F(u) and its gradient in window coordinates
// u in [0, 1]^2 (linear or logarithmic per axis, CurveAxis):
//   predictor   u_pred = u_k + h t_k, t_k the unit tangent perp(grad F) oriented along the march
//   corrector   Newton on F along the normal n = perp(t_k) of the prediction:
//               u <- u - (F / (grad F . n)) n, until |step| < NewtonParams::tolerance; a corrector
//               that moved the point more than 2 h is a rejected step
//   ends        the window's edge (the end point placed on the edge, F = 0 solved along it), a
//               closed curve (back within 1.5 h of the start after having been 3 max_step away),
//               max_points
//   events      a PlaneCurveTest (the Hopf curve's l1: its zeros are the Bautin points), a sign
//               change between two consecutive points located on their chord (locate_on_chord)
// The curve is marched both ways from a seed on F = 0 (one way if it closes).
//
// PALC problems with a vector of unknowns (palc.hpp, palc_continuation): the engine holds the
// point and its tangent and runs the trial (tangent_predictor, the problem's corrector under the
// arclength constraint, one retry after it fails), the turn control, the order of the acceptance
// (finalise hook, measures, boundary events, the point recorded) and the events: the problem's
// test functions watched by TestFunctionWatch and located by locate_zero along the step length.
// The cycle branches (src/bifurcation/cycle_driver.hpp) are such a problem: PALC in the
// collocation's scaled arclength, the bordered collocation Newton with chord reuse as the
// corrector (collocation_problem.hpp), the anchors dropped at a grazing as its retry, the step
// grown or shrunk by its iterations, the mesh aligned with the crossings on every accepted point
// and adapted every adapt_every steps; folds, period doublings, tori and grazing (floquet.hpp's
// test functions) are the events, the parameter end a boundary event. A fixed-parameter solve
// far from its guess walks there by natural_continuation (docs/architecture.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace stickslip {

/// Why the march along a curve stopped, one per end. Names for output: to_string.
enum class CurveEnd {
  edge,           ///< left the window; the last point is on its edge
  closed,         ///< came back to its start (a closed curve inside the window)
  max_points,     ///< ContinuationParams::max_steps reached (the options' max_points)
  step_collapse,  ///< the step fell below min_step (the corrector failed, or the curve turns too fast)
  bad_seed,       ///< the seed is not on the curve (no gradient, or its corrector failed)
  split           ///< (chart) a piece of a Delta_(n-1) branch cut where Liu's side conditions change
};
/// "edge", "closed", "max_points", "step size collapse", "bad seed",
/// "split at a change of Liu's side conditions" (the strings of docs/json.md).
const char* to_string(CurveEnd e);

/// Both ends of a traced curve (backward from the seed, forward from it; equal for a closed curve
/// or a one-point failure).
struct CurveEnds {
  CurveEnd backward = CurveEnd::edge;  ///< why the march backward from the seed stopped
  CurveEnd forward = CurveEnd::edge;   ///< why the march forward from the seed stopped
  bool operator==(const CurveEnds&) const = default;  ///< both ends equal
};
/// One name for output: "edge" when both ends are the same, "edge/max_points" when they differ.
std::string to_string(const CurveEnds& e);

/// Newton corrector (the NewtonPar of BifurcationKit.jl).
struct NewtonParams {
  int max_iterations = 16;    ///< iterations before the corrector fails
  /// On the update: window units (plane curves), the max-norm of the scaled update (cycles).
  double tolerance = 1e-14;
  double max_update = 0.5;    ///< a larger update is a divergence (plane curves, window units)
  /// An update below this that is no smaller than half the one before has stopped converging: the
  /// point is at the rounding noise of F (where F is a difference of large terms, e.g. Delta_2 =
  /// l1 l2 - l0 with l1 itself cancelling, the noise in the position is well above `tolerance`)
  /// and counts as converged (plane curves). Newton on the AD gradient converges quadratically
  /// until then.
  double noise_tolerance = 1e-8;
};

/// Step control and limits of a march with its corrector's settings (ContinuationPar of
/// BifurcationKit.jl: ds, dsmin, dsmax, max_steps, NewtonPar), one struct for every problem:
/// the plane curves in window units (chart.hpp, hopf_curve.hpp), the cycle branches in the
/// collocation's scaled arclength (CycleOptions::continuation).
struct ContinuationParams {
  double max_step = 0.01;             ///< largest step (dsmax)
  double min_step = 1e-9;             ///< smallest step before the march gives up (dsmin)
  double first_step = 0.0025;         ///< the first step (ds)
  double growth = 1.3;                ///< step growth after an accepted step
  /// The step rule. False: grow by `growth` after every accepted step. True: grow when the
  /// corrector took at most half of newton.max_iterations, shrink by `shrink` when it took three
  /// quarters or more, else keep the step.
  bool grow_by_iterations = false;
  double shrink = 0.7;                ///< step factor after a slow corrector (grow_by_iterations)
  /// The smallest cosine between successive tangents (turn control; 0.98: ~11 degrees; -inf: none).
  double min_cos = 0.98;
  std::size_t max_steps = 19999;      ///< accepted steps per march (per direction of a plane curve)
  NewtonParams newton;                ///< the corrector

  /// The step after a rejected trial.
  double rejected(double h) const { return 0.5 * h; }
  /// The step after an accepted one that took `iterations` corrector iterations.
  double accepted(double h, int iterations) const {
    if (!grow_by_iterations) return std::min(h * growth, max_step);
    if (2 * iterations <= newton.max_iterations) return std::min(h * growth, max_step);
    if (4 * iterations >= 3 * newton.max_iterations) return std::max(h * shrink, min_step);
    return h;
  }
};

/// The step limits of an algorithm's options (ChartOptions, HopfCurveOptions: max_step, min_step,
/// max_points per direction) on the engine's defaults for the rest: the first step a quarter of
/// max_step, and max_points - 1 steps (the start is a point).
template <class Options>
ContinuationParams continuation_params(const Options& o) {
  ContinuationParams cp;
  cp.max_step = o.max_step;
  cp.min_step = o.min_step;
  cp.first_step = o.max_step * 0.25;
  cp.max_steps = o.max_points == 0 ? 0 : o.max_points - 1;
  return cp;
}

/// What a march cost (reported by charts and Hopf curves as the cycle branches report theirs).
struct ContinuationStats {
  std::size_t evaluations = 0;        ///< F and grad F evaluations
  std::size_t newton_iterations = 0;  ///< corrector iterations
  std::size_t steps = 0;              ///< accepted steps, both directions
  std::size_t rejected = 0;           ///< halved steps
  /// Add the counts of another march.
  ContinuationStats& operator+=(const ContinuationStats& o) {
    evaluations += o.evaluations;
    newton_iterations += o.newton_iterations;
    steps += o.steps;
    rejected += o.rejected;
    return *this;
  }
};

/// The march every curve runs on. Problem (the curve's state lives in it):
///   bool trial(double h, int& iterations)  predict from the current point with step h and
///                                           correct; false: the corrector failed
///   double turn_cos() const                 cosine between the trial's tangent and the current
///                                           one (+inf where there is no current tangent yet)
///   std::optional<End> accept(double h, int iterations)
///                                           make the trial the current point; its events and
///                                           ends; an End stops the march
///   End collapsed()                         the step fell below params.min_step
///   End out_of_steps()                      params.max_steps accepted steps taken
/// The first trial has params.first_step. Counts accepted and rejected steps into stats.
template <class Problem>
auto march(Problem& problem, const ContinuationParams& params, ContinuationStats& stats)
    -> decltype(problem.collapsed()) {
  const ContinuationParams& policy = params;
  double h = params.first_step;
  std::size_t steps = 0;
  while (true) {
    if (steps >= params.max_steps) return problem.out_of_steps();
    int iterations = 0;
    if (!problem.trial(h, iterations) || problem.turn_cos() < policy.min_cos) {
      ++stats.rejected;
      h = policy.rejected(h);
      if (h < policy.min_step) return problem.collapsed();
      continue;
    }
    ++stats.steps;
    ++steps;
    if (auto end = problem.accept(h, iterations)) return *end;
    h = policy.accepted(h, iterations);
  }
}

/// Sign changes of one test function along a march, counted against the last value above its
/// noise floor (a test at rounding level, e.g. the fold test d mu / ds along the nearly vertical
/// stretch of a canard explosion, neither starts nor ends a bracket). Values that are not finite
/// are skipped.
class TestFunctionWatch {
 public:
  /// A watch whose values of magnitude <= noise are skipped.
  explicit TestFunctionWatch(double noise = 0) : noise_(noise) {}
  /// A sign change seen by update().
  struct Change {
    std::size_t since;  ///< index of the point with the last value of the other sign
    bool adjacent;      ///< since == index - 1: a bracket of one step, for locate_zero
  };
  /// The value at point `index`; a Change when its sign differs from the reference's.
  std::optional<Change> update(double value, std::size_t index) {
    if (!std::isfinite(value) || std::abs(value) <= noise_) return std::nullopt;
    const bool changed = have_ && (value_ > 0) != (value > 0);
    const Change c{index_, have_ && index_ + 1 == index};
    have_ = true;
    value_ = value;
    index_ = index;
    if (!changed) return std::nullopt;
    return c;
  }

 private:
  double noise_;
  bool have_ = false;
  double value_ = 0;
  std::size_t index_ = 0;
};

/// The locator of every event: a zero of a test function between two points of a curve.
struct LocatorParams {
  int max_iterations = 16;     ///< trials before the locator gives up
  double width_tol = 1e-6;     ///< stop when the bracket is narrower than this (in s)
  double residual_tol = 1e-12; ///< or |test| below this times |f0| + |f1|
};
/// What locate_zero did.
struct Located {
  bool refined = false;  ///< the bracket or the test value met its tolerance
  int trials = 0;        ///< trials evaluated
};
/// Illinois (the regula falsi that halves the value kept twice on one side) on s in [s0, s1],
/// test values f0, f1 of opposite signs there. trial(s) corrects the point at s onto the curve and
/// returns its test value (std::nullopt where the corrector fails; the caller keeps the point).
/// Stops at the first failed or non-finite trial, unrefined.
template <class Trial>
Located locate_zero(Trial&& trial, double s0, double s1, double f0, double f1,
                    const LocatorParams& lp) {
  Located out;
  const double scale = std::abs(f0) + std::abs(f1);
  int side = 0;
  for (int k = 0; k < lp.max_iterations; ++k) {
    const double s = (s0 * f1 - s1 * f0) / (f1 - f0);
    const std::optional<double> value = trial(s);
    if (!value) break;
    ++out.trials;
    const double fs = *value;
    if (!std::isfinite(fs)) break;
    // An exact zero ends it whatever the tolerances (it would become both ends of the bracket).
    if (fs == 0 || std::abs(fs) < lp.residual_tol * scale || std::abs(s1 - s0) < lp.width_tol) {
      out.refined = true;
      break;
    }
    if ((fs > 0) == (f1 > 0)) {
      s1 = s;
      f1 = fs;
      if (side == -1) f0 *= 0.5;
      side = -1;
    } else {
      s0 = s;
      f0 = fs;
      if (side == 1) f1 *= 0.5;
      side = 1;
    }
    if (k == lp.max_iterations - 1) out.refined = std::abs(s1 - s0) < 1e3 * lp.width_tol;
  }
  return out;
}

/// A point of a continuation window, u in [0, 1]^2 (CurveAxis).
using WindowPoint = std::array<double, 2>;

/// The engine's predictors. PALC (pseudo-arclength continuation, BifurcationKit's PALC()): from x
/// along the unit tangent t, x + h t. Natural continuation (Natural()): in the parameter, from the
/// secant through the last two points (prev at p_prev, x at p) extended to the parameter q,
/// x + (q - p) / (p - p_prev) (x - prev); x itself when there is no previous point (prev empty).
template <class V>
V tangent_predictor(const V& x, const V& t, double h) {
  return x + h * t;
}
/// u + h t in the window (the plane curves' PALC predictor).
inline WindowPoint tangent_predictor(const WindowPoint& u, const WindowPoint& t, double h) {
  return {u[0] + h * t[0], u[1] + h * t[1]};
}
/// The natural continuation's predictor at the parameter q: x + (q - p) / (p - p_prev) (x - prev),
/// x itself when prev is empty.
template <class V>
V secant_predictor(const V& x, const V& prev, double p, double p_prev, double q) {
  V y = x;
  if (prev.size() == x.size()) y += (q - p) / (p - p_prev) * (x - prev);
  return y;
}

namespace detail {
// Natural continuation as a problem of the march: each trial finalises the current point, predicts
// by the secant and corrects at the fixed parameter of the step; the march ends at the target.
template <class Problem, class V>
class NaturalMarch {
 public:
  NaturalMarch(Problem& problem, V& x, double from, double to)
      : problem_(problem), x_(x), at_(from), at_prev_(from), to_(to), dir_(to >= from ? 1.0 : -1.0) {}
  bool trial(double h, int&) {
    if (problem_.finalise(x_)) prev_.resize(0);  // new unknowns: no secant through the old ones
    next_ = std::abs(to_ - at_) <= h ? to_ : at_ + dir_ * h;
    y_ = secant_predictor(x_, prev_, at_, at_prev_, next_);
    if (problem_.correct(y_, next_)) return true;
    problem_.restore(x_);
    return false;
  }
  double turn_cos() const { return std::numeric_limits<double>::infinity(); }
  std::optional<bool> accept(double, int) {
    prev_ = std::move(x_);
    at_prev_ = at_;
    x_ = std::move(y_);
    at_ = next_;
    if (at_ == to_) return true;
    return std::nullopt;
  }
  bool collapsed() const { return false; }
  bool out_of_steps() const { return false; }

 private:
  Problem& problem_;
  V& x_;
  V prev_, y_;
  double at_, at_prev_, to_, dir_, next_ = 0;
};
}  // namespace detail

/// Natural continuation in the parameter (BifurcationKit's Natural()) on the engine's march: x, a
/// point at the parameter `from`, carried to the parameter `to`, each step predicted by the secant
/// (secant_predictor) and corrected at its fixed parameter, its length under params (a failed
/// correction halves it, down to params.min_step; a good one grows it; the last step is cut to end
/// exactly at `to`). Problem:
///   bool correct(V& y, double p)   y corrected at the fixed parameter p; false: failed
///   bool finalise(V& x)            the hook of the current point before each step (a cycle's
///                                  mesh anchored on its crossings); true if it changed x's
///                                  unknowns (the secant restarts)
///   void restore(const V& x)       after a failed correction, the problem's state of x again
/// Returns whether x reached `to`; a failure leaves x at the last parameter reached.
template <class Problem, class V>
bool natural_continuation(Problem& problem, V& x, double from, double to,
                          const ContinuationParams& params, ContinuationStats& stats) {
  if (from == to) return true;
  detail::NaturalMarch<Problem, V> m(problem, x, from, to);
  return march(m, params, stats);
}

/// One axis of the continuation window: [from, to], linear or logarithmic; u in [0, 1].
struct CurveAxis {
  /// @var CurveAxis::from
  /// The value at u = 0.
  /// @var CurveAxis::to
  /// The value at u = 1.
  double from = 0, to = 1;
  bool log = false;  ///< logarithmic (from and to of one sign, nonzero)
  /// The value at window coordinate u.
  double value(double u) const { return log ? from * std::pow(to / from, u) : from + (to - from) * u; }
  /// d value / du at u.
  double dvalue(double u) const { return log ? value(u) * std::log(to / from) : to - from; }
  /// The window coordinate u of value v.
  double coord(double v) const {
    return log ? std::log(v / from) / std::log(to / from) : (v - from) / (to - from);
  }
};

/// The problem of a plane curve: F and its gradient in window coordinates.
class PlaneCurveProblem {
 public:
  /// F and its gradient at a point.
  struct Eval {
    double f = 0;         ///< F(u)
    WindowPoint g{0, 0};  ///< grad F(u) in window coordinates
  };
  virtual ~PlaneCurveProblem() = default;
  /// F and grad F at u (F not finite: not evaluable there).
  virtual Eval eval(const WindowPoint& u) const = 0;
};

/// A test function watched along a plane curve's march (the Hopf curve's l1, whose zeros are the
/// Bautin points): evaluated at every point the march accepts, each sign change between two
/// consecutive points (TestFunctionWatch) located on their chord as soon as the march has both
/// (locate_on_chord, to lambda_tol in the chord's parameter).
class PlaneCurveTest {
 public:
  virtual ~PlaneCurveTest() = default;
  /// The test at u, a point of the curve or a trial of the locator (NaN: not evaluable there).
  virtual double value(const WindowPoint& u) = 0;
  double lambda_tol = 1e-12;  ///< the locator's bracket in the chord's parameter lambda
};

/// A zero of the test located during the march, between points[segment] and points[segment + 1].
struct PlaneCurveZero {
  std::size_t segment = 0;  ///< the index of the point before it
  WindowPoint u{0, 0};  ///< on the curve (the locator's last trial)
};

/// A traced curve in window coordinates.
struct PlaneCurve {
  std::vector<WindowPoint> points;  ///< in order along the curve (a closed curve repeats its start)
  CurveEnds ends;         ///< why each march stopped
  bool closed = false;    ///< the curve came back to its start
  ContinuationStats stats;  ///< what the marches cost
  std::vector<double> tests;         ///< the test at each point (with a PlaneCurveTest)
  std::vector<PlaneCurveZero> zeros; ///< its located zeros, in order along the curve
};

/// Newton from u along the unit direction n until F = 0. On success `at` holds F and grad F at
/// the converged point. Counts into stats.
bool correct_along(const PlaneCurveProblem& problem, WindowPoint& u, const WindowPoint& n,
                   const NewtonParams& newton, ContinuationStats& stats,
                   PlaneCurveProblem::Eval& at);

/// Trace the curve through `seed` (on F = 0 to the corrector's tolerance; see
/// correct_seed) both ways until each end leaves the window or the curve closes, with the zeros
/// of `test` (if given) located on the way. Numerical trouble ends a march with its CurveEnd;
/// nothing is thrown.
PlaneCurve continue_plane_curve(const PlaneCurveProblem& problem, const WindowPoint& seed,
                                const ContinuationParams& params, PlaneCurveTest* test = nullptr);

/// Put a seed near the curve onto it, along the gradient. False: no gradient or no convergence.
bool correct_seed(const PlaneCurveProblem& problem, WindowPoint& u, const NewtonParams& newton,
                  ContinuationStats& stats);

/// A zero of test(u) between two consecutive points ua, ub of a curve (test of opposite signs
/// fa, fb there): u(lambda) = ua + lambda (ub - ua) corrected onto F = 0 along the chord's normal,
/// lambda by locate_zero to a bracket of lambda_tol. `test` returns NaN where it cannot be
/// evaluated; the point found is returned in `out`. False: a trial failed (corrector, NaN).
/// The correctors' evaluations and iterations count into stats.
bool locate_on_chord(const PlaneCurveProblem& problem, const WindowPoint& ua, const WindowPoint& ub,
                     double fa, double fb, const std::function<double(const WindowPoint&)>& test,
                     double lambda_tol, const NewtonParams& newton, WindowPoint& out,
                     ContinuationStats& stats);

}  // namespace stickslip
