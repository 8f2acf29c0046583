// Time integration of a model's vector field with adaptive error control, dense output and events.
//
//   dw/dt = f(w)        (models/belt.hpp for the paper's belt oscillator: x [m], y [m/s], z [m], t [s])
//
// The parts (docs/integration.md), each in a header of its own:
//   steppers.hpp      one step of each method and its dense output:
//     dopri5  explicit Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving
//             ODEs I, sec. II.5 and II.6): FSAL, 6 f evaluations per step, free 4th-order dense
//             output (Hairer's DOPRI5 coefficients), Hairer's stiffness test h |f(y7) - f(y6)| /
//             |y7 - y6| > 3.25.
//     dop853  explicit Dormand-Prince 8(5,3) (Hairer, Norsett & Wanner I, sec. II.5 and II.10, the
//             dop853.f code): FSAL, 12 f evaluations per step, 7th-order dense output (3 more f
//             evaluations, computed only when events, observers or output need it), the error of
//             the embedded 5th-order solution (not Hairer's blend with the 3rd-order one, which
//             under-estimates on the stick-slip cycle), Hairer's stiffness test (threshold 6.1).
//             A model that offers the stage form of its field (models/belt.hpp with lugre) gets
//             the fused stage chain, which shortens the chain of dependent operations from one
//             stage to the next (same method, equal to rounding; IntegrateOptions::fused_stages).
//     rodas4  linearly implicit Rosenbrock 4(3) "RODAS" (Hairer & Wanner, Solving ODEs II, sec.
//             IV.7): L-stable and stiffly accurate, 6 f evaluations, one Jacobian and one LU per
//             step, 3rd-order dense output. The Jacobian is the AD Jacobian of the model's field
//             (model/concept.hpp), never a hand-derived one.
//     rodas5p linearly implicit Rosenbrock 5(4) Rodas5P (Steinebach 2023, BIT 63:27): L-stable and
//             stiffly accurate, 8 f evaluations, one Jacobian and one LU per step, 4th-order dense
//             output.
//   controllers.hpp   the error norm, the starting step and the step-size controllers: Gustafsson's
//             PI controller (dopri5), Hairer's dop853 controller, Hairer & Wanner's RODAS
//             controller with Gustafsson's predictive correction (rodas4, rodas5p).
//   events.hpp        switching surfaces (one per kink of the field: each contact's relative
//             velocity v_r and the model's other kinks) and Poincare sections, located on the
//             dense output by TOMS 748, as CVODE's root functions.
//   integrate_impl.hpp the driver: steps, landings, events, output, the automatic method choice.
//
// automatic: starts explicit with dop853 and switches to rodas4 (rodas5p when rtol <= 1e-8) when
// the stiffness test fires repeatedly and rodas4's steps then grow well beyond the explicit ones
// (a trial), and back when h * rho(J) is small again (rho: spectral radius of the AD Jacobian).
//
// Error control: err = sqrt(mean_i (e_i / (atol_i + rtol max(|w0_i|, |w1_i|)))^2) <= 1 (Hairer's
// norm). The default absolute tolerances are rtol times the physical scale of each component
// (the model's scales; for the belt (F_S / k, max(|v_b|, v_s), F_S / sigma0)).
//
// Switching surfaces: at a kink of the field (|v_r| in Eq. 1 at v_r = 0), an accepted step that
// crossed it would pay for the kink with rejections and lose order. Whenever a trial step changes
// the sign of a switching function, the earliest crossing is located on the trial step's dense
// output and the step is retried with the length that lands on the surface, so that every
// accepted step lies on one side of every kink. A crossing is an event; an event function that is
// zero at the start (the paper's initial condition has v_r = 0) does not fire there.
//
// Set-valued contacts (coulomb friction, model/contacts.hpp): each contact is in a mode, slipping
// in either direction or stuck, with the mode's smooth field (integrate/contact_modes.hpp). A
// mode's events (v_r = 0 while slipping, |required force| = F_S while stuck) end a step on the
// located crossing; the new modes are decided there (a linear complementarity problem when
// several contacts are at rest), every change is logged, the stepper restarts. Accumulating
// events are status zeno, an instant without consistent modes status mode_conflict.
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

#include "stickslip/integrate/contact_mode.hpp"
#include "stickslip/integrate/dense_output.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// Which integration method. Names at the edges: "auto", "explicit" (= "dopri5"), "implicit"
/// (= "rodas4"), "dop853", "rodas5p".
enum class Method { automatic, dopri5, rodas4, dop853, rodas5p };

/// "auto", "dopri5", "rodas4", "dop853", "rodas5p".
std::string_view method_name(Method m);
/// @throws InputError naming the unknown method and listing the valid names.
Method method_from_name(std::string_view name);

/// How an integration ended.
enum class IntegrationStatus {
  success,              ///< reached t_end
  stopped,              ///< the observer asked to stop (e.g. an attractor converged)
  step_size_underflow,  ///< the step fell below h_min
  /// a bound on the work was hit: max_steps accepted steps, or max_rejections rejected trial
  /// steps in a row, without reaching t_end (the message says which)
  max_steps,
  /// the field is not finite at the initial state (at once, before any step), or the state
  /// became NaN or infinite and step reduction down to h_min did not help; the message names
  /// the time and the first state or derivative that is not finite
  non_finite,
  zeno,                 ///< a contact's mode events accumulate (IntegrateOptions::zeno_events)
  mode_conflict,        ///< no consistent mode set of the contacts at an instant
};
/// The enumerator's name, e.g. "step_size_underflow".
std::string_view status_name(IntegrationStatus s);

/// A Poincare section w[component] = value. direction: +1 counts upward crossings only, -1
/// downward only, 0 both.
struct Section {
  int component = 0;   ///< the state component
  double value = 0.0;  ///< the section's level, in the component's unit
  int direction = +1;  ///< +1 upward, -1 downward, 0 both
};

/// A crossing of a switching function, or of a Poincare section.
enum class EventKind { switching, section };

/// An event: a crossing of switching function `index` (the model's order: contacts first), or of
/// section `index`.
struct Event {
  EventKind kind = EventKind::switching;  ///< a switching function or a section
  int index = 0;      ///< which switching function or section
  int direction = 0;  ///< +1: the event function went from negative to positive
  double t = 0.0;     ///< time of the crossing [s]
  Eigen::VectorXd w;  ///< state at the crossing
};

/// Run counters (every result carries them).
struct IntegrationStats {
  std::int64_t steps = 0;            ///< accepted steps
  std::int64_t rejected = 0;         ///< steps rejected by the error test
  std::int64_t landings = 0;         ///< steps shortened to land on a switching surface
  std::int64_t f_evals = 0;          ///< evaluations of the vector field
  std::int64_t jacobian_evals = 0;   ///< AD Jacobians
  std::int64_t lu_decompositions = 0;  ///< LU decompositions (implicit steps)
  std::int64_t events = 0;           ///< events recorded (switching + sections)
  std::int64_t method_switches = 0;  ///< automatic explicit <-> implicit switches
  std::int64_t steps_explicit = 0;   ///< accepted steps of dopri5 or dop853
  std::int64_t steps_implicit = 0;   ///< accepted steps of rodas4 or rodas5p
  std::int64_t transitions = 0;      ///< changes of a contact's mode (set-valued contacts)
};

/// Which samples an integration keeps: none, one per accepted step, or uniform in time.
enum class OutputMode { none, every_step, uniform };

/// How to integrate: method, tolerances, step bounds, events and output (docs/integration.md).
struct IntegrateOptions {
  Method method = Method::automatic;  ///< the method (automatic: the file comment)
  double rtol = 1e-8;  ///< relative tolerance, allowed 1e-14 <= rtol <= 1e-2
  /// Absolute tolerance per component (empty: rtol times the model's scales); a negative entry
  /// means rtol times that component's scale.
  std::vector<double> atol;
  double h_initial = 0.0;  ///< first step [s]; 0: Hairer's starting-step estimate
  bool fixed_step = false;  ///< constant step h_initial, no error control (order studies only)
  double h_max = std::numeric_limits<double>::infinity();  ///< [s]
  std::int64_t max_steps = 50'000'000;  ///< bound on accepted steps (status max_steps)
  /// Bound on rejected trial steps in a row (error test or a non-finite trial; status max_steps).
  /// Every rejection shrinks the step by at least 0.9 (0.25 after a non-finite trial), so a run
  /// reaches h_min long before this; it bounds the loop whatever the field does.
  std::int64_t max_rejections = 10'000;
  bool locate_switching = true;   ///< land on switching surfaces and record their events
  bool record_switching = true;   ///< keep switching events in the result (counted anyway)
  /// dop853 on a model with a stage form (the belt with lugre): the fused stage chain (the same
  /// method, results equal to rounding). false: the generic chain (tests and the ablation
  /// benchmark).
  bool fused_stages = true;
  std::vector<Section> sections;  ///< user events
  /// Samples to keep: none, one per accepted step (and the start), or every output_step.
  OutputMode output = OutputMode::none;
  double output_step = 0.0;  ///< [s], for OutputMode::uniform
  std::size_t max_samples = 1'000'000;  ///< bound on stored samples (uniform: checked up front)
  /// Zeno-like chatter of set-valued contacts: `zeno_events` mode events of one contact within
  /// `zeno_window` seconds end the run with status zeno (0: 1e-9 (t_end - t0)).
  int zeno_events = 20;
  double zeno_window = 0.0;  ///< [s] (see zeno_events)
};

/// What an observer sees after each accepted step: the step's dense output, its end points and the
/// events that fired in it (in time order).
struct StepView {
  const DenseStep& dense;            ///< the step's dense output
  const Eigen::VectorXd& w0;         ///< the state at the step's start
  const Eigen::VectorXd& w1;         ///< the state at its end
  const std::vector<Event>& events;  ///< the events of the step, in time order
  Method method;  ///< method that took the step (dopri5, dop853, rodas4 or rodas5p)
};
/// Return false to stop the integration (status `stopped`).
using StepObserver = std::function<bool(const StepView&)>;

/// Output samples: times and states, one row per sample (row-major: sample k is w[k * dim ..]).
struct SampleTable {
  int dim = 0;            ///< the state dimension: the length of a row
  std::vector<double> t;  ///< the sample times [s]
  std::vector<double> w;  ///< the states, row-major
  /// Models with set-valued contacts: the contacts' modes at each sample (row-major, `contacts`
  /// per row; the mode of the step the sample lies in), else empty.
  int contacts = 0;
  std::vector<ContactMode> modes;  ///< the modes, `contacts` per row (empty without contacts)
  std::size_t size() const { return t.size(); }  ///< the number of samples
  bool empty() const { return t.empty(); }       ///< no sample
  /// Append a sample: time [s] and `dim` state values.
  void push(double time, const double* state) {
    t.push_back(time);
    w.insert(w.end(), state, state + dim);
  }
  /// Append a sample with the contacts' modes (`contacts` of them; null: none).
  void push(double time, const double* state, const ContactMode* m) {
    push(time, state);
    if (m) modes.insert(modes.end(), m, m + contacts);
  }
  /// The modes of sample k, null if none are kept.
  const ContactMode* modes_at(std::size_t k) const {
    return modes.empty() ? nullptr : modes.data() + k * static_cast<std::size_t>(contacts);
  }
  /// The state of sample k (a view of its row).
  Eigen::Map<const Eigen::VectorXd> state(std::size_t k) const {
    return Eigen::Map<const Eigen::VectorXd>(w.data() + k * static_cast<std::size_t>(dim), dim);
  }
  /// Component i of sample k.
  double component(std::size_t k, int i) const { return w[k * static_cast<std::size_t>(dim) + i]; }
};

/// The outcome of integrate(): how the run ended, where, its counters, events and samples.
struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::success;  ///< how the run ended
  std::string message;  ///< why it ended early (empty for success)
  double t = 0.0;       ///< time reached [s]
  Eigen::VectorXd w;    ///< state reached
  IntegrationStats stats;  ///< the run's counters
  std::vector<Event> events;  ///< the events recorded, in time order
  SampleTable samples;  ///< the output samples (IntegrateOptions::output)
  bool samples_truncated = false;  ///< every_step output hit max_samples
  Method last_method = Method::dopri5;  ///< the method of the last step
  double last_step = 0.0;  ///< last accepted step [s]
  /// Set-valued contacts (docs/integration.md, "Contact modes"): every change of a contact's
  /// mode, in time order (kept when IntegrateOptions::record_switching, counted always), and the
  /// modes at the end.
  std::vector<ModeTransition> transitions;
  std::vector<ContactMode> final_modes;  ///< the contacts' modes at the end
  /// The run reached t_end or the observer stopped it.
  bool ok() const {
    return status == IntegrationStatus::success || status == IntegrationStatus::stopped;
  }
};

/// Physical scale of each state component of p's model (for the belt: (F_S / k, max(|v_b|, v_s),
/// F_S / sigma0)).
Eigen::VectorXd physical_scales(const Parameters& p);

/// Integrate p's model from (t0, w0) to t_end.
/// @throws InputError for a w0 of the wrong size or not finite, t_end <= t0 or non-finite, rtol
///   out of [1e-14, 1e-2], a negative or non-finite atol, a bad section component or direction,
///   a uniform output step <= 0 or one that would give more than max_samples rows.
IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                            const IntegrateOptions& options, const StepObserver& observer = {});

/// A linear test system dw/dt = A w, integrated by the same methods, controller and event logic
/// (its "switching surface" is w[1] = switching_value). Closed-form solutions make it the oracle for
/// orders of accuracy and event times (tests/test_integrate.cpp). Absolute tolerances default to
/// rtol * scales.
struct LinearSystem {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();  ///< the matrix A
  double switching_value = 0.0;  ///< the switching surface is w[1] = switching_value
  Eigen::Vector3d scales{1.0, 1.0, 1.0};  ///< physical scales of the components
};
/// Integrate the linear test system from (t0, w0) to t_end. @throws InputError as integrate().
IntegrationResult integrate(const LinearSystem& sys, const Eigen::VectorXd& w0, double t0,
                            double t_end, const IntegrateOptions& options,
                            const StepObserver& observer = {});

/// Spectral radius of the AD Jacobian of p's model at w [1/s] (stiffness estimate).
double spectral_radius(const Parameters& p, const Eigen::VectorXd& w);

/// Find theta in [lo, hi] with g(dense.at_theta(theta)) = 0, given a sign change of g between lo
/// and hi (TOMS 748 to ~1e-15 relative in t). Used for events and by the attractor measures.
double locate_on_step(const DenseStep& dense, const std::function<double(const Eigen::VectorXd&)>& g,
                      double lo, double hi);

}  // namespace stickslip
