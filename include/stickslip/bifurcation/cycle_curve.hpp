// Curves of special points of cycles in a plane of two parameters (x, y): folds of cycles (limit
// points, LPC), period doublings, torus (Neimark-Sacker) points and grazing (the cycle touches
// v_r = 0, where stick-slip begins), with the codimension-two points on them. What bounds the
// region where the sliding equilibrium coexists with a stick-slip cycle (docs/periodic.md,
// "Curves of cycles in two parameters").
//
// Reduced defining system. At fixed y, the cycles near the special point form the one-parameter
// branch z(s) = (orbit, period, x)(s) of periodic.hpp (s its scaled arclength). A special point of
// type k is a zero of the branch's test function (floquet.hpp, cycle_test_functions):
//     fold              tau_0 = dx/ds                  (the tangent's parameter component)
//     period doubling   tau_1 = prod (m_i + 1)         (nontrivial multipliers)
//     torus             tau_2 = prod_(i<j) (m_i m_j - 1)
//     grazing           tau_3 = min over the orbit of v_r
// The curve point at y is the cycle z on a hyperplane <z - z_p, d>_w = s across the branch
// (solve_cycle_section, periodic.hpp: the collocation BVP with x free, well posed through the
// fold), with s located where tau_k(s) = 0 by the secant method. That is the minimally augmented
// system of Kuznetsov (Elements of Applied Bifurcation Theory, 3rd ed., Sec. 10.3) and of MatCont's
// LPC continuation with the orbit eliminated by the cycle solver, as the Hopf curve eliminates
// the equilibrium (hopf_curve.hpp): the scalar condition is solved in the one unknown s that the
// section leaves. The curve is followed in y by the continuation engine's natural continuation
// (continuation.hpp: march, secant_predictor in y for the orbit and x), from the seed both ways
// to the window's edges.
//
// The canard. On the paper's model the fold of cycles above the Bautin point sits on a canard
// plateau: x is constant to ~3e-12 (relative 3e-14) along the branch over cycle amplitudes from
// 2.5e-4 to 1.1e-3 m (measured at vb = 1.75e-3, docs/periodic.md), so where on the plateau
// dx/ds = 0 is rounding noise while the fold's x is sharp. The fold condition is therefore taken
// as x stationary: the search stops once |dx/ds| times a step of flat_step in s changes x by less
// than x_flat relative (a quadratic fold of curvature x'' is then located in x to
// (x_flat |x| / flat_step)^2 / (2 x''), far below the collocation's own error). Any cycle of the
// plateau is then the curve's point, with the same x to 1e-12; the grazing curve, whose condition
// is sharp along the plateau, shows the same x there.
//
// Ends: the window's edges (edge), max_points, and the step in y falling below min_step (step
// size collapse). A fold curve that reaches the Hopf curve ends where its cycles shrink to the
// equilibrium: at a generalized Hopf (Bautin) point the fold's amplitude A obeys A^2 ~ (y - y_B),
// and with x - x_B linear in y there as well, the end is extrapolated linearly in A^2 from the
// curve's last two points (end `hopf`, special point `bautin`). A turn of the curve in y (a cusp
// of cycles, where two fold curves meet) is not followed by the continuation in y: the curve ends
// there with step size collapse.
//
// Codimension-two points on a curve: the Bautin end (above); where the fold's cycle touches
// v_r = 0 (its min v_r changes sign along the fold curve: the fold and grazing curves meet or
// part, `fold_grazing`); on a torus curve the strong resonances 1:1 .. 1:4 (the complex pair's
// angle theta through 2 pi / q, `resonance_1_q`). Each is located between the two curve points
// where its test function changes sign by a safeguarded secant in y (the secant on the side where
// the test is positive, min v_r being kinked at 0; Illinois; bisection), each iterate a point of
// the curve solved afresh at its y (folds to dx/ds = 0 without the flat level, since min v_r
// changes along the branch at a fold), to 1e-12 of the window's height; `spread` is the last step
// (the bracket's width where a point does not solve).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/bifurcation/periodic_types.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// The special points a curve follows, in the order of cycle_test_functions (floquet.hpp).
enum class CycleCurveType { fold = 0, period_doubling = 1, torus = 2, grazing = 3 };
/// "fold", "period_doubling", "torus", "grazing".
const char* to_string(CycleCurveType t);
/// The CycleEvent of a one-parameter branch whose special point seeds the curve.
CycleEvent cycle_event_of(CycleCurveType t);

/// A curve of special points of cycles: its type, window, steps and the cycles' options.
struct CycleCurveOptions {
  CycleCurveType type = CycleCurveType::fold;  ///< the special points followed
  /// @var CycleCurveOptions::x_min
  /// The window in x, lower end (see x_max).
  double x_min = 0, x_max = 1;  ///< the window in x (the seed branch is bounded by it)
  /// @var CycleCurveOptions::y_min
  /// The window in y, lower end (see y_max).
  double y_min = 0, y_max = 1;  ///< the window in y
  /// @var CycleCurveOptions::max_step
  /// Steps in y, in units of the window's height (y_max - y_min). max_step: the largest.
  /// @var CycleCurveOptions::min_step
  /// The smallest step in y before the curve ends (step size collapse), in the same units.
  /// @var CycleCurveOptions::first_step
  /// The first step in y, in the same units.
  double max_step = 0.02, min_step = 1e-9, first_step = 2e-3;
  std::size_t max_points = 2000;  ///< per direction
  /// The cycles' options (mesh, Newton): the seed branch's, and every curve point's.
  CycleOptions cycle;
  /// Fold on a canard plateau (the file comment): x stationary to x_flat relative over flat_step.
  double x_flat = 1e-12;
  double flat_step = 1e-2;  ///< the step in s over which x is stationary (see x_flat)
  /// Values of y where the curve gets a point (the march's step is cut to land on each): its
  /// intersections with those lines.
  std::vector<double> y_marks;
  /// Called with each accepted curve point (progress; the library prints nothing).
  std::function<void(double y)> on_point;
};

/// One point of a curve of special points of cycles: its parameters and its cycle.
struct CycleCurvePoint {
  /// @var CycleCurvePoint::x
  /// The parameter x.
  /// @var CycleCurvePoint::y
  /// The parameter y.
  double x = 0, y = 0;
  double period = 0;          ///< [s]
  double amplitude = 0;       ///< half the range of state 0 over the cycle
  double min_vr = 0;          ///< the cycle's grazing measure (min v_r)
  double test = 0;            ///< the located test function (the file comment), ~0
  bool stable = false;        ///< all nontrivial multipliers inside the unit circle
  double period_error = 0;    ///< the collocation's error estimate (CyclePoint::period_error)
  std::vector<std::complex<double>> multipliers;  ///< the cycle's Floquet multipliers
};

/// A codimension-two point on a curve of cycles (the file comment).
struct CycleCurveSpecial {
  std::string type;   ///< "bautin", "fold_grazing", "resonance_1_q"
  /// @var CycleCurveSpecial::x
  /// The parameter x.
  /// @var CycleCurveSpecial::y
  /// The parameter y.
  double x = 0, y = 0;
  std::size_t after = 0;  ///< between points[after] and points[after + 1] (bautin: the last point)
  /// How well it is located: a cusp, the distance in y between the last points of its two folds
  /// (the midpoint is reported); a Bautin end, the change of its extrapolation from the last but
  /// one pair of points.
  double spread = 0;
};

/// A traced curve of special points of cycles, its codimension-two points and its ends.
struct CycleCurve {
  CycleCurveType type = CycleCurveType::fold;  ///< the special points followed
  std::vector<CycleCurvePoint> points;  ///< in order of y along the curve
  std::vector<CycleCurveSpecial> special;  ///< the codimension-two points, in order along the curve
  /// @var CycleCurve::end_backward
  /// Why each end stopped: "edge", "max_points", "step size collapse", "hopf" (the cycles shrink
  /// to the equilibrium: the Bautin end), backward (decreasing y from the seed) and forward.
  /// @var CycleCurve::end_forward
  /// Why the forward end (increasing y from the seed) stopped (see end_backward).
  std::string end_backward, end_forward;
  CycleSpecialPoint seed;      ///< the one-parameter branch's special point the curve starts from
  std::size_t seed_index = 0;  ///< its curve point
  int evaluations = 0;         ///< section solves
  double seconds = 0;          ///< wall time [s]
};

/// The curve of special points of `opt.type` through the one-parameter branch's special point
/// nearest (seed_x, seed_y): the branch in x from the Hopf point of x nearest seed_x at
/// y = seed_y (cycles.hpp, bounded by the window), its special point of that type nearest
/// seed_x, continued in y both ways (the file comment). Smooth models only (a model whose
/// contacts stick has hybrid cycles: an InputError). @throws InputError for bad names, a window
/// outside the parameters' valid sets, or no special point of the type on the seed branch.
CycleCurve cycle_curve(const Parameters& base, const std::string& x, const std::string& y,
                       double seed_x, double seed_y, const CycleCurveOptions& opt);

}  // namespace stickslip
