// Hybrid periodic orbits of models with set-valued (sticking) contacts: a stick-slip cycle as a
// sequence of segments, each with its contact modes and its own smooth field (model/
// contact_field.hpp), solved by collocation on every segment and continued in one parameter
// (docs/periodic.md, "Hybrid cycles").
//
// The multi-segment boundary value problem of COCO's hybrid-periodic-orbit toolbox (Dankowicz &
// Schilder, "Recipes for Continuation", SIAM 2013, ch. 4) and TC-HAT (Thota & Dankowicz, SIAM J.
// Appl. Dyn. Syst. 7 (2008) 1283-1322). Segment k (k = 0 .. S-1) has the modes m_k (each contact
// slipping with s = +-1 or stuck), duration T_k (an unknown) and its state u_k(tau), tau in [0, 1]
// (time t = T_k tau from the segment's start):
//     u_k'(tau) = T_k f_(m_k)(u_k(tau), mu)                      (collocation, each segment)
//     u_k(1) = u_(k+1)(0),  u_(S-1)(1) = u_0(0)                   (continuity, periodicity)
//     g_k(u_k(1), mu) = 0                                         (the event that ends segment k)
// where the one contact c whose mode changes from m_k to m_(k+1) gives the event:
//     slip -> stuck, or slip -> slip the other way:  g = v_r,c(u)             (v_r reaches 0)
//     stuck -> slip:  g = (F_S,c - |F_c(u)|) / F_S,c, F_c the required force in m_k (it reaches
//                     the static bound)
// The events fix the orbit's time shift, so there is no phase condition; the unknowns (the node
// values, the S durations, mu) and the equations balance with one more, the arclength condition
// of the continuation (or mu fixed). A forced field (its time t a state, dt/dt = 1: HybridSetup::
// time_state) replaces the time's periodicity by
//     t_(S-1)(1) - t_0(0) = k T_f(mu)                             (k forcing periods)
// with t_0(0), the forcing's phase at segment 0's event, an unknown; its multipliers are those
// of the monodromy matrix without the time's row and column (no trivial one). Each segment is collocated at the Gauss points on its own
// mesh (degree m, collocation.hpp); a stick segment of the belt block (x' = v_b, v' = 0) is a
// polynomial of degree 1, which the collocation represents exactly, so stick segments are
// collocated like the others (docs/decisions.md, "Hybrid cycles"). Newton's method on the whole
// system, sparse (Eigen's SparseLU: the segments couple only through their ends), with the
// Jacobian of each mode's field by automatic differentiation and the events' gradients and the
// parameter column by central differences.
//
// Floquet multipliers: the monodromy matrix M = S_(S-1) P_(S-1) ... S_0 P_0, P_k the segment's
// propagator from the linearised collocation (AUTO's condensation, interval by interval) and S_k
// the saltation matrix at the end of segment k (Leine & Nijmeijer, "Dynamics and Bifurcations of
// Non-Smooth Mechanical Systems", Springer 2004, Sec. 3.5; di Bernardo et al., "Piecewise-smooth
// Dynamical Systems", Springer 2008, Sec. 2.5):
//     S = I + (f_+ - f_-) grad g^T / (grad g . f_-)
// Entering stick, grad v_r . f_+ = 0 (the stuck field keeps v_r), so grad v_r^T S = 0: S is
// singular and a direction is removed; those multipliers are exactly zero, counted from the
// singular values of M (below 1e-10 of the largest) and reported as 0 with their number
// (CyclePoint::zero_multipliers), not as the rounding of the product.
//
// Sequence changes. After each accepted point the sequence is checked: every duration > 0, every
// slipping contact's s v_r > 0 inside its segments, every stuck contact's |F| < F_S inside its
// stick segments, and at every slip reversal the required force beyond F_S (else the contact
// would stick there). Where a check fails between two points, the parameter where it is zero is
// located (secant on mu with the hybrid system solved at fixed mu; to 1e-12 relative) and the
// branch ends there with status sequence_change; the caller goes on with the new sequence (a
// stick segment that vanishes: the pure-slip cycle of the smooth collocation; otherwise the cycle
// a simulation just past the change reaches). The change is a special point: grazing_sliding
// where a stick segment is born or vanishes at a tangency with v_r = 0 (Kuznetsov, Rinaldi &
// Gragnani, Int. J. Bifurcation Chaos 13 (2003) 2157), crossing_sliding where a reversal's required
// force reaches F_S (the crossing becomes a stick phase), else sequence_change with what changed.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/periodic_types.hpp"
#include "stickslip/integrate/contact_mode.hpp"
#include "stickslip/model/contact_field.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// One segment of a hybrid orbit.
struct HybridSegment {
  std::vector<ContactMode> modes;  ///< one per contact
  double duration = 0;             ///< [s]
  std::vector<double> mesh;        ///< its mesh on [0, 1]
  Eigen::MatrixXd nodes;           ///< n x (ntst ncol + 1) node values (unscaled)
  int ntst() const { return int(mesh.size()) - 1; }  ///< its mesh intervals
};

/// A hybrid periodic orbit: its segments in order (segment 0 starts at an event).
struct HybridOrbit {
  std::vector<HybridSegment> segments;  ///< in time order
  int ncol = 4;        ///< degree m of the polynomials
  double param = 0;    ///< the parameter mu
  double period() const;  ///< T [s], the sum of the segments' durations
  /// The orbit on one mesh over [0, 1] of the period (the segments' meshes joined), for output
  /// and for the smooth collocation when a stick segment has vanished.
  PeriodicOrbit joined() const;
};

/// The contact whose mode changes from segment a to segment b; -1 if none or several do.
int changed_contact(const HybridSegment& a, const HybridSegment& b);

/// A segment of duration at most this fraction of the period has vanished: the located point of a
/// sequence change, whose multipliers leave it out and whose new sequence is the orbit without it.
inline constexpr double vanished_fraction = 1e-7;

/// The orbit o without its segments of duration at most `fraction` of the period, neighbours of
/// equal modes joined into one segment (their meshes and nodes concatenated: the new sequence at
/// a change where a stick phase inside a slip, or a slip inside a stick phase, vanished). Where
/// the last and the first segment join, the last one's row `time_state` (>= 0: a forced
/// response's time) is shifted back by the period, so that it runs on into the first.
HybridOrbit without_vanished(const HybridOrbit& o, double fraction, int time_state = -1);

/// What the hybrid solver needs of a model at one parameter set.
struct HybridSetup {
  ContactField* field = nullptr;  ///< the model's contact fields (not owned)
  std::vector<double> base;   ///< every parameter's value
  std::size_t which = 0;      ///< the continuation parameter
  Eigen::VectorXd state_scale;  ///< the states' continuation scales
  double vr_scale = 1;        ///< a relative velocity's scale [m/s] (sequence checks)
  /// A forced field (CycleOptions::time_state): the state that is the time (dt/dt = 1), -1 for an
  /// autonomous one. Its periodicity row becomes t(end) - t(0) = period_multiple T_f(mu), the
  /// period fixed by the forcing (segment 0 still starts at an event: t(0), the forcing's phase
  /// there, is an unknown), and its row and column leave the monodromy matrix (no trivial
  /// multiplier).
  int time_state = -1;
  std::function<double(double, double*)> forced_period;  ///< T_f(mu) [s] (forced)
  int period_multiple = 1;                                ///< k of a period-k response (forced)
};

/// The hybrid orbit solved at fixed parameter `param` from `guess` (same segments and meshes);
/// converged orbit and its measured point.
struct HybridSolve {
  bool converged = false;  ///< Newton converged
  HybridOrbit orbit;       ///< the orbit
  CyclePoint point;        ///< its measured point
  std::string message;     ///< why not, when not converged
};
/// `adapt_passes`: the meshes adapted to the solution and solved again this many times.
HybridSolve solve_hybrid_at(const HybridSetup& s, const HybridOrbit& guess, double param,
                            const CycleOptions& opt, int adapt_passes = 2);

/// The sequence check of an orbit (file comment): its smallest value (negative: the sequence does
/// not hold) and what it measures.
struct SequenceCheck {
  double value = 0;   ///< the smallest measure (negative: the sequence does not hold)
  std::string what;   ///< "duration of segment k", ...
  /// What its zero is: grazing_sliding (a stick segment's duration, a slip touching v_r = 0
  /// inside), crossing_sliding (a reversal's required force at the static bound), else
  /// sequence_change.
  CycleEvent kind = CycleEvent::sequence_change;
  /// Every measure checked, in a fixed order for one segment sequence (value of each), so that
  /// the one that fails can be followed from point to point.
  std::vector<double> values;
  std::vector<std::string> whats;  ///< what each of values measures (as `what`)
  std::vector<CycleEvent> kinds;   ///< what each one's zero is (as `kind`)
  /// For each measure of a slip reversal's required force (its zero: a stop is born there), the
  /// segment the reversal follows; -1 for the other measures.
  std::vector<int> reversal_after;
  std::vector<int> reversal_contact;  ///< the contact of each such measure (as reversal_after)
  /// For each measure of a segment's duration, that segment; -1 for the other measures.
  std::vector<int> duration_of;
  std::size_t worst = 0;  ///< the index of the smallest
};
/// The sequence check of the orbit o (see SequenceCheck).
SequenceCheck check_sequence(const HybridSetup& s, const HybridOrbit& o);

/// The branch of hybrid orbits from `start` (converged or nearly so) in the direction of
/// opt.param_end, recorded as CyclePoints with their segments. Ends: reached_end, parameter_bound,
/// max_steps, step_too_small, period_limit, or sequence_change with the located orbit in
/// `last_orbit` (and as the branch's last point and special point).
struct HybridBranch {
  CycleBranch branch;      ///< the points, special points, status and counters
  HybridOrbit last_orbit;  ///< the orbit of the last point (sequence_change: the located one)
  SequenceCheck change;    ///< sequence_change: the check at the located point (what reaches 0)
};
/// `direction` (+1, -1) is the parameter's direction of the first step; 0: towards opt.param_end.
HybridBranch continue_hybrid(const HybridSetup& s, const HybridOrbit& start, const CycleOptions& opt,
                             double direction = 0);

/// A hybrid orbit from one period of a simulation that sticks: from the state `w0` (at t = 0), the
/// transitions of the contacts' modes in [0, 2.2 period] give the segments of one period from
/// the first transition; each is sampled on a uniform mesh of its share of `ntst` intervals (at
/// least 4) from the integrator's dense output. Empty segments and `why` set when the simulation
/// has no mode changes or several contacts change at one instant.
HybridOrbit hybrid_orbit_from_simulation(const Parameters& p, const Eigen::VectorXd& w0,
                                         double period, int ntst, int ncol, double rtol,
                                         std::string& why);

}  // namespace stickslip
