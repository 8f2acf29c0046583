// Time integration of the belt oscillator (MODEL.md, paper Eq. 6) with adaptive error control,
// dense output and events.
//
//   dw/dt = f(w),  w = (x, y, z),  f = belt_rhs(p, w)        x [m], y [m/s], z [m], t [s]
//
// Methods (docs/integration.md):
//   dopri5  explicit Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving
//           ODEs I, sec. II.5 and II.6): FSAL, 6 f evaluations per step, free 4th-order dense output
//           (Hairer's DOPRI5 coefficients), PI step controller (Gustafsson 1991), Hairer's stiffness
//           test h |f(y7) - f(y6)| / |y7 - y6| > 3.25.
//   rodas4  linearly implicit Rosenbrock 4(3) "RODAS" (Hairer & Wanner, Solving ODEs II, sec. IV.7):
//           L-stable and stiffly accurate, 6 f evaluations, one Jacobian and one 3x3 LU per step,
//           3rd-order dense output. The Jacobian is the AD Jacobian of belt_rhs (linear/jacobian.hpp),
//           never a hand-derived one.
//   rodas5p linearly implicit Rosenbrock 5(4) Rodas5P (Steinebach 2023, BIT 63:27): L-stable and
//           stiffly accurate, 8 f evaluations, one Jacobian and one 3x3 LU per step, 4th-order
//           dense output.
//   dop853  explicit Dormand-Prince 8(5,3) (Hairer, Norsett & Wanner I, sec. II.5 and II.10, the
//           dop853.f code): FSAL, 12 f evaluations per step, 7th-order dense output (3 more f
//           evaluations, computed only when events, observers or output need it), the error of
//           the embedded 5th-order solution (not Hairer's blend with the 3rd-order one, which
//           under-estimates on the stick-slip cycle), Hairer's controller with safety factor 0.8,
//           Hairer's stiffness test (threshold 6.1). On the belt oscillator its stages are built
//           from the stage form of f (belt_rhs_stage_form), which shortens the chain of
//           dependent operations from one stage to the next (same method, equal to rounding;
//           IntegrateOptions::fused_stages).
//   automatic  starts explicit with dop853 and switches to rodas4 (rodas5p when rtol <= 1e-8)
//           when the stiffness test fires
//           repeatedly and rodas4's steps then grow well beyond the explicit ones (a trial), and
//           back when h * rho(J) is small again (rho: spectral radius of the AD Jacobian).
//
// Error control: err = sqrt(mean_i (e_i / (atol_i + rtol max(|w0_i|, |w1_i|)))^2) <= 1 (Hairer's
// norm). The default absolute tolerances are rtol times the physical scale of each component:
// (F_S / k, max(|v_b|, v_s), F_S / sigma0) (see physical_scales()).
//
// Switching surface v_r = v_b - y = 0: |v_r| and, for delta = 1, the Stribeck curve have a kink
// there. Whenever a trial step changes the sign of v_r, the crossing is located on the trial step's
// dense output (TOMS 748) and the step is retried with the length that lands on the surface, so
// that every accepted step lies on one side of the kink (smooth) and the controller does not pay
// for the kink with rejections. A crossing is an event; an event function that is zero at the
// start (the paper's initial condition has v_r = 0) does not fire there.
//
// User events: Poincare sections w[component] = value with a direction.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/model/belt_oscillator.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// Which integration method. Names at the edges: "auto", "explicit" (= "dopri5"), "implicit"
/// (= "rodas4"), "dop853", "rodas5p".
enum class Method { automatic, dopri5, rodas4, dop853, rodas5p };

std::string_view method_name(Method m);
/// @throws InputError naming the unknown method and listing the valid names.
Method method_from_name(std::string_view name);

enum class IntegrationStatus {
  success,              ///< reached t_end
  stopped,              ///< the observer asked to stop (e.g. an attractor converged)
  step_size_underflow,  ///< the step fell below h_min
  max_steps,            ///< max_steps accepted steps without reaching t_end
  non_finite,           ///< the state became NaN or infinite and step reduction did not help
};
std::string_view status_name(IntegrationStatus s);

/// A Poincare section w[component] = value. direction: +1 counts upward crossings only, -1
/// downward only, 0 both.
struct Section {
  int component = 0;
  double value = 0.0;
  int direction = +1;
};

enum class EventKind { switching, section };

struct Event {
  EventKind kind = EventKind::switching;
  int index = 0;      ///< section index (0 for the switching surface)
  int direction = 0;  ///< +1: the event function went from negative to positive
  double t = 0.0;
  State<double> w{};
};

/// Run counters (every result carries them).
struct IntegrationStats {
  std::int64_t steps = 0;            ///< accepted steps
  std::int64_t rejected = 0;         ///< steps rejected by the error test
  std::int64_t landings = 0;         ///< steps shortened to land on v_r = 0 (not rejections)
  std::int64_t f_evals = 0;          ///< evaluations of belt_rhs
  std::int64_t jacobian_evals = 0;   ///< AD Jacobians
  std::int64_t lu_decompositions = 0;
  std::int64_t events = 0;           ///< events recorded (switching + sections)
  std::int64_t method_switches = 0;  ///< automatic explicit <-> implicit switches
  std::int64_t steps_explicit = 0;
  std::int64_t steps_implicit = 0;
};

enum class OutputMode { none, every_step, uniform };

struct IntegrateOptions {
  Method method = Method::automatic;
  double rtol = 1e-8;  ///< relative tolerance, allowed 1e-14 <= rtol <= 1e-2
  /// Absolute tolerance per component; a negative entry means rtol * physical_scales(p)[i].
  std::array<double, state_dim> atol{-1.0, -1.0, -1.0};
  double h_initial = 0.0;  ///< first step [s]; 0: Hairer's starting-step estimate
  bool fixed_step = false;  ///< constant step h_initial, no error control (order studies only)
  double h_max = std::numeric_limits<double>::infinity();  ///< [s]
  std::int64_t max_steps = 50'000'000;
  bool locate_switching = true;   ///< land on v_r = 0 and record switching events
  bool record_switching = true;   ///< keep switching events in the result (counted anyway)
  /// dop853 on the belt oscillator: the fused stage chain (belt_rhs_stage_form; the same method,
  /// results equal to rounding). false: the generic chain (tests and the ablation benchmark).
  bool fused_stages = true;
  std::vector<Section> sections;  ///< user events
  OutputMode output = OutputMode::none;
  double output_step = 0.0;  ///< [s], for OutputMode::uniform
  std::size_t max_samples = 1'000'000;  ///< bound on stored samples (uniform: checked up front)
};

/// The dense output of one accepted step on [t0, t0 + h]:
///   w(t0 + theta h) = r0 + theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) (r4
///                     + theta (r5 + (1 - theta) (r6 + theta r7))))))
/// (Hairer's form; dop853: order 7, dopri5: order 4 with r5 = r6 = r7 = 0, rodas4: order 3 with
/// r4 = ... = r7 = 0, rodas5p: order 4 with r5 = r6 = r7 = 0).
struct DenseStep {
  double t0 = 0.0;
  double h = 0.0;
  std::array<State<double>, 8> r{};
  State<double> at_theta(double theta) const;
  State<double> operator()(double t) const { return at_theta((t - t0) / h); }
  double t1() const { return t0 + h; }
};

/// What an observer sees after each accepted step: the step's dense output, its end points and the
/// events that fired in it (in time order).
struct StepView {
  const DenseStep& dense;
  const State<double>& w0;
  const State<double>& w1;
  const std::vector<Event>& events;
  Method method;  ///< method that took the step (dopri5, dop853, rodas4 or rodas5p)
};
/// Return false to stop the integration (status `stopped`).
using StepObserver = std::function<bool(const StepView&)>;

struct Sample {
  double t = 0.0;
  State<double> w{};
};

struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::success;
  std::string message;
  double t = 0.0;       ///< time reached [s]
  State<double> w{};    ///< state reached
  IntegrationStats stats;
  std::vector<Event> events;
  std::vector<Sample> samples;
  bool samples_truncated = false;  ///< every_step output hit max_samples
  Method last_method = Method::dopri5;
  double last_step = 0.0;  ///< last accepted step [s]
  bool ok() const {
    return status == IntegrationStatus::success || status == IntegrationStatus::stopped;
  }
};

/// Physical scale of each state component: (F_S / k, max(|v_b|, v_s), F_S / sigma0).
State<double> physical_scales(const Parameters& p);

/// Integrate from (t0, w0) to t_end.
/// @throws InputError for a non-finite w0, t_end <= t0 or non-finite, rtol out of [1e-14, 1e-2],
///   a negative or non-finite atol, a bad section component or direction, a uniform output step
///   <= 0 or one that would give more than max_samples rows.
IntegrationResult integrate(const Parameters& p, const State<double>& w0, double t0, double t_end,
                            const IntegrateOptions& options, const StepObserver& observer = {});

/// A linear test system dw/dt = A w, integrated by the same methods, controller and event logic
/// (its "switching surface" is w[1] = switching_value). Closed-form solutions make it the oracle for
/// orders of accuracy and event times (tests/test_integrate.cpp). Absolute tolerances default to
/// rtol * scales.
struct LinearSystem {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  double switching_value = 0.0;
  State<double> scales{1.0, 1.0, 1.0};
};
IntegrationResult integrate(const LinearSystem& sys, const State<double>& w0, double t0,
                            double t_end, const IntegrateOptions& options,
                            const StepObserver& observer = {});

/// Spectral radius of the AD Jacobian of belt_rhs at w [1/s] (stiffness estimate).
double spectral_radius(const Parameters& p, const State<double>& w);

/// Find theta in [lo, hi] with g(dense.at_theta(theta)) = 0, given a sign change of g between lo
/// and hi (TOMS 748 to ~1e-15 relative in t). Used for events and by the attractor measures.
double locate_on_step(const DenseStep& dense, const std::function<double(const State<double>&)>& g,
                      double lo, double hi);

}  // namespace stickslip
