// The tracer of a curve of cycles' special points in two parameters: its points, their location
// on a section of the one-parameter branch, and the walks along that branch (bifurcation/
// cycle_curve.hpp has the method). A private header of src/bifurcation/cycle_curve.cpp, the one
// translation unit that instantiates it for each state size.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/integrate/attractor.hpp"

namespace stickslip::cycle_curve_detail {

// a - b for two orbits (b resampled onto a's mesh): a direction along a branch.
inline PeriodicOrbit difference(const PeriodicOrbit& a, const PeriodicOrbit& b) {
  PeriodicOrbit d = a;
  d.nodes -= a.mesh == b.mesh ? b.nodes : interpolate_piecewise(b.mesh, b.nodes, b.ncol, a.mesh);
  d.period = a.period - b.period;
  d.param = a.param - b.param;
  return d;
}

// a + f (a - b) when a and b share a mesh (the secant predictor in y), else a.
inline PeriodicOrbit extrapolated(const PeriodicOrbit& a, const PeriodicOrbit* b, double f) {
  if (!b || b->mesh != a.mesh || !(std::abs(f) < 10)) return a;
  PeriodicOrbit p = a;
  p.nodes += f * (a.nodes - b->nodes);
  p.period += f * (a.period - b->period);
  p.param += f * (a.param - b->param);
  return p;
}

// The angle of the nontrivial complex pair on or near the unit circle (torus points); NaN if none.
inline double pair_angle(const CyclePoint& p) {
  for (std::size_t i = 0; i < p.multipliers.size(); ++i) {
    if (int(i) == p.trivial) continue;
    const std::complex<double> m = p.multipliers[i];
    if (m.imag() > 0) return std::arg(m);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Half the range of state 0 over the orbit's nodes (a cheap amplitude for directions).
inline double node_amplitude(const PeriodicOrbit& o) {
  return 0.5 * (o.nodes.row(0).maxCoeff() - o.nodes.row(0).minCoeff());
}

template <class M>
class CurveTracer {
 public:
  CurveTracer(const M& model, const Parameters& base, std::size_t wx, std::size_t wy,
              const CycleCurveOptions& opt)
      : model_(model), base_(base), wx_(wx), wy_(wy), opt_(opt), k_(int(opt.type)) {}

  // One point of the curve and what the next step needs of it. kind (folds): +1 a maximum of x
  // along the branch at fixed y, -1 a minimum; the type of a fold is kept along a piece of the
  // curve and flips at a cusp.
  struct State {
    double y = 0;
    PeriodicOrbit orbit, tangent;
    CycleCurvePoint point;
    int kind = 0;
  };

  // The field and cycle options at y (the grazing measure is the model's at that y).
  struct At {
    double y;
    CycleOptions o;
    generic::ParamField<M> field;
  };
  At at(double y) const {
    CycleOptions o = opt_.cycle;
    const Parameters p = base_.with(wy_, y);
    generic::prepare_cycle_options(model_, p, wx_, seed_x_, o);
    return {y, std::move(o), generic::ParamField<M>{&model_, promote<double>(model_, p.data()), wx_}};
  }

  struct Eval {
    CycleSectionSolve sol;
    double tau = 0;
    bool ok = false;
  };
  Eval eval(const At& c, const PeriodicOrbit& base, const PeriodicOrbit& dir, double s, int passes = 0,
            const PeriodicOrbit* warm = nullptr) {
    ++evaluations_;
    Eval e;
    e.sol = solve_cycle_section<M::dim>(c.field, base, dir, s, c.o, passes, warm);
    if (!e.sol.converged) return e;
    e.tau = cycle_test_functions(e.sol.point, c.o.trivial_tol)[std::size_t(k_)];
    e.ok = std::isfinite(e.tau);
    return e;
  }

  // |tau| at or below this is a flat x (folds only; the file comment's canard): the change of x
  // over flat_step in s below x_flat relative.
  double flat_level(const Eval& e) const {
    if (k_ != 0 || sharp_) return 0;
    return opt_.x_flat * std::max(std::abs(e.sol.point.param), std::abs(seed_x_)) / opt_.flat_step;
  }
  // A departure of x from a fold's x that is not rounding: 1e3 times the flatness.
  double departure(double x) const { return 1e3 * opt_.x_flat * std::max(std::abs(x), std::abs(seed_x_)); }

  State state_of(const At& c, const Eval& e, int kind) const {
    State st;
    st.y = c.y;
    st.orbit = e.sol.orbit;
    st.tangent = e.sol.tangent;
    st.kind = kind;
    CycleCurvePoint& p = st.point;
    const CyclePoint& q = e.sol.point;
    p.x = q.param;
    p.y = c.y;
    p.period = q.period;
    p.amplitude = cycle_amplitude(q);
    p.min_vr = q.grazing_value;
    p.test = e.tau;
    p.stable = q.stable;
    p.period_error = q.period_error;
    p.multipliers = q.multipliers;
    return st;
  }

  // The sign of s that goes along the branch towards smaller cycles (the Hopf side).
  static double backward(const PeriodicOrbit& o, const PeriodicOrbit& t) {
    PeriodicOrbit a = o, b = o;
    const double h = 1e-3 / std::max(t.nodes.cwiseAbs().maxCoeff(), 1e-300) * std::max(node_amplitude(o), 1e-300);
    a.nodes += h * t.nodes;
    b.nodes -= h * t.nodes;
    return node_amplitude(a) > node_amplitude(b) ? -1.0 : 1.0;
  }

  // Walk along the branch at st.y from st in the direction `sign` of s (steps growing from 0.02
  // to 0.5), until x departs from st's x by more than departure(): +1 if it falls (st is a
  // maximum seen from that side), -1 if it rises, 0 if neither before the cycles shrink to a
  // fiftieth of st's or 24 steps. With `partner`, the walk goes on past the departure to the
  // next zero of the fold test (the other fold of a cusp) and locates it there.
  int walk(const State& st, double sign, std::optional<State>* partner = nullptr) {
    const At c = at(st.y);
    PeriodicOrbit z = st.orbit, t = st.tangent;
    double l = 0.02;
    int departed = 0;
    Eval prev;
    prev.ok = false;
    for (int step = 0; step < 40; ++step) {
      const Eval e = eval(c, z, t, sign * l);
      if (!e.ok) {
        l *= 0.5;
        if (l < 1e-5) return departed;
        continue;
      }
      const double dx = e.sol.point.param - st.point.x;
      if (!departed && std::abs(dx) > departure(st.point.x)) {
        departed = dx < 0 ? 1 : -1;
        if (!partner) return departed;
      }
      if (node_amplitude(e.sol.orbit) < 0.02 * node_amplitude(st.orbit)) return departed;
      if (departed && partner) {
        // Past the departure: the fold test along the walk's orientation changes sign at the
        // partner (tau is dx/ds with s along t, which the walk keeps: sign * tau > 0 while x
        // moves away from st ... towards the partner's extremum).
        const double level = flat_level(e);
        const double toward = sign * e.tau * double(departed);  // < 0 while x still departs
        if (std::abs(e.tau) <= level || toward > 0) {
          if (std::abs(e.tau) <= level) {
            *partner = state_of(c, e, -st.kind);
            return departed;
          }
          // Bracket between the walk's last two points: the secant on the section through prev.
          if (!prev.ok) return departed;
          *partner = locate(c.y, prev.sol.orbit, prev.sol.tangent, sign * l, -st.kind);
          return departed;
        }
      }
      prev = e;
      z = e.sol.orbit;
      t = e.sol.tangent;
      l = std::min(2 * l, 0.5);
    }
    return departed;
  }

  // The special point at y on the section through `base` along `dir` (the secant method on the
  // test function in s from s = 0, Illinois once bracketed), solved again on an adapted mesh.
  // Folds: of type `kind` (0: either, at the seed), checked to be a true extremum of x along the
  // branch (a sign change of dx/ds above the flat level, or a flat point from which x falls (a
  // maximum) or rises (a minimum) towards the smaller cycles).
  std::optional<State> locate(double y, const PeriodicOrbit& base, const PeriodicOrbit& dir, double probe, int kind) {
    const At c = at(y);
    Eval e0 = eval(c, base, dir, 0);
    if (!e0.ok) return std::nullopt;
    double s0 = 0, f0 = e0.tau;
    double s1 = probe;
    std::optional<double> bs0, bf0, bs1, bf1;  // a bracket of signs above the flat level
    std::optional<double> pos_s0, pos_s1;       // the last two points with tau > 0 (grazing)
    double pos_f0 = 0, pos_f1 = 0;
    auto strong = [&](const Eval& e) { return std::abs(e.tau) > flat_level(e); };
    if (strong(e0)) {
      bs0 = s0;
      bf0 = f0;
    }
    if (k_ == 3 && f0 > 0) {
      pos_s1 = s0;
      pos_f1 = f0;
    }
    double best_s = 0;
    bool flat = !strong(e0) || f0 == 0;
    bool converged = flat;
    // Each trial starts Newton from the last converged cycle on the section (a warm start: two or
    // three iterations instead of eight from base + s d).
    PeriodicOrbit warm = e0.sol.orbit;
    for (int it = 0; !converged && it < 40; ++it) {
      const Eval e = eval(c, base, dir, s1, 0, &warm);
      if (!e.ok) {
        s1 = 0.5 * (s0 + s1);
        if (std::abs(s1 - s0) < 1e-12) return std::nullopt;
        continue;
      }
      const double f1 = e.tau;
      best_s = s1;
      warm = e.sol.orbit;
      if (!strong(e) || f1 == 0) {
        flat = !bs1 ? true : flat;
        converged = true;
        break;
      }
      // The bracket: [bs0, bs1] with opposite signs, kept by Illinois once formed.
      if (!bs1) {
        if (bs0 && (f1 > 0) != (*bf0 > 0)) {
          bs1 = s1;
          bf1 = f1;
        } else {
          bs0 = s1;
          bf0 = f1;
        }
      } else if ((f1 > 0) == (*bf1 > 0)) {
        bs1 = s1;
        bf1 = f1;
        *bf0 *= 0.5;
      } else {
        bs0 = s1;
        bf0 = f1;
        *bf1 *= 0.5;
      }
      // Grazing: min v_r is smooth on the side where the cycle does not cross v_r = 0 and kinked
      // at 0 (past it the cycle crosses, taken as one smooth segment), where Illinois converges
      // only linearly: the secant through the last two points on the smooth side instead.
      if (k_ == 3 && f1 > 0) {
        pos_s0 = pos_s1;
        pos_f0 = pos_f1;
        pos_s1 = s1;
        pos_f1 = f1;
      }
      double sn;
      const bool smooth_secant = k_ == 3 && bs1 && pos_s0 && pos_f1 != pos_f0;
      const double ss = smooth_secant ? *pos_s1 - pos_f1 * (*pos_s1 - *pos_s0) / (pos_f1 - pos_f0) : 0;
      if (smooth_secant && (ss - *bs0) * (ss - *bs1) < 0) {
        sn = ss;
        if (std::abs(sn - s1) < 1e-12 * std::max(1.0, std::abs(s1))) {
          converged = true;
          break;
        }
      } else if (bs1) {
        sn = (*bs0 * *bf1 - *bs1 * *bf0) / (*bf1 - *bf0);
        if (std::abs(*bs1 - *bs0) < 1e-12 * std::max(1.0, std::abs(sn))) {
          converged = true;
          break;
        }
      } else {
        const double step = f1 - f0 != 0 ? -f1 * (s1 - s0) / (f1 - f0) : (s1 - s0);
        const double limit = 4 * std::abs(s1 - s0);
        sn = s1 + std::clamp(step, -limit, limit);
        if (std::abs(sn - s1) < 1e-12 * std::max(1.0, std::abs(s1))) {
          converged = true;
          break;
        }
      }
      s0 = s1;
      f0 = f1;
      s1 = sn;
      if (std::abs(s1) > 2.0) return std::nullopt;  // wandered off along the branch
    }
    if (!converged) return std::nullopt;
    const Eval fin = eval(c, base, dir, best_s, 1, &warm);
    if (!fin.ok) return std::nullopt;
    // A fold of cycles this small (amplitude below 5e-4 of state 0's scale, next to a Bautin
    // point) is below what the fold test resolves: the orbit's shape is good to the Newton
    // tolerance (1e-10 scaled) only, and dx/ds is noise (measured: 1e-6 .. 7e-6 at amplitudes of
    // 1.2e-6 .. 2.8e-6 m on the paper's model, against 1e-9 on the plateau); the curve ends here
    // and its Bautin end is extrapolated from the points before.
    if (k_ == 0 && !c.o.state_scale.empty() && node_amplitude(fin.sol.orbit) < 5e-4 * c.o.state_scale[0])
      return std::nullopt;
    State st = state_of(c, fin, kind);
    // The next point's first probe: about where this one was found on its section.
    last_probe_ = std::clamp(2 * std::abs(best_s), 1e-6, 1e-2);
    if (k_ != 0) return st;
    const bool bracketed = bool(bs1);
    int found = 0;
    if (bracketed) {
      // x rises (dx/ds > 0) on the smaller-s side of a maximum.
      const double lo = std::min(*bs0, *bs1) == *bs0 ? *bf0 : *bf1;
      found = lo > 0 ? 1 : -1;
    } else {
      // A flat point: from which side does x depart, towards the smaller cycles?
      // Falling towards the smaller cycles: a maximum (a canard's plateau, which rises from the
      // Hopf side). Rising there is no proof of a minimum (x may go on falling past a plateau, on
      // a branch without folds): a minimum counts as a sign change of dx/ds, or, on a curve of
      // minima (kind -1, found so by a sign change at the curve's earlier points), as a flat
      // point from which x rises both ways along the branch (a march's step can land so near the
      // next fold that the secant's first probe is flat: the forced Duffing oscillator's lower
      // fold, docs/periodic.md).
      const double back = backward(st.orbit, st.tangent);
      const int side = walk(st, back);
      found = side > 0 ? 1 : (side < 0 && kind == -1 && walk(st, -back) < 0) ? -1 : 0;
    }
    if (found == 0 || (kind != 0 && found != kind)) return std::nullopt;
    st.kind = found;
    return st;
  }

  // The seed: the one-parameter branch in x at seed_y, its special point nearest seed_x.
  State seed(double seed_x, double seed_y, CycleCurve& out) {
    seed_x_ = seed_x;
    CycleOptions o = opt_.cycle;
    o.keep_orbits = true;
    o.param_min = opt_.x_min;
    o.param_max = opt_.x_max;
    const Parameters p = base_.with(wy_, seed_y);
    // A forced model has no Hopf point: its branch starts from the response a simulation reaches
    // at the window's low end (from the model's initial state) and runs across the window.
    const bool forced = base_.model().info().forced();
    CycleRun run;
    if (forced) {
      SimulationStart start;
      const Parameters p0 = p.with(wx_, opt_.x_min);
      start.initial = paper_initial_state(p0);
      o.param_end = opt_.x_max;
      run = cycles_from_simulation(p0, base_.name(wx_), start, o);
    } else {
      run = generic::cycles(model_, p, wx_, seed_x, o);
    }
    const CycleBranch& br = run.branch;
    const CycleEvent want = cycle_event_of(opt_.type);
    const CycleSpecialPoint* best = nullptr;
    std::string found;
    for (const CycleSpecialPoint& sp : br.special) {
      found += fmt::format("{}{} at {}", found.empty() ? "" : ", ", to_string(sp.type), format_double(sp.point.param));
      if (sp.type == want && sp.after + 1 < br.orbits.size() &&
          (!best || std::abs(sp.point.param - seed_x) < std::abs(best->point.param - seed_x)))
        best = &sp;
    }
    if (!best)
      throw InputError(fmt::format(
          "cycle-curve: the branch of cycles in {} from {} ({} = {}) has no {} point "
          "(its special points: {}; it ended: {})",
          base_.name(wx_),
          forced ? "the simulated response at " + format_double(opt_.x_min)
                 : "the Hopf point at " + format_double(run.hopf.value),
          base_.name(wy_), format_double(seed_y), to_string(want), found.empty() ? "none" : found,
          to_string(br.status)));
    out.seed = *best;
    // A fold on a canard plateau (x flat along the branch) may be bracketed by cycles that cross
    // v_r = 0, which the section solve takes as one smooth segment, and where the plateau's cycles
    // barely change their amplitude: start from the plateau's first cycle, next to where x rises.
    std::size_t j = best->after;
    if (opt_.type == CycleCurveType::fold && br.points.size() == br.orbits.size()) {
      const double xf = best->point.param;
      auto on_plateau = [&](std::size_t q) { return std::abs(br.points[q].param - xf) <= departure(xf); };
      while (j > 0 && on_plateau(j - 1)) --j;
      std::size_t k = j;
      while (k + 2 < br.points.size() && on_plateau(k) && !(br.points[k].grazing_value > 0)) ++k;
      j = on_plateau(k) && br.points[k].grazing_value > 0 ? k : best->after;
    }
    const PeriodicOrbit& o0 = br.orbits[j];
    const PeriodicOrbit& o1 = br.orbits[j + 1];
    const PeriodicOrbit dir = difference(o1, o0);
    const double span = std::abs(o1.param - o0.param) > 0
                            ? std::clamp((best->point.param - o0.param) / (o1.param - o0.param), 0.1, 1.0)
                            : 0.5;
    std::optional<State> st;
    for (double frac : {span, 0.5, 1.0}) {
      st = locate(seed_y, o0, dir, section_length(seed_y, dir) * frac, 0);
      if (st) break;
    }
    if (!st)
      throw InputError(fmt::format("cycle-curve: the {} point of the branch at {} = {} near {} = {} could not be "
                                   "solved on a section of the branch (a fold on a canard needs a mesh that "
                                   "resolves it: --ntst 200 or more)",
                                   to_string(want), base_.name(wy_), format_double(seed_y), base_.name(wx_),
                                   format_double(best->point.param)));
    return *st;
  }

  // |dir|_w, the chord's length in the section's norm (periodic.hpp: the scaled nodes' mean
  // square, the period's and the parameter's shares over their scales), for the first probe.
  double section_length(double y, const PeriodicOrbit& dir) const {
    const At c = at(y);
    double sum = 0;
    const Eigen::Index n = dir.nodes.rows(), g = dir.nodes.cols();
    for (Eigen::Index q = 0; q < n; ++q) {
      const double sc = std::size_t(q) < c.o.state_scale.size() ? c.o.state_scale[std::size_t(q)] : 1.0;
      sum += dir.nodes.row(q).squaredNorm() / (sc * sc * double(g));
    }
    const double ms = c.o.param_scale > 0 ? c.o.param_scale : 1.0;
    sum += dir.period * dir.period + (dir.param / ms) * (dir.param / ms);
    return std::max(std::sqrt(sum), 1e-4);
  }

  // At a cusp (the march's step collapsed on a fold of type st.kind): the other fold of the pair,
  // at the same y, towards the smaller cycles from a maximum, towards the larger from a minimum.
  std::optional<State> partner(const State& st) {
    if (k_ != 0 || st.kind == 0) return std::nullopt;
    const double back = backward(st.orbit, st.tangent);
    std::optional<State> other;
    walk(st, st.kind > 0 ? back : -back, &other);
    return other;
  }

  double seed_x_ = 0;
  double last_probe_ = 1e-3;
  // Folds located without the flat level: dx/ds to its zero (the secant's bracket to 1e-12 in
  // s), for measures that change along the branch at the fold (min v_r, fold_grazing): a flat
  // point's s is good to flat_level / x'' only, its min v_r to that times d(min v_r)/ds.
  bool sharp_ = false;
  int evaluations_ = 0;

 private:
  const M& model_;
  const Parameters& base_;
  std::size_t wx_, wy_;
  const CycleCurveOptions& opt_;
  int k_;
};

}  // namespace stickslip::cycle_curve_detail
