// Curves of special points of cycles in two parameters (bifurcation/cycle_curve.hpp has the
// method). The tracer is a template on the erased field Field<N> (model/field.hpp), instantiated
// here once for each state size the analyses are compiled for.
#include "stickslip/bifurcation/cycle_curve.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

const char* to_string(CycleCurveType t) {
  switch (t) {
    case CycleCurveType::fold: return "fold";
    case CycleCurveType::period_doubling: return "period_doubling";
    case CycleCurveType::torus: return "torus";
    case CycleCurveType::grazing: return "grazing";
  }
  return "?";
}

CycleEvent cycle_event_of(CycleCurveType t) {
  switch (t) {
    case CycleCurveType::fold: return CycleEvent::fold;
    case CycleCurveType::period_doubling: return CycleEvent::period_doubling;
    case CycleCurveType::torus: return CycleEvent::torus;
    case CycleCurveType::grazing: return CycleEvent::grazing;
  }
  return CycleEvent::fold;
}

namespace {

// a - b for two orbits (b resampled onto a's mesh): a direction along a branch.
PeriodicOrbit difference(const PeriodicOrbit& a, const PeriodicOrbit& b) {
  PeriodicOrbit d = a;
  d.nodes -= a.mesh == b.mesh ? b.nodes : interpolate_piecewise(b.mesh, b.nodes, b.ncol, a.mesh);
  d.period = a.period - b.period;
  d.param = a.param - b.param;
  return d;
}

// a + f (a - b) when a and b share a mesh (the secant predictor in y), else a.
PeriodicOrbit extrapolated(const PeriodicOrbit& a, const PeriodicOrbit* b, double f) {
  if (!b || b->mesh != a.mesh || !(std::abs(f) < 10)) return a;
  PeriodicOrbit p = a;
  p.nodes += f * (a.nodes - b->nodes);
  p.period += f * (a.period - b->period);
  p.param += f * (a.param - b->param);
  return p;
}

// The angle of the nontrivial complex pair on or near the unit circle (torus points); NaN if none.
double pair_angle(const CyclePoint& p) {
  for (std::size_t i = 0; i < p.multipliers.size(); ++i) {
    if (int(i) == p.trivial) continue;
    const std::complex<double> m = p.multipliers[i];
    if (m.imag() > 0) return std::arg(m);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Half the range of state 0 over the orbit's nodes (a cheap amplitude for directions).
double node_amplitude(const PeriodicOrbit& o) {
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

// The march in y from a curve point in one direction, as a problem of the engine's march.
template <class M>
class CurveMarch {
 public:
  using State = typename CurveTracer<M>::State;
  CurveMarch(CurveTracer<M>& tracer, const State& start, double dir, const CycleCurveOptions& opt,
             std::vector<State>& points)
      : tr_(tracer), opt_(opt), dir_(dir), points_(points), marks_(opt.y_marks) {
    points_.push_back(start);
    // Farthest first along the march, so that the nearest mark ahead is the last to cut the step.
    std::sort(marks_.begin(), marks_.end(), [&](double a, double b) { return a * dir_ > b * dir_; });
  }
  bool trial(double h, int& iterations) {
    iterations = 0;
    const State& cur = points_.back();
    const double height = opt_.y_max - opt_.y_min;
    double y = cur.y + dir_ * h * height;
    at_edge_ = false;
    if (dir_ > 0 && y >= opt_.y_max) {
      y = opt_.y_max;
      at_edge_ = true;
    }
    if (dir_ < 0 && y <= opt_.y_min) {
      y = opt_.y_min;
      at_edge_ = true;
    }
    // A mark between here and there: the step lands on it.
    for (double mk : marks_)
      if ((mk - cur.y) * dir_ > 0 && (mk - y) * dir_ <= 0) {  // the nearest mark wins
        y = mk;
        at_edge_ = mk == (dir_ > 0 ? opt_.y_max : opt_.y_min);
      }
    const State* prev = points_.size() >= 2 ? &points_[points_.size() - 2] : nullptr;
    const PeriodicOrbit guess =
        prev ? extrapolated(cur.orbit, &prev->orbit, (y - cur.y) / (cur.y - prev->y)) : cur.orbit;
    trial_ = tr_.locate(y, guess, cur.tangent, tr_.last_probe_, cur.kind);
    if (!trial_) return false;
    // A point that jumped (to another branch of cycles) from the secant's prediction: the step
    // again, shorter. The amplitude against the current point's (the prediction's orbit is an
    // extrapolation), x against the predicted x in units of the window.
    const double da = std::abs(trial_->point.amplitude - cur.point.amplitude) /
                      std::max(cur.point.amplitude, 1e-300);
    const double dxw = std::abs(trial_->point.x - guess.param) / (opt_.x_max - opt_.x_min);
    return da <= 0.25 && dxw <= 0.05;
  }
  double turn_cos() const { return std::numeric_limits<double>::infinity(); }
  std::optional<std::string> accept(double, int) {
    points_.push_back(std::move(*trial_));
    if (opt_.on_point) opt_.on_point(points_.back().y);
    const double x = points_.back().point.x;
    if (at_edge_ || x <= opt_.x_min || x >= opt_.x_max) return std::string("edge");
    return std::nullopt;
  }
  std::string collapsed() const { return "step size collapse"; }
  std::string out_of_steps() const { return "max_points"; }

 private:
  CurveTracer<M>& tr_;
  const CycleCurveOptions& opt_;
  double dir_;
  std::vector<State>& points_;
  std::optional<State> trial_;
  bool at_edge_ = false;
  std::vector<double> marks_;
};

// The codimension-two points' test functions on a curve point (cycle_curve.hpp's file comment):
// on a fold curve min v_r (fold_grazing); on a torus curve cos(theta) - cos(2 pi / q) for the
// strong resonances q = 1 .. 4 (resonance_1_q); NaN where a point has none.
struct CodimTwoTest {
  std::string type;
  std::function<double(const CycleCurvePoint&)> value;
};
std::vector<CodimTwoTest> codimension_two_tests(CycleCurveType type) {
  std::vector<CodimTwoTest> tests;
  if (type == CycleCurveType::fold)
    tests.push_back({"fold_grazing", [](const CycleCurvePoint& p) { return p.min_vr; }});
  if (type == CycleCurveType::torus)
    for (int q = 1; q <= 4; ++q)
      tests.push_back({fmt::format("resonance_1_{}", q), [q](const CycleCurvePoint& p) {
                         CyclePoint c;
                         c.multipliers = p.multipliers;
                         const double th = pair_angle(c);
                         return std::isfinite(th) ? std::cos(th) - std::cos(2 * std::numbers::pi / q) : NAN;
                       }});
  return tests;
}

template <class M>
CycleCurve trace(const M& model, const Parameters& base, std::size_t wx, std::size_t wy, double seed_x,
                 double seed_y, const CycleCurveOptions& opt) {
  const auto clock_start = std::chrono::steady_clock::now();
  CycleCurve out;
  out.type = opt.type;
  CurveTracer<M> tracer(model, base, wx, wy, opt);
  using State = typename CurveTracer<M>::State;
  const State start = tracer.seed(seed_x, seed_y, out);
  ContinuationParams cp;
  cp.max_step = opt.max_step;
  cp.min_step = opt.min_step;
  cp.first_step = opt.first_step;
  cp.growth = 1.5;
  cp.max_steps = opt.max_points;
  ContinuationStats stats;
  double amax = start.point.amplitude;
  // One side of the curve from the seed: marches in y, turning at each cusp onto the other fold
  // of the pair (the march goes on in the other direction of y). Points in order along the curve,
  // with the cusps' indices.
  auto side = [&](double dir, std::string& end, std::vector<CycleCurveSpecial>& cusps) {
    std::vector<State> all;
    auto run = [&](const State& from, double d, std::string& why, std::size_t max_steps = 0) {
      std::vector<State> pts;
      CurveMarch<M> m(tracer, from, d, opt, pts);
      ContinuationParams limits = cp;
      if (max_steps > 0) limits.max_steps = std::min(limits.max_steps, max_steps);
      why = march(m, limits, stats);
      for (const State& q : pts) amax = std::max(amax, q.point.amplitude);
      return pts;
    };
    all = run(start, dir, end);
    for (int piece = 0; piece < 8 && end == "step size collapse"; ++piece) {
      const State last = all.back();
      // A fold that shrinks to the equilibrium (Bautin) ends the curve; one that vanishes
      // against another fold (a cusp of cycles) turns onto it. The two folds of a cusp part
      // slowly in x, so the partner is looked for at the last point at least 1e-3 (3e-3, 1e-2) of the
      // window's height back from the collapse, and its fold is followed from there both ways:
      // to the cusp (the same collapse, from the partner's side) and on.
      if (last.point.amplitude < 0.1 * amax) break;
      std::optional<State> other;
      const double height = opt.y_max - opt.y_min;
      for (double back : {1e-3, 3e-3, 1e-2}) {
        std::size_t q = all.size() - 1;
        while (q > 0 && std::abs(all[q].y - last.y) < back * height) --q;
        // The march's points may be far apart there (a long step, then the halvings to the
        // collapse): a fold point at that distance from the collapse, located afresh.
        std::optional<State> from = all[q];
        if (std::abs(all[q].y - last.y) > 2 * back * height)
          from = tracer.locate(last.y - dir * back * height, last.orbit, last.tangent, tracer.last_probe_, last.kind);
        if (from) other = tracer.partner(*from);
        if (other) break;
      }
      if (!other) break;
      std::string to_cusp;
      // Towards the cusp: a short stretch (the partner is 1e-3 .. 1e-2 of the window back), where
      // the folds' cycles change like sqrt(y - y_c) and the steps shrink to the collapse.
      const std::vector<State> a = run(*other, dir, to_cusp, 40);
      // A cusp is where the two folds meet: the partner's march towards it collapses as well. One
      // that reaches the window's edge instead met no fold (the first march stopped for another
      // reason): no cusp, and the curve ends at the first collapse.
      if (to_cusp != "step size collapse") break;
      cusps.push_back({"cusp", 0.5 * (last.point.x + a.back().point.x), 0.5 * (last.y + a.back().y), all.size() - 1,
                       std::abs(last.y - a.back().y)});
      all.insert(all.end(), a.rbegin(), a.rend());  // from the cusp back to the partner
      dir = -dir;
      const std::vector<State> b = run(*other, dir, end);
      all.insert(all.end(), b.begin() + 1, b.end());
    }
    return all;
  };
  std::vector<CycleCurveSpecial> cusps_back, cusps_fwd;
  const std::vector<State> back = side(-1.0, out.end_backward, cusps_back);
  const std::vector<State> fwd = side(1.0, out.end_forward, cusps_fwd);
  for (auto it = back.rbegin(); it != back.rend(); ++it) out.points.push_back(it->point);
  out.seed_index = out.points.size() - 1;
  for (std::size_t i = 1; i < fwd.size(); ++i) out.points.push_back(fwd[i].point);
  const std::size_t nb = back.size();
  for (CycleCurveSpecial cp2 : cusps_back) {
    cp2.after = nb - 2 - cp2.after;  // the cusp lies between the partners, reversed order
    out.special.push_back(cp2);
  }
  for (CycleCurveSpecial cp2 : cusps_fwd) {
    cp2.after = nb - 1 + cp2.after;
    out.special.push_back(cp2);
  }
  // The Bautin end of a fold curve: its cycles shrink towards the equilibrium (the last amplitude
  // below a tenth of the largest on the curve); extrapolated to A = 0 linearly in A^2.
  auto bautin_end = [&](const std::vector<State>& pts, std::string& end, std::size_t after) {
    if (opt.type != CycleCurveType::fold || end != "step size collapse" || pts.size() < 3) return;

    // The pairs: the last point and the last one with A^2 at least twice its own (two points of
    // nearly one amplitude, as the march's last halved steps leave, would extrapolate noise); the
    // spread from the next such pair back.
    const CycleCurvePoint& b = pts.back().point;
    if (!(b.amplitude < 0.1 * amax)) return;
    auto back_from = [&](std::size_t from, double amp) {
      std::size_t q = from;
      while (q > 0 && !(pts[q].point.amplitude >= std::sqrt(2.0) * amp)) --q;
      return q;
    };
    const std::size_t ia = back_from(pts.size() - 1, b.amplitude);
    const std::size_t ic = back_from(ia, pts[ia].point.amplitude);
    const CycleCurvePoint& a = pts[ia].point;
    if (!(a.amplitude >= std::sqrt(2.0) * b.amplitude)) return;  // no pair: not a Bautin end
    // x and y are smooth in q = A^2 there: the quadratic through the three points b, a, c
    // (q_c >= 2 q_a >= 4 q_b), extrapolated to q = 0; the spread is its distance from the line
    // through b and a.
    auto q_of = [](const CycleCurvePoint& p) { return p.amplitude * p.amplitude; };
    const CycleCurvePoint& c3 = pts[ic].point;
    const bool three = c3.amplitude >= std::sqrt(2.0) * a.amplitude;
    auto at_zero = [&](double yb, double ya, double yc) {
      const double qb = q_of(b), qa = q_of(a), qc = q_of(c3);
      const double line = yb - qb * (ya - yb) / (qa - qb);
      if (!three) return std::array<double, 2>{line, line};
      // Lagrange through (q_b, y_b), (q_a, y_a), (q_c, y_c) at q = 0.
      const double quad = yb * qa * qc / ((qb - qa) * (qb - qc)) + ya * qb * qc / ((qa - qb) * (qa - qc)) +
                          yc * qb * qa / ((qc - qb) * (qc - qa));
      return std::array<double, 2>{quad, line};
    };
    const std::array<double, 2> ex = at_zero(b.x, a.x, c3.x), ey = at_zero(b.y, a.y, c3.y);
    const std::array<double, 2> e{ex[0], ey[0]};
    end = "hopf";
    out.special.push_back({"bautin", e[0], e[1], after, three ? std::abs(ey[1] - ey[0]) : NAN});
  };
  // A forced model has no Hopf curve: an amplitude that shrinks along its curve ends nowhere special.
  if (!base.model().info().forced()) {
    bautin_end(back, out.end_backward, 0);
    bautin_end(fwd, out.end_forward, out.points.size() - 1);
  }
  // The codimension-two points between consecutive points of each side: the zero in y of the test
  // function (a safeguarded secant, below), each iterate a point of the curve located afresh at
  // its y from the nearer end of the bracket (as a march's step), to 1e-12 of the window's
  // height; the chord between the two curve points when no iterate solves.
  auto between = [&](const std::vector<State>& pts, bool reversed) {
    tracer.sharp_ = true;
    for (const CodimTwoTest& t : codimension_two_tests(opt.type))
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const double fa0 = t.value(pts[i].point), fb0 = t.value(pts[i + 1].point);
        if (!std::isfinite(fa0) || !std::isfinite(fb0) || (fa0 > 0) == (fb0 > 0)) continue;
        const std::size_t after = reversed ? nb - 2 - i : nb - 1 + i;
        State a = pts[i], b = pts[i + 1];
        double fa = fa0, fb = fb0;
        const double tol = 1e-12 * (opt.y_max - opt.y_min);
        // The zero by a safeguarded secant: through the last two points where f > 0 (min v_r is
        // smooth on that side and kinked at 0, where the cycle starts to cross v_r = 0; past it, it
        // can stay within 1e-8 of 0 for a stretch, a LuGre contact's near-stick), else Illinois
        // (the end kept twice in a row has its value halved), and a bisection where the bracket
        // has not halved in two iterates. Converged when the bracket or the step is below tol;
        // the point is the last one solved, `spread` that step (or the bracket's width when a
        // point does not solve or the iterates run out).
        int kept = 0;
        double y_last = NAN, spread = NAN;
        std::optional<CycleCurvePoint> last;
        std::vector<std::pair<double, double>> pos{fa0 > 0 ? std::pair{a.y, fa0} : std::pair{b.y, fb0}};
        std::array<double, 2> widths{INFINITY, INFINITY};  // the bracket one and two iterates back
        for (int it = 0; it < 80; ++it) {
          const double width = std::abs(b.y - a.y);
          if (width <= tol) {
            spread = width;
            break;
          }
          double y = (a.y * fb - b.y * fa) / (fb - fa);
          bool secant = false;
          if (pos.size() == 2 && pos[1].second != pos[0].second) {
            const double sy = pos[1].first - pos[1].second * (pos[1].first - pos[0].first) / (pos[1].second - pos[0].second);
            if ((sy - a.y) * (sy - b.y) < 0) {
              y = sy;
              secant = true;
            }
          }
          if (!secant && width > 0.5 * widths[1]) y = 0.5 * (a.y + b.y);
          widths = {width, widths[0]};
          if (std::isfinite(y_last) && std::abs(y - y_last) <= tol) {
            spread = std::abs(y - y_last);
            break;
          }
          const State& from = std::abs(y - a.y) < std::abs(y - b.y) ? a : b;
          const std::optional<State> m = tracer.locate(y, from.orbit, from.tangent, tracer.last_probe_, from.kind);
          const double fm = m ? t.value(m->point) : NAN;
          if (!std::isfinite(fm)) break;
          y_last = y;
          last = m->point;
          if (fm == 0) {
            spread = 0;
            break;
          }
          if (fm > 0) {
            pos.push_back({y, fm});
            if (pos.size() > 2) pos.erase(pos.begin());
          }
          if ((fm > 0) == (fa > 0)) {
            a = *m;
            fa = fm;
            if (kept == -1) fb *= 0.5;
            kept = -1;
          } else {
            b = *m;
            fb = fm;
            if (kept == 1) fa *= 0.5;
            kept = 1;
          }
        }
        if (!std::isfinite(spread)) spread = std::abs(b.y - a.y);
        // No point solved: the chord between the two curve points.
        const double f = fa0 / (fa0 - fb0);
        const double x = last ? last->x : pts[i].point.x + f * (pts[i + 1].point.x - pts[i].point.x);
        const double y = last ? last->y : pts[i].y + f * (pts[i + 1].y - pts[i].y);
        out.special.push_back({t.type, x, y, after, spread});
      }
  };
  between(back, true);
  between(fwd, false);
  tracer.sharp_ = false;
  out.evaluations = tracer.evaluations_;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return out;
}

}  // namespace

CycleCurve cycle_curve(const Parameters& base, const std::string& x, const std::string& y, double seed_x,
                       double seed_y, const CycleCurveOptions& opt) {
  const std::size_t wx = base.index(x), wy = base.index(y);
  if (wx == wy) throw InputError("cycle-curve: --x and --y must be different parameters (both are " + x + ")");
  if (!(opt.x_min < opt.x_max) || !(opt.y_min < opt.y_max))
    throw InputError("cycle-curve: the window must have x_min < x_max and y_min < y_max");
  if (!(seed_x >= opt.x_min && seed_x <= opt.x_max && seed_y >= opt.y_min && seed_y <= opt.y_max))
    throw InputError(fmt::format("cycle-curve: the seed ({}, {}) must lie in the window [{}, {}] x [{}, {}]",
                                 format_double(seed_x), format_double(seed_y), format_double(opt.x_min),
                                 format_double(opt.x_max), format_double(opt.y_min), format_double(opt.y_max)));
  // The window's corners inside the parameters' valid sets.
  for (double xv : {opt.x_min, opt.x_max})
    for (double yv : {opt.y_min, opt.y_max}) {
      std::vector<double> v = base.values();
      v[wx] = xv;
      v[wy] = yv;
      base.set().validate(v, "the cycle-curve window");
    }
  if (base.model().impl().contact_field(base))
    throw InputError("cycle-curve: the model's contacts stick (friction=coulomb): its cycles are hybrid, and "
                     "cycle-curve follows smooth cycles only (use a regularised law, e.g. friction=lugre)");
  return with_field(base.model(), [&](const auto& f) { return trace(f, base, wx, wy, seed_x, seed_y, opt); });
}

}  // namespace stickslip
