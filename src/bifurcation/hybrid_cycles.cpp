// Hybrid periodic orbits (include/stickslip/bifurcation/hybrid_cycles.hpp has the method): the
// orbit's joined form, a single solve at a parameter, the checks of a segment sequence and the
// orbit from a simulation. The collocation system is in hybrid_system.hpp, the branch in
// hybrid_continuation.cpp.
#include "stickslip/bifurcation/hybrid_cycles.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <vector>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/model_concept.hpp"

#include "hybrid_system.hpp"

namespace stickslip {

double HybridOrbit::period() const {
  double t = 0;
  for (const auto& s : segments) t += s.duration;
  return t;
}

PeriodicOrbit HybridOrbit::joined() const {
  PeriodicOrbit o;
  o.ncol = ncol;
  o.param = param;
  o.period = period();
  if (segments.empty()) return o;
  const Eigen::Index n = segments.front().nodes.rows();
  int total = 0;
  for (const auto& s : segments) total += s.ntst();
  o.nodes.resize(n, Eigen::Index(total) * ncol + 1);
  o.mesh.reserve(std::size_t(total) + 1);
  double t0 = 0;
  Eigen::Index col = 0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const HybridSegment& s = segments[k];
    const double frac = o.period > 0 ? s.duration / o.period : 0;
    for (int j = 0; j < s.ntst(); ++j) o.mesh.push_back(t0 + frac * s.mesh[std::size_t(j)]);
    const Eigen::Index take = Eigen::Index(s.ntst()) * ncol;
    o.nodes.middleCols(col, take) = s.nodes.leftCols(take);
    col += take;
    t0 += frac;
  }
  o.mesh.push_back(1.0);
  o.nodes.col(col) = segments.front().nodes.col(0);
  return o;
}

int changed_contact(const HybridSegment& a, const HybridSegment& b) {
  int c = -1;
  for (std::size_t i = 0; i < a.modes.size(); ++i)
    if (a.modes[i] != b.modes[i]) {
      if (c >= 0) return -1;
      c = int(i);
    }
  return c;
}

HybridOrbit without_vanished(const HybridOrbit& o, double fraction, int time_state) {
  const double period = o.period();
  auto join = [&](const HybridSegment& a, const HybridSegment& b) {
    HybridSegment j;
    j.modes = a.modes;
    j.duration = a.duration + b.duration;
    const double fa = j.duration > 0 ? a.duration / j.duration : 0.5;
    for (int i = 0; i < a.ntst(); ++i) j.mesh.push_back(fa * a.mesh[std::size_t(i)]);
    for (const double m : b.mesh) j.mesh.push_back(fa + (1 - fa) * m);
    const Eigen::Index take = Eigen::Index(a.ntst()) * o.ncol;
    j.nodes.resize(a.nodes.rows(), take + b.nodes.cols());
    j.nodes << a.nodes.leftCols(take), b.nodes;
    return j;
  };
  HybridOrbit out = o;
  out.segments.clear();
  for (const HybridSegment& s : o.segments) {
    if (s.duration <= fraction * period) continue;
    if (!out.segments.empty() && out.segments.back().modes == s.modes)
      out.segments.back() = join(out.segments.back(), s);
    else
      out.segments.push_back(s);
  }
  if (out.segments.size() >= 2 && out.segments.back().modes == out.segments.front().modes) {
    HybridSegment last = out.segments.back();
    if (time_state >= 0) last.nodes.row(time_state).array() -= period;
    out.segments.front() = join(last, out.segments.front());
    out.segments.pop_back();
  }
  return out;
}

using namespace hybrid_detail;

SequenceCheck check_sequence(const HybridSetup& su, const HybridOrbit& o) {
  SequenceCheck out;
  out.value = std::numeric_limits<double>::infinity();
  auto consider = [&](double v, std::string what, CycleEvent kind, int after = -1, int contact = -1,
                      int segment = -1) {
    if (v < out.value) {
      out.value = v;
      out.what = what;
      out.kind = kind;
      out.worst = out.values.size();
    }
    out.values.push_back(v);
    out.whats.push_back(std::move(what));
    out.kinds.push_back(kind);
    out.reversal_after.push_back(after);
    out.reversal_contact.push_back(contact);
    out.duration_of.push_back(segment);
  };
  constexpr CycleEvent grazing = CycleEvent::grazing_sliding, other = CycleEvent::sequence_change;
  std::vector<double> p = su.base;
  p[su.which] = o.param;
  su.field->set_parameters(p);
  const double period = o.period();
  const int nc = su.field->contacts();
  std::vector<double> force(static_cast<std::size_t>(nc));
  for (std::size_t k = 0; k < o.segments.size(); ++k) {
    const HybridSegment& s = o.segments[k];
    // What a segment's vanishing duration is, from the modes around it (one contact c changes):
    // its stick phase inside its slip (slip s, stick, slip s) a grazing-sliding point; its stop at
    // its reversal (slip s, stick, slip -s) a crossing-sliding point (the reversal crosses v_r =
    // 0 without stopping beyond it); its slip excursion inside its stick phase (stick, slip,
    // stick) an adding-sliding point; its slip from a reversal to a stop (slip -s, slip s, stick)
    // a switching-sliding point (the reversal lands in the stick region). Otherwise two events
    // merge (several contacts change at one instant): a sequence change.
    const std::size_t nk = o.segments.size();
    const HybridSegment& before = o.segments[(k + nk - 1) % nk];
    const HybridSegment& after = o.segments[(k + 1) % nk];
    const bool inserted = nk >= 2 && before.modes == after.modes;
    int differs = 0, c_changed = -1;
    for (std::size_t c = 0; c < s.modes.size(); ++c)
      if (s.modes[c] != before.modes[c] || s.modes[c] != after.modes[c]) {
        ++differs;
        c_changed = int(c);
      }
    const ContactMode m_before = c_changed >= 0 ? before.modes[std::size_t(c_changed)] : ContactMode::stick;
    const ContactMode m_here = c_changed >= 0 ? s.modes[std::size_t(c_changed)] : ContactMode::stick;
    const ContactMode m_after = c_changed >= 0 ? after.modes[std::size_t(c_changed)] : ContactMode::stick;
    const bool one = nk >= 2 && differs == 1;
    const bool stuck_inserted = one && inserted && m_here == ContactMode::stick;
    const bool stop_at_reversal = one && m_here == ContactMode::stick && m_before != ContactMode::stick &&
                                  m_after == ContactMode(-int(m_before));
    const bool excursion = one && inserted && m_before == ContactMode::stick;
    const bool switching = one && m_here != ContactMode::stick && m_before == ContactMode(-int(m_here)) &&
                           m_after == ContactMode::stick;
    const CycleEvent kind = stuck_inserted     ? grazing
                            : stop_at_reversal ? CycleEvent::crossing_sliding
                            : excursion        ? CycleEvent::adding_sliding
                            : switching        ? CycleEvent::switching_sliding
                                               : other;
    consider(s.duration / period,
             stuck_inserted     ? fmt::format("the duration of segment {}", k)
             : stop_at_reversal ? fmt::format("the duration of segment {} (a stop at a slip reversal)", k)
             : excursion        ? fmt::format("the duration of segment {} (a slip inside a stick phase)", k)
             : switching        ? fmt::format("the duration of segment {} (a slip from a reversal to a stop)", k)
                                : fmt::format("the duration of segment {} (the events at its ends merge)", k),
             kind, -1, -1, int(k));
    su.field->set_modes(s.modes);
    // Inside the segment: slips keep their sign, stuck contacts their force below the bound. The
    // first and last mesh intervals are left out: a slip that starts at a breakaway where the
    // kinetic curve is continuous starts tangentially (v_r ~ t^2), and its first nodes' v_r is
    // at rounding level; a new touching of v_r = 0 happens inside.
    // A segment about to vanish (below 1e-3 of the period) is watched by its duration alone: its
    // interior then shrinks onto its tangential start.
    const Eigen::Index mc = o.ncol;
    const Eigen::Index last = s.duration > 1e-3 * period ? s.nodes.cols() : 0;
    for (Eigen::Index g = mc + 1; g + mc + 1 < last; ++g) {
      const double* w = s.nodes.col(g).data();
      bool forces_done = false;
      for (int c = 0; c < nc; ++c) {
        const ContactMode m = s.modes[std::size_t(c)];
        if (m != ContactMode::stick) {
          consider(double(int(m)) * su.field->relative_velocity(w, c) / su.vr_scale,
                   fmt::format("contact {}'s relative velocity inside segment {}", c, k), grazing);
        } else {
          if (!forces_done) su.field->forces(w, force.data());
          forces_done = true;
          const double b = su.field->bound(c);
          // Its zero: a slip excursion is born inside the stick phase (adding-sliding).
          consider((b - std::abs(force[std::size_t(c)])) / b,
                   fmt::format("contact {}'s force against its static bound inside segment {}", c, k),
                   CycleEvent::adding_sliding);
        }
      }
    }
    // A reversal at the end of the segment (contact c from slip s to slip -s at v_r = 0) is a
    // crossing only while the force that would hold c there exceeds its bound.
    const HybridSegment& next = o.segments[(k + 1) % nk];
    const int c = changed_contact(s, next);
    if (c >= 0 && s.modes[std::size_t(c)] != ContactMode::stick && next.modes[std::size_t(c)] != ContactMode::stick) {
      std::vector<ContactMode> held = s.modes;
      held[std::size_t(c)] = ContactMode::stick;
      su.field->set_modes(held);
      su.field->forces(s.nodes.col(s.nodes.cols() - 1).data(), force.data());
      const double b = su.field->bound(c);
      consider((std::abs(force[std::size_t(c)]) - b) / b,
               fmt::format("contact {}'s required force at its reversal after segment {} against its static bound", c, k),
               CycleEvent::crossing_sliding, int(k), c);
    }
  }
  return out;
}

HybridSolve solve_hybrid_at(const HybridSetup& su, const HybridOrbit& guess, double param,
                            const CycleOptions& opt, int adapt_passes) {
  HybridSolve out;
  HybridSystem sys(su, guess, opt);
  HybridOrbit g = guess;
  g.param = param;
  Vec x = sys.pack(g);
  Vec extra = Vec::Zero(sys.nv());
  extra(sys.imu()) = 1.0;
  int its = 0;
  const Vec x0 = x;
  if (!sys.newton(x, extra, x0, 0.0, its, nullptr)) {
    out.message = sys.singular_
                      ? "the hybrid system is singular at this cycle: it is not isolated (a family of "
                        "cycles with a neutral direction, e.g. chain blocks whose slips may shift "
                        "against each other)"
                      : "Newton's method did not converge on the hybrid cycle";
    return out;
  }
  // The meshes adapted to the solved orbit (a slip that starts at a tangency with v_r = 0 has a
  // fast phase where the Stribeck slope drives it), then solved again.
  for (int pass = 0; pass < adapt_passes; ++pass) {
    sys.adapt(x, {});
    if (!sys.newton(x, extra, x0, 0.0, its, nullptr)) {
      out.message = "Newton's method did not converge on the hybrid cycle's adapted mesh";
      return out;
    }
  }
  out.converged = true;
  out.orbit = sys.unpack(x, guess.ncol);
  out.point = measure(sys, su, out.orbit);
  out.point.newton_iterations = its;
  return out;
}

HybridOrbit hybrid_orbit_from_simulation(const Parameters& p, const Eigen::VectorXd& w0,
                                         double period, int ntst, int ncol, double rtol,
                                         std::string& why) {
  HybridOrbit o;
  o.ncol = ncol;
  IntegrateOptions io;
  io.rtol = rtol;
  // Up to four periods: the return map's period may be a part of the mode changes' own (the
  // blocks of a chain exchanging their roles from one return to the next).
  const IntegrationResult r = integrate(p, w0, 0.0, 4.2 * period, io, StepObserver{});
  const auto& tr = r.transitions;
  if (tr.empty()) {
    why = "the simulated cycle has no change of a contact's mode";
    return o;
  }
  // The modes before the first transition: each contact's `from` at its first change, else the
  // sign of its relative velocity at w0.
  const auto cf = p.model().impl().contact_field(p);
  const int nc = cf->contacts();
  std::vector<ContactMode> before(static_cast<std::size_t>(nc), ContactMode::slip_positive);
  for (int c = 0; c < nc; ++c) {
    auto it = std::find_if(tr.begin(), tr.end(), [&](const ModeTransition& m) { return m.contact == c; });
    if (it != tr.end())
      before[std::size_t(c)] = it->from;
    else {
      const double v = cf->relative_velocity(w0.data(), c);
      before[std::size_t(c)] = v > 0 ? ContactMode::slip_positive : v < 0 ? ContactMode::slip_negative : ContactMode::stick;
    }
  }
  // One period from the first transition: up to the same transition k periods later (k = 1 .. 4,
  // the first whose segments close: the modes before it are those before the first).
  const std::size_t i0 = 0;
  std::vector<double> starts;
  for (int k = 1; k <= 4 && o.segments.empty(); ++k) {
    std::size_t i1 = tr.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = i0 + 1; i < tr.size(); ++i)
      if (tr[i].contact == tr[i0].contact && tr[i].from == tr[i0].from && tr[i].to == tr[i0].to) {
        const double d = std::abs(tr[i].t - tr[i0].t - k * period);
        if (d < best) {
          best = d;
          i1 = i;
        }
      }
    if (i1 == tr.size() || best > 1e-3 * period) continue;
    std::vector<ContactMode> modes = before;
    modes[std::size_t(tr[i0].contact)] = tr[i0].to;
    std::vector<HybridSegment> segs;
    starts.clear();
    for (std::size_t i = i0; i < i1; ++i) {
      if (i > i0) {
        // One instant to the simulation's accuracy, not to rounding: two contacts that change
        // together by symmetry (two blocks in phase) do so slightly apart after a simulation whose
        // antiphase part decays slowly (1e-7 of the period after 500 periods in a two-block
        // chain next to where its antiphase cycles branch off), and a segment that short is no
        // segment of the orbit (its collocation is singular to working accuracy).
        if (tr[i].t - tr[i - 1].t <= 1e-6 * period) {
          why = "several contacts change their modes at one instant (not supported by the hybrid cycles)";
          return HybridOrbit{};
        }
        modes[std::size_t(tr[i].contact)] = tr[i].to;
      }
      HybridSegment sg;
      sg.modes = modes;
      sg.duration = (i + 1 < i1 ? tr[i + 1].t : tr[i1].t) - tr[i].t;
      segs.push_back(std::move(sg));
      starts.push_back(tr[i].t);
    }
    if (segs.size() >= 2 && changed_contact(segs.back(), segs.front()) == tr[i0].contact)
      o.segments = std::move(segs);
  }
  if (o.segments.empty()) {
    why = "the simulation's mode changes do not repeat within four periods of the cycle";
    return o;
  }
  const double t_stop = starts.front() + o.period();
  // Intervals: a segment where every contact sticks is a rigid motion with the belts (for the
  // belt block a polynomial of degree 1): a twentieth of ntst; the others share the rest in
  // proportion to their durations (the mesh adaptation then moves them within each segment).
  auto all_stuck = [](const HybridSegment& s) {
    return std::all_of(s.modes.begin(), s.modes.end(), [](ContactMode m) { return m == ContactMode::stick; });
  };
  double moving = 0;
  int rigid = 0;
  for (const auto& s : o.segments) {
    if (all_stuck(s))
      ++rigid;
    else
      moving += s.duration;
  }
  const int rigid_share = std::max(4, ntst / 20);
  const int left = std::max(4, ntst - rigid * rigid_share);
  for (auto& s : o.segments) {
    const int share = all_stuck(s) ? rigid_share
                                   : std::max(4, int(std::lround(double(left) * s.duration / moving)));
    s.mesh = uniform_mesh(share);
    s.nodes.resize(w0.size(), share * ncol + 1);
  }
  // The nodes from the dense output of every step (steps end at the events).
  struct Request {
    double t;
    std::size_t seg;
    Eigen::Index col;
  };
  std::vector<Request> req;
  for (std::size_t k = 0; k < o.segments.size(); ++k) {
    const HybridSegment& s = o.segments[k];
    const Eigen::Index cols = s.nodes.cols();
    for (Eigen::Index g = 0; g < cols; ++g)
      req.push_back({starts[k] + s.duration * double(g) / double(cols - 1), k, g});
  }
  std::stable_sort(req.begin(), req.end(), [](const Request& a, const Request& b) { return a.t < b.t; });
  std::size_t next = 0;
  auto observer = [&](const StepView& v) {
    const double te = v.dense.t0 + v.dense.h;
    for (; next < req.size(); ++next) {
      if (req[next].t > te) break;
      const double th = v.dense.h > 0 ? std::clamp((req[next].t - v.dense.t0) / v.dense.h, 0.0, 1.0) : 1.0;
      o.segments[req[next].seg].nodes.col(req[next].col) = v.dense.at_theta(th);
    }
    return true;
  };
  const IntegrationResult r2 = integrate(p, w0, 0.0, t_stop, io, observer);
  for (; next < req.size(); ++next) o.segments[req[next].seg].nodes.col(req[next].col) = r2.w;
  o.param = 0;  // set by the caller
  return o;
}

}  // namespace stickslip
