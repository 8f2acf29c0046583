// The summary.json of each command that runs a request (requests/), assembled once for both
// front ends: the CLI writes it (summary.json under --out, --json), Python returns it from the
// result's to_json() (basin's dict is it, with arrays beside). Each is the command's results
// (results_json.hpp, integrate_json.hpp) with "model", "parameters" and "metadata"
// (metadata_json, output.hpp; `argv` is the command line, empty from Python). The keys are
// sorted (nlohmann::json's objects), so the text depends on the contents alone.
//
// The types are declared here, not included: a command includes only the results it writes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stickslip {

class Parameters;
struct LinearAnalysis;
struct HopfRequest;
struct HopfScan;
struct HopfCurveRequest;
struct HopfCurve;
struct CycleCurveRequest;
struct CycleCurve;
struct StabilityChart;
struct EigenTrack;
struct SimulateRequest;
struct SimulateSetup;
struct SimulationResult;
struct SweepRequest;
struct SweepOptions;
struct SweepResult;
struct CyclesRequest;
struct CycleOptions;
struct CycleRun;
struct BasinRequest;
class BasinPlan;
struct BasinResult;
struct MapRequest;
class MapPlan;
struct MapResult;

/// The command line of a run (empty from Python), written into the metadata.
using Argv = std::vector<std::string>;

/// The linear analysis (to_json(LinearAnalysis), results_json.hpp).
nlohmann::json analyze_summary(const Parameters& p, const LinearAnalysis& a, const Argv& argv);
/// The scan with the request's "param" and "range" {from, to, n, log}.
nlohmann::json hopf_summary(const Parameters& p, const HopfRequest& r, const HopfScan& scan, const Argv& argv);
/// The curve of special points of cycles, with the request's axes x and y.
nlohmann::json cycle_curve_summary(const Parameters& p, const CycleCurveRequest& r, const CycleCurve& c,
                                   const Argv& argv);
/// The Hopf curve, with the request's axes x and y.
nlohmann::json hopf_curve_summary(const Parameters& p, const HopfCurveRequest& r, const HopfCurve& c,
                                  const Argv& argv);
/// The stability chart (to_json(const StabilityChart&, const ParameterSet&), results_json.hpp).
nlohmann::json chart_summary(const Parameters& p, const StabilityChart& c, const Argv& argv);
/// The eigenvalue track.
nlohmann::json eigen_summary(const Parameters& p, const EigenTrack& t, const Argv& argv);
/// The simulation (simulation_json, integrate_json.hpp) with the request's method and rtol and the
/// setup's initial state and stick threshold.
nlohmann::json simulate_summary(const Parameters& p, const SimulateRequest& r, const SimulateSetup& s,
                                const SimulationResult& res, const Argv& argv);
/// The sweep (sweep_json, integrate_json.hpp) with the request's direction and method.
nlohmann::json sweep_summary(const Parameters& p, const SweepRequest& r, const SweepOptions& o,
                             const SweepResult& res, const Argv& argv);
/// The cycle branch (cycles_json, integrate_json.hpp) with the request's param and the options.
nlohmann::json cycles_summary(const Parameters& p, const CyclesRequest& r, const CycleOptions& o,
                              const CycleRun& run, const Argv& argv);
/// With "plane" (the request's plane_states), "processes" (of an MPI job, 1 without), "threads"
/// (per process) and metadata.seeds.
nlohmann::json basin_summary(const Parameters& p, const BasinRequest& r, const BasinPlan& plan,
                             const BasinResult& res, int processes, const Argv& argv);
/// The axes, "continue", the counts of each kind of cell, "equilibrium_where_linearly_unstable",
/// t_end, rtol, "processes" and "threads".
nlohmann::json map_summary(const Parameters& p, const MapRequest& r, const MapPlan& plan, const MapResult& res,
                           int processes, const Argv& argv);

}  // namespace stickslip
