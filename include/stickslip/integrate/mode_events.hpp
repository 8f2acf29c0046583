// The driver's side of the set-valued contacts' modes (contact_modes.hpp has the mode logic and
// the equations): the modes at the start, the earliest mode event inside a step, the choice at its
// end, the log of transitions and the test for Zeno-like accumulations (docs/integration.md,
// "Contact modes").
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/integrate/contact_modes.hpp"
#include "stickslip/integrate/dense_output.hpp"
#include "stickslip/integrate/events.hpp"
#include "stickslip/integrate/integrator.hpp"

namespace stickslip::integration {

/// The driver's side of the contact modes (integrate_impl.hpp): the modes at the start, the
/// earliest mode event inside a step (the step is cut there), the choice at its end, the log of
/// transitions and the test for Zeno-like accumulations. The mode event functions are the first
/// count() switching functions of the System.
template <class Sys>
class ModeEvents {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Eigen::Matrix<double, dim, 1>;  ///< the state vector

  /// The contact modes of sys (kept by reference), with the Zeno test of `options` over [t0,
  /// t_end] (zeno_window 0: 1e-9 (t_end - t0)).
  ModeEvents(const Sys& sys, const IntegrateOptions& options, double t0, double t_end)
      : sys_(sys), modes_(sys.contact_modes()), n_(modes_.count()),
        zeno_events_(options.zeno_events),
        zeno_window_(options.zeno_window > 0 ? options.zeno_window : 1e-9 * (t_end - t0)),
        record_(options.record_switching), history_(static_cast<std::size_t>(n_)) {
    std::vector<double> s(std::size_t(sys.switching_count()));
    if (!s.empty()) sys.switching_scales(s.data());
    zero_tol_.resize(static_cast<std::size_t>(n_));
    // At rest to rounding: |v_r| within 1000 ulp of its scale, or within 1e-3 of the tolerance.
    for (int c = 0; c < n_; ++c)
      zero_tol_[std::size_t(c)] = std::max(1e3 * eps, 1e-3 * options.rtol) * s[std::size_t(c)];
  }

  int count() const { return n_; }  ///< the number of contacts
  const ContactMode* modes() const { return modes_.mode_data(); }  ///< the current modes, one per contact
  const std::vector<ContactMode>& modes_vector() const { return modes_.modes(); }  ///< the same, as a vector
  int changes() const { return changes_; }  ///< the mode changes of the last transition

  /// The modes at the start (w may be projected onto v_r = 0). false: a conflict (res says so).
  bool start(double t, State& w, IntegrationResult& res) {
    const auto choice = modes_.start(w, zero_tol_);
    if (!choice.ok) return fail_conflict(t, choice, res);
    return true;
  }
  /// Each mode function's sign while its mode lasts (a new slip starts at v_r = 0 with the
  /// direction it will take; a stuck contact's F_S - |F_req| is inside its bound).
  void set_signs(SwitchingSurfaces<Sys>& surfaces) const {
    for (int c = 0; c < n_; ++c) surfaces.set_sign(std::size_t(c), modes_.event_sign(c));
  }
  /// theta in [0, 1] of the earliest mode event of a step (located on its dense output as every
  /// event: the end on the far side of the crossing), or 2 if none; g1: the switching functions
  /// at the step's end; dense_of(): the step's dense output, asked for only when a function
  /// changed sign or may have crossed and come back inside (dop853 computes it on demand); (w0,
  /// f0) and (w1, f1): the state and its rate at the step's start and end.
  template <class DenseOf>
  double earliest(const DenseOf& dense_of, const std::vector<double>& g1,
                  const SwitchingSurfaces<Sys>& surfaces, const State& w0, const State& f0,
                  const State& w1, const State& f1) const {
    double th = 2.0;
    for (int c = 0; c < n_; ++c) {
      const int s = surfaces.sign(std::size_t(c));
      if (s == 0) continue;
      auto g = [&](const State& x) { return surfaces.value(x, std::size_t(c)); };
      if (modes_.mode(c) == ContactMode::stick || dips(c, s, w0, f0, w1, f1)) {
        const auto [lo, hi] = first_excess(dense_of(), g, s);
        if (lo < hi) {
          th = std::min(th, locate(dense_of(), g, lo, hi));
          continue;
        }
      }
      if (sign_of(g1[std::size_t(c)]) == s) continue;
      const DenseOutput<dim>& dense = dense_of();
      const auto [lo, hi] = bracket(dense, g, s);
      th = std::min(th, lo == hi ? lo : locate(dense, g, lo, hi));
    }
    return th;
  }
  /// At (t, w), the end of a step that ended on a mode event (g: the switching functions at w):
  /// the contacts whose function crossed, the stuck ones and any other at rest choose their
  /// modes; every change is logged. false: stop (a conflict or an accumulation; res says which).
  bool transition(double t, State& w, SwitchingSurfaces<Sys>& surfaces, const std::vector<double>& g,
                  IntegrationResult& res) {
    std::vector<int> at_rest, fired;
    std::vector<char> breaking(std::size_t(n_), 0);
    for (int c = 0; c < n_; ++c) {
      const int s = surfaces.sign(std::size_t(c));
      const bool crossed = s != 0 && sign_of(g[std::size_t(c)]) != s;
      if (crossed) fired.push_back(c);
      const ContactMode m = modes_.mode(c);
      if (m == ContactMode::stick) {
        at_rest.push_back(c);
        breaking[std::size_t(c)] = crossed ? 1 : 0;
      } else if (crossed || std::abs(modes_.relative_velocity(w, c)) <= zero_tol_[std::size_t(c)]) {
        at_rest.push_back(c);
      }
    }
    const std::vector<ContactMode> before = modes_.modes();
    const auto choice = modes_.choose(w, at_rest, breaking);
    if (!choice.ok) return fail_conflict(t, choice, res);
    changes_ = 0;
    for (int c = 0; c < n_; ++c) {
      const ContactMode from = before[std::size_t(c)], to = modes_.mode(c);
      const bool changed = from != to;
      if (changed) {
        ++changes_;
        ++res.stats.transitions;
        if (record_) res.transitions.push_back({c, t, from, to});
      }
      if (changed || std::find(fired.begin(), fired.end(), c) != fired.end()) {
        // Zeno-like accumulation: zeno_events events of this contact within zeno_window.
        auto& h = history_[std::size_t(c)];
        h.push_back(t);
        if (int(h.size()) > zeno_events_) h.erase(h.begin());
        if (int(h.size()) == zeno_events_ && t - h.front() <= zeno_window_) {
          res.status = IntegrationStatus::zeno;
          res.message = fmt::format(
              "contact {} ({}) had {} mode events within {} s up to t = {} (a Zeno-like "
              "accumulation of transitions; the run stops there)",
              c + 1, sys_.contact_name(c), zeno_events_, t - h.front(), t);
          return false;
        }
      }
    }
    set_signs(surfaces);
    return true;
  }

 private:
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  /// The bracket of the crossing of a mode function g (sign s while the mode lasts, the opposite
  /// at the step's end). A function that starts the step at exactly 0 (a new mode: v_r projected
  /// to 0, leaving it in the direction s) has its crossing where it comes back, not at theta = 0:
  /// the step's samples theta = 1/8 .. 1 give the first one with the opposite sign, halving
  /// towards 0 finds a point with sign s before it. None (the function leaves 0 on the wrong
  /// side): the event is at the start, (0, 0).
  template <class G>
  std::pair<double, double> bracket(const DenseOutput<dim>& dense, const G& g, int s) const {
    if (g(dense.r[0]) != 0.0) return {0.0, 1.0};
    State x(dense.r[0].size());
    double lo = 0.0;
    for (int j = 1; j <= 8; ++j) {
      const double th = j / 8.0;
      dense.at_theta(th, x);
      const int sj = sign_of(g(x));
      if (sj == s) {
        lo = th;
        continue;
      }
      if (lo > 0.0) return {lo, th};
      for (double t = th / 2; t > 1e-12 * th; t /= 2) {
        dense.at_theta(t, x);
        if (sign_of(g(x)) == s) return {t, th};
      }
      return {0.0, 0.0};
    }
    return {0.0, 1.0};
  }

  /// Whether a slipping contact's s v_r falls at the step's start and rises at its end with both
  /// ends on its side: a minimum inside, which may reach 0 (a stop born at a graze of v_r = 0,
  /// shorter than the step: missed at the ends). The rates from the states' (f0, f1), by a
  /// central difference (v_r is linear in the state for the built-in contacts: exact).
  bool dips(int c, int s, const State& w0, const State& f0, const State& w1, const State& f1) const {
    auto sv = [&](const State& w) { return s * modes_.relative_velocity(w, c); };
    if (!(sv(w0) > 0) || !(sv(w1) > 0)) return false;
    auto rate = [&](const State& w, const State& f) {
      const double e = 1e-6 / std::max(f.template lpNorm<Eigen::Infinity>(), 1e-300);
      const State a = w + e * f, b = w - e * f;
      return (sv(a) - sv(b)) / (2 * e);
    };
    return rate(w0, f0) < 0 && rate(w1, f1) > 0;
  }

  /// The first crossing inside a step of a stuck contact's F_S - |F_req| (g, sign s while it
  /// holds), or of a slipping one's v_r that dips (dips()). The state of a stuck block hardly changes (Den Hartog's oscillator: not at all), so
  /// its steps are long, and a forcing's peak inside one can lift |F_req| above F_S and back
  /// (missed at the step's ends: the block was held past its bound by 0.1 % of F_S at eta =
  /// 0.2), or above and back before the crossing at the step's end (the root finder on the whole
  /// step found that last one). g on the dense output at theta = 0, 1/8, .., 1; at each local
  /// minimum of those samples before the first one that crossed, s g is minimised on the two
  /// intervals around it (Brent, boost::math::tools::brent_find_minima). The bracket (lo, hi) of
  /// the first crossing, or (0, 0): none, or g is at its bound at the step's start (then the
  /// caller's bracket of a crossing at the step's end applies).
  template <class G>
  std::pair<double, double> first_excess(const DenseOutput<dim>& dense, const G& g, int s) const {
    constexpr int samples = 8;
    State x(dense.r[0].size());
    auto sg = [&](double th) {
      dense.at_theta(th, x);
      return s * g(x);
    };
    std::array<double, samples + 1> v{};
    v[0] = s * g(dense.r[0]);
    if (!(v[0] > 0)) return {0.0, 0.0};
    int crossed = 0;
    for (int j = 1; j <= samples && crossed == 0; ++j) {
      v[std::size_t(j)] = sg(double(j) / samples);
      if (!(v[std::size_t(j)] > 0)) crossed = j;
    }
    const int last = crossed > 0 ? crossed - 1 : samples;
    for (int j = 0; j <= last; ++j) {
      const bool below_left = j == 0 || v[std::size_t(j)] <= v[std::size_t(j - 1)];
      const bool below_right = j == samples || v[std::size_t(j)] <= v[std::size_t(j + 1)];
      if (!below_left || !below_right) continue;
      const double a = double(std::max(j - 1, 0)) / samples, b = double(std::min(j + 1, samples)) / samples;
      const auto [at, value] = boost::math::tools::brent_find_minima(sg, a, b, 40);
      if (value > 0) continue;
      return {at < double(j) / samples ? a : double(j) / samples, at};  // s g > 0 at its start
    }
    if (crossed > 0) return {double(crossed - 1) / samples, double(crossed) / samples};
    return {0.0, 0.0};
  }

  bool fail_conflict(double t, const typename ContactModes<typename Sys::Model>::Choice& choice,
                     IntegrationResult& res) const {
    std::string names;
    for (int c : choice.conflict)
      names += (names.empty() ? "" : ", ") + fmt::format("{} ({})", c + 1, sys_.contact_name(c));
    res.status = IntegrationStatus::mode_conflict;
    res.message = fmt::format("no consistent contact modes at t = {}: contact{} {}: {}", t,
                              choice.conflict.size() == 1 ? "" : "s", names, choice.why);
    return false;
  }

  const Sys& sys_;
  ContactModes<typename Sys::Model>& modes_;
  int n_;
  int zeno_events_;
  double zeno_window_;
  bool record_;
  std::vector<double> zero_tol_;
  std::vector<std::vector<double>> history_;
  int changes_ = 0;
};

}  // namespace stickslip::integration
