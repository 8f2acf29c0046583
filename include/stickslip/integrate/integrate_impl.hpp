// The integrator's driver (integrator.hpp says what it does): steps with the chosen stepper,
// lands on switching surfaces, records events and output, calls the observer, adjusts the step
// with the method's controller and chooses between explicit and implicit methods. Templated on
// the System (a model bound to its parameters, ModelSystem in integrate_system.hpp), so that the
// vector field is inlined into the steppers' stage chains.
#pragma once

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "stickslip/integrate/controllers.hpp"
#include "stickslip/integrate/events.hpp"
#include "stickslip/integrate/integrate_system.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/integrate/mode_events.hpp"
#include "stickslip/integrate/steppers.hpp"
#include "stickslip/linear/spectrum.hpp"
#include "stickslip/model/concept.hpp"

namespace stickslip::integration {

/// Integrate sys from (t0, w0) to t_end; `scales` are the physical scales of the states (the
/// default absolute tolerances are rtol times them); observer(StepViewT<Dim>) returns false to
/// stop (an empty one: never). Options are validated first.
template <class Sys>
IntegrationResult integrate_system(const Sys& sys, const Vec<Sys::dim>& scales,
                                   const Vec<Sys::dim>& w0, double t0, double t_end,
                                   const IntegrateOptions& options, ObserverRef<Sys::dim> observer) {
  constexpr int Dim = Sys::dim;
  constexpr bool modal = has_modes_v<Sys>;
  using State = Vec<Dim>;
  const Eigen::Index n = sys.n();
  validate_options(w0, n, t0, t_end, options);
  IntegrationResult res;
  IntegrationStats& stats = res.stats;
  res.samples.dim = static_cast<int>(n);
  // Set-valued contacts: the modes, their events and transitions (contact_modes.hpp).
  std::conditional_t<modal, ModeEvents<Sys>, NoModeEvents> mode_events(sys, options, t0, t_end);
  const std::size_t nmode = static_cast<std::size_t>(mode_events.count());
  res.samples.contacts = mode_events.count();
  int mode_changes = 0;  // changes at the start of the next step (for the observer)
  State atol(n);
  for (Eigen::Index i = 0; i < n; ++i)
    atol[i] = (options.atol.empty() || options.atol[std::size_t(i)] < 0) ? options.rtol * scales[i]
                                                             : options.atol[std::size_t(i)];
  const ErrorNorm<Dim> norm(atol, options.rtol);
  Evaluator<Sys> ev(sys, stats);
  Dopri5Stepper<Sys> dopri5(n);
  Dop853Stepper<Sys> dop853(n);
  RosenbrockStepper<Sys, tableaus::Rodas4Tableau> rodas4(n);
  RosenbrockStepper<Sys, tableaus::Rodas5pTableau> rodas5p(n);

  // Automatic: the explicit method is DOP853 at every tolerance: with its 5th-order error estimate
  // it needs fewer f evaluations than dopri5 for the same error on S3 from rtol 1e-3 to 1e-10, and
  // its per-step overhead is lower (docs/decisions.md).
  const Method explicit_method = Method::dop853;
  // The implicit method: Rodas5P at tight tolerances, where its order 5 pays (on the stiff
  // variants of S1 and S3 at rtol 1e-8 and 1e-10), rodas4 above (at rtol 1e-6 it is the faster and
  // the more accurate one; bench/README.md).
  const Method implicit_method = options.rtol <= 1e-8 ? Method::rodas5p : Method::rodas4;
  Method method = options.method == Method::automatic ? explicit_method : options.method;
  const bool automatic = options.method == Method::automatic;
  auto order_of = [](Method m) {
    return m == Method::dop853 ? 7.0 : (m == Method::dopri5 || m == Method::rodas5p ? 4.0 : 3.0);
  };
  // A step cut short at a mode event hands the dense output of its accepted part to every
  // consumer (restrict_dense).
  DenseOutput<Dim> cut_storage;
  const DenseOutput<Dim>* cut_dense = nullptr;
  auto dense_of = [&](Method m) -> const DenseOutput<Dim>& {
    if (cut_dense) return *cut_dense;
    switch (m) {
      case Method::dop853: return dop853.dense(ev);
      case Method::rodas4: return rodas4.dense(ev);
      case Method::rodas5p: return rodas5p.dense(ev);
      default: return dopri5.dense(ev);
    }
  };
  double t = t0;
  State w = w0;
  res.status = IntegrationStatus::success;
  // Set-valued contacts: the modes at the start (a conflict there is the run's status).
  if constexpr (modal) mode_events.start(t0, w, res);
  State f(n);
  ev.rhs(w, f);
  // A field that is not finite at the start cannot be stepped from (every trial would be
  // rejected and shrunk to h_min): the status at once, for every method.
  if (res.status == IntegrationStatus::success && !finite<Dim>(f)) {
    res.status = IntegrationStatus::non_finite;
    res.message = "the vector field is not finite at the initial state: " + non_finite_report(sys, t, w, f);
  }
  // f's y component as smooth - late when dop853 computed it in stage form (Dop853Stepper).
  double f_smooth_y = n > 1 ? f[1] : 0.0, f_late = 0.0;
  double h = 0.0;
  if (res.status == IntegrationStatus::success) {
    h = options.h_initial > 0
            ? options.h_initial
            : initial_step<Dim>(norm, w, f, order_of(method), std::min(options.h_max, t_end - t0),
                                [&](const State& x, State& fx) { ev.rhs(x, fx); });
    h = std::min({h, options.h_max, t_end - t0});
  }

  // Event bookkeeping: the last non-zero sign of each event function (0: not yet known, so a
  // function that starts at zero does not fire at t0).
  SwitchingSurfaces<Sys> surfaces(sys, w);
  if constexpr (modal) mode_events.set_signs(surfaces);
  // The first nmode switching functions are the contacts' mode events (always located; a step
  // ends on them); the rest are kinks, landed on as below.
  const std::size_t nsw = options.locate_switching ? surfaces.size() : nmode;
  std::vector<double> sw_tol(surfaces.size()), g1(surfaces.size()), g0(surfaces.size());
  {
    std::vector<double> s(surfaces.size());
    if (!s.empty()) sys.switching_scales(s.data());
    for (std::size_t k = 0; k < s.size(); ++k) sw_tol[k] = options.rtol * s[k];
  }
  const std::size_t nsec = options.sections.size();
  std::vector<int> sec_sign(nsec);
  for (std::size_t s = 0; s < nsec; ++s)
    sec_sign[s] = sign_of(w[options.sections[s].component] - options.sections[s].value);

  // Output
  std::size_t next_sample = 0;
  State sample(n);
  auto emit_uniform = [&](const DenseOutput<Dim>* d, double upto, bool include_end) {
    while (true) {
      const double ts = t0 + static_cast<double>(next_sample) * options.output_step;
      if (ts > t_end * (1 + 1e-15) + 1e-300) break;
      if (ts > upto || (!include_end && ts == upto)) break;
      if (d)
        d->at_theta((ts - d->t0) / d->h, sample);
      else
        sample = w;
      res.samples.push(ts, sample.data(), mode_events.modes());
      ++next_sample;
    }
  };
  if (options.output == OutputMode::every_step) res.samples.push(t, w.data(), mode_events.modes());
  if (options.output == OutputMode::uniform) emit_uniform(nullptr, t0, true);

  StepSizeControl control;
  bool last_rejected = false;
  int stiff_count = 0, nonstiff_count = 0;   // explicit stiffness test
  int implicit_checks = 0, easy_count = 0;   // implicit -> explicit test
  constexpr int stiff_needed_first = 15;     // consecutive stiff explicit steps before a switch
  int stiff_needed = stiff_needed_first;
  constexpr int implicit_trial_steps = 8;    // implicit steps before the trial verdict
  constexpr double implicit_gain = 4.0;      // how much longer the implicit steps must have become
  double h_explicit = 0.0;                   // the explicit step at the last switch
  int hidden_checks = 0;                      // crawling explicit steps in a row (hidden stiffness)
  int landing_tries = 0;   // landings of the current step
  int landing_chain = 0;   // consecutive accepted steps that were landings
  double h_before_landing = 0.0;
  const double uround = std::numeric_limits<double>::epsilon();
  std::vector<Event> step_events;
  StepResult<Dim> result(n);
  // Hairer's h |lambda| estimate of the last explicit step (the stiffness test of the automatic
  // method choice).
  auto explicit_stiffness = [&] {
    return method == Method::dop853 ? dop853.stiffness() : dopri5.stiffness();
  };
  State state_at(n);
  std::int64_t rejected_in_a_row = 0;  // rejected trials since the last accepted step

  while (res.status == IntegrationStatus::success) {
    cut_dense = nullptr;
    const double remaining = t_end - t;
    if (remaining <= 10 * uround * std::max(std::abs(t_end), 1.0)) break;
    if (stats.steps >= options.max_steps) {
      res.status = IntegrationStatus::max_steps;
      res.message = fmt::format("{} steps taken without reaching t_end = {} (reached t = {})",
                                stats.steps, t_end, t);
      break;
    }
    if (h >= remaining * (1 - 1e-12) || t + h >= t_end) h = remaining;
    const double h_min = 16 * uround * std::max(std::abs(t), 1.0);
    if (!(h >= h_min)) {
      // A step size that is not a number would never fall below h_min (NaN compares false):
      // it stops here too rather than loop.
      res.status = std::isnan(h) ? IntegrationStatus::non_finite : IntegrationStatus::step_size_underflow;
      res.message = std::isnan(h) ? fmt::format("the step size is {} at t = {}", h, t)
                                  : fmt::format("step size {} fell below {} at t = {}", h, h_min, t);
      break;
    }

    bool ok;
    if (method == Method::dopri5) {
      dopri5.step(ev, norm, w, f, t, h, result);
      ok = finite<Dim>(result.w1) && std::isfinite(result.err);
    } else if (method == Method::dop853) {
      dop853.step(ev, norm, w, f, f_smooth_y, f_late, t, h, result, options.fused_stages);
      ok = finite<Dim>(result.w1) && std::isfinite(result.err);
    } else {
      ok = (method == Method::rodas5p ? rodas5p.step(ev, norm, w, f, t, h, result)
                                      : rodas4.step(ev, norm, w, f, t, h, result)) &&
           std::isfinite(result.err);
    }
    if (!ok) {
      ++stats.rejected;
      h *= 0.25;
      last_rejected = true;
      if (h < h_min) {
        res.status = IntegrationStatus::non_finite;
        res.message = fmt::format("the solution is not finite on any step down to h = {}: {}", 4 * h,
                                  non_finite_report(sys, t, result.w1, f));
        break;
      }
      if (++rejected_in_a_row >= options.max_rejections) break;  // status max_steps below the loop
      continue;
    }

    // Land on a switching surface: if this trial changes the sign of a switching function,
    // shorten it to end on the earliest such surface.
    if (nsw > 0) surfaces.values(result.w1, g1);
    {
      bool any = false;
      for (std::size_t k = nmode; k < nsw; ++k)
        if (surfaces.sign(k) != 0 && sign_of(g1[k]) != surfaces.sign(k)) any = true;
      if (any) {
        const DenseOutput<Dim>& dense = dense_of(method);
        surfaces.values(w, g0);
        // Take the step across instead when the state is already within the tolerance of the
        // surface, when the crossing is within a sliver of the start (relative to the step the
        // controller wanted before the first landing), or after two landings in a row (each
        // landing on an interpolant that spans the kink can end a little short): the kink costs
        // nothing measurable there, and this rules out Zeno-like chains of ever shorter steps.
        const double h_ref = landing_chain > 0 ? h_before_landing : h;
        double th_land = 2.0;
        for (std::size_t k = nmode; k < nsw; ++k) {
          if (surfaces.sign(k) == 0 || sign_of(g1[k]) == surfaces.sign(k)) continue;
          const double th = locate(dense, [&](const State& x) { return surfaces.value(x, k); }, 0.0, 1.0);
          const bool near = std::abs(g0[k]) <= sw_tol[k];
          if (!near && th * h > 1e-6 * h_ref && th < 1.0 - 1e-12) th_land = std::min(th_land, th);
        }
        if (th_land <= 1.0 && landing_chain < 2 && landing_tries < 3) {
          if (landing_tries == 0 && landing_chain == 0) h_before_landing = h;
          ++landing_tries;
          ++stats.landings;
          h = th_land * h;
          continue;
        }
      }
    }

    if (result.err > 1.0 && !options.fixed_step) {
      // Rejected: shrink (no growth right after a rejection).
      ++stats.rejected;
      h *= StepSizeControl::rejected(method, result.err);
      last_rejected = true;
      if (++rejected_in_a_row >= options.max_rejections) break;  // status max_steps below the loop
      continue;
    }

    // A mode event inside the accepted step: the step ends there, on the dense output of its
    // part before the event (the mode's field is smooth across the event, so the step and its
    // error estimate hold up to it).
    bool mode_event = false;
    if constexpr (modal) {
      const double th_e = mode_events.earliest(
          [&]() -> const DenseOutput<Dim>& { return dense_of(method); }, g1, surfaces, w, f, result.w1, result.f1);
      if (th_e <= 1.0) {
        mode_event = true;
        if (th_e < 1.0) {
          restrict_dense(dense_of(method), th_e, cut_storage);
          cut_dense = &cut_storage;
          h = th_e * h;
          cut_storage.at_theta(1.0, result.w1);
          surfaces.values(result.w1, g1);
        }
      }
    }

    // Accepted step [t, t + h].
    ++stats.steps;
    rejected_in_a_row = 0;
    (is_implicit(method) ? stats.steps_implicit : stats.steps_explicit)++;
    const State& w1 = result.w1;
    step_events.clear();
    for (std::size_t k = nmode; k < nsw; ++k) {
      const int s1 = sign_of(g1[k]);
      if (s1 != 0 && surfaces.sign(k) != 0 && s1 != surfaces.sign(k)) {
        const DenseOutput<Dim>& dense = dense_of(method);
        const double th = locate(dense, [&](const State& x) { return surfaces.value(x, k); }, 0.0, 1.0);
        dense.at_theta(th, state_at);
        step_events.push_back({EventKind::switching, static_cast<int>(k), s1 > 0 ? 1 : -1,
                               t + th * h, state_at});
      }
      if (s1 != 0) surfaces.set_sign(k, s1);
    }
    for (std::size_t s = 0; s < nsec; ++s) {
      const Section& sec = options.sections[s];
      auto g = [&sec](const State& x) { return x[sec.component] - sec.value; };
      const int s1 = sign_of(g(w1));
      if (s1 != 0 && sec_sign[s] != 0 && s1 != sec_sign[s]) {
        const int dir = s1 > 0 ? 1 : -1;
        if (sec.direction == 0 || sec.direction == dir) {
          const DenseOutput<Dim>& dense = dense_of(method);
          const double th = locate(dense, g, 0.0, 1.0);
          dense.at_theta(th, state_at);
          step_events.push_back(
              {EventKind::section, static_cast<int>(s), dir, t + th * h, state_at});
        }
      }
      if (s1 != 0) sec_sign[s] = s1;
    }
    std::sort(step_events.begin(), step_events.end(),
              [](const Event& a, const Event& b) { return a.t < b.t; });
    stats.events += static_cast<std::int64_t>(step_events.size());
    for (const Event& e : step_events)
      if (e.kind == EventKind::section || options.record_switching) res.events.push_back(e);

    if (options.output == OutputMode::uniform) emit_uniform(&dense_of(method), t + h, true);
    const double t_new = (h == remaining) ? t_end : t + h;
    if (options.output == OutputMode::every_step) {
      if (res.samples.size() < options.max_samples)
        res.samples.push(t_new, w1.data(), mode_events.modes());
      else
        res.samples_truncated = true;
    }
    bool keep_going = true;
    if (observer)
      keep_going = observer(StepViewT<Dim>{dense_of(method), w, w1, step_events, method,
                                           mode_events.modes(), mode_changes});
    mode_changes = 0;

    const double h_taken = h;
    t = t_new;
    w = w1;
    f = result.f1;
    f_smooth_y = method == Method::dop853 ? dop853.next_smooth_y() : (n > 1 ? f[1] : 0.0);
    f_late = method == Method::dop853 ? dop853.next_late() : 0.0;
    res.last_step = h_taken;

    // Next step size: the method's controller.
    double hnew = control.accepted(method, h_taken, result.err, dop853.err_sq());
    if (last_rejected) hnew = std::min(hnew, h_taken);
    last_rejected = false;
    if (landing_tries > 0) {
      // The step was cut to reach the surface: the controller's proposal after a short step is
      // too timid; resume with the step the controller had before the cut (bounded growth).
      hnew = std::max(hnew, std::min(h_before_landing, 10 * h_taken));
      landing_tries = 0;
      ++landing_chain;
    } else {
      landing_chain = 0;
    }
    for (const Event& e : step_events)
      if (e.kind == EventKind::switching) landing_chain = 0;
    h = options.fixed_step ? options.h_initial : std::min(hnew, options.h_max);

    // Automatic method choice: to the implicit method when the explicit steps keep hitting the
    // stability boundary, back when the implicit steps are no longer much longer than the
    // explicit ones.
    if (automatic && !options.fixed_step) {
      // Hidden stiffness: Hairer's test estimates h |lambda| from the last two stages, i.e. in
      // the direction the solution moves; a stiff mode that the solution does not excite (a
      // bristle state started exactly at its quasi-steady value) still bounds the
      // explicit step by stability, but never shows in that estimate, and the run crawls at h ~
      // 6 / |lambda| to max_steps. When the steps left at this size exceed 1e6 (a run that
      // crawls; S3 and the sweeps never get there), every 100 such steps in a row the spectral radius of
      // the AD Jacobian decides: h rho > 3 (near dop853's stability boundary 6.39) while the
      // stage estimate sees less than a tenth of it is stiffness the test missed, and the switch
      // is immediate (the trial below then keeps it only if the implicit steps grow).
      bool hidden = false;
      const bool crawling = !is_implicit(method) && (t_end - t) > 1e6 * h_taken;
      hidden_checks = crawling ? hidden_checks + 1 : 0;  // consecutive: not the odd landing step
      if (hidden_checks >= 100) {
        hidden_checks = 0;
        const double hr = h_taken * stickslip::spectral_radius_of<Dim>(ev.jacobian(w));
        hidden = hr > 3.0 && explicit_stiffness() < 0.1 * hr;
      }
      if (!is_implicit(method)) {
        auto switch_to_implicit = [&] {
          method = implicit_method;
          ++stats.method_switches;
          control.switched_to_implicit();
          stiff_count = 0;
          implicit_checks = 0;
          easy_count = 0;
          h_explicit = h_taken;
        };
        // Hairer's stiffness thresholds: 3.25 (dopri5), 6.1 (dop853).
        if (hidden) {
          switch_to_implicit();
        } else if (explicit_stiffness() > (method == Method::dop853 ? 6.1 : 3.25)) {
          nonstiff_count = 0;
          if (++stiff_count >= stiff_needed) switch_to_implicit();
        } else if (++nonstiff_count >= 6) {
          stiff_count = 0;
        }
      } else if (++implicit_checks == implicit_trial_steps) {
        // The trial of the switch: it pays only if the implicit steps have grown well beyond the explicit
        // step at the switch; otherwise go back and ask for twice as long a stiff stretch before
        // the next try (up to 100x the first). Why: on S3 the stiff stretches are the late slip
        // phases (|lambda| ~ 500-800, about 0.3 s each), where rodas4's steps reach only 3-5x the
        // explicit ones, and rodas4 (order 4, 3rd-order estimate) is the less accurate method for
        // the same rtol and is kept into the stick phase, where it is also the slower one. With
        // the trial, S3 stays explicit after two failed tries; without it, it switched in every
        // cycle and ended 10x less accurate than dop853 alone (docs/decisions.md). S1 (the decay
        // to the equilibrium) passes at once.
        if (h_taken < implicit_gain * h_explicit) {
          method = explicit_method;
          ++stats.method_switches;
          h = std::min(h, h_explicit);
          stiff_needed = std::min(2 * stiff_needed, 100 * stiff_needed_first);
          stiff_count = 0;
          nonstiff_count = 0;
        }
      } else if (implicit_checks % 10 == 0) {
        const double rho = stickslip::spectral_radius_of<Dim>(ev.last_jacobian());
        if (h * rho < 1.5) {
          if (++easy_count >= 3) {
            method = explicit_method;
            ++stats.method_switches;
            easy_count = 0;
            stiff_count = 0;
            nonstiff_count = 0;
          }
        } else {
          easy_count = 0;
        }
      }
    }
    // After a mode event: the modes are chosen at the step's end and the stepper restarts on
    // the new mode's field (its first stage, the implicit methods' Jacobian, the controller's
    // history and the step, Hairer's starting step).
    if constexpr (modal) {
      if (mode_event) {
        if (!mode_events.transition(t, w, surfaces, g1, res)) break;
        mode_changes = mode_events.changes();
        ev.rhs(w, f);
        ev.invalidate_jacobian();
        control = StepSizeControl{};
        last_rejected = false;
        landing_tries = 0;
        landing_chain = 0;
        if (options.fixed_step) {
          h = options.h_initial;
        } else if (t_end - t > 0) {
          h = initial_step<Dim>(norm, w, f, order_of(method), std::min(options.h_max, t_end - t),
                                [&](const State& x, State& fx) { ev.rhs(x, fx); });
          h = std::min(h, options.h_max);
        }
      }
    }
    if (!keep_going) {
      res.status = IntegrationStatus::stopped;
      break;
    }
  }
  if (rejected_in_a_row >= options.max_rejections) {
    res.status = IntegrationStatus::max_steps;
    res.message = fmt::format("{} trial steps rejected in a row at t = {} (last h = {})", rejected_in_a_row, t, h);
  }
  if (options.output == OutputMode::every_step && !res.samples.empty() && res.samples.t.back() != t &&
      res.samples.size() < options.max_samples)
    res.samples.push(t, w.data(), mode_events.modes());
  if constexpr (modal) res.final_modes = mode_events.modes_vector();
  res.t = t;
  res.w = w;
  res.last_method = method;
  return res;
}

}  // namespace stickslip::integration

namespace stickslip::generic {

/// Integrate a model at parameters p (integrator.hpp); observer(StepViewT<M::dim>), or empty.
template <class M>
IntegrationResult integrate(const M& model, const double* p, const Eigen::VectorXd& w0, double t0,
                            double t_end, const IntegrateOptions& options,
                            integration::ObserverRef<M::dim> observer = {}) {
  using State = integration::Vec<M::dim>;
  if (w0.size() != model.size())
    throw InputError(fmt::format("initial state has {} components (allowed: {}, the model's "
                                 "states)", w0.size(), model.size()));
  const integration::ModelSystem<M> sys(model, p);
  const State scales = state_scales(model, p);
  const State start = w0;
  return integration::integrate_system(sys, scales, start, t0, t_end, options, observer);
}

}  // namespace stickslip::generic
