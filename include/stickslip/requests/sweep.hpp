// A brute-force sweep as a user asks for it - `stickslip sweep` and Python's stickslip.sweep -
// with its field table (requests/field.hpp): n values of `param` on [from, to], each point from
// the previous attractor (integrate/sweep.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/integrate/sweep.hpp"
#include "stickslip/model/parameters.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// A brute-force sweep as `stickslip sweep` and Python's stickslip.sweep take it (fields();
/// integrate/sweep.hpp).
struct SweepRequest {
  std::string param = "sigma2";      ///< the swept parameter (any parameter of the model)
  /// @var SweepRequest::from
  /// The first value.
  /// @var SweepRequest::to
  /// The last value.
  double from = 40, to = 120;
  std::size_t n = 200;               ///< >= 2
  std::string direction = "up";      ///< up, down or both
  double t_end = 200.0;              ///< [s] simulated time allowed per point, > 0
  double rtol = 1e-8;                ///< 1e-14 .. 1e-2
  std::string method = "auto";       ///< method_from_name (integrator.hpp)
  double cycle_tol = 1e-6;           ///< agreement of section returns for a converged cycle
  std::optional<double> stick_threshold;  ///< [m/s]; unset: 1e-2 |v_b|
  double transient = 0.0;            ///< [s]
  int threads = 2;                   ///< 1 or 2 (up and down on separate threads)
  /// @var SweepRequest::x0
  /// Initial displacement of the first point [m] (unset: the model's; see z0).
  /// @var SweepRequest::y0
  /// Initial velocity of the first point [m/s] (unset: the model's; see z0).
  std::optional<double> x0, y0, z0;  ///< start of the first point; unset: the model's
  std::vector<std::string> initial;  ///< NAME=VALUE per state
  long long max_steps = 50'000'000;  ///< accepted steps allowed per point

  static const FieldTable<SweepRequest>& fields();  ///< the request's fields (field.hpp)
  /// Check the request and build the sweep's options. @throws RequestError naming the field.
  SweepOptions validate(const Parameters& p) const;
  /// sweep() (integrate/sweep.hpp) from p with the checked options o.
  SweepResult run(const Parameters& p, const SweepOptions& o,
                  const std::function<void(double)>& progress = {}) const;
};

}  // namespace stickslip
