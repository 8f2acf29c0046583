// One pseudo-arclength continuation engine for the curves stickslip traces in a plane of two
// parameters: the stability chart's boundaries (chart.hpp: Delta_(n-1) = 0 and l0 = 0) and the
// Hopf curves (hopf_curve.hpp: Delta_(n-1) = 0 with l1 along it). A problem supplies a scalar
// F(u) and its gradient in window coordinates u in [0, 1]^2 (linear or logarithmic per axis,
// CurveAxis); the engine owns the rest:
//
//   predictor   u_pred = u_k + h t_k, t_k the unit tangent perp(grad F) oriented along the march
//   corrector   Newton on F along the normal n = perp(t_k) of the prediction:
//               u <- u - (F / (grad F . n)) n, until |step| < NewtonParams::tolerance
//   step control  halve h on a failed corrector, on a turn with cos(t_k, t_(k+1)) < min_cos or on a
//               corrector that moved the point more than 2 h; grow h by `growth` up to max_step
//               after an accepted step; give up below min_step (CurveEnd::step_collapse)
//   events      the window's edge (the end point placed on the edge, F = 0 solved along it), a
//               closed curve (back within 1.5 h of the start after having been 3 max_step away),
//               max_points
//
// The curve is marched both ways from a seed on F = 0 (one way if it closes). This is the shape
// of BifurcationKit.jl's continuation(problem, PALC, ContinuationPar{NewtonPar}): the problem is
// the residual and its derivative, the parameters are plain structs with their defaults here.
// Special points on a traced curve (the Bautin points, l1 = 0 on a Hopf curve) are zeros of a
// test function between two consecutive points: locate_on_chord finds them with TOMS 748 on the
// chord, each trial corrected onto F = 0 by the same corrector.
//
// The cycle branches (periodic.hpp) have their own driver for now: their corrector is the bordered
// collocation Newton with chord reuse, and their events (folds, period doublings, tori, grazing)
// are located by an Illinois iteration along the arclength (docs/architecture.md).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace stickslip {

/// Why the march along a curve stopped, one per end. Names for output: to_string.
enum class CurveEnd {
  edge,           ///< left the window; the last point is on its edge
  closed,         ///< came back to its start (a closed curve inside the window)
  max_points,     ///< ContinuationParams::max_points reached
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
  CurveEnd backward = CurveEnd::edge;
  CurveEnd forward = CurveEnd::edge;
  bool operator==(const CurveEnds&) const = default;
};
/// One name for output: "edge" when both ends are the same, "edge/max_points" when they differ.
std::string to_string(const CurveEnds& e);

/// Newton corrector (the NewtonPar of BifurcationKit.jl).
struct NewtonParams {
  int max_iterations = 16;
  double tolerance = 1e-14;   ///< on the update, in window units
  double max_update = 0.5;    ///< a larger update is a divergence (window units)
};

/// Step control and limits of a march (ContinuationPar).
struct ContinuationParams {
  double max_step = 0.01;             ///< largest step [window units]
  double min_step = 1e-9;             ///< smallest step before the march gives up
  double first_step = 0.25;           ///< the first step, as a fraction of max_step
  double growth = 1.3;                ///< step growth after an accepted step
  double min_cos = 0.98;              ///< smallest cosine between successive tangents (~11 degrees)
  std::size_t max_points = 20000;     ///< per direction
  NewtonParams newton;
};

/// The step limits of an algorithm's options (ChartOptions, HopfCurveOptions: max_step, min_step,
/// max_points) on the engine's defaults for the rest.
template <class Options>
ContinuationParams continuation_params(const Options& o) {
  ContinuationParams cp;
  cp.max_step = o.max_step;
  cp.min_step = o.min_step;
  cp.max_points = o.max_points;
  return cp;
}

/// What a march cost (reported by charts and Hopf curves as the cycle branches report theirs).
struct ContinuationStats {
  std::size_t evaluations = 0;        ///< F and grad F evaluations
  std::size_t newton_iterations = 0;
  std::size_t steps = 0;              ///< accepted steps, both directions
  std::size_t rejected = 0;           ///< halved steps
  ContinuationStats& operator+=(const ContinuationStats& o) {
    evaluations += o.evaluations;
    newton_iterations += o.newton_iterations;
    steps += o.steps;
    rejected += o.rejected;
    return *this;
  }
};

using WindowPoint = std::array<double, 2>;

/// One axis of the continuation window: [from, to], linear or logarithmic; u in [0, 1].
struct CurveAxis {
  double from = 0, to = 1;
  bool log = false;
  double value(double u) const { return log ? from * std::pow(to / from, u) : from + (to - from) * u; }
  double dvalue(double u) const { return log ? value(u) * std::log(to / from) : to - from; }
  double coord(double v) const {
    return log ? std::log(v / from) / std::log(to / from) : (v - from) / (to - from);
  }
};

/// The problem of a plane curve: F and its gradient in window coordinates.
class PlaneCurveProblem {
 public:
  struct Eval {
    double f = 0;
    WindowPoint g{0, 0};
  };
  virtual ~PlaneCurveProblem() = default;
  virtual Eval eval(const WindowPoint& u) const = 0;
};

/// A traced curve in window coordinates.
struct PlaneCurve {
  std::vector<WindowPoint> points;  ///< in order along the curve (a closed curve repeats its start)
  CurveEnds ends;
  bool closed = false;
  ContinuationStats stats;
};

/// Newton from u along the unit direction n until F = 0. On success `at` holds F and grad F at
/// the converged point. Counts into stats.
bool correct_along(const PlaneCurveProblem& problem, WindowPoint& u, const WindowPoint& n,
                   const NewtonParams& newton, ContinuationStats& stats,
                   PlaneCurveProblem::Eval& at);

/// Trace the curve through `seed` (on F = 0 to the corrector's tolerance; see
/// correct_seed) both ways until each end leaves the window or the curve closes. Numerical
/// trouble ends a march with its CurveEnd; nothing is thrown.
PlaneCurve continue_plane_curve(const PlaneCurveProblem& problem, const WindowPoint& seed,
                                const ContinuationParams& params);

/// Put a seed near the curve onto it, along the gradient. False: no gradient or no convergence.
bool correct_seed(const PlaneCurveProblem& problem, WindowPoint& u, const NewtonParams& newton,
                  ContinuationStats& stats);

/// A zero of test(u) between two consecutive points ua, ub of a curve (test of opposite signs
/// fa, fb there): u(lambda) = ua + lambda (ub - ua) corrected onto F = 0 along the chord's normal,
/// lambda by TOMS 748 to a relative tolerance lambda_tol. `test` returns NaN where it cannot be
/// evaluated; the point found is returned in `out`. False: a trial failed (corrector, NaN).
bool locate_on_chord(const PlaneCurveProblem& problem, const WindowPoint& ua, const WindowPoint& ub,
                     double fa, double fb, const std::function<double(const WindowPoint&)>& test,
                     double lambda_tol, const NewtonParams& newton, WindowPoint& out);

}  // namespace stickslip
