// Brute-force bifurcation diagram: the attractor of a model at each value of one parameter, by
// simulation (integrate/attractor.hpp), with continuation from point to point.
//
// Each value mu_j of the grid (from, to, n points, linear spacing) starts from the attractor found
// at mu_(j-1) (the last section return of a cycle, or the final state), so that coexisting
// attractors show up as hysteresis between a sweep up and a sweep down. The first point starts from
// `w0` (default: the model's initial state, for the belt the paper's). A point whose integration fails is recorded with its
// status and the sweep goes on from the last good start. Up and down sweeps are independent and
// run on separate threads.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "stickslip/integrate/attractor.hpp"

namespace stickslip {

/// The sweeps to run: up, down or both (two independent runs).
enum class SweepDirection { up, down, both };
/// @throws InputError for an unknown name ("up", "down", "both").
SweepDirection direction_from_name(std::string_view name);

/// The grid and the simulations of a sweep (see the file comment).
struct SweepOptions {
  std::string param = "sigma2";  ///< a parameter name (or alias) of the model
  /// @var SweepOptions::from
  /// The first grid value, in the parameter's unit.
  /// @var SweepOptions::to
  /// The last grid value, in the parameter's unit.
  double from = 40.0, to = 120.0;
  std::size_t n = 200;  ///< grid points, >= 2
  SweepDirection direction = SweepDirection::up;  ///< up, down or both sweeps
  double duration = 200.0;  ///< [s] simulated time allowed per point
  IntegrateOptions integrate;  ///< the integration of every point
  AttractorOptions attractor;  ///< how every point's attractor is decided
  std::optional<Eigen::VectorXd> w0;  ///< start of the first point (default: the model's initial state)
  int threads = 2;                  ///< 1: up and down one after the other
};

/// One grid point of a sweep: its attractor and the run that found it.
struct SweepPoint {
  double value = 0.0;  ///< the parameter's value
  bool up = true;      ///< of the sweep up (false: down)
  AttractorKind attractor = AttractorKind::undecided;  ///< equilibrium, cycle or undecided
  CycleMeasures cycle;  ///< valid for a cycle
  IntegrationStatus status = IntegrationStatus::success;  ///< how the integration ended
  bool failed = false;  ///< the integration did not reach its end or stop on a decision
  std::string message;  ///< the simulation's message (SimulationResult::message)
  Eigen::VectorXd start;  ///< the initial state of the point
  Eigen::VectorXd final_state;  ///< the state at the end of its run
  double t_end = 0.0;  ///< simulated time used [s]
  /// max_i |w_i - w_e,i| / s_i at the end, to the model's equilibrium (SimulationResult).
  double equilibrium_distance = 0.0;
  IntegrationStats stats;  ///< the integration's counters
};

/// The points of the sweeps up and down (one of them empty unless both were asked for).
struct SweepResult {
  std::vector<SweepPoint> up;    ///< in increasing parameter order
  std::vector<SweepPoint> down;  ///< in decreasing parameter order
};

/// Run the sweep. `progress` (may be empty) is called with the fraction done, from one thread at a
/// time. @throws InputError for bad options (n < 2, from == to, a grid value out of the
/// parameter's range, bad integration or attractor options).
SweepResult sweep(const Parameters& base, const SweepOptions& options,
                  const std::function<void(double)>& progress = {});

}  // namespace stickslip
