// The types of the continuation of periodic orbits (periodic.hpp has the method and the
// algorithms): the orbit on its collocation mesh, the options, a measured point of a branch, its
// special points, the branch and the results of single solves. Units: the model's (states, the
// parameter), seconds for periods and durations. A header without the algorithms' templates, for
// the code that only reads or writes these (results, JSON, the bindings).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/integrate/contact_mode.hpp"

namespace stickslip {

/// Why a cycle branch ended.
enum class CycleStatus {
  reached_end,     ///< the parameter reached CycleOptions::param_end (last point exactly there)
  parameter_bound, ///< the branch reached the edge of the parameter's valid set (param_min, param_max)
  max_steps,       ///< max_steps continuation steps done
  step_too_small,  ///< Newton failed with ds below ds_min
  period_limit,    ///< the period exceeded period_max (approach to a homoclinic orbit?)
  start_failed,    ///< no first cycle converged
  grazing_stop,    ///< (smooth branch of a model with sticking contacts) the cycle touched v_r = 0,
                   ///< or a reversal's force reached the static bound: the contact sticks there
  sequence_change, ///< (hybrid cycles, hybrid_cycles.hpp) the segment sequence changed there
  hopf_point,      ///< (hybrid cycles) on as pure-slip cycles down to the Hopf point they are born at
  closed,          ///< (hybrid cycles) back at an earlier special point: the rest would retrace the
                   ///< branch (a closed branch, or the mirror image of its start under a symmetry)
};
/// The enumerator's name, e.g. "reached_end".
const char* to_string(CycleStatus s);

/// Hybrid cycles (hybrid_cycles.hpp), the sliding bifurcations of di Bernardo, Kowalczyk and
/// Nordmark (Physica D 170 (2002) 175) in friction terms: grazing_sliding, a stick segment is
/// born or vanishes inside a slip where the orbit touches v_r = 0; crossing_sliding, a crossing
/// of v_r = 0 (a slip reversal) becomes a stick phase (the required force there reaches the
/// static bound); adding_sliding, a slip excursion is born or vanishes inside a stick phase
/// (the required force touches the static bound inside it); switching_sliding, the slip between
/// a reversal and a stop vanishes (the reversal lands in the stick region); sequence_change,
/// another change of the segment sequence (several contacts at one instant).
/// branch_point (hybrid cycles): a multiplier passes +1 without a fold, where another branch
/// crosses (the march goes straight on along its own).
enum class CycleEvent {
  fold,
  period_doubling,
  torus,
  grazing,
  grazing_sliding,
  sequence_change,
  crossing_sliding,
  branch_point,
  adding_sliding,
  switching_sliding
};
/// The enumerator's name, e.g. "period_doubling".
const char* to_string(CycleEvent e);

/// A periodic orbit on its collocation mesh (original, unscaled units).
struct PeriodicOrbit {
  std::vector<double> mesh;  ///< N + 1 points, 0 .. 1
  int ncol = 4;              ///< degree m of the polynomials
  Eigen::MatrixXd nodes;     ///< dim x (N ncol + 1) node values
  double period = 0;         ///< T [s]
  double param = 0;          ///< the parameter mu
  /// The state at t in [0, 1] (the fraction t of the period).
  Eigen::VectorXd at(double t) const { return evaluate_piecewise(mesh, nodes, ncol, t); }
  int ntst() const { return int(mesh.size()) - 1; }  ///< mesh intervals N
};

/// The start of a branch at a Hopf point.
struct HopfStart {
  Eigen::VectorXd equilibrium;   ///< the equilibrium at the Hopf point
  Eigen::VectorXcd eigenvector;  ///< J q = i omega q
  double omega = 0;              ///< rad per unit time
  double param = 0;              ///< the parameter mu at the Hopf point
};

struct CyclePoint;

/// One segment of a hybrid cycle (hybrid_cycles.hpp): the contacts' modes and its duration.
struct CycleSegment {
  std::vector<ContactMode> modes;  ///< one per contact
  double duration = 0;  ///< [s]
};

/// The options of a cycle branch: mesh, continuation, stops, scales, special points, kinks and
/// forcing (docs/periodic.md).
struct CycleOptions {
  int ntst = 100;                 ///< mesh intervals N (2 .. 20000)
  int ncol = 4;                   ///< degree m of the polynomials (2 .. 7)
  /// The engine's step control and corrector (continuation.hpp) in the scaled arclength: first
  /// step ds = 1e-2 (first_step), ds_min = 1e-8, ds_max = 0.5, growth 1.5 after a corrector of at
  /// most half newton.max_iterations, shrink 0.7 after three quarters or more, min_cos 0.95
  /// between successive tangents (turn control), max_steps 2000; Newton to newton.tolerance 1e-10
  /// (max-norm of the scaled update) in at most newton.max_iterations = 10 iterations.
  ContinuationParams continuation{.max_step = 0.5,
                                  .min_step = 1e-8,
                                  .first_step = 1e-2,
                                  .growth = 1.5,
                                  .grow_by_iterations = true,
                                  .shrink = 0.7,
                                  .min_cos = 0.95,
                                  .max_steps = 2000,
                                  .newton = {.max_iterations = 10, .tolerance = 1e-10}};
  double param_end = std::numeric_limits<double>::quiet_NaN();  ///< stop there (NaN: never)
  /// The parameter's valid set (the model's ParameterInfo; cycles() fills it in): the branch
  /// stops at its edge, with a last point on a closed edge (sigma2 = 0) and none past an open
  /// one (m > 0), status parameter_bound. A branch can turn towards the edge however far away
  /// param_end lies: the vertical branch of a degenerate Hopf point at sigma2 = 0 went on to
  /// sigma2 = -3, values the model refuses everywhere else.
  double param_min = -std::numeric_limits<double>::infinity();
  double param_max = std::numeric_limits<double>::infinity();  ///< the valid set's upper end
  /// @var CycleOptions::param_min_open
  /// param_min itself is excluded (no point on that edge).
  /// @var CycleOptions::param_max_open
  /// param_max itself is excluded (no point on that edge).
  bool param_min_open = false, param_max_open = false;
  double period_max = std::numeric_limits<double>::infinity();  ///< stop beyond this period
  /// Chord iterations: once the scaled update is below chord_below and still contracting fast,
  /// Newton reuses the last factorised Jacobian (only the residual is evaluated); 0: never.
  double chord_below = 1e-3;
  int adapt_every = 3;            ///< adapt the mesh every this many steps (0: never)
  double adapt_floor = 0.05;      ///< density floor of the mesh adaptation (collocation.hpp)
  double param_scale = 1;         ///< mu_s
  double period_scale = 0;        ///< T_s (0: the first period)
  std::vector<double> state_scale;  ///< s, one per component (empty: all 1)
  bool detect = true;             ///< detect and refine special points
  double fold_noise = 1e-6;       ///< |d mu/ds| below this is noise for fold detection
  int refine_max_iter = 16;       ///< special points: trials of the locator per special point
  double refine_tol = 1e-6;       ///< special points: bracket width in s relative to the step
  bool keep_orbits = false;       ///< store every orbit in CycleBranch::orbits
  /// Grazing test function of an orbit and its measured point (extrema filled; empty: none).
  /// A zero crossing is a `grazing` point.
  std::function<double(const PeriodicOrbit&, const CyclePoint&)> grazing;
  /// Contacts that stick: the reversal test of an orbit and its measured point, the smallest
  /// (|F_c| - F_S,c) / F_S,c over the crossings of v_r,c = 0 (slip reversals), F_c the force that
  /// would hold contact c stuck there (NaN without a crossing; empty: none). A zero crossing is a
  /// `crossing_sliding` point: below it the contact sticks at its reversal instead of crossing
  /// (di Bernardo, Kowalczyk, Nordmark, Physica D 170 (2002) 175, "crossing-sliding"), and with
  /// stop_at_grazing the branch ends there as at a grazing.
  std::function<double(const PeriodicOrbit&, const CyclePoint&)> reversal;
  /// Called with every accepted point (progress reporting; the library itself never prints).
  std::function<void(const CyclePoint&)> on_point;
  /// Multipliers count as unreliable (period-doubling and torus tests skipped) when the computed
  /// trivial multiplier is farther than this from 1.
  double trivial_tol = 1e-2;
  /// The field's switching functions g(w, mu, out) (its kinks, e.g. v_r = 0 of each contact);
  /// empty: a smooth field. With them the orbit's crossings of the switching surfaces are segment
  /// ends (collocation_problem.hpp, docs/periodic.md "Segments"): their times are unknowns of
  /// Newton's method with one event condition g_c(u(t_k), mu) = 0 each, so that no polynomial
  /// straddles a kink (the order 2m comes back), and the monodromy matrix has a saltation matrix
  /// at each.
  std::function<void(const Eigen::VectorXd& w, double mu, Eigen::VectorXd& out)> switching;
  /// A point's crossings are its segment ends when each is within kink_tol of its anchor (t in
  /// [0, 1]); else the point is re-solved on a mesh anchored on them (the segment sequence
  /// changed during the step), at most kink_passes times.
  double kink_tol = 1e-9;
  /// End the branch at its first grazing or crossing-sliding point (status grazing_stop, the
  /// located orbit its last point and CycleBranch::last): a model whose contacts stick there goes
  /// on as a hybrid cycle.
  bool stop_at_grazing = false;
  int kink_passes = 6;            ///< re-solves on crossing-anchored meshes per point (see kink_tol)
  /// A forced field (ForcingInfo, model/parameters.hpp): the state time_state (the last one) is
  /// the time, dt/dt = 1, and the period is fixed by the forcing, T = period_multiple *
  /// forced_period(mu) (forced_period also gives dT/dmu into its second argument). The rows of
  /// the system change (docs/periodic.md "Forced responses"): t(0) = 0 replaces the time's
  /// periodicity (its collocation gives t(1) = T exactly), T = k T_f(mu) the phase condition; the
  /// multipliers are those of the other states (no trivial one). time_state < 0: autonomous.
  int time_state = -1;
  int period_multiple = 1;  ///< k: a response of k forcing periods (forced fields; see time_state)
  /// T_f(mu) of a forced field, and dT_f/dmu into *dperiod (see time_state).
  std::function<double(double mu, double* dperiod)> forced_period;
  /// Per point, the orbit re-solved on the halved mesh (every other point, the crossings kept):
  /// the differences are the point's error estimates (CyclePoint::period_error, ...).
  bool error_estimate = true;
};

/// One point of a cycle branch.
struct CyclePoint {
  double param = 0;   ///< the parameter mu
  double period = 0;  ///< T [s]
  /// @var CyclePoint::max
  /// Extrema of each component over the cycle: times on the collocation polynomial, values by a
  /// Gauss step from the mesh point before each (order 2m, like the period). max: the maxima.
  /// @var CyclePoint::min
  /// The minima of each component over the cycle (see max).
  Eigen::VectorXd max, min;
  std::vector<std::complex<double>> multipliers;  ///< all dim multipliers, decreasing modulus
  int trivial = -1;            ///< index of the trivial multiplier (the one closest to 1; -1:
                               ///< none, a forced response)
  double trivial_error = 0;    ///< |trivial multiplier - 1| (accuracy indicator)
  bool stable = false;         ///< all nontrivial multipliers inside the unit circle
  double param_rate = 0;       ///< d mu / ds (tangent); sign change = fold
  /// The grazing test function (CycleOptions::grazing) at this point; NaN without one.
  double grazing_value = std::numeric_limits<double>::quiet_NaN();
  /// The reversal test (CycleOptions::reversal) at this point; NaN without one or without a
  /// crossing.
  double reversal_margin = std::numeric_limits<double>::quiet_NaN();
  double ds = 0;               ///< the step that reached this point
  int newton_iterations = 0;   ///< the corrector's iterations at this point
  int ntst = 0;                ///< mesh intervals N of its orbit
  /// Error estimates (CycleOptions::error_estimate): |value - the value on the halved mesh|. When
  /// the error behaves like C h^p with p >= 1 this bounds it (it is (2^p - 1) times the error),
  /// down to what the Newton tolerance leaves (about 1e-11 s in the period of S3 at the default 1e-10);
  /// NaN when not estimated (ntst < 4, or the coarse solve failed).
  double period_error = std::numeric_limits<double>::quiet_NaN();
  /// @var CyclePoint::max_error
  /// The error estimate of max, per component (empty: none).
  /// @var CyclePoint::min_error
  /// The error estimate of min, per component (empty: none).
  Eigen::VectorXd max_error, min_error;
  double grazing_error = std::numeric_limits<double>::quiet_NaN();  ///< of grazing_value
  /// Hybrid cycles (set-valued contacts that stick): the segments from the first event, and the
  /// number of multipliers that are exactly zero (a stick phase removes that many directions;
  /// they are listed as 0). Empty and 0 for a smooth cycle.
  std::vector<CycleSegment> segments;
  int zero_multipliers = 0;    ///< multipliers exactly zero (see segments)
  int crossings = 0;          ///< crossings of the switching surfaces on the orbit
  double kink_offset = 0;     ///< the largest distance of a crossing from its segment end (t in [0, 1])
};

/// A special point of a cycle branch: a fold, a period doubling, a torus bifurcation, a grazing or
/// a change of a hybrid cycle's segments.
struct CycleSpecialPoint {
  CycleEvent type{};  ///< what happens there
  CyclePoint point;   ///< the located point (refined: the test function zero)
  std::size_t after = 0;     ///< index in CycleBranch::points of the point before it
  bool refined = false;      ///< the test function was driven to zero (else: the bracket's best)
};

/// A branch of periodic orbits: its points in order, its special points, why it ended and what it
/// cost.
struct CycleBranch {
  CycleStatus status = CycleStatus::start_failed;  ///< why the branch ended
  std::string message;             ///< the status's detail, for people
  std::vector<CyclePoint> points;  ///< the accepted points, in order along the branch
  std::vector<CycleSpecialPoint> special;  ///< in order along the branch
  std::vector<PeriodicOrbit> orbits;  ///< with keep_orbits
  PeriodicOrbit last;  ///< the orbit of the last point (at grazing_stop: the grazing orbit)
  /// @var CycleBranch::steps
  /// Accepted continuation steps.
  /// @var CycleBranch::rejected
  /// Rejected continuation steps.
  /// @var CycleBranch::newton_iterations
  /// Newton iterations of the corrector.
  /// @var CycleBranch::factorizations
  /// Factorisations of the collocation Jacobian.
  int steps = 0, rejected = 0, newton_iterations = 0, factorizations = 0;
  int estimate_iterations = 0;  ///< Newton iterations of the error estimates (also factorizations)
  double seconds = 0;  ///< wall time [s]
};

/// Result of a fixed-parameter solve (solve_cycle_at).
struct CycleSolve {
  bool converged = false;  ///< Newton converged
  PeriodicOrbit orbit;     ///< the cycle
  CyclePoint point;        ///< its measures (multipliers, extrema, ...)
};

/// A cycle of the branch through `base` (the other parameters fixed, mu free) on a hyperplane
/// across it (solve_cycle_section): the orbit, its measured point (multipliers, grazing value, and
/// param_rate = d mu / d s) and the branch's tangent there, d(nodes, period, mu) / d s, on the
/// orbit's mesh.
struct CycleSectionSolve {
  bool converged = false;  ///< Newton converged
  PeriodicOrbit orbit;     ///< the cycle
  CyclePoint point;        ///< its measured point
  PeriodicOrbit tangent;   ///< d(nodes, period, mu) / d s on the orbit's mesh
};

/// @throws InputError naming the option for values out of range.
void validate(const CycleOptions& opt, int dim);

}  // namespace stickslip
