// The templated attractor detection of attractor.hpp (the method is in its file comment): a
// tracker that watches the integration step by step (an observer of integrate_impl.hpp).
#pragma once

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrate_impl.hpp"
#include "stickslip/linear/spectrum.hpp"

namespace stickslip::integration {

template <int Dim>
double distance(const Vec<Dim>& a, const Vec<Dim>& b, const Vec<Dim>& s) {
  double d = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]) / s[i]);
  return d;
}

/// The attractor tracker of one simulation of the System Sys (a ModelSystem).
template <class Sys>
class Tracker {
 public:
  static constexpr int dim = Sys::dim;
  using State = Vec<dim>;
  static constexpr double inf = std::numeric_limits<double>::infinity();

  /// `rate[i]`: the state that is state i's time derivative, or -1 (ModelInfo::states);
  /// `contacts`: the number of contacts (switching functions 0 .. contacts-1 are relative
  /// velocities).
  Tracker(const Sys& sys, const State& eq, bool eq_stable, const State& scales, std::vector<int> rate,
          int contacts, double stick_threshold, const AttractorOptions& options, double t0,
          int section_index)
      : sys_(sys), options_(options), t_measure_(t0 + options.transient), section_(section_index),
        scales_(scales),
        eq_(eq), rate_(std::move(rate)), contacts_(contacts), thr_(stick_threshold),
        eq_stable_(eq_stable), g_(std::size_t(sys.switching_count())), cur_(Interval(eq.size())) {
    cur_.t_start = t0;
  }

  /// The largest real part of the equilibrium's eigenvalues (the linear rule's rate).
  void set_leading_rate(double re) { leading_re_ = re; }

  bool on_step(const StepViewT<dim>& v) {
    const DenseOutput<dim>& d = v.dense;
    double th_a = 0.0;
    for (const Event& e : v.events) {
      if (e.kind == EventKind::switching) {
        if (e.index < contacts_) ++cur_.switchings;
        continue;
      }
      if (e.index != section_) continue;
      const double th_e = std::clamp((e.t - d.t0) / d.h, 0.0, 1.0);
      accumulate(d, th_a, th_e);
      cur_.t_end = e.t;
      on_return(e.t, e.w);
      cur_ = Interval(eq_.size());
      cur_.t_start = e.t;
      th_a = th_e;
      if (decided_) return !options_.stop_when_converged;
    }
    accumulate(d, th_a, 1.0);
    const double t1 = d.t1();
    last_eq_distance_ = distance<dim>(v.w1, eq_, scales_);
    if (!decided_ && eq_stable_ && t1 >= t_measure_ && last_eq_distance_ < options_.equilibrium_tol) {
      decide(AttractorKind::equilibrium, t1,
             fmt::format("within {} of the equilibrium", options_.equilibrium_tol));
    }
    return !(decided_ && options_.stop_when_converged);
  }

  void finish(SimulationResult& r) const {
    r.attractor = kind_;
    r.decided_at = decided_at_;
    r.decided_by_linear_rate = by_linear_rate_;
    r.returns = static_cast<int>(returns_.size());
    r.message = message_;
    if (kind_ == AttractorKind::cycle) r.cycle = cycle_;
  }

 private:
  // Measures accumulated between two section returns.
  struct Interval {
    double t_start = 0.0, t_end = 0.0;
    State min, max;
    double min_vr = inf;  // smallest contact relative velocity at the points seen
    double stick_time = 0.0;
    int switchings = 0;
    explicit Interval(Eigen::Index n) : min(State::Constant(n, inf)), max(State::Constant(n, -inf)) {}
  };
  struct Return {
    double t;
    State w;
    Interval interval;  // the interval that ends at this return
  };

  void decide(AttractorKind k, double t, std::string msg) {
    decided_ = true;
    kind_ = k;
    decided_at_ = t;
    message_ = std::move(msg);
  }

  void update(const State& w) {
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      cur_.min[i] = std::min(cur_.min[i], w[i]);
      cur_.max[i] = std::max(cur_.max[i], w[i]);
    }
    if (contacts_ > 0) {
      sys_.switching(w, g_.data());
      for (int c = 0; c < contacts_; ++c) cur_.min_vr = std::min(cur_.min_vr, g_[std::size_t(c)]);
    }
  }
  // |v_r| - threshold of the contact nearest to sticking (< 0: some contact sticks).
  double stick_gap(const State& s) const {
    sys_.switching(s, g_.data());
    double m = inf;
    for (int c = 0; c < contacts_; ++c) m = std::min(m, std::abs(g_[std::size_t(c)]));
    return m - thr_;
  }

  // Extremes and stick time over theta in [a, b] of one step.
  void accumulate(const DenseOutput<dim>& d, double a, double b) {
    if (!(b > a)) return;
    constexpr int n = 6;
    const Eigen::Index nw = eq_.size();
    std::array<double, n + 1> th{};
    std::array<State, n + 1> w;
    for (int i = 0; i <= n; ++i) {
      th[i] = a + (b - a) * i / n;
      w[i] = d.at_theta(th[i]);
      update(w[i]);
    }
    for (int i = 0; i < n; ++i) {
      // A displacement's extremes where its velocity changes sign (on the dense output).
      for (Eigen::Index c = 0; c < nw; ++c) {
        const int r = rate_[std::size_t(c)];
        if (r < 0) continue;
        if ((w[i][r] < 0) != (w[i + 1][r] < 0)) {
          const double t = locate(d, [r](const State& s) { return s[r]; }, th[i], th[i + 1]);
          update(d.at_theta(t));
        }
      }
      // Stick time: |v_r| < threshold, crossings of the threshold located on the dense output.
      if (contacts_ > 0) {
        const double g0 = stick_gap(w[i]), g1 = stick_gap(w[i + 1]);
        const double dt = (th[i + 1] - th[i]) * d.h;
        if (g0 < 0 && g1 < 0) {
          cur_.stick_time += dt;
        } else if ((g0 < 0) != (g1 < 0)) {
          const double t = locate(d, [this](const State& s) { return stick_gap(s); }, th[i], th[i + 1]);
          cur_.stick_time += (g0 < 0 ? t - th[i] : th[i + 1] - t) * d.h;
        }
      }
    }
    // The other states' extremes inside the step: refine interior sample extremes by Brent
    // minimisation.
    for (Eigen::Index c = 0; c < nw; ++c) {
      if (rate_[std::size_t(c)] >= 0) continue;
      for (int i = 1; i < n; ++i)
        for (int sgn : {-1, 1}) {
          const double vi = sgn * w[i][c];
          if (vi > sgn * w[i - 1][c] && vi > sgn * w[i + 1][c]) {
            auto f = [&](double t) { return -sgn * d.component(t, c); };
            const auto m = boost::math::tools::brent_find_minima(f, th[i - 1], th[i + 1], 40);
            update(d.at_theta(m.first));
          }
        }
    }
  }

  void on_return(double t, const Eigen::VectorXd& wv) {
    const State w = wv;
    if (t < t_measure_ || decided_) {
      if (t >= t_measure_) returns_.push_back({t, w, cur_});
      return;
    }
    returns_.push_back({t, w, cur_});
    const int k = static_cast<int>(returns_.size()) - 1;
    // Equilibrium by geometric decay in the linear regime (file comment).
    if (k >= 3 && eq_stable_) {
      double dd[4];
      for (int j = 0; j < 4; ++j) dd[j] = distance<dim>(returns_[k - j].w, eq_, scales_);
      const double r1 = dd[0] / dd[1], r2 = dd[1] / dd[2], r3 = dd[2] / dd[3];
      if (dd[0] < 1e-2 && r1 < 1 && r2 < 1 && r3 < 1 && std::abs(r1 - r2) < 0.02 * (1 - r1) + 1e-3 &&
          std::abs(r2 - r3) < 0.02 * (1 - r1) + 1e-3 &&
          dd[0] * r1 / (1 - r1) < std::max(1e-2, options_.equilibrium_tol)) {
        decide(AttractorKind::equilibrium, t,
               fmt::format("returns decay geometrically to the equilibrium (ratio {:.6g} per return)", r1));
        return;
      }
    }
    // Equilibrium by the linear rule (AttractorOptions::linear_rate_decides): in the linear
    // regime the distance to the equilibrium shrinks per return by exp(Re lambda_1 dt), lambda_1
    // the leading eigenvalue; two successive returns within 10 % of that rate (in the logarithm)
    // decide, however slow the decay (near a Hopf point r -> 1). For a subcritical Hopf point the
    // cubic term slows the decay by the factor 1 - (r / r_u)^2 (r_u the unstable cycle's radius),
    // so agreement within 10 % also places the trajectory at r < 0.32 r_u, well inside the basin.
    if (options_.linear_rate_decides && k >= 2 && eq_stable_ && leading_re_ < 0) {
      double dd[3];
      for (int j = 0; j < 3; ++j) dd[j] = distance<dim>(returns_[k - j].w, eq_, scales_);
      const double p1 = leading_re_ * (returns_[k].t - returns_[k - 1].t);
      const double p2 = leading_re_ * (returns_[k - 1].t - returns_[k - 2].t);
      if (dd[0] < 1e-2 && dd[1] > 0 && dd[2] > 0) {
        const double l1 = std::log(dd[0] / dd[1]), l2 = std::log(dd[1] / dd[2]);
        if (std::abs(l1 - p1) < 0.1 * std::abs(p1) && std::abs(l2 - p2) < 0.1 * std::abs(p2)) {
          decide(AttractorKind::equilibrium, t,
                 fmt::format("returns decay at the linear rate to the equilibrium (ratio {:.6g} per "
                             "return, predicted {:.6g})", std::exp(l1), std::exp(p1)));
          by_linear_rate_ = true;
          return;
        }
      }
    }
    for (int m = 1; m <= options_.max_multiplicity; ++m) {
      if (k < 2 * m) break;
      const double dk = distance<dim>(returns_[k].w, returns_[k - m].w, scales_);
      const double dk1 = distance<dim>(returns_[k - 1].w, returns_[k - 1 - m].w, scales_);
      if (!(dk < options_.cycle_tol && dk1 < options_.cycle_tol)) continue;
      const double r = dk1 > 0 ? dk / dk1 : 0.0;
      const bool drift_ok = r < 1 ? dk * r / (1 - r) < options_.cycle_tol : dk < 0.1 * options_.cycle_tol;
      if (!drift_ok) continue;
      // A "cycle" that is the equilibrium seen at rounding level is the equilibrium.
      if (distance<dim>(w, eq_, scales_) < 10 * options_.equilibrium_tol) {
        if (eq_stable_) decide(AttractorKind::equilibrium, t, "section returns sit on the equilibrium");
        return;
      }
      build_cycle(k, m, dk);
      decide(AttractorKind::cycle, t,
             fmt::format("period-{} cycle: returns agree to {:.3g} (tolerance {})", m, dk, options_.cycle_tol));
      return;
    }
  }

  void build_cycle(int k, int m, double gap) {
    CycleMeasures c;
    c.period = returns_[k].t - returns_[k - m].t;
    Interval all(eq_.size());
    for (int j = k - m + 1; j <= k; ++j) {
      const Interval& iv = returns_[j].interval;
      for (Eigen::Index i = 0; i < eq_.size(); ++i) {
        all.min[i] = std::min(all.min[i], iv.min[i]);
        all.max[i] = std::max(all.max[i], iv.max[i]);
      }
      all.min_vr = std::min(all.min_vr, iv.min_vr);
      all.stick_time += iv.stick_time;
      all.switchings += iv.switchings;
    }
    c.state_min = all.min;
    c.state_max = all.max;
    c.amplitude = 0.5 * (all.max[0] - all.min[0]);
    c.min_vr = contacts_ > 0 ? all.min_vr : std::numeric_limits<double>::quiet_NaN();
    c.stick_fraction = c.period > 0 ? all.stick_time / c.period : 0.0;
    c.switchings = all.switchings;
    c.multiplicity = m;
    c.return_gap = gap;
    c.section_state = returns_[k].w;
    c.section_time = returns_[k].t;
    cycle_ = c;
  }

  const Sys& sys_;
  AttractorOptions options_;
  double t_measure_;
  int section_;
  State scales_;
  State eq_;
  std::vector<int> rate_;
  int contacts_;
  double thr_;
  bool eq_stable_;
  double leading_re_ = std::numeric_limits<double>::quiet_NaN();  ///< max Re lambda at eq
  mutable std::vector<double> g_;
  Interval cur_;
  std::vector<Return> returns_;
  bool decided_ = false;
  AttractorKind kind_ = AttractorKind::undecided;
  double decided_at_ = 0.0;
  bool by_linear_rate_ = false;
  std::string message_ = "not decided within the time allowed";
  CycleMeasures cycle_;
  double last_eq_distance_ = 0.0;
};

}  // namespace stickslip::integration

namespace stickslip::generic {

template <class M>
SimulationResult simulate(const M& model, const double* p, const Eigen::VectorXd& w0, double t0,
                          double t_end, const IntegrateOptions& options, const AttractorOptions& a) {
  using namespace integration;
  using State = Vec<M::dim>;
  validate(a);
  if (w0.size() != model.size())
    throw InputError(fmt::format("initial state has {} components (allowed: {}, the model's "
                                 "states)", w0.size(), model.size()));
  const ModelSystem<M> sys(model, p);
  const State scales = state_scales(model, p);
  State eq(model.size());
  const bool has_eq = equilibrium_of(model, p, eq.data());
  // Only a linearly stable equilibrium (all Re lambda < 0 of the AD Jacobian) can be the
  // attractor: a start at or near an unstable one must not be reported as converged. Without an
  // isolated equilibrium (the belt at v_b = 0) the section passes through the start instead.
  bool eq_stable = false;
  double leading_re = std::numeric_limits<double>::quiet_NaN();
  if (has_eq) {
    const EigenDecomposition<M::dim> d = eigen_decomposition<M::dim>(state_jacobian(model, p, eq.data()), false);
    eq_stable = d.ok && (d.values.real().array() < 0).all();
    if (d.ok) leading_re = d.values.real().maxCoeff();
  } else {
    eq = w0;
  }
  IntegrateOptions with_section = options;  // plus the Poincare section x = x_e, upward
  with_section.sections.push_back({0, eq[0], +1});
  const int section_index = static_cast<int>(with_section.sections.size()) - 1;
  std::vector<int> rate;
  for (const StateInfo& s : model.info().states) rate.push_back(s.rate);
  int contacts = 0;
  for (const SwitchingInfo& s : model.info().switching)
    if (s.kind == SwitchingKind::contact) ++contacts;
  const double thr = std::isnan(a.stick_threshold) ? 1e-2 * model.stick_speed(p) : a.stick_threshold;
  Tracker<ModelSystem<M>> tracker(sys, eq, eq_stable, scales, rate, contacts, thr, a, t0,
                                  section_index);
  tracker.set_leading_rate(leading_re);
  SimulationResult r;
  const State start = w0;
  auto observe = [&tracker](const StepViewT<M::dim>& v) { return tracker.on_step(v); };
  r.integration = integrate_system(sys, scales, start, t0, t_end, with_section,
                                   ObserverRef<M::dim>::of(observe));
  tracker.finish(r);
  r.equilibrium = has_eq ? Eigen::VectorXd(eq)
                         : Eigen::VectorXd::Constant(model.size(), std::numeric_limits<double>::quiet_NaN());
  const State wend = r.integration.w;
  r.equilibrium_distance = has_eq ? distance<M::dim>(wend, eq, scales) : std::numeric_limits<double>::quiet_NaN();
  if (!r.integration.ok() && r.attractor == AttractorKind::undecided)
    r.message = fmt::format("integration failed ({}): {}", status_name(r.integration.status),
                            r.integration.message);
  return r;
}

}  // namespace stickslip::generic
