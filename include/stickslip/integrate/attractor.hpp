// What a trajectory of a model settles on: an equilibrium (the model's, for the belt the sliding
// equilibrium, docs/model.md Eqs. 4, 5, or another one found on the way), a periodic orbit (the
// stick-slip or Hopf cycle), or neither within the time allowed.
//
// Method (docs/integration.md): the trajectory is integrated (integrate/integrator.hpp) with the
// Poincare section x = x_e crossed upward (dx/dt > 0; x is the model's first state, x_1 for a
// chain; without a model equilibrium x = x(t0)). Successive returns w_k are compared in the
// physical scales s = physical_scales(p):  d_k = max_i |w_k,i - w_(k-m),i| / s_i.
//
// Cycle: of multiplicity m (m returns per period, m = 1..max_multiplicity) when d_k and d_(k-1)
// are below cycle_tol and the extrapolated remaining drift d_k r / (1 - r), r = d_k / d_(k-1), is
// below cycle_tol too. A cycle accepted at m is reported at the smallest divisor q of m at which
// each of the last m returns agrees with the one q before it to cycle_tol: returns at noise level
// give ratios r near 1 that can fail the drift test at the true multiplicity while passing at a
// multiple, and a period-1 cycle must not be reported as period 2.
//
// Equilibria: the model's (closed form or Newton from its guess), and those found while the
// trajectory settles: when its speed in the state scales, max_i |w1_i - w0_i| / (s_i h) over an
// accepted step, has dropped to a tenth of the fastest seen (then by each further factor 10),
// away from the linear regime (distance 1e-2) of every known equilibrium, one Newton step on the
// AD Jacobian at the current state predicts the distance to the nearest root; below 1e-2, Newton
// from there (model/concept.hpp, newton_equilibrium) converges to it, and a root not yet known
// (distance 1e-6) is added with its stability. The trajectory is classified against all of them:
// an equilibrium is reached when max_i |w_i - w_e,i| / s_i < equilibrium_tol, or when, at the last
// four returns, that distance is below 1e-2 (the linear regime) and shrinks geometrically with a
// consistent ratio r < 1; only a linearly stable equilibrium (Re lambda < 0 for every eigenvalue
// of the AD Jacobian at w_e) can be reached. SimulationResult::equilibrium_reached says which.
//
// Measures over one converged period (between the returns k-q and k): period T [s], amplitude of
// x (half peak-to-peak) [m], the extremes of every state (at the zeros of its time derivative on
// the dense output, located in every step from end to end: the derivative is the state's rate
// state where the model names one (x -> y = dx/dt), else the derivative of the dense output), min
// v_r [m/s] (the smallest relative velocity of any contact, at the sample points and those
// extremes), the number of v_r = 0 crossings per period (all contacts), and the fraction of the
// period during which some contact sticks, |v_r| < stick_threshold (default 1e-2 |v_b|, the
// model's stick speed).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "stickslip/integrate/integrator.hpp"

namespace stickslip {

/// What a trajectory settled on: an equilibrium, a cycle, or neither within the time allowed.
enum class AttractorKind { equilibrium, cycle, undecided };
/// "equilibrium", "cycle", "undecided".
std::string_view attractor_name(AttractorKind k);

/// How a simulation decides its attractor (see the file comment).
struct AttractorOptions {
  double cycle_tol = 1e-6;        ///< relative (to physical scales) agreement of returns
  double equilibrium_tol = 1e-6;  ///< relative distance to the equilibrium
  int max_multiplicity = 4;       ///< period-m cycles, m = 1..max_multiplicity
  double transient = 0.0;         ///< [s] returns before t0 + transient are not used
  bool stop_when_converged = true;  ///< stop the integration once the attractor is decided
  /// |v_r| below this counts as sticking [m/s]; NaN: 1e-2 |v_b|.
  double stick_threshold = std::numeric_limits<double>::quiet_NaN();
  /// The linear rule (attractor_impl.hpp): section returns in the linear regime (distance below
  /// 1e-2) that decay at the leading eigenvalue's rate, exp(Re lambda_1 dt) within 10 % in the
  /// logarithm, twice in a row, decide the equilibrium without waiting for equilibrium_tol (basin
  /// stability and attractor maps turn it on; simulate's default is off).
  bool linear_rate_decides = false;
};

/// The measures of a converged cycle over one period (see the file comment).
struct CycleMeasures {
  double period = 0.0;      ///< [s]
  double amplitude = 0.0;   ///< (x_max - x_min) / 2 [m] of the first state
  /// @var CycleMeasures::state_min
  /// The minimum of each state over the period.
  /// @var CycleMeasures::state_max
  /// The maximum of each state over the period.
  Eigen::VectorXd state_min, state_max;
  double min_vr = 0.0;      ///< [m/s]
  double stick_fraction = 0.0;  ///< share of the period with some |v_r| < stick threshold
  int switchings = 0;       ///< contact crossings v_r = 0 per period
  int multiplicity = 1;     ///< section returns per period
  double return_gap = 0.0;  ///< d_k at convergence (see file comment)
  Eigen::VectorXd section_state;  ///< state at the last return (start of a continuation)
  double section_time = 0.0;  ///< time of the last return [s]
  double x_min() const { return state_min.size() ? state_min[0] : 0.0; }  ///< the first state's minimum
  double x_max() const { return state_max.size() ? state_max[0] : 0.0; }  ///< the first state's maximum
};

/// An equilibrium a simulation classified against: the model's, or one found by Newton from the
/// trajectory (file comment).
struct KnownEquilibrium {
  Eigen::VectorXd state;    ///< the equilibrium w_e
  bool stable = false;      ///< every eigenvalue of the AD Jacobian has Re lambda < 0
  bool from_model = false;  ///< the model's equilibrium (SimulationResult::equilibrium)
};

/// The outcome of simulate(): the integration and the attractor it settled on.
struct SimulationResult {
  IntegrationResult integration;  ///< the run (status, final state, counters, events, samples)
  AttractorKind attractor = AttractorKind::undecided;  ///< equilibrium, cycle or undecided
  CycleMeasures cycle;            ///< valid when attractor == cycle
  Eigen::VectorXd equilibrium;    ///< the model's equilibrium (NaN where it has none)
  /// The equilibrium the trajectory reached (attractor == equilibrium; else empty): the model's
  /// or one found on the way.
  Eigen::VectorXd equilibrium_reached;
  std::vector<KnownEquilibrium> equilibria;  ///< the model's first (if it has one), then those found
  double equilibrium_distance = 0.0;  ///< max_i |w_i - w_e,i| / s_i at the end (the model's w_e)
  double decided_at = 0.0;        ///< [s] time the attractor was decided
  bool decided_by_linear_rate = false;  ///< by AttractorOptions::linear_rate_decides' rule
  int returns = 0;                ///< section returns seen
  std::string message;            ///< how the attractor was decided, or why the integration failed
};

/// Integrate p's model from (t0, w0) to t_end and classify the attractor (see file comment). The
/// section x = x_e upward is added to options.sections (as the last section).
/// @throws InputError as integrate(), and for attractor options out of range.
SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                          const IntegrateOptions& options, const AttractorOptions& attractor = {});

/// The model's default initial state (for the belt the paper's: x0 = 0.01 m, y0 = v_b, z0 =
/// 1.1e-5 m, Figs. 5-7).
Eigen::VectorXd paper_initial_state(const Parameters& p);

/// @throws InputError for attractor options out of range.
void validate(const AttractorOptions& a);

}  // namespace stickslip
