// The stroboscopic classification of a forced model's response (integrate/forced.hpp).
#include "stickslip/integrate/forced.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "stickslip/core/error.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

double forcing_period(const Parameters& p) {
  const ModelInfo& info = p.model().info();
  if (!info.forcing) throw InputError(fmt::format("model {} is not forced (it has no forcing period)", info.name));
  const double period = info.forcing->period(p.data(), std::size_t(-1), nullptr);
  if (!(std::isfinite(period) && period > 0)) {
    std::string at;
    for (std::size_t i = 0; i < p.size(); ++i)
      at += fmt::format("{}{} = {}", i ? ", " : "", p.model().parameter_set().info(i).name, format_double(p[i]));
    throw InputError(fmt::format("the forcing period {} = {} at {} (allowed: a finite number > 0)",
                                 info.forcing->period_text, format_double(period), at));
  }
  return period;
}

namespace {

/// What one forcing period of the trajectory did: the extremes of each state, the smallest
/// relative velocity, the time with a contact near sticking, the contact crossings.
struct PeriodRecord {
  Eigen::VectorXd lo, hi;
  double min_vr = std::numeric_limits<double>::infinity();
  double stick_time = 0.0;
  int crossings = 0;
};

}  // namespace

SimulationResult simulate_forced(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                                 const IntegrateOptions& options, const AttractorOptions& a) {
  validate(a);
  const double period = forcing_period(p);
  const ModelConcept& model = p.model().impl();
  const ModelInfo& info = p.model().info();
  const int n = info.dim(), ts = info.forcing->time_state;
  const Eigen::VectorXd scale = model.scales(p);
  std::vector<int> contacts;
  for (std::size_t i = 0; i < info.switching.size(); ++i)
    if (info.switching[i].kind == SwitchingKind::contact) contacts.push_back(static_cast<int>(i));
  const double thr = std::isnan(a.stick_threshold) ? 1e-2 * model.stick_speed(p) : a.stick_threshold;
  const int kmax = a.max_multiplicity;

  SimulationResult out;
  out.equilibrium = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  std::deque<Eigen::VectorXd> strobes;  // S_j, newest last (at most kmax + 2)
  std::deque<PeriodRecord> periods;     // the periods between them, newest last (at most kmax)
  PeriodRecord current;
  current.lo = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  current.hi = -current.lo;
  long j = 0;  // index of the next strobe time t0 + j T
  bool decided = false;
  int found_k = 0;
  double gap = 0.0;
  auto distance = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    double d = 0.0;
    for (int i = 0; i < n; ++i)
      if (i != ts) d = std::max(d, std::abs(u[i] - v[i]) / scale[i]);
    return d;
  };
  // The smallest k whose last two gaps and extrapolated drift are below cycle_tol on the newest
  // strobe (file comment); 0: none.
  auto passing = [&](double& d_out) {
    const int have = static_cast<int>(strobes.size());
    for (int k = 1; k <= kmax; ++k) {
      if (have < k + 2 || static_cast<int>(periods.size()) < k) break;
      const double d1 = distance(strobes[have - 1], strobes[have - 1 - k]);
      const double d0 = distance(strobes[have - 2], strobes[have - 2 - k]);
      if (!(d1 < a.cycle_tol && d0 < a.cycle_tol)) continue;
      const double r = d0 > 0 ? d1 / d0 : 0.0;
      if (r < 1 && d1 * r / (1 - r) < a.cycle_tol) {
        d_out = d1;
        return k;
      }
    }
    return 0;
  };
  // A period-1 response approached along a spiral of the stroboscopic map (multipliers near -1)
  // passes the test at k = 2 before k = 1 (S_j - S_(j-2) is the smaller gap): a k > 1 is kept
  // pending for 8 k more strobes, and a smaller k that passes meanwhile wins (measured: 8 of 200
  // basin samples of the Duffing oscillator between its folds were period 2 without it).
  int pending_k = 0;
  long pending_from = 0;
  double pending_gap = 0.0;
  auto decide = [&]() {
    double d = 0.0;
    const int k = passing(d);
    if (k == 1 || (k > 0 && pending_k > 0 && k < pending_k && pending_k % k == 0)) {
      found_k = k;
      gap = d;
      return true;
    }
    if (k > 0 && pending_k == 0) {
      pending_k = k;
      pending_from = j;
      pending_gap = d;
    }
    if (pending_k > 0 && j - pending_from >= 8L * pending_k) {
      found_k = pending_k;
      gap = pending_gap;
      return true;
    }
    return false;
  };
  auto sample = [&](const Eigen::VectorXd& w, double dt) {
    if (contacts.empty()) return;
    const Eigen::VectorXd g = model.switching(p, w);
    bool near = false;
    for (int c : contacts) {
      current.min_vr = std::min(current.min_vr, g[c]);
      near = near || std::abs(g[c]) <= thr;
    }
    if (near) current.stick_time += dt;
  };
  auto observer = [&](const StepView& v) {
    const DenseStep& d = v.dense;
    const double ta = d.t0, tb = d.t1();
    // The part of the step in each forcing period: extremes at the zeros of each component's
    // derivative (bisection on the dense output), samples for min v_r and the stick time.
    double from = ta;
    while (from < tb) {
      const double strobe = t0 + static_cast<double>(j) * period;
      const double to = std::min(tb, strobe);
      if (to > from) {
        const double th0 = (from - ta) / d.h, th1 = (to - ta) / d.h;
        constexpr int pieces = 8;
        for (int i = 0; i < n; ++i) {
          if (i == ts) continue;
          double tl = th0, dl = d.component_derivative(tl, i);
          for (int q = 1; q <= pieces; ++q) {
            const double tr = th0 + (th1 - th0) * q / pieces, dr = d.component_derivative(tr, i);
            if ((dl < 0) != (dr < 0)) {
              double lo = tl, hi = tr, dlo = dl;
              for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
                const double mid = 0.5 * (lo + hi), dm = d.component_derivative(mid, i);
                if ((dm < 0) == (dlo < 0)) {
                  lo = mid;
                  dlo = dm;
                } else {
                  hi = mid;
                }
              }
              const double val = d.component(0.5 * (lo + hi), i);
              current.lo[i] = std::min(current.lo[i], val);
              current.hi[i] = std::max(current.hi[i], val);
            }
            tl = tr;
            dl = dr;
          }
          for (double th : {th0, th1}) {
            const double val = d.component(th, i);
            current.lo[i] = std::min(current.lo[i], val);
            current.hi[i] = std::max(current.hi[i], val);
          }
        }
        for (int q = 0; q < pieces; ++q) {
          const double th = th0 + (th1 - th0) * (q + 0.5) / pieces;
          sample(d.at_theta(th), (to - from) / pieces);
        }
      }
      for (const Event& e : v.events)
        if (e.kind == EventKind::switching && e.t > from && e.t <= to &&
            std::find(contacts.begin(), contacts.end(), e.index) != contacts.end())
          ++current.crossings;
      if (to < strobe) break;
      // A strobe time in this step: S_j from the dense output; the period it closes is recorded.
      Eigen::VectorXd s = d.at_theta((strobe - ta) / d.h);
      if (j > 0) {
        periods.push_back(current);
        if (static_cast<int>(periods.size()) > kmax) periods.pop_front();
      }
      current = PeriodRecord{};
      current.lo = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
      current.hi = -current.lo;
      if (strobe >= t0 + a.transient) {
        strobes.push_back(std::move(s));
        if (static_cast<int>(strobes.size()) > kmax + 2) strobes.pop_front();
      }
      ++j;
      out.returns = static_cast<int>(j);
      if (!decided && decide()) {
        decided = true;
        out.decided_at = strobe;
        if (a.stop_when_converged) return false;
      }
      from = strobe;
    }
    return true;
  };
  out.integration = model.integrate(p, w0, t0, t_end, options, observer);
  if (!decided) {
    out.attractor = AttractorKind::undecided;
    out.message = out.integration.ok()
                      ? fmt::format("no periodic response of at most {} forcing periods (T = {}) decided "
                                    "by t = {}: quasi-periodic, chaotic, or a longer transient",
                                    kmax, format_double(period), format_double(out.integration.t))
                      : out.integration.message;
    return out;
  }
  out.attractor = AttractorKind::cycle;
  CycleMeasures& c = out.cycle;
  c.period = found_k * period;
  c.multiplicity = found_k;
  c.return_gap = gap;
  c.state_min = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  c.state_max = -c.state_min;
  double stick = 0.0, min_vr = std::numeric_limits<double>::infinity();
  int crossings = 0;
  for (int q = static_cast<int>(periods.size()) - found_k; q < static_cast<int>(periods.size()); ++q) {
    const PeriodRecord& r = periods[static_cast<std::size_t>(q)];
    c.state_min = c.state_min.cwiseMin(r.lo);
    c.state_max = c.state_max.cwiseMax(r.hi);
    stick += r.stick_time;
    min_vr = std::min(min_vr, r.min_vr);
    crossings += r.crossings;
  }
  c.section_state = strobes.back();
  c.section_time = out.decided_at;
  if (ts >= 0) {
    // The time's "extremes" over the response are its ends (t0 + j T - k T .. t0 + j T).
    c.state_min[ts] = c.section_time - c.period;
    c.state_max[ts] = c.section_time;
  }
  c.amplitude = 0.5 * (c.state_max[0] - c.state_min[0]);
  c.min_vr = contacts.empty() ? std::numeric_limits<double>::quiet_NaN() : min_vr;
  c.stick_fraction = stick / c.period;
  // A set-valued contact changes mode at its crossings (a slip reversal, a stick): the
  // transitions of the last k periods.
  for (const ModeTransition& m : out.integration.transitions)
    if (m.t > c.section_time - c.period && m.t <= c.section_time) ++crossings;
  c.switchings = crossings;
  return out;
}

}  // namespace stickslip
