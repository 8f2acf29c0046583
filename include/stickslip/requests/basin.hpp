// Basin stability and attractor maps as `stickslip basin` / `stickslip map` and Python's
// stickslip.basin / stickslip.map take them (integrate/basin.hpp), with their field tables
// (requests/field.hpp).
//
// Some fields belong to one front end. basin's initial states are a CSV file on the command line
// (initial_states_file, --initial-states) and an array in Python (initial_states). The CLI's
// checkpoint, resume and no_figures (and basin's plane, which picks the states of the CLI's
// basin figure) are CLI-only: Python runs a plan on threads in one call, with no checkpoint
// folder to resume from and no figures; an MPI job (mpirun) is the CLI's alone.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/integrate/basin.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A basin stability run as `stickslip basin` and Python's stickslip.basin take it (fields();
/// integrate/basin.hpp).
struct BasinRequest {
  std::size_t samples = 1000;            ///< per parameter value (ignored with initial states)
  long long seed = 1;                    ///< >= 0
  std::vector<std::string> box;          ///< NAME:LO:HI per boxed state
  std::string initial_states_file;       ///< CLI: CSV of initial states (header of state names)
  std::vector<Eigen::VectorXd> initial_states;  ///< Python: rows of an array
  std::optional<std::string> param;      ///< a parameter study: with from, to, n
  /// @var BasinRequest::from
  /// The study's first value.
  /// @var BasinRequest::to
  /// The study's last value.
  std::optional<double> from, to;
  std::size_t n = 11;                    ///< values of the study
  /// @var BasinRequest::t_end
  /// Simulated time allowed per sample [s]; a sample stops once decided.
  /// @var BasinRequest::rtol
  /// Relative tolerance, 1e-14 .. 1e-2.
  /// @var BasinRequest::match_tol
  /// Relative difference of period and amplitude below which two cycles are one attractor.
  double t_end = 500, rtol = 1e-8, match_tol = 1e-3;
  std::string method = "auto";           ///< method_from_name (integrator.hpp)
  std::size_t chunk = 32;                ///< samples per unit of work and of the checkpoint
  int threads = 0;                       ///< 0: all cores
  std::string checkpoint;                ///< CLI only
  bool resume = false;                   ///< CLI only
  std::string plane;                     ///< CLI only: A,B, the states of the basin figure
  bool no_figures = false;               ///< CLI only

  static const FieldTable<BasinRequest>& fields();  ///< the request's fields (field.hpp)
  /// Check the request and build the plan's options (initial states read from the file; threads
  /// 0 is every core). @throws RequestError naming the field.
  BasinOptions validate(const Parameters& p) const;
  /// The checked plan of `o` (validate's, threads possibly set by the front end); the plan's
  /// errors about a field's flag (--param, --box) are about that field.
  BasinPlan plan(const Parameters& p, const BasinOptions& o) const;
  /// The two states of the basin figure and the summary's "plane": `plane`, else the first two
  /// boxed states, else the first two states. @throws RequestError about `plane`.
  std::array<int, 2> plane_states(const ModelInfo& model) const;
};

/// An attractor map as `stickslip map` and Python's stickslip.map take it (fields();
/// integrate/basin.hpp).
struct MapRequest {
  /// @var MapRequest::x
  /// The x parameter.
  /// @var MapRequest::y
  /// The y parameter.
  std::string x = "sigma2", y = "vb";
  /// @var MapRequest::x_range
  /// The x range (A, B).
  /// @var MapRequest::y_range
  /// The y range (C, D).
  std::pair<double, double> x_range{0, 200}, y_range{0.0005, 0.005};
  /// @var MapRequest::nx
  /// Grid points in x (see ny).
  std::size_t nx = 41, ny = 31;          ///< 2 .. 100000 each, nx * ny <= 1e8
  /// @var MapRequest::log_x
  /// A logarithmic x axis.
  /// @var MapRequest::log_y
  /// A logarithmic y axis.
  bool log_x = false, log_y = false;
  bool continue_from_neighbour = false;  ///< each cell from the previous cell's attractor
  std::vector<std::string> initial;      ///< NAME=VALUE per state (others: the model's)
  /// @var MapRequest::t_end
  /// Simulated time allowed per cell [s]; a cell stops once decided.
  /// @var MapRequest::rtol
  /// Relative tolerance, 1e-14 .. 1e-2.
  double t_end = 500, rtol = 1e-8;
  std::string method = "auto";           ///< method_from_name (integrator.hpp)
  int threads = 0;                       ///< 0: all cores
  std::string checkpoint;                ///< CLI only
  bool resume = false;                   ///< CLI only
  bool no_figures = false;               ///< CLI only

  static const FieldTable<MapRequest>& fields();  ///< the request's fields (field.hpp)
  /// @throws RequestError naming the field.
  MapOptions validate(const Parameters& p) const;
  /// The checked plan (MapPlan: the chart's rules for the grid; its errors about --x-range,
  /// --y-range are about those fields).
  MapPlan plan(const Parameters& p, const MapOptions& o) const;
};

}  // namespace stickslip
