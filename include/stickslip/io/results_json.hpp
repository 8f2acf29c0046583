// JSON forms of the results (the public contract documented in docs/json.md). The CLI's summaries
// and the Python bindings use these same functions.
#pragma once

#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {

/// Complex numbers as [{re, im}, ...].
nlohmann::json complex_list_json(const std::vector<std::complex<double>>& v);

/// A state vector as an object keyed by the model's state names ({"x": .., "y": .., "z": ..}).
nlohmann::json state_json(const Eigen::VectorXd& w, const ModelInfo& model);

/// The model block of every summary: {name, options: {key: value}, states: [{name, unit}]}.
nlohmann::json model_json(const ModelInfo& model);

/// One parameter as {name, unit, default, range, description, aliases} (range: the allowed set as
/// text, e.g. "m > 0 kg", with the model's relations such as "Fs >= Fc").
nlohmann::json parameters_list_json(const ParameterSet& set);

/// `stickslip models --json`: {"models": [{name, description, options: [{name, description,
/// default, choices}], states: [{name, unit}], parameters: [...]}], "friction_laws": [{name,
/// description, source, parameters: [...]}]}; a model's states and parameters are those of its
/// default options.
nlohmann::json models_json();

/// analyze: status, message, equilibrium {state names}, jacobian (rows), characteristic (a_0 = 1
/// first), hurwitz (Delta_1..Delta_n), conditions, eigenvalues [{re, im}], stable (null when
/// status is not ok), failed_condition, verdict, routh_hurwitz_stable, eigenvalues_stable,
/// polynomial_error, polynomial_trusted.
nlohmann::json to_json(const LinearAnalysis& a, const ModelInfo& model);

/// hopf: hopf_points [{param, value, omega, transversality, eigenvalues, conditions,
/// first_lyapunov (null if not computable), criticality ("supercritical", "subcritical",
/// "degenerate", or null with first_lyapunov)}], rejected
/// [{param, value, reason, conditions}], evaluations; every point also crossing, simple,
/// unstable_others, liu_trusted, liu_agrees, detected_by, eigen_transversality, lyapunov_status;
/// the scan eigen_scan, eigen_evaluations, failed_samples.
nlohmann::json to_json(const HopfScan& s);
/// One Hopf point as in to_json(const HopfScan&).
nlohmann::json to_json(const HopfPoint& h);

/// The counters of a traced curve or chart (continuation.hpp): evaluations, newton_iterations,
/// steps, rejected.
nlohmann::json to_json(const ContinuationStats& s);

/// chart: x, y axes, boundaries [{kind, closed, end_status, points: [[x, y], ...]; Hopf branches
/// also first_lyapunov: [l1 or null per point], criticality: ["supercritical" | "subcritical" |
/// "degenerate" or null per point]}], the region counts (cells per label), and special_points
/// [{type: "bautin", x, y, omega, branch}], polynomial_trusted, degree, evaluations (of the
/// boundary functions) and stats (the tracing's counters).
nlohmann::json to_json(const StabilityChart& c, const ParameterSet& params);

/// eigen: param (as the range spells it), range {from, to, n}, branches [{branch (1-based),
/// max_re: the largest real part along the branch}], first and last [{re, im}] (the eigenvalues
/// at the first and the last sample).
nlohmann::json to_json(const EigenTrack& t);

/// hopf-curve: x, y (the names as given), end_status, closed, steps, points [{x, y, omega,
/// first_lyapunov, criticality}] (null where not computable), special_points [{type: "bautin",
/// x, y, omega}], stats.
nlohmann::json to_json(const HopfCurve& c, const std::string& x, const std::string& y);
/// {"curves": [{"type", "x", "y", "points": [{x, y, period, amplitude, min_vr, test, stable}],
/// "special_points": [{type, x, y}], "end": "backward/forward", "seed": {...}, "evaluations"}]}
/// (docs/json.md).
nlohmann::json to_json(const CycleCurve& c, const std::string& x, const std::string& y);

}  // namespace stickslip
