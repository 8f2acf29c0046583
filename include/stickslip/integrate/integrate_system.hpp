// What the integrator's driver (integrate_impl.hpp) works on: a model bound to its parameters as
// the steppers' System (ModelSystem), the observer's view of a step inside the library, and the
// reports it makes. Templated on the model, like the driver (their speed needs the field inlined).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <utility>

#include "stickslip/integrate/integrator.hpp"
#include "stickslip/integrate/mode_events.hpp"
#include "stickslip/integrate/steppers.hpp"
#include "stickslip/model/concept.hpp"

namespace stickslip::integration {
/// What an observer inside the library sees after each accepted step (the fixed-size form of
/// StepView).
template <int Dim>
struct StepViewT {
  const DenseOutput<Dim>& dense;     ///< the step's dense output
  const Vec<Dim>& w0;                ///< the state at the step's start
  const Vec<Dim>& w1;                ///< the state at its end
  const std::vector<Event>& events;  ///< the events of the step, in time order
  Method method;                     ///< the method that took the step
  /// Set-valued contacts: their modes during the step (constant over it) and the number of mode
  /// changes at its start; nullptr and 0 for other models.
  const ContactMode* modes = nullptr;
  int mode_changes = 0;  ///< mode changes at the step's start (see modes)
};

/// An observer of the driver: a function and its context (no allocation, one indirect call per
/// step). One driver is instantiated per System whatever observes it (the attractor tracker,
/// a public StepObserver, none).
template <int Dim>
struct ObserverRef {
  bool (*fn)(void*, const StepViewT<Dim>&) = nullptr;  ///< the function, called with ctx
  void* ctx = nullptr;  ///< the observer's state
  /// fn(ctx, v): false stops the integration.
  bool operator()(const StepViewT<Dim>& v) const { return fn(ctx, v); }
  explicit operator bool() const { return fn != nullptr; }  ///< whether there is an observer
  /// The observer that calls f(view); f must outlive it.
  template <class F>
  static ObserverRef of(F& f) {
    return {[](void* c, const StepViewT<Dim>& v) { return (*static_cast<F*>(c))(v); }, &f};
  }
};

/// A model bound to its parameters: the System of the steppers. A model with set-valued
/// contacts (model/contacts.hpp) runs in contact modes (contact_modes.hpp): its field is the
/// current modes' field, its first switching functions are the modes' event functions.
template <class M>
struct ModelSystem {
  static constexpr int dim = M::dim;  ///< the model's state dimension (Eigen::Dynamic: run time)
  /// The model offers the fused stage form (models/belt.hpp: stage_form, scaled_vr, du_dlate).
  static constexpr bool has_stage_form = stickslip::detail::HasStageForm<M>;
  /// The model has set-valued contacts and runs in contact modes.
  static constexpr bool has_modes = stickslip::detail::HasSetValuedContacts<M>;
  using Model = M;         ///< the model type
  using State = Vec<dim>;  ///< the state vector
  const M* model;          ///< the model (not owned)
  ParamStore<double, M::num_params> p;  ///< its parameter values
  double du_dlate_ = 0.0;  ///< the model's du_dlate at p (has_stage_form only)
  /// The modes (shared by the copies the steppers hold); has_modes only.
  std::shared_ptr<ContactModes<M>> modes_;

  /// The model m (kept by pointer) at the parameter values `values`.
  ModelSystem(const M& m, const double* values) : model(&m), p(promote<double>(m, values)) {
    if constexpr (has_stage_form) du_dlate_ = m.du_dlate(p.data());
    if constexpr (has_modes)
      modes_ = std::make_shared<ContactModes<M>>(m, p.data(), state_scales(m, p.data()));
  }
  Eigen::Index n() const { return model->size(); }  ///< the state dimension n
  /// The name of state i (for messages).
  const std::string& state_name(Eigen::Index i) const { return model->info().states[std::size_t(i)].name; }
  /// f(w): the model's field, or the current modes' field.
  void rhs(const State& w, State& f) const {
    if constexpr (has_modes)
      modes_->field(w, f);
    else
      model->rhs(p.data(), w.data(), f.data());
  }
  /// df/dw of rhs at w, by automatic differentiation.
  Eigen::Matrix<double, dim, dim> jacobian(const State& w) const {
    if constexpr (has_modes)
      return forward_jacobian<dim>([&](const auto* wd, auto* fd) { modes_->field_t(wd, fd); },
                                   w.data(), model->size());
    else
      return state_jacobian(*model, p.data(), w.data());
  }
  int switching_count() const { return model->switching_count(); }  ///< the model's
  /// The model's switching functions at w; in contact modes, the first are the modes' event
  /// functions.
  void switching(const State& w, double* g) const {
    model->switching(p.data(), w.data(), g);
    if constexpr (has_modes) modes_->event_values(w, g);
  }
  void switching_scales(double* s) const { model->switching_scales(p.data(), s); }  ///< the model's
  /// The contacts' relative velocities first (the model's own switching functions).
  void relative_velocities(const State& w, double* g) const { model->switching(p.data(), w.data(), g); }
  /// The contacts' modes (has_modes only).
  ContactModes<M>& contact_modes() const
    requires(has_modes)
  {
    return *modes_;
  }
  /// The name of contact c's switching function (for messages).
  const std::string& contact_name(int c) const { return model->info().switching[std::size_t(c)].name; }
  /// The fused stage form of dop853 (Dop853Stepper): f = smooth - late e_y.
  void stage_form(const State& w, double u, State& f, double& smooth_y, double& late) const
    requires(has_stage_form)
  {
    const auto s = model->stage_form(p.data(), w.data(), u);
    f[0] = s.smooth[0];
    f[1] = s.smooth[1] - s.late;
    f[2] = s.smooth[2];
    smooth_y = s.smooth[1];
    late = s.late;
  }
  /// The scaled relative velocity u at velocity y (models/belt.hpp).
  double scaled_vr(double y) const
    requires(has_stage_form)
  {
    return model->scaled_vr(p.data(), y);
  }
  /// du/d(late) (models/belt.hpp), taken once at construction.
  double du_dlate() const
    requires(has_stage_form)
  {
    return du_dlate_;
  }
};

/// rodas4 or rodas5p.
inline bool is_implicit(Method m) { return m == Method::rodas4 || m == Method::rodas5p; }

/// True for a System in contact modes (ModelSystem of a model with set-valued contacts).
template <class Sys>
inline constexpr bool has_modes_v = requires { requires Sys::has_modes; };

/// The mode bookkeeping of a System without contact modes: nothing (compiled away).
struct NoModeEvents {
  /// Nothing to set up (the signature of ModeEvents).
  template <class Sys>
  NoModeEvents(const Sys&, const IntegrateOptions&, double, double) {}
  const ContactMode* modes() const { return nullptr; }  ///< no modes
  int count() const { return 0; }  ///< no contacts
};

/// The public (run-time-sized) view of an internal step, passed to a StepObserver.
template <int Dim>
bool call_public_observer(const StepObserver& observer, const StepViewT<Dim>& v) {
  DenseStep d;
  d.t0 = v.dense.t0;
  d.h = v.dense.h;
  for (int i = 0; i < 8; ++i) d.r[std::size_t(i)] = v.dense.r[std::size_t(i)];
  const Eigen::VectorXd w0 = v.w0, w1 = v.w1;
  return observer(StepView{d, w0, w1, v.events, v.method});
}

/// What is not finite, for a status message: "d(y)/dt = nan at t = 0 (x = -3, y = 0)" when the
/// field f is not finite at w, else "y = inf at t = 1.5" for the state w (a System with
/// state_name(i) names its states, others number them: w[1]).
template <class Sys, class State>
std::string non_finite_report(const Sys& sys, double t, const State& w, const State& f) {
  auto name = [&](Eigen::Index i) -> std::string {
    if constexpr (requires { sys.state_name(i); })
      return sys.state_name(i);
    else
      return fmt::format("w[{}]", i);
  };
  std::string at;
  for (Eigen::Index i = 0; i < w.size(); ++i) at += fmt::format("{}{} = {}", i ? ", " : "", name(i), w[i]);
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (!std::isfinite(w[i])) return fmt::format("{} = {} at t = {}", name(i), w[i], t);
  for (Eigen::Index i = 0; i < f.size(); ++i)
    if (!std::isfinite(f[i])) return fmt::format("d({})/dt = {} at t = {} ({})", name(i), f[i], t, at);
  return fmt::format("a trial step is not finite at t = {} ({})", t, at);
}

/// @throws InputError for options out of range (integrator.hpp, integrate()).
void validate_options(const Eigen::VectorXd& w0, Eigen::Index n, double t0, double t_end,
                      const IntegrateOptions& options);

}  // namespace stickslip::integration
