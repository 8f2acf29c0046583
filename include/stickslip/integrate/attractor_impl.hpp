// The templated attractor detection of attractor.hpp (the method is in its file comment): a
// tracker that watches the integration step by step (an observer of integrate_impl.hpp).
#pragma once

#include <Eigen/LU>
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

/// max_i |a_i - b_i| / s_i: the distance in the physical scales s.
template <int Dim>
double distance(const Vec<Dim>& a, const Vec<Dim>& b, const Vec<Dim>& s) {
  double d = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]) / s[i]);
  return d;
}

/// The attractor tracker of one simulation of the System Sys (a ModelSystem: its model and
/// parameters give Newton's equilibria).
template <class Sys>
class Tracker {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Vec<dim>;               ///< the state vector
  static constexpr double inf = std::numeric_limits<double>::infinity();  ///< +infinity

  /// An equilibrium the trajectory is classified against: the model's, or one found by Newton
  /// from where the trajectory settles.
  struct Equilibrium {
    State w;              ///< the equilibrium w_e
    bool stable = false;  ///< Re lambda < 0 for every eigenvalue of the AD Jacobian at w
    double leading_re = std::numeric_limits<double>::quiet_NaN();  ///< max Re lambda (linear rule)
    bool from_model = false;  ///< the model's equilibrium (not one found by Newton)
  };

  /// `equilibria`: the model's (if it has one); `rate[i]`: the state that is state i's time
  /// derivative, or -1 (ModelInfo::states); `contacts`: the number of contacts (switching
  /// functions 0 .. contacts-1 are relative velocities).
  Tracker(const Sys& sys, std::vector<Equilibrium> equilibria, const State& scales, std::vector<int> rate,
          int contacts, double stick_threshold, const AttractorOptions& options, double t0,
          int section_index)
      : sys_(sys), options_(options), t_measure_(t0 + options.transient), section_(section_index),
        scales_(scales), inv_scales_(scales.cwiseInverse()), eqs_(std::move(equilibria)),
        rate_(std::move(rate)), contacts_(contacts), thr_(stick_threshold),
        g_(std::size_t(sys.switching_count())), cur_(Interval(scales.size())) {
    cur_.t_start = t0;
  }

  /// The observer of the integration: the step's section returns and measures, the
  /// classification; false stops the run (decided, with stop_when_converged).
  bool on_step(const StepViewT<dim>& v) {
    const DenseOutput<dim>& d = v.dense;
    double th_a = 0.0;
    modes_ = v.modes;
    cur_.switchings += v.mode_changes;  // contact mode changes (set-valued contacts)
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
      cur_ = Interval(scales_.size());
      cur_.t_start = e.t;
      th_a = th_e;
      if (decided_) return !options_.stop_when_converged;
    }
    accumulate(d, th_a, 1.0);
    const double t1 = d.t1();
    if (!decided_ && t1 >= t_measure_) {
      for (std::size_t e = 0; e < eqs_.size(); ++e)
        if (eqs_[e].stable && distance<dim>(v.w1, eqs_[e].w, scales_) < options_.equilibrium_tol) {
          decide_equilibrium(e, t1, fmt::format("within {} of the equilibrium", options_.equilibrium_tol));
          break;
        }
    }
    if (!decided_) look_for_equilibrium(v);
    return !(decided_ && options_.stop_when_converged);
  }

  /// The attractor, its measures and the equilibria into r.
  void finish(SimulationResult& r) const {
    r.attractor = kind_;
    r.decided_at = decided_at_;
    r.decided_by_linear_rate = by_linear_rate_;
    r.returns = static_cast<int>(returns_.size());
    r.message = message_;
    if (kind_ == AttractorKind::cycle) r.cycle = cycle_;
    if (kind_ == AttractorKind::equilibrium) r.equilibrium_reached = eqs_[reached_].w;
    for (const Equilibrium& e : eqs_) r.equilibria.push_back({e.w, e.stable, e.from_model});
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
  // The equilibrium e is reached; a found one is named in the message by its state.
  void decide_equilibrium(std::size_t e, double t, std::string msg) {
    reached_ = e;
    if (!eqs_[e].from_model) {
      std::string at;
      for (Eigen::Index i = 0; i < eqs_[e].w.size(); ++i) at += fmt::format("{}{:.9g}", i ? ", " : "", eqs_[e].w[i]);
      msg += fmt::format(" ({}), found by Newton from the trajectory", at);
    }
    decide(AttractorKind::equilibrium, t, std::move(msg));
  }

  // Equilibria other than the model's (file comment): when the trajectory's speed in the state
  // scales, max_i |w1_i - w0_i| / (s_i h) over the step (the mean field, free), has fallen to a
  // tenth of the fastest seen and then by each further factor 10, and the trajectory is not in
  // the linear regime (distance 1e-2) of a known equilibrium, one Newton step on the AD Jacobian
  // predicts the distance to the nearest root; below 1e-2, Newton from the current state
  // (newton_equilibrium) finds it, and a root not yet known is added with its stability. The
  // factor-10 ratchet bounds the Jacobians to a few per decade of speed (at most max_searches).
  void look_for_equilibrium(const StepViewT<dim>& v) {
    double speed = 0;
    for (Eigen::Index i = 0; i < scales_.size(); ++i)
      speed = std::max(speed, std::abs(v.w1[i] - v.w0[i]) * inv_scales_[i]);
    speed /= v.dense.h;
    speed_max_ = std::max(speed_max_, speed);
    if (!(speed <= 0.1 * std::min(speed_max_, speed_at_search_)) || searches_ >= max_searches) return;
    for (const Equilibrium& e : eqs_)
      if (distance<dim>(v.w1, e.w, scales_) < 1e-2) return;
    ++searches_;
    speed_at_search_ = speed;
    const State& w1 = v.w1;
    State f(w1.size());
    sys_.rhs(w1, f);
    const Eigen::Matrix<double, dim, dim> jac = sys_.jacobian(w1);
    if (!f.allFinite() || !jac.allFinite()) return;
    const Eigen::FullPivLU<Eigen::Matrix<double, dim, dim>> lu(jac);
    if (!lu.isInvertible()) return;
    const State step = lu.solve(f);
    if (!((step.array() / scales_.array()).abs().maxCoeff() < 1e-2)) return;
    State w = w1;
    if (!newton_equilibrium(*sys_.model, sys_.p.data(), w).found) return;
    for (const Equilibrium& e : eqs_)
      if (distance<dim>(w, e.w, scales_) < 1e-6) return;
    Equilibrium e;
    e.w = w;
    const EigenDecomposition<dim> ed = eigen_decomposition<dim>(sys_.jacobian(w), false);
    e.stable = ed.ok && (ed.values.real().array() < 0).all();
    if (ed.ok) e.leading_re = ed.values.real().maxCoeff();
    eqs_.push_back(e);
  }

  void update(const State& w) {
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      cur_.min[i] = std::min(cur_.min[i], w[i]);
      cur_.max[i] = std::max(cur_.max[i], w[i]);
    }
    if (contacts_ > 0) {
      sys_.relative_velocities(w, g_.data());
      for (int c = 0; c < contacts_; ++c) cur_.min_vr = std::min(cur_.min_vr, g_[std::size_t(c)]);
    }
  }
  // |v_r| - threshold of the contact nearest to sticking (< 0: some contact sticks).
  double stick_gap(const State& s) const {
    sys_.relative_velocities(s, g_.data());
    double m = inf;
    for (int c = 0; c < contacts_; ++c) m = std::min(m, std::abs(g_[std::size_t(c)]));
    return m - thr_;
  }

  // Extremes and stick time over theta in [a, b] of one step, on n sub-intervals. Every state's
  // extremes are at the zeros of its time derivative, located on the dense output from end to
  // end of the step. Where the model names the state's rate (x -> y = dx/dt: the integrated
  // velocity, as accurate as the state), at the zeros of that state between samples whose signs
  // differ. Otherwise at the zeros of the dense output's derivative (one order less accurate,
  // which moves the value at the extremum only by the square of that error), bracketed by the
  // samples: around an interior sample that is a strict local extreme of the samples (the
  // derivative there says on which side), and in the first or last sub-interval where the
  // derivative at the step's end has the opposite sign of the samples' difference (an extremum
  // just inside the step, which a test of interior samples alone misses). Two derivative
  // evaluations per state and step, at its ends in closed form, plus three per extremum.
  void accumulate(const DenseOutput<dim>& d, double a, double b) {
    if (!(b > a)) return;
    // Set-valued contacts: the step's modes say exactly whether some contact sticks.
    if (modes_) {
      bool stuck = false;
      for (int c = 0; c < contacts_; ++c) stuck = stuck || modes_[c] == ContactMode::stick;
      if (stuck) cur_.stick_time += (b - a) * d.h;
    }
    constexpr int n = 6;
    const Eigen::Index nw = scales_.size();
    std::array<double, n + 1> th{};
    std::array<State, n + 1> w;
    for (int i = 0; i <= n; ++i) {
      th[i] = a + (b - a) * i / n;
      w[i] = d.at_theta(th[i]);
      update(w[i]);
    }
    for (Eigen::Index c = 0; c < nw; ++c) {
      const int r = rate_[std::size_t(c)];
      if (r >= 0) {
        for (int i = 0; i < n; ++i)
          if ((w[i][r] < 0) != (w[i + 1][r] < 0)) {
            const double t = locate(d, [r](const State& s) { return s[r]; }, th[i], th[i + 1]);
            update(d.at_theta(t));
          }
        continue;
      }
      auto slope = [&d, c](double x) { return d.component_derivative(x, c); };
      // The extremum (a maximum if is_max) in [lo, hi] at the derivative's zero; where the
      // derivative does not change sign there (two extrema between samples: the interpolant's
      // wiggles at the noise level of a nearly constant state), the extreme value on
      // [wide_lo, wide_hi] by Brent's minimisation instead.
      auto extremum_in = [&](double lo, double hi, bool is_max, double wide_lo, double wide_hi) {
        if ((slope(lo) < 0) != (slope(hi) < 0)) {
          d.at_theta(locate_theta(d, slope, lo, hi, extremum_theta_tol), at_);
        } else {
          const double sgn = is_max ? -1.0 : 1.0;
          auto f = [&d, c, sgn](double x) { return sgn * d.component(x, c); };
          d.at_theta(boost::math::tools::brent_find_minima(f, wide_lo, wide_hi, 40).first, at_);
        }
        update(at_);
      };
      const double d_a = a == 0.0 ? d.component_derivative_at_start(c) : slope(a);
      const double d_b = b == 1.0 ? d.component_derivative_at_end(c) : slope(b);
      if (d_a != 0.0 && (d_a < 0) != (w[1][c] < w[0][c])) extremum_in(th[0], th[1], d_a > 0, th[0], th[1]);
      for (int i = 1; i < n; ++i) {
        const double v = w[i][c], vl = w[i - 1][c], vr = w[i + 1][c];
        const bool is_max = v > vl && v > vr, is_min = v < vl && v < vr;
        if (!is_max && !is_min) continue;
        const bool rising = slope(th[i]) > 0;
        if (rising == is_max)
          extremum_in(th[i], th[i + 1], is_max, th[i - 1], th[i + 1]);
        else
          extremum_in(th[i - 1], th[i], is_max, th[i - 1], th[i + 1]);
      }
      if (d_b != 0.0 && (d_b < 0) != (w[n][c] < w[n - 1][c]))
        extremum_in(th[n - 1], th[n], d_b < 0, th[n - 1], th[n]);
    }
    // Stick time: |v_r| < threshold, crossings of the threshold located on the dense output.
    if (contacts_ > 0 && !modes_) {
      for (int i = 0; i < n; ++i) {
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
  }

  void on_return(double t, const Eigen::VectorXd& wv) {
    const State w = wv;
    if (t < t_measure_ || decided_) {
      if (t >= t_measure_) returns_.push_back({t, w, cur_});
      return;
    }
    returns_.push_back({t, w, cur_});
    const int k = static_cast<int>(returns_.size()) - 1;
    // Equilibrium by geometric decay in the linear regime (file comment), for each stable one.
    for (std::size_t e = 0; k >= 3 && e < eqs_.size(); ++e) {
      if (!eqs_[e].stable) continue;
      double dd[4];
      for (int j = 0; j < 4; ++j) dd[j] = distance<dim>(returns_[k - j].w, eqs_[e].w, scales_);
      const double r1 = dd[0] / dd[1], r2 = dd[1] / dd[2], r3 = dd[2] / dd[3];
      if (dd[0] < 1e-2 && r1 < 1 && r2 < 1 && r3 < 1 && std::abs(r1 - r2) < 0.02 * (1 - r1) + 1e-3 &&
          std::abs(r2 - r3) < 0.02 * (1 - r1) + 1e-3 &&
          dd[0] * r1 / (1 - r1) < std::max(1e-2, options_.equilibrium_tol)) {
        decide_equilibrium(e, t,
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
    for (std::size_t e = 0; options_.linear_rate_decides && k >= 2 && e < eqs_.size(); ++e) {
      const double re = eqs_[e].leading_re;
      if (!(eqs_[e].stable && re < 0)) continue;
      double dd[3];
      for (int j = 0; j < 3; ++j) dd[j] = distance<dim>(returns_[k - j].w, eqs_[e].w, scales_);
      const double p1 = re * (returns_[k].t - returns_[k - 1].t);
      const double p2 = re * (returns_[k - 1].t - returns_[k - 2].t);
      if (dd[0] < 1e-2 && dd[1] > 0 && dd[2] > 0) {
        const double l1 = std::log(dd[0] / dd[1]), l2 = std::log(dd[1] / dd[2]);
        if (std::abs(l1 - p1) < 0.1 * std::abs(p1) && std::abs(l2 - p2) < 0.1 * std::abs(p2)) {
          decide_equilibrium(e, t,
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
      // The remaining drift of the returns to their limits: extrapolated geometrically for r < 1;
      // for r >= 1 (returns at the noise floor) the returns must agree ten times closer.
      const double drift = r < 1 ? dk * r / (1 - r) : dk;
      const bool drift_ok = r < 1 ? drift < options_.cycle_tol : dk < 0.1 * options_.cycle_tol;
      if (!drift_ok) continue;
      // A "cycle" that is an equilibrium seen at rounding level is that equilibrium.
      for (std::size_t e = 0; e < eqs_.size(); ++e)
        if (distance<dim>(w, eqs_[e].w, scales_) < 10 * options_.equilibrium_tol) {
          if (eqs_[e].stable) decide_equilibrium(e, t, "section returns sit on the equilibrium");
          return;
        }
      // The period: the smallest divisor q of m at which the returns agree (see lag_agrees).
      int q = 1;
      while (q < m && !(m % q == 0 && lag_agrees(k, m, q, options_.cycle_tol + 2 * drift))) ++q;
      const double gap = q == m ? dk : distance<dim>(returns_[k].w, returns_[k - q].w, scales_);
      build_cycle(k, q, gap);
      decide(AttractorKind::cycle, t,
             fmt::format("period-{} cycle: returns agree to {:.3g} (tolerance {})", q, gap, options_.cycle_tol));
      return;
    }
  }

  // Whether the cycle accepted at multiplicity m (its returns k-m .. k) repeats after q returns,
  // q a divisor of m: every one of the last m returns is within `tol` of the one q before it.
  // The caller's tol is cycle_tol plus twice the drift the test at m left to the returns' limits:
  // limits that may agree to cycle_tol are one point. Why the test at q can fail where m passes:
  // returns at the integrator's noise floor (the stick-slip cycle at sigma2 = 86.85 alternates
  // by 4e-9 between successive returns, 7e-13 between every other one) give a lag-q ratio
  // r = d_k / d_(k-1) of about 1, whose geometric extrapolation d_k r / (1 - r) is huge just
  // below 1; a period-1 cycle then passed at m = 2. A true period-m orbit has its m returns per
  // period apart, by far more than the tolerance.
  bool lag_agrees(int k, int m, int q, double tol) const {
    for (int j = k - m + 1; j <= k; ++j)
      if (!(distance<dim>(returns_[j].w, returns_[j - q].w, scales_) < tol)) return false;
    return true;
  }

  void build_cycle(int k, int m, double gap) {
    CycleMeasures c;
    c.period = returns_[k].t - returns_[k - m].t;
    const Eigen::Index nw = scales_.size();
    Interval all(nw);
    for (int j = k - m + 1; j <= k; ++j) {
      const Interval& iv = returns_[j].interval;
      for (Eigen::Index i = 0; i < nw; ++i) {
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

  static constexpr int max_searches = 64;  // Newton searches for equilibria per run
  // Where a derivative's zero is located to in theta: the value there moves by the square of the
  // error (an extremum), so 1e-9 of a step leaves it exact to rounding.
  static constexpr double extremum_theta_tol = 1e-9;

  const Sys& sys_;
  AttractorOptions options_;
  double t_measure_;
  int section_;
  State scales_, inv_scales_;
  State at_;  // accumulate's state at a located extremum
  std::vector<Equilibrium> eqs_;  // the model's first (if it has one), then those found
  std::vector<int> rate_;
  int contacts_;
  double thr_;
  mutable std::vector<double> g_;
  Interval cur_;
  const ContactMode* modes_ = nullptr;  ///< the current step's contact modes (set-valued contacts)
  std::vector<Return> returns_;
  bool decided_ = false;
  AttractorKind kind_ = AttractorKind::undecided;
  double decided_at_ = 0.0;
  bool by_linear_rate_ = false;
  std::size_t reached_ = 0;  // the equilibrium reached (kind_ == equilibrium)
  std::string message_ = "not decided within the time allowed";
  CycleMeasures cycle_;
  double speed_max_ = 0.0, speed_at_search_ = inf;  // look_for_equilibrium's trigger
  int searches_ = 0;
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
  using Tr = Tracker<ModelSystem<M>>;
  std::vector<typename Tr::Equilibrium> equilibria;
  if (has_eq) {
    typename Tr::Equilibrium e;
    e.w = eq;
    e.from_model = true;
    const EigenDecomposition<M::dim> d = eigen_decomposition<M::dim>(state_jacobian(model, p, eq.data()), false);
    e.stable = d.ok && (d.values.real().array() < 0).all();
    if (d.ok) e.leading_re = d.values.real().maxCoeff();
    equilibria.push_back(e);
  }
  IntegrateOptions with_section = options;  // plus the Poincare section x = x_e, upward
  with_section.sections.push_back({0, has_eq ? eq[0] : w0[0], +1});
  const int section_index = static_cast<int>(with_section.sections.size()) - 1;
  std::vector<int> rate;
  for (const StateInfo& s : model.info().states) rate.push_back(s.rate);
  int contacts = 0;
  for (const SwitchingInfo& s : model.info().switching)
    if (s.kind == SwitchingKind::contact) ++contacts;
  const double thr = std::isnan(a.stick_threshold) ? 1e-2 * model.stick_speed(p) : a.stick_threshold;
  Tr tracker(sys, std::move(equilibria), scales, rate, contacts, thr, a, t0, section_index);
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
