#include "stickslip/bifurcation/cycles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <boost/math/tools/roots.hpp>
#include <fmt/format.h>

#include "stickslip/bifurcation/hybrid_cycles.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

double parameter_scale(const Parameters& base, std::size_t which, double near) {
  const double s = std::max({std::abs(near), std::abs(base.values()[which]),
                             std::abs(base.set().info(which).default_value)});
  return s > 0 && std::isfinite(s) ? s : 1.0;
}

ParamRange hopf_search_range(const Parameters& base, std::size_t which, double near) {
  const double half =
      near != 0 ? 0.5 * std::max(std::abs(near), 1e-6 * parameter_scale(base, which, near)) : 1.0;
  ParamRange range{base.name(which), near - half, near + half, 4001, Spacing::linear};
  // Keep the search inside the parameter's valid set (e.g. sigma2 >= 0).
  const ParameterInfo& info = base.set().info(which);
  if (range.from < info.min || (info.min_open && range.from <= info.min))
    range.from = info.min_open ? info.min + std::max(std::abs(near) * 1e-3, 1e-12) : info.min;
  if (range.to > info.max || (info.max_open && range.to >= info.max))
    range.to = info.max_open ? info.max - std::max(std::abs(near) * 1e-3, 1e-12) : info.max;
  return range;
}

const char* to_string(CycleStart s) { return s == CycleStart::hopf ? "hopf" : "simulation"; }

namespace {
// The branch stops at param_end: a value outside the parameter's valid set (sigma2 = -5) would
// continue into parameters the model refuses everywhere else.
void check_branch_end(const Parameters& base, const std::string& param, const CycleOptions& opt) {
  if (std::isnan(opt.param_end)) return;
  std::vector<double> values = base.values();
  values[base.index(param)] = opt.param_end;
  base.set().validate(values, "the end of the cycle branch (--to)");
}

// One period of the simulated cycle from its section return, at the nodes of a uniform mesh of
// `ntst` intervals and degree `ncol` (node j ncol + i at t = (j + i / ncol) / ntst of the period:
// periodic.hpp's layout), read from the integrator's dense output of each step.
PeriodicOrbit sampled_orbit(const Parameters& base, const Eigen::VectorXd& w0, double period,
                            int ntst, int ncol, const IntegrateOptions& io) {
  PeriodicOrbit o;
  o.ncol = ncol;
  o.period = period;
  o.mesh.resize(std::size_t(ntst) + 1);
  for (int j = 0; j <= ntst; ++j) o.mesh[std::size_t(j)] = double(j) / ntst;
  const int nodes = ntst * ncol + 1;
  o.nodes.resize(w0.size(), nodes);
  int next = 0;
  auto observer = [&](const StepView& v) {
    const double t_end = v.dense.t0 + v.dense.h;
    for (; next < nodes; ++next) {
      const double t = period * double(next) / double(nodes - 1);
      if (t > t_end) break;
      const double th = v.dense.h > 0 ? std::clamp((t - v.dense.t0) / v.dense.h, 0.0, 1.0) : 1.0;
      o.nodes.col(next) = v.dense.at_theta(th);
    }
    return true;
  };
  const IntegrationResult r = integrate(base, w0, 0.0, period, io, observer);
  for (; next < nodes; ++next) o.nodes.col(next) = r.w;  // t = period, past the last step's end by rounding
  return o;
}

// A smooth branch of a model whose contacts stick ends where its orbit first sticks: where it
// touches v_r = 0 (a grazing) or where a crossing of v_r = 0 would hold (CycleOptions::reversal).
// The reversal test: at each crossing of v_r,c = 0 (its time on the orbit's polynomials: a
// crossing is a segment end of the mesh only once the segments are established, and a forced
// response's are not always) the force that would hold c stuck, with the other contacts slipping
// in their own directions, against c's static bound.
void stop_where_it_sticks(const Parameters& base, std::size_t which, CycleOptions& opt) {
  std::shared_ptr<ContactField> cf(base.model().impl().contact_field(base).release());
  if (!cf) return;
  opt.stop_at_grazing = true;
  opt.reversal = [cf, values = base.values(), which](const PeriodicOrbit& o, const CyclePoint&) {
    std::vector<double> q = values;
    q[which] = o.param;
    cf->set_parameters(q);
    const int nc = cf->contacts();
    const Eigen::Index cols = o.nodes.cols() - 1;  // the last node is the first again
    // The node times: i / ncol of each mesh interval.
    auto node_time = [&](Eigen::Index c) {
      const Eigen::Index j = std::min<Eigen::Index>(c / o.ncol, o.ntst() - 1);
      return o.mesh[std::size_t(j)] +
             (o.mesh[std::size_t(j) + 1] - o.mesh[std::size_t(j)]) * double(c - j * o.ncol) / o.ncol;
    };
    Eigen::MatrixXd vr(nc, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (int c = 0; c < nc; ++c) vr(c, j) = cf->relative_velocity(o.nodes.col(j).data(), c);
    std::vector<ContactMode> modes(static_cast<std::size_t>(nc));
    std::vector<double> force(static_cast<std::size_t>(nc));
    double best = std::numeric_limits<double>::quiet_NaN();
    for (int c = 0; c < nc; ++c)
      for (Eigen::Index j = 0; j < cols; ++j) {
        // A sign change of v_r,c from node j to the next (an exact zero counted at its node): the
        // crossing's time on the orbit's polynomials (TOMS 748, to rounding), its state there.
        const Eigen::Index next = (j + 1) % cols;
        const double a = vr(c, j), b = vr(c, next);
        if (!(a * b < 0 || (a == 0 && vr(c, (j + cols - 1) % cols) * b < 0))) continue;
        Eigen::VectorXd w = o.nodes.col(j);
        if (a != 0) {
          const double t0 = node_time(j), t1 = next == 0 ? 1.0 : node_time(next);
          auto v_at = [&](double t) { return cf->relative_velocity(o.at(t).data(), c); };
          std::uintmax_t iterations = 60;
          const auto [lo, hi] = boost::math::tools::toms748_solve(
              v_at, t0, t1, a, b, boost::math::tools::eps_tolerance<double>(52), iterations);
          w = o.at(0.5 * (lo + hi));
        }
        for (int d = 0; d < nc; ++d)
          modes[std::size_t(d)] = d == c ? ContactMode::stick
                                  : vr(d, j) < 0 ? ContactMode::slip_negative
                                                 : ContactMode::slip_positive;
        cf->set_modes(modes);
        cf->forces(w.data(), force.data());
        const double bound = cf->bound(c);
        const double margin = (std::abs(force[std::size_t(c)]) - bound) / bound;
        if (!(margin >= best)) best = margin;  // (NaN best: the first)
      }
    return best;
  };
}

// The hybrid solver's view of the model at base (hybrid_cycles.hpp), with the scales of opt.
HybridSetup hybrid_setup(const Parameters& base, std::size_t which, ContactField& cf,
                         const CycleOptions& opt) {
  HybridSetup su;
  su.field = &cf;
  su.base = base.values();
  su.which = which;
  su.state_scale = Eigen::Map<const Eigen::VectorXd>(opt.state_scale.data(), Eigen::Index(opt.state_scale.size()));
  // A relative velocity's scale: its largest change along one state's scale.
  const Eigen::Index n = su.state_scale.size();
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  double vs = 0;
  for (int c = 0; c < cf.contacts(); ++c)
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::VectorXd e = z;
      e[i] = su.state_scale[i];
      vs = std::max(vs, std::abs(cf.relative_velocity(e.data(), c) - cf.relative_velocity(z.data(), c)));
    }
  su.vr_scale = vs > 0 ? vs : 1.0;
  su.time_state = opt.time_state;
  su.forced_period = opt.forced_period;
  su.period_multiple = opt.period_multiple;
  return su;
}

// A forced hybrid orbit's time moved into [0, T_f) (CycleOptions::time_state; autonomous: as it
// is): only the forcing's phase matters, and a simulated cycle's time is thousands of seconds.
void wrap_time(HybridOrbit& o, const CycleOptions& opt) {
  if (opt.time_state < 0 || o.segments.empty()) return;
  const double tf = opt.forced_period(o.param, nullptr);
  const double shift = std::floor(o.segments.front().nodes(opt.time_state, 0) / tf) * tf;
  for (HybridSegment& s : o.segments) s.nodes.row(opt.time_state).array() -= shift;
}

// A hybrid orbit without stick phases as the smooth collocation's start. A forced one from the
// time where the forcing's phase is 0 (the collocation's t(0) = 0, CycleOptions::time_state),
// resampled there on `fine` uniform intervals (solve_cycle_at adapts them).
PeriodicOrbit smooth_guess(const HybridOrbit& h, const CycleOptions& opt) {
  PeriodicOrbit po = h.joined();
  if (opt.time_state < 0) return po;
  const int ts = opt.time_state;
  const double period = h.period(), tf = opt.forced_period(h.param, nullptr);
  const double t0 = po.nodes(ts, 0);
  const double tau0 = std::fmod(std::ceil(t0 / tf) * tf - t0, period) / period;
  const int fine = std::min(4 * opt.ntst, 20'000);
  PeriodicOrbit out;
  out.ncol = po.ncol;
  out.period = period;
  out.param = po.param;
  out.mesh.resize(std::size_t(fine) + 1);
  for (int j = 0; j <= fine; ++j) out.mesh[std::size_t(j)] = double(j) / fine;
  const int nodes = fine * po.ncol + 1;
  out.nodes.resize(po.nodes.rows(), nodes);
  for (int c = 0; c < nodes; ++c) {
    const double tau = double(c) / double(nodes - 1);
    double at = tau + tau0;
    at -= std::floor(at);
    out.nodes.col(c) = po.at(at);
    out.nodes(ts, c) = tau * period;
  }
  return out;
}

// b's points and special points after a's (b's first point, a repeat of a's last, skipped when
// `skip_first`); b's status, message and last orbit.
void append_branch(CycleBranch& a, const CycleBranch& b, bool skip_first) {
  const std::size_t from = skip_first && !b.points.empty() ? 1 : 0;
  const std::size_t shift = a.points.size() - from;
  a.points.insert(a.points.end(), b.points.begin() + std::ptrdiff_t(from), b.points.end());
  if (b.orbits.size() >= from) a.orbits.insert(a.orbits.end(), b.orbits.begin() + std::ptrdiff_t(from), b.orbits.end());
  for (CycleSpecialPoint sp : b.special) {
    sp.after += shift;
    a.special.push_back(std::move(sp));
  }
  a.status = b.status;
  a.message = b.message;
  a.last = b.last;
  a.steps += b.steps;
  a.rejected += b.rejected;
  a.newton_iterations += b.newton_iterations;
  a.factorizations += b.factorizations;
  a.seconds += b.seconds;
}

// The stick-slip cycle that a simulation at p1 from w0 reaches (at most 500 periods of the
// cycle it left, event-located at rtol 1e-11), as a hybrid orbit at p1's parameter `which`;
// empty segments and `why` when it reaches no cycle or one without mode changes.
HybridOrbit stuck_cycle_at(const Parameters& p1, std::size_t which, const Eigen::VectorXd& w0,
                           double period, const CycleOptions& opt, std::string& why) {
  IntegrateOptions io;
  io.rtol = 1e-11;
  AttractorOptions ao;
  ao.stop_when_converged = true;
  const SimulationResult sim = simulate(p1, w0, 0.0, 500.0 * period, io, ao);
  HybridOrbit o;
  if (sim.attractor != AttractorKind::cycle) {
    why = "a simulation just past it reaches no cycle";
    return o;
  }
  o = hybrid_orbit_from_simulation(p1, sim.cycle.section_state, sim.cycle.period, opt.ntst, opt.ncol,
                                   1e-12, why);
  o.param = p1.values()[which];
  wrap_time(o, opt);
  return o;
}

// The pure-slip branch from the Hopf point nearest the grazing orbit g's parameter (searched as
// cycles does), up to its grazing: appended to br in reverse (from g down to the Hopf point) when
// it ends at g (the parameter to 1e-8 of its scale, the period to 1e-6), br's status then
// hopf_point. False (br unchanged) otherwise.
bool append_pure_slip_from_hopf(const Parameters& base, std::size_t which, const HybridOrbit& g,
                                const CycleOptions& opt, CycleBranch& br) {
  CycleOptions up = opt;
  stop_where_it_sticks(base, which, up);
  up.param_end = std::numeric_limits<double>::quiet_NaN();
  up.on_point = nullptr;
  CycleRun run;
  try {
    run = with_field(base.model(), [&](const auto& f) { return generic::cycles(f, base, which, g.param, up); });
  } catch (const InputError&) {
    return false;  // no Hopf point near
  }
  const CycleBranch& h = run.branch;
  if (h.status != CycleStatus::grazing_stop || h.points.size() < 2) return false;
  const CyclePoint& end = h.points.back();
  const double scale = std::max(std::abs(g.param), opt.param_scale);
  if (std::abs(end.param - g.param) > 1e-8 * scale || std::abs(end.period - g.period()) > 1e-6 * g.period())
    return false;
  // h's points but its last (g itself), from g's side down to the Hopf point.
  const std::size_t n = h.points.size() - 1;
  CycleBranch rev;
  for (std::size_t i = n; i-- > 0;) {
    rev.points.push_back(h.points[i]);
    rev.points.back().param_rate = -rev.points.back().param_rate;
    if (opt.keep_orbits && i < h.orbits.size()) rev.orbits.push_back(h.orbits[i]);
  }
  for (const CycleSpecialPoint& sp : h.special) {
    if (sp.type == CycleEvent::grazing || sp.after + 1 >= n) continue;
    CycleSpecialPoint r = sp;
    r.after = n - 2 - sp.after;
    rev.special.push_back(r);
  }
  rev.status = CycleStatus::hopf_point;
  rev.message = br.message + fmt::format("; on as the pure-slip cycles down to the Hopf point at {} = {} "
                                         "(its branch, reversed)",
                                         base.name(which), format_double(run.hopf.value));
  rev.last = br.last;
  rev.steps = h.steps;
  rev.rejected = h.rejected;
  rev.newton_iterations = h.newton_iterations;
  rev.factorizations = h.factorizations;
  rev.seconds = h.seconds;
  append_branch(br, rev, false);
  return true;
}

// The orbit o with a stop of contact c of duration 0 after segment k (at its end state): where a
// reversal's required force reaches the static bound, the sequence a stop is born into.
HybridOrbit with_stop_after(const HybridOrbit& o, std::size_t k, int c) {
  HybridOrbit out = o;
  HybridSegment stop;
  stop.modes = o.segments[k].modes;
  stop.modes[std::size_t(c)] = ContactMode::stick;
  stop.duration = 0;
  constexpr int intervals = 4;
  for (int j = 0; j <= intervals; ++j) stop.mesh.push_back(double(j) / intervals);
  const Eigen::VectorXd end = o.segments[k].nodes.col(o.segments[k].nodes.cols() - 1);
  stop.nodes = end.replicate(1, intervals * o.ncol + 1);
  out.segments.insert(out.segments.begin() + std::ptrdiff_t(k) + 1, std::move(stop));
  return out;
}

// The hybrid branch from `guess` (a stick-slip cycle), and, where its stick segments vanish at a
// grazing-sliding point, on as the pure-slip cycles of the smooth collocation.
// A special point of `before` (all of them, or but the last: the change just located) where the
// cycle p is: the same parameter, period and amplitude to 1e-8 of their sizes.
bool passed_before(const CycleBranch& before, const CyclePoint& p, bool but_last, double mu_scale) {
  const std::size_t n = before.special.size() - (but_last && !before.special.empty() ? 1 : 0);
  for (std::size_t i = 0; i < n; ++i) {
    const CyclePoint& q = before.special[i].point;
    if (std::abs(q.param - p.param) <= 1e-8 * mu_scale && std::abs(q.period - p.period) <= 1e-8 * p.period &&
        q.max.size() == p.max.size() && ((q.max - p.max).cwiseAbs().array() <= 1e-8 * (1 + p.max.cwiseAbs().array())).all())
      return true;
  }
  return false;
}

CycleBranch hybrid_branch(const Parameters& base, std::size_t which, const HybridOrbit& guess,
                          const CycleOptions& opt, double direction, const CycleBranch* earlier) {
  const auto cf = base.model().impl().contact_field(base);
  const HybridSetup su = hybrid_setup(base, which, *cf, opt);
  HybridBranch hb = continue_hybrid(su, guess, opt, direction);
  CycleBranch br = std::move(hb.branch);
  for (int change = 0; change < 8 && br.status == CycleStatus::sequence_change && !br.points.empty(); ++change) {
    const double period = hb.last_orbit.period();
    HybridOrbit o = without_vanished(hb.last_orbit, vanished_fraction, su.time_state);
    const bool sticks = std::any_of(o.segments.begin(), o.segments.end(), [](const HybridSegment& s) {
      return std::find(s.modes.begin(), s.modes.end(), ContactMode::stick) != s.modes.end();
    });
    const std::size_t np = br.points.size();
    // The way the branch came: from the last two points of different parameter (the located
    // change can repeat the point before it).
    double came = 1.0;
    for (std::size_t q = np; q-- > 1;)
      if (br.points[q].param != br.points[q - 1].param) {
        came = br.points[q].param < br.points[q - 1].param ? -1.0 : 1.0;
        break;
      }
    const bool vanished = o.segments.size() < hb.last_orbit.segments.size();
    if (!o.segments.empty() && !sticks && vanished) {
      // Only slip left: the smooth collocation takes over, until it grazes again. The pure-slip
      // cycles lie on the side the hybrid branch came from where the branch folds at the grazing
      // point (the paper's values), else beyond it.
      CycleOptions smooth = opt;
      stop_where_it_sticks(base, which, smooth);
      const PeriodicOrbit po = smooth_guess(o, opt);
      // Each way first a few steps, the way chosen, then the branch that way.
      CycleOptions probe = smooth;
      probe.continuation.max_steps = std::min<std::size_t>(smooth.continuation.max_steps, 3);
      probe.on_point = nullptr;
      CycleBranch sm;
      double way = 0;
      for (const double dir : {-came, came}) {
        sm = with_field(base.model(), [&](const auto& f) {
          return generic::cycles_from_orbit(f, base, which, po, probe, dir);
        });
        // Not the way where a reversal would hold at once (past a crossing-sliding point from
        // its sticking side the slipping cycles lie beyond it, not back).
        const bool holds = sm.points.size() >= 2 && sm.points[1].reversal_margin < 0;
        if (sm.points.size() >= 3 && sm.status != CycleStatus::start_failed && !holds) {
          way = dir;
          break;
        }
      }
      if (way == 0 && !sm.points.empty()) {
        sm.message = "neither way has slipping cycles that hold";
        sm.points.clear();
      }
      if (sm.points.empty()) {
        // At the paper's values the grazing orbit sits on a canard (the pure-slip period changes
        // by 3 s within 1e-10 in sigma2), where the smooth collocation does not start from it;
        // the pure-slip cycles that end there are those born at a Hopf point: that branch,
        // reversed, when it ends at this grazing orbit.
        if (append_pure_slip_from_hopf(base, which, hb.last_orbit, opt, br)) return br;
        br.message += "; the pure-slip cycles from there did not start (" + sm.message + ")";
        return br;
      }
      // Slipping cycles from a change the branch has passed before (the non-stop responses it came
      // down from, reached again up the mirror image of its one-stop responses): the rest would
      // retrace them.
      const double mu_scale = std::max(std::abs(o.param), opt.param_scale);
      if ((earlier && passed_before(*earlier, sm.points.front(), false, mu_scale)) ||
          passed_before(br, sm.points.front(), true, mu_scale)) {
        br.status = CycleStatus::closed;
        br.message += "; from there on it would retrace its own earlier points (the slipping cycles "
                      "it passed at the same parameter and period)";
        return br;
      }
      if (way != 0 && probe.continuation.max_steps < smooth.continuation.max_steps)
        sm = with_field(base.model(), [&](const auto& f) {
          return generic::cycles_from_orbit(f, base, which, po, smooth, way);
        });
      append_branch(br, sm, true);
      return br;
    }
    // The new sequence at the change itself where the change says what it is: the orbit without
    // its vanished segments (a stop at a reversal, one contact's stick phase inside the others'
    // motion), or with a stop of duration 0 born where a reversal's required force reached the
    // static bound (crossing-sliding). Continued from there both ways: the way its new segment
    // grows is the branch's way on; the other fails its sequence check at once.
    std::vector<HybridOrbit> direct;
    if (o.segments.size() >= 2 && vanished) direct.push_back(o);
    const SequenceCheck& ch = hb.change;
    if (ch.worst < ch.reversal_after.size() && ch.reversal_after[ch.worst] >= 0)
      direct.push_back(with_stop_after(hb.last_orbit, std::size_t(ch.reversal_after[ch.worst]),
                                       ch.reversal_contact[ch.worst]));
    bool went_on = false;
    const double mu_scale = std::max(std::abs(hb.last_orbit.param), opt.param_scale);
    for (const HybridOrbit& d : direct) {
      for (const double dir : {came, -came}) {
        HybridBranch nb;
        try {
          nb = continue_hybrid(su, d, opt, dir);
        } catch (const InputError&) {
          break;  // not a sequence of one contact's change at each event
        }
        // Gone on: a few points away from the change (a branch may come back to its parameter:
        // the two-stop orbits between mirror images of a one-stop response).
        const bool moved = std::any_of(nb.branch.points.begin(), nb.branch.points.end(), [&](const CyclePoint& q) {
          return std::abs(q.param - d.param) > 1e-9 * mu_scale;
        });
        if (nb.branch.points.size() < 3 || !moved) continue;
        append_branch(br, nb.branch, true);
        hb = std::move(nb);
        went_on = true;
        break;
      }
      if (went_on) break;
    }
    if (went_on) continue;
    // Another sequence: the cycle that a simulation a little past the change reaches (a stable
    // cycle), continued on with its own segments.
    const double mu_c = hb.last_orbit.param;
    const double mu_1 = mu_c + came * 1e-3 * std::max(std::abs(mu_c), opt.param_scale);
    if (!std::isnan(opt.param_end) && (opt.param_end - mu_1) * came <= 0) return br;
    const ParameterInfo& pi = base.set().info(which);
    if (mu_1 < pi.min || mu_1 > pi.max) return br;
    std::string why;
    HybridOrbit next = stuck_cycle_at(base.with(which, mu_1), which,
                                      hb.last_orbit.segments.front().nodes.col(0), period, opt, why);
    // The same sequence again: the change is not crossed by the simulation (it reached the same
    // kind of cycle on the other side), so the branch ends there.
    auto sequence = [](const HybridOrbit& h) {
      std::vector<std::vector<ContactMode>> q;
      for (const HybridSegment& g : h.segments) q.push_back(g.modes);
      return q;
    };
    if (!next.segments.empty() && sequence(next) == sequence(hb.last_orbit))
      why = "a simulation just past it reaches a cycle of the same segment sequence";
    if (next.segments.empty() || sequence(next) == sequence(hb.last_orbit)) {
      br.message += "; the branch does not go on (" + why + ")";
      return br;
    }
    next.param = mu_1;
    hb = continue_hybrid(su, next, opt, came);
    if (hb.branch.points.empty()) {
      br.message += "; the cycle past it did not converge (" + hb.branch.message + ")";
      return br;
    }
    // Segments that the solve shrinks to nothing: the simulation's cycle has contacts that change
    // together (two blocks in phase), slightly apart only because its antiphase part had not died
    // out yet.
    const CyclePoint& first = hb.branch.points.front();
    if (std::any_of(first.segments.begin(), first.segments.end(),
                    [&](const CycleSegment& g) { return g.duration < 1e-6 * first.period; })) {
      br.message += "; the branch does not go on (the cycle a simulation just past it reaches has "
                    "several contacts changing their modes at one instant, not supported by the "
                    "hybrid cycles)";
      return br;
    }
    append_branch(br, hb.branch, false);
  }
  return br;
}

// The stick-slip cycle just past a grazing orbit g (the smooth branch's end, moving in the
// parameter's direction `direction`): simulated from g's state of smallest v_r at a parameter a
// little beyond, its hybrid orbit, and the grazing-sliding point where its stick segment's
// duration is 0 (a secant on the parameter, the hybrid system solved at each value).
struct PastGrazing {
  bool ok = false;
  std::string why;
  HybridOrbit start;
  double side = 0;  ///< the side of the grazing point where the stick-slip cycles are (+-1)
  std::optional<HybridSolve> onset;
  CycleBranch toward;  ///< the hybrid branch from `start` back to the onset (without it)
};
PastGrazing past_grazing(const Parameters& base, std::size_t which, const PeriodicOrbit& g,
                         double direction, const CycleOptions& opt) {
  PastGrazing out;
  const double mu_g = g.param;
  const double delta = 1e-3 * std::max(std::abs(mu_g), opt.param_scale);
  // The stick-slip cycles lie on one side of the grazing point: on the branch's way on, or back
  // (a nonsmooth fold, where an unstable pure-slip cycle meets the stick-slip one).
  for (const double side : {direction, -direction}) {
    out.start = stuck_cycle_at(base.with(which, mu_g + side * delta), which, g.nodes.col(0), g.period, opt, out.why);
    if (out.start.segments.empty()) continue;
    out.side = side;
    out.ok = true;
    break;
  }
  if (!out.ok) return out;
  direction = out.side;
  // The stick segment (the one with a stuck contact) and its duration's zero.
  const auto cf = base.model().impl().contact_field(base);
  const HybridSetup su = hybrid_setup(base, which, *cf, opt);
  int k = -1;
  for (std::size_t i = 0; i < out.start.segments.size(); ++i) {
    const auto& m = out.start.segments[i].modes;
    if (std::find(m.begin(), m.end(), ContactMode::stick) != m.end()) k = int(i);
  }
  if (k < 0) return out;
  HybridSolve a = solve_hybrid_at(su, out.start, out.start.param, opt);
  if (!a.converged) return out;
  out.start = a.orbit;
  // Back towards the grazing point: the branch's stretch there, which ends where the stick
  // segment's duration reaches 0 (the grazing-sliding point, located on the hybrid side).
  CycleOptions back = opt;
  back.param_end = mu_g;
  back.on_point = nullptr;
  HybridBranch hb = continue_hybrid(su, a.orbit, back, -direction);
  if (hb.branch.status == CycleStatus::sequence_change && !hb.branch.special.empty() &&
      (hb.branch.special.back().type == CycleEvent::grazing_sliding ||
       hb.branch.special.back().type == CycleEvent::crossing_sliding)) {
    HybridSolve onset;
    onset.converged = true;
    onset.orbit = hb.last_orbit;
    onset.point = hb.branch.special.back().point;
    out.onset = std::move(onset);
    hb.branch.points.pop_back();  // the located point: the onset
  }
  out.toward = std::move(hb.branch);
  return out;
}

// A smooth branch of a model with contacts that stick, ended where its orbit sticks (status
// grazing_stop: stop_where_it_sticks), goes on as hybrid cycles: from the cycle a simulation a
// little past the located orbit reaches, back to the onset where it can be located from the hybrid
// side, and on from there. `near`: the parameter value the branch's scales were prepared at.
void continue_where_it_sticks(const Parameters& base, std::size_t which, double near, CycleOptions opt,
                              CycleBranch& br) {
  const double direction =
      br.points.back().param >= br.points[br.points.size() - 2].param ? 1.0 : -1.0;
  // The scales and bounds the smooth branch had (generic::cycles prepared its own copy).
  with_field(base.model(), [&](const auto& f) {
    generic::prepare_cycle_options(f, base, which, near, opt);
    return 0;
  });
  const PastGrazing pg = past_grazing(base, which, br.last, direction, opt);
  if (!pg.ok) {
    br.message += "; the hybrid branch past it could not start (" + pg.why + ")";
    return;
  }
  // The grazing point is the grazing-sliding point, located from the hybrid side (the stick
  // segment's duration 0) when it could be; the branch keeps the pure-slip side's grazing orbit
  // (min v_r = 0) as its last smooth point: two locations of one point (docs/periodic.md).
  for (CycleSpecialPoint& sp : br.special)
    if (sp.type == CycleEvent::grazing) {
      sp.type = CycleEvent::grazing_sliding;
      if (pg.onset) {
        sp.point = pg.onset->point;
        sp.refined = true;
      }
    }
  // The stretch from the onset to the start (the march back, reversed), then on from the start.
  CycleBranch between;
  between.points.assign(pg.toward.points.rbegin(), pg.toward.points.rend());
  for (CyclePoint& q : between.points) q.param_rate = -q.param_rate;
  between.status = br.status;
  append_branch(br, between, false);
  CycleBranch hy = hybrid_branch(base, which, pg.start, opt, pg.side, &br);
  // A simulation past a crossing-sliding point that reaches a slipping cycle: the smooth side
  // stopped early (a reversal left tangentially, the static level equal to the kinetic one, is
  // resolved less well by the smooth collocation), and the hybrid branch's first crossing-sliding
  // point, its reversals as events, is the point: one special point where it is located there.
  auto stuck = [](const HybridSegment& g) {
    return std::find(g.modes.begin(), g.modes.end(), ContactMode::stick) != g.modes.end();
  };
  if (std::none_of(pg.start.segments.begin(), pg.start.segments.end(), stuck)) {
    auto sp = std::find_if(br.special.begin(), br.special.end(),
                           [](const CycleSpecialPoint& q) { return q.type == CycleEvent::crossing_sliding; });
    auto again = std::find_if(hy.special.begin(), hy.special.end(),
                              [](const CycleSpecialPoint& q) { return q.type == CycleEvent::crossing_sliding; });
    if (sp != br.special.end() && again != hy.special.end()) {
      sp->point = again->point;
      sp->refined = again->refined;
      hy.special.erase(again);
    }
  }
  append_branch(br, hy, !between.points.empty());
}
}  // namespace

CycleRun cycles(const Parameters& base, const std::string& param, double near, CycleOptions opt) {
  if (base.model().info().forced())
    throw InputError(fmt::format("--from-hopf: {}; a forced model has no Hopf point to start from "
                                 "(use --from-simulation)",
                                 forced_equilibrium_obstacle(base.model().info())));
  check_branch_end(base, param, opt);
  const std::size_t which = base.index(param);
  // Contacts that stick: the pure-slip branch ends where the cycle first touches v_r = 0 (or a
  // reversal would hold), and goes on as a hybrid cycle with a stick segment (hybrid_cycles.hpp).
  stop_where_it_sticks(base, which, opt);
  CycleRun run = with_field(base.model(),
                            [&](const auto& f) { return generic::cycles(f, base, which, near, opt); });
  if (!opt.stop_at_grazing || run.branch.status != CycleStatus::grazing_stop || run.branch.points.size() < 2)
    return run;
  continue_where_it_sticks(base, which, run.hopf.value, opt, run.branch);
  return run;
}

CycleRun cycles_from_simulation(const Parameters& base, const std::string& param,
                                const SimulationStart& start, CycleOptions opt) {
  check_branch_end(base, param, opt);
  const std::size_t which = base.index(param);
  validate(opt, base.model().dim());
  if (!(start.t_end > 0) || !std::isfinite(start.t_end))
    throw InputError(fmt::format("--t-end {} is out of range (allowed: a finite number > 0)",
                                 format_double(start.t_end)));
  IntegrateOptions io;
  io.rtol = start.rtol;
  AttractorOptions ao;
  ao.transient = start.transient;
  ao.stop_when_converged = true;
  const SimulationResult sim = simulate(base, start.initial, 0.0, start.t_end, io, ao);
  if (sim.attractor != AttractorKind::cycle)
    throw InputError(fmt::format(
        "--from-simulation: the simulation from the initial state reached {} by t = {} s, not a "
        "cycle to start the branch from{}",
        sim.attractor == AttractorKind::equilibrium ? "an equilibrium" : "no decided attractor",
        format_double(sim.integration.t), sim.message.empty() ? "" : " (" + sim.message + ")"));
  CycleRun out;
  out.start = CycleStart::simulation;
  out.initial_state = start.initial;
  out.simulated_period = sim.cycle.period;
  out.section_state = sim.cycle.section_state;
  out.section_time = sim.cycle.section_time;
  // A contact that sticks during the last period (set-valued friction): a hybrid orbit. A
  // crossing of v_r = 0 from one slip to the other is a segment end of the one field, allowed.
  const double last_period_from = sim.cycle.section_time - 1.000001 * sim.cycle.period;
  const bool sticks = std::any_of(sim.integration.transitions.begin(), sim.integration.transitions.end(),
                                  [&](const ModeTransition& m) {
                                    return m.to == ContactMode::stick && m.t >= last_period_from;
                                  });
  const ModelInfo& info = base.model().info();
  // A forced response: its period is k forcing periods (the stroboscopic map's), fixed.
  if (info.forced()) opt.period_multiple = sim.cycle.multiplicity;
  if (sticks) {
    // A hybrid orbit: its segments from the simulation's mode changes (hybrid_cycles.hpp).
    std::string why;
    HybridOrbit guess = hybrid_orbit_from_simulation(base, sim.cycle.section_state, sim.cycle.period,
                                                     opt.ntst, opt.ncol, 1e-12, why);
    if (guess.segments.empty()) throw InputError("--from-simulation: " + why);
    guess.param = base.values()[which];
    with_field(base.model(), [&](const auto& f) {
      generic::prepare_cycle_options(f, base, which, guess.param, opt);
      return 0;
    });
    wrap_time(guess, opt);
    out.branch = hybrid_branch(base, which, guess, opt, 0.0, nullptr);
    return out;
  }
  Eigen::VectorXd w = sim.cycle.section_state;
  if (info.forced()) {
    // The orbit from the last strobe time, a multiple of T after t = 0, so that the time of the
    // collocation (from 0) sees the forcing in the same phase.
    w[info.forcing->time_state] = 0.0;
  }
  // Sampled on four times the branch's mesh, so that solve_cycle_at adapts its ntst intervals to
  // the orbit (a stick-slip cycle's fast slip needs them bunched) rather than to a coarse guess.
  const int fine = std::min(4 * opt.ntst, 20'000);
  PeriodicOrbit guess = sampled_orbit(base, w, sim.cycle.period, fine, opt.ncol, io);
  guess.param = base.values()[which];
  // Contacts that stick: a slipping cycle ends where it first sticks (a grazing, a reversal that
  // would hold), then goes on as hybrid cycles (autonomous) or ends there (forced).
  stop_where_it_sticks(base, which, opt);
  out.branch = with_field(base.model(), [&](const auto& f) {
    return generic::cycles_from_orbit(f, base, which, guess, opt);
  });
  CycleBranch& br = out.branch;
  if (!opt.stop_at_grazing || br.status != CycleStatus::grazing_stop || br.points.size() < 2) return out;
  continue_where_it_sticks(base, which, guess.param, opt, br);
  return out;
}

}  // namespace stickslip
