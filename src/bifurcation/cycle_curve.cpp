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

#include "cycle_curve_tracer.hpp"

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

using namespace cycle_curve_detail;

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
