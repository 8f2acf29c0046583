// JSON forms of the simulation results (docs/json.md): the summaries of `stickslip simulate`,
// `sweep` and `cycles` without their `parameters` and `metadata` blocks. The CLI and the Python
// bindings (python/src/bind_simulate.cpp, bind_sweep.cpp, bind_cycles.cpp) both build their --json
// / to_json() from these functions, so the two agree key for key and digit for digit.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/sweep.hpp"

namespace stickslip {

/// Step, evaluation and event counters of one integration.
nlohmann::json stats_json(const IntegrationStats& s);
/// Measures of a converged cycle (period [s], amplitude [m], min v_r [m/s], the extremes of each
/// state as `<state>_min`, `<state>_max`, ...).
nlohmann::json cycle_json(const CycleMeasures& c, const ModelInfo& model);

/// simulate: initial_state, final_state {t, the states by name}, status, attractor, message, decided_at,
/// returns, equilibrium (the model's), equilibrium_distance, equilibrium_reached (only for an
/// equilibrium: the one reached, the model's or one found), cycle (only for a cycle), stats, method (the text
/// the caller gave), last_method, rtol, stick_threshold [m/s] (the one used), series_rows (=
/// samples), series_truncated.
nlohmann::json simulation_json(const SimulationResult& r, const Eigen::VectorXd& w0,
                               std::string_view method, double rtol, double stick_threshold,
                               const ModelInfo& model);

/// sweep: param, range {from, to, n}, direction and method (the caller's texts), t_end (=
/// options.duration), rtol, failed (count), points [{value, direction, attractor, failed, status,
/// message, t_used, final_state, stats, cycle (only for a cycle)}], up points first.
nlohmann::json sweep_json(const SweepResult& r, const SweepOptions& options,
                          std::string_view direction, std::string_view method,
                          const ModelInfo& model);

/// cycles: param (the caller's text), hopf (to_json(HopfPoint)), status, message, special_points
/// [{type, param, value, period, amplitude, min_vr, stable, refined}], points (count), counters,
/// options {ntst, ncol, ds, ds_min, ds_max, max_steps, newton_tol, adapt_every, to = param_end}.
nlohmann::json cycles_json(const CycleRun& r, std::string_view param, const CycleOptions& options);

}  // namespace stickslip
