// A simulation as a user asks for it - the options of `stickslip simulate` and the keyword
// arguments of Python's stickslip.simulate - with its field table (requests/field.hpp), checked
// once by validate() and run by run() (integrate/attractor.hpp).
//
// Defaults: the model's initial state (for the belt the paper's, x0 = 0.01 m, y0 = v_b, z0 =
// 1.1e-5 m; docs/model.md), t in [0, 100] s, rtol 1e-8, the automatic method choice, one output
// row per accepted step. The initial state is given by state name (`initial`: {"x_2=0.01"}), or,
// for models with states named x, y and z, by x0, y0, z0.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/parameters.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// Everything simulate() needs, from a checked request.
struct SimulateSetup {
  Eigen::VectorXd w0;          ///< the initial state (at t = 0)
  double t_end = 0.0;          ///< the end time [s]
  IntegrateOptions integrate;  ///< the integration's options
  AttractorOptions attractor;  ///< how the attractor is decided
  double stick_threshold = 0.0;  ///< the one used [m/s]
  int user_sections = 0;         ///< events with a section index below this are the user's
};

/// One simulation as `stickslip simulate` and Python's stickslip.simulate take it (fields()).
struct SimulateRequest {
  /// @var SimulateRequest::x0
  /// Initial displacement [m] (unset: the model's initial state; see z0).
  /// @var SimulateRequest::y0
  /// Initial velocity [m/s] (unset: the model's initial state; see z0).
  std::optional<double> x0, y0, z0;  ///< [m, m/s, m]; unset: the model's initial state
  std::vector<std::string> initial;  ///< NAME=VALUE per state (after x0, y0, z0)
  double t_end = 100.0;              ///< [s], > 0 (the run starts at t = 0)
  double rtol = 1e-8;                ///< 1e-14 .. 1e-2
  std::string method = "auto";       ///< method_from_name (integrator.hpp)
  double output_step = 0.0;          ///< [s]; 0: every accepted step
  std::size_t max_rows = 1'000'000;  ///< limit of time-series rows
  double cycle_tol = 1e-6;           ///< returns agree to this for a converged cycle
  std::optional<double> stick_threshold;  ///< [m/s]; unset: 1e-2 |v_b|
  double transient = 0.0;            ///< [s] returns before this are not used
  bool stop_when_converged = false;  ///< stop once the attractor is decided
  long long max_steps = 50'000'000;  ///< accepted steps allowed
  std::vector<std::string> sections; ///< user Poincare sections, STATE:VALUE:DIRECTION

  static const FieldTable<SimulateRequest>& fields();  ///< the request's fields (field.hpp)
  /// Check the request and build the options. @throws RequestError naming the field, its value
  /// and the allowed range (e.g. "--rtol 1 is out of range (allowed: 1e-14 <= rtol <= 1e-2)").
  SimulateSetup validate(const Parameters& p) const;
  /// simulate() (integrate/attractor.hpp) of p's model from s.w0 at t = 0 to s.t_end.
  SimulationResult run(const Parameters& p, const SimulateSetup& s) const;
};

/// Parse "STATE:VALUE:DIRECTION" (a state name of the model, e.g. x, y or z for the belt; a finite
/// value; direction +1, -1 or 0), e.g. "x:0.012:+1". @throws RequestError about `sections`.
Section parse_section(const std::string& text, const ModelInfo& model);

/// The initial state from the model's default and x0, y0, z0 and NAME=VALUE assignments, for the
/// request whose fields are `fields` (x0, y0, z0, initial). @throws RequestError naming the field
/// and the valid state names.
Eigen::VectorXd initial_state_of(const Parameters& p, const std::optional<double>& x0,
                                 const std::optional<double>& y0, const std::optional<double>& z0,
                                 const std::vector<std::string>& initial,
                                 const std::vector<FieldInfo>& fields);

/// Kind of an event of a simulation: 0 a contact's v_r = 0 crossing, 1 a return to the
/// attractor's own section (x = x_e upward), 2 a user section (its index in
/// SimulateRequest::sections), 3 another kink of the field (e.g. the elasto-plastic stick edge).
int event_kind(const Event& e, int user_sections, int contacts);

}  // namespace stickslip
