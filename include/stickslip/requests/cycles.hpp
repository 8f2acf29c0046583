// A branch of periodic orbits from a Hopf point or from the cycle a simulation reaches, as
// `stickslip cycles` and Python's stickslip.cycles take it (bifurcation/cycles.hpp,
// docs/periodic.md), with its field table (requests/field.hpp). `to` has no default: the CLI
// requires it (require_given, after the config's [cycles] table), Python takes it as a required
// keyword argument; exactly one of from_hopf and from_simulation says where the branch starts.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A branch of cycles as `stickslip cycles` and Python's stickslip.cycles take it (fields();
/// bifurcation/cycles.hpp).
struct CyclesRequest {
  std::string param = "sigma2";     ///< the continuation parameter (any parameter of the model)
  std::optional<double> from_hopf;  ///< start at the Hopf point nearest this value
  bool from_simulation = false;     ///< start from the cycle a simulation reaches
  /// @var CyclesRequest::x0
  /// The simulation's initial state (from_simulation; simulate's fields): the model's initial
  /// state with x0, y0, z0 and NAME=VALUE assignments. x0: the displacement [m].
  /// @var CyclesRequest::y0
  /// The simulation's initial velocity [m/s] (see x0).
  /// @var CyclesRequest::z0
  /// The simulation's initial bristle deflection [m] (see x0).
  std::optional<double> x0, y0, z0;
  std::vector<std::string> initial;  ///< NAME=VALUE per state of the simulation's start
  double t_end = 1000.0;            ///< [s] longest simulation (from_simulation), > 0
  double to = std::nan("");         ///< end value of the parameter, finite
  int ntst = 200;                   ///< mesh intervals, 2 .. 20000
  int ncol = 4;                     ///< collocation points per interval, 2 .. 7
  /// @var CyclesRequest::ds
  /// The first arclength step (scaled units; see ds_max).
  /// @var CyclesRequest::ds_min
  /// The smallest step (see ds_max).
  double ds = 1e-2, ds_min = 1e-8, ds_max = 0.5;  ///< arclength steps, 0 < ds_min <= ds <= ds_max
  int max_steps = 2000;             ///< 1 .. 100000
  double newton_tol = 1e-10;        ///< 0 < newton_tol < 1e-2
  int adapt_every = 3;              ///< 0: never
  bool error_estimate = true;       ///< each point re-solved on the halved mesh
  double min_cos = 0.95;            ///< -1 < min_cos < 1
  bool no_figures = false;          ///< CLI only: no cycle_branch figure

  static const FieldTable<CyclesRequest>& fields();  ///< the request's fields (field.hpp)
  /// The continuation's options (param_end = to). @throws RequestError naming the field.
  CycleOptions validate() const;
  /// From the Hopf point of `param` nearest from_hopf (its errors about --from-hopf are about
  /// that field), or from the simulated cycle (from_simulation). `o` from validate(), with the
  /// front end's on_point.
  CycleRun run(const Parameters& p, const CycleOptions& o) const;
};

}  // namespace stickslip
