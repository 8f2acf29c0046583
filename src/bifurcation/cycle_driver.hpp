// The driver of a cycle branch (periodic.hpp) on the continuation engine's PALC (palc.hpp): the
// collocation problem (collocation_problem.hpp) as the engine's problem, that is its bordered
// Newton as the corrector, the anchors dropped at a grazing as the retry, the alignment with the
// crossings and the mesh adaptation as the hooks of an accepted point, the measures and the test
// functions of folds, period doublings, tori and grazing (floquet.hpp), which the engine watches
// and locates, and the parameter end; walk_to, natural continuation in the parameter. Compiled in
// src/bifurcation/periodic_{2,3,dyn}.cpp. A private header of the library.
#pragma once

#include "collocation_problem.hpp"
#include "stickslip/bifurcation/palc.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <optional>
#include <string>

namespace stickslip {

namespace detail {

// A cycle branch as a problem of the engine's PALC (palc.hpp): the corrector is the bordered
// collocation Newton under the arclength constraint, the retry after a failed corrector drops the
// anchors at a grazing, the finalisation aligns the mesh with the crossings, an accepted point is
// measured and may end the branch at the parameter end or the period limit, and every
// adapt_every points the mesh is adapted. The engine watches and locates the four test functions.
template <int N>
class CycleProblem {
 public:
  using Vec = Eigen::VectorXd;
  using Point = CyclePoint;
  using End = CycleStatus;

  CycleProblem(CollocationProblem<N>& prob, Vec phase_ref, const CycleOptions& opt, bool from_hopf,
               CycleBranch& br)
      : prob_(prob), opt_(opt), br_(br), phase_ref_(std::move(phase_ref)), from_hopf_(from_hopf) {}

  // The phase reference of the first step from a Hopf point is the eigenvector's ripple (the
  // start guess, the equilibrium, has no phase); of every other step the point it starts from.
  bool correct(const Vec& x, const Vec& t, double h, bool start, Vec& y, Vec& ty, int& iters) {
    prob_.sync(x);  // the arclength weights on x's mesh
    const Vec a = prob_.weighted(t);
    const bool ok = prob_.newton(y, prob_.phase_row((from_hopf_ && start) ? phase_ref_ : x), a,
                                 a.dot(x) + h, iters, &ty);
    br_.newton_iterations += iters;
    return ok;
  }
  bool retry(Vec& x, Vec& t, int& iters) {
    if (prob_.ns() == 0) return false;
    // The segments of x may not hold along the whole step: at a grazing two crossings merge and
    // the event conditions have no solution beyond it. The step again on x's mesh as it is,
    // without anchors; the next point's alignment finds its own segment sequence.
    prob_.drop_anchors({&x, &t});
    // The anchored tangent's node rates are taken in the frame of a mesh that moves with the
    // anchors; on the now fixed mesh they are not the branch's direction (measured: a cosine of
    // 0.897 with the next point's tangent at the canard's top, below min_cos for every step
    // length). The tangent again, from the system without anchors.
    Vec tn;
    if (prob_.tangent_at(x, t, tn, iters)) t = tn / prob_.norm(tn);
    return true;
  }
  double norm(const Vec& t) const { return prob_.norm(t); }
  double cosine(const Vec& a, const Vec& b) const { return prob_.weighted(a).dot(b); }

  CyclePoint point(const Vec& y, const Vec& ty, double h, int iters) {
    CyclePoint p = prob_.measure(y, true);
    p.param_rate = ty(prob_.imu());
    p.ds = h;
    p.newton_iterations = iters;
    return p;
  }
  // The four of cycle_test_functions (fold, period doubling, torus, grazing: CycleEvent's order),
  // then the reversal test (CycleOptions::reversal), whose zero is a crossing-sliding point.
  std::array<double, 5> tests(const CyclePoint& p) const {
    const std::array<double, 4> t = cycle_test_functions(p, opt_.trivial_tol);
    return {t[0], t[1], t[2], t[3], p.reversal_margin};
  }
  std::array<double, 5> noise() const { return {opt_.fold_noise, 0, 0, 0, 0}; }
  static CycleEvent event_of(std::size_t e) {
    return e == 4 ? CycleEvent::crossing_sliding : static_cast<CycleEvent>(e);
  }
  bool detect() const { return opt_.detect; }
  LocatorParams locator(double h) const { return step_locator(opt_.refine_max_iter, opt_.refine_tol, h); }

  // The new orbit's crossings of the switching surfaces. Are they its anchors (the segments of
  // the previous point, carried through the step)? If not (a grazing was passed: crossings
  // appeared or merged), the events between the two points are found first, on the segments the
  // two points share, and then the new point gets its own (finalise).
  bool watch_before_finalise(const Vec& y) {
    k_ = prob_.crossings(y, &which_);
    change_ = prob_.follows_kinks() && !prob_.anchored_on(y, k_, which_);
    return change_;
  }
  // The alignment: the previous point and the tangents follow onto the new point's mesh.
  void finalise(Vec& y, Vec& ty, Vec& x, Vec& t) {
    crossings_ = 0;
    offset_ = 0;
    br_.newton_iterations += prob_.align(y, k_, which_, {&x}, {&ty, &t}, crossings_, offset_);
    if (change_ && prob_.ns() > 0) {
      // The new anchors' rates: the tangent of the extended system (one more factorisation), so
      // that the next predictor moves the crossings with the orbit.
      Vec tn;
      int its = 0;
      if (prob_.tangent_at(y, ty, tn, its)) ty = tn;
      br_.newton_iterations += its;
    }
    if (crossings_ > 0 || change_) {
      ty /= prob_.norm(ty);
      t /= prob_.norm(t);
    }
  }
  // A point of the branch: measured, its crossings, and its error estimates.
  CyclePoint measured(const Vec& y, const Vec& ty, double h, int iters) {
    return measured(y, ty, h, iters, crossings_, offset_);
  }
  std::optional<CycleStatus> boundary(const Vec& x, const Vec& y, const Vec& ty, double h,
                                      bool have_point) {
    return parameter_end(x, y, ty, h, have_point);
  }
  void record(const CyclePoint& p, const Vec& y) {
    br_.points.push_back(p);
    if (opt_.on_point) opt_.on_point(p);
    if (opt_.keep_orbits) br_.orbits.push_back(prob_.orbit(y));
  }
  const CyclePoint& recorded(std::size_t q) const { return br_.points[q]; }
  std::optional<CycleStatus> accepted(Vec& x, Vec& t, const CyclePoint& p) {
    if (grazed_ && grazing_orbit_.nodes.size() == 0) {
      br_.last = prob_.orbit(x);  // not located: the first point past it ends the branch
      return finish(CycleStatus::grazing_stop, stop_what() + " near param " + format_double(p.param));
    }
    if (grazed_) {
      // The points past the grazing are not cycles of a contact that sticks there: the located
      // grazing orbit is the branch's last point (CycleOptions::stop_at_grazing).
      br_.points.pop_back();
      if (opt_.keep_orbits) br_.orbits.pop_back();
      br_.points.push_back(br_.special.back().point);
      br_.last = grazing_orbit_;
      if (opt_.keep_orbits) br_.orbits.push_back(grazing_orbit_);
      return finish(CycleStatus::grazing_stop,
                    stop_what() + " at param " + format_double(br_.special.back().point.param));
    }
    if (p.period > opt_.period_max) {
      br_.last = prob_.orbit(x);
      return finish(CycleStatus::period_limit, "period above period_max");
    }
    if (opt_.adapt_every > 0 && ++since_adapt_ >= opt_.adapt_every) {
      since_adapt_ = 0;
      prob_.adapt(x, {&t});
      t /= prob_.norm(t);
    }
    return std::nullopt;
  }
  // The torus test is also zero at a neutral saddle (a real pair m, 1/m; floquet.hpp): a torus
  // only with a complex pair on the unit circle.
  void event(std::size_t e, CyclePoint best, const Vec& best_y, std::size_t segment, bool refined) {
    const CycleEvent type = event_of(e);
    if (type == CycleEvent::torus && !has_complex_nontrivial_pair_on_circle(best)) return;
    if (best_y.size() > 0) prob_.estimate(best_y, best);
    if ((type == CycleEvent::grazing || type == CycleEvent::crossing_sliding) && opt_.stop_at_grazing &&
        !grazed_) {
      grazed_ = true;
      stop_ = type;
      grazing_orbit_ = best_y.size() > 0 ? prob_.orbit(best_y) : PeriodicOrbit{};
    }
    br_.special.push_back({type, std::move(best), segment, refined});
  }

  CycleStatus collapsed(const Vec& x, bool have_point) {
    if (!have_point) return finish(CycleStatus::start_failed, "no first cycle converged");
    br_.last = prob_.orbit(x);
    return finish(CycleStatus::step_too_small,
                  "continuation step below ds_min at param " + format_double(x(prob_.imu())));
  }
  CycleStatus out_of_steps(const Vec& x) {
    br_.last = prob_.orbit(x);
    return finish(CycleStatus::max_steps, "max_steps reached");
  }

 private:
  CycleStatus finish(CycleStatus s, std::string msg) {
    br_.status = s;
    br_.message = std::move(msg);
    return s;
  }
  CyclePoint measured(const Vec& x, const Vec& t, double h, int iters, int crossings, double offset) {
    CyclePoint p = point(x, t, h, iters);
    p.crossings = crossings;
    p.kink_offset = offset;
    prob_.estimate(x, p);
    return p;
  }

  // The parameter end, a boundary event: a last point exactly at param_end (fixed-parameter
  // Newton from the chord's point at param_end). Also on the first step (from the start guess: the
  // Hopf point or the given orbit), which can pass an end close to the start.
  // The edges of the parameter's valid set (CycleOptions::param_min, param_max) end the branch
  // the same way; past an open edge (no point may lie on it) the branch ends without a point.
  std::optional<CycleStatus> parameter_end(const Vec& x, const Vec& y, const Vec& ty, double ds,
                                           bool have_point) {
    const double mu0 = x(prob_.imu()), mu1 = y(prob_.imu());
    if (mu1 == mu0) return std::nullopt;
    struct Bound {
      double value;
      CycleStatus status;
      bool open;
    };
    std::optional<Bound> first;
    double first_frac = 2.0;
    // `slack`: a bound counts as crossed only beyond it by more than the parameter's rounding
    // level on the branch (a vertical branch at a bound wanders +-1e-13 about it).
    auto consider = [&](double v, CycleStatus s, bool open, double slack) {
      if (!std::isfinite(v)) return;
      const double side0 = mu0 - v, side1 = mu1 - v;
      if (slack == 0 ? side0 * side1 > 0
                     : !(std::abs(side1) > slack && std::signbit(side1) != std::signbit(side0)))
        return;
      const double f = std::clamp((v - mu0) / (mu1 - mu0), 0.0, 1.0);
      if (f < first_frac) {
        first_frac = f;
        first = Bound{v, s, open};
      }
    };
    const double slack = 1e-6 * std::abs(opt_.param_scale);
    consider(opt_.param_end, CycleStatus::reached_end, false, 0.0);
    consider(opt_.param_min, CycleStatus::parameter_bound, opt_.param_min_open, slack);
    consider(opt_.param_max, CycleStatus::parameter_bound, opt_.param_max_open, slack);
    if (!first) return std::nullopt;
    const std::string why = first->status == CycleStatus::reached_end
                                ? std::string("reached param_end")
                                : fmt::format("reached the edge {} of the parameter's valid set",
                                              first->value);
    if (first->open) {
      br_.last = prob_.orbit(have_point ? x : y);
      return finish(first->status, why + " (open: no point on it)");
    }
    const double end_value = first->value;
    const double frac = first_frac;
    Vec xe = x + frac * (y - x);
    Vec a = Vec::Zero(prob_.nv());
    a(prob_.imu()) = 1;
    int its = 0;
    bool ok = prob_.newton(xe, prob_.phase_row(have_point ? x : y), a, end_value, its, nullptr);
    if (!ok) {
      // Interpolating can fail: the start guess is no cycle (at a Hopf point it is the
      // equilibrium plus a small eigenvector ripple), or the step was long and the two orbits
      // differ in shape (e.g. where a stick phase appears), so that even a guess 99% of the
      // way to the new orbit is outside Newton's basin. Start again from the new orbit.
      br_.newton_iterations += its;
      xe = y;
      ok = prob_.newton(xe, prob_.phase_row(y), a, end_value, its, nullptr);
    }
    if (!ok) return std::nullopt;
    br_.newton_iterations += its;
    int crossings_e = 0;
    double offset_e = 0;
    br_.newton_iterations += prob_.align(xe, crossings_e, offset_e);
    br_.points.push_back(measured(xe, ty, frac * ds, its, crossings_e, offset_e));
    if (opt_.keep_orbits) br_.orbits.push_back(prob_.orbit(xe));
    br_.last = prob_.orbit(xe);
    return finish(first->status, why);
  }

  CollocationProblem<N>& prob_;
  const CycleOptions& opt_;
  CycleBranch& br_;
  Vec phase_ref_;
  bool from_hopf_;
  int since_adapt_ = 0;
  // Between watch_before_finalise and finalise: the new orbit's crossings and whether they differ
  // from its anchors; after finalise: the aligned point's crossings and kink offset.
  std::vector<double> k_;
  std::vector<int> which_;
  bool change_ = false;
  int crossings_ = 0;
  double offset_ = 0;
  // What ended the branch (CycleOptions::stop_at_grazing), for its message.
  std::string stop_what() const {
    return stop_ == CycleEvent::crossing_sliding
               ? "a slip reversal's required force reaches the static bound (crossing-sliding: the "
                 "contact sticks there instead of reversing)"
               : "the cycle touches v_r = 0";
  }
  bool grazed_ = false;           // CycleOptions::stop_at_grazing: the grazing was seen
  CycleEvent stop_ = CycleEvent::grazing;  // and whether it was a grazing or a crossing-sliding
  PeriodicOrbit grazing_orbit_;   // its located orbit
};

// The walk of walk_to as a problem of the engine's natural continuation (continuation.hpp): the
// corrector is the bordered Newton at a fixed parameter, the finalise hook anchors the orbit's
// crossings (align), and a failed correction gives the mesh back to the last orbit. `its`
// accumulates every Newton iteration spent.
template <int N>
struct ParameterWalk {
  CollocationProblem<N>& prob;
  int& its;
  bool correct(Eigen::VectorXd& y, double mu) {
    int n = 0;  // (newton counts from 0 each call)
    const bool ok = prob.resolve_at(y, mu, n);
    its += n;
    return ok;
  }
  bool finalise(Eigen::VectorXd& x) {
    int crossings = 0;
    double offset = 0;
    const std::vector<int> anchors = prob.anchors();
    its += prob.align(x, crossings, offset);
    return prob.anchors() != anchors;
  }
  void restore(const Eigen::VectorXd& x) { prob.sync(x); }
};

// x (an orbit at its own parameter x(imu), or near it) solved at the parameter `param`: directly
// when Newton converges from x, else by natural continuation in the parameter from x's own value
// (natural_continuation: each step from the secant through the last two orbits, its crossings
// anchored again; the first step half the distance, a failed step halved, a good one doubled,
// down to 1e-6 of the distance). A guess from a branch point can lie far from `param` where the
// orbit changes fast (the stick phase grows): a jump of 1.7 in sigma2 near 60 on the S2 branch,
// from which Newton does not converge at once. Returns whether x converged at `param`; a failure
// leaves x at the last parameter reached. `its` accumulates every Newton iteration spent.
template <int N>
bool walk_to(CollocationProblem<N>& prob, Eigen::VectorXd& x, double param, int& its) {
  ParameterWalk<N> walk{prob, its};
  const Eigen::VectorXd x0 = x;
  if (walk.correct(x, param)) return true;
  x = x0;
  const double at = x(prob.imu());
  if (!walk.correct(x, at)) {
    x = x0;
    return false;
  }
  const double span = param - at;
  ContinuationParams cp;
  cp.first_step = std::abs(0.5 * span);
  cp.max_step = std::numeric_limits<double>::infinity();
  cp.min_step = 1e-6 * std::abs(span);
  cp.growth = 2;
  cp.min_cos = -std::numeric_limits<double>::infinity();
  cp.max_steps = std::numeric_limits<std::size_t>::max();
  ContinuationStats stats;
  return natural_continuation(walk, x, at, param, cp, stats);
}

template <int N>
CycleBranch run_continuation(CollocationProblem<N>& prob, Eigen::VectorXd x,
                             Eigen::VectorXd tangent, Eigen::VectorXd phase_ref,
                             const CycleOptions& opt, bool from_hopf) {
  const auto clock_start = std::chrono::steady_clock::now();
  CycleBranch br;
  CycleProblem<N> problem(prob, std::move(phase_ref), opt, from_hopf, br);
  ContinuationStats stats;
  palc_continuation(problem, std::move(x), std::move(tangent), opt.continuation, stats);
  br.steps = int(stats.steps);
  br.rejected = int(stats.rejected);
  br.factorizations = prob.factorizations();
  br.estimate_iterations = prob.estimate_iterations();
  br.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return br;
}

template <int N>
Eigen::Matrix<double, N, 1> scale_array(const CycleOptions& opt, int n) {
  Eigen::Matrix<double, N, 1> s = Eigen::Matrix<double, N, 1>::Ones(n);
  if (!opt.state_scale.empty())
    for (int c = 0; c < n; ++c) s[c] = opt.state_scale[std::size_t(c)];
  return s;
}

}  // namespace detail


template <int N>
CycleBranch continue_cycles_kernel(const CollocationKernel<N>& field, const HopfStart& start,
                                   const CycleOptions& opt) {
  const int n = static_cast<int>(start.equilibrium.size());
  validate(opt, n);
  const double t0 = 2 * std::numbers::pi / start.omega;
  const Eigen::Matrix<double, N, 1> scale = detail::scale_array<N>(opt, n);
  detail::CollocationProblem<N> prob(field, opt, scale,
                                     opt.period_scale > 0 ? opt.period_scale : t0, opt.ntst);
  Eigen::MatrixXd eq(n, prob.nodes()), phi(n, prob.nodes());
  const std::vector<double>& mesh = prob.mesh();
  for (int j = 0; j < prob.ntst(); ++j)
    for (int i = 0; i <= opt.ncol; ++i) {
      const double t = mesh[j] + (mesh[j + 1] - mesh[j]) * double(i) / opt.ncol;
      const Eigen::VectorXcd q = start.eigenvector * std::exp(std::complex<double>(0, 2 * std::numbers::pi * t));
      phi.col(j * opt.ncol + i) = q.real();
      eq.col(j * opt.ncol + i) = start.equilibrium;
    }
  Eigen::VectorXd x = prob.pack(eq, t0, start.param);
  Eigen::VectorXd tangent = prob.pack(phi, 0, 0);
  // Normalise q so that the scaled tangent has unit norm (its size sets the first amplitude).
  tangent /= prob.norm(tangent);
  return detail::run_continuation(prob, x, tangent, tangent, opt, true);
}

template <int N>
CycleBranch continue_cycles_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& orbit,
                                   double direction, const CycleOptions& opt) {
  const int n = static_cast<int>(orbit.nodes.rows());
  validate(opt, n);
  const Eigen::Matrix<double, N, 1> scale = detail::scale_array<N>(opt, n);
  CycleOptions o = opt;
  o.ncol = orbit.ncol;
  detail::CollocationProblem<N> prob(field, o, scale,
                                     opt.period_scale > 0 ? opt.period_scale : orbit.period,
                                     orbit.ntst());
  prob.set_mesh(orbit.mesh);
  Eigen::VectorXd x = prob.pack(orbit.nodes, orbit.period, orbit.param);
  // Correct at fixed parameter first, then take the tangent from the bordered system.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(prob.nv());
  a(prob.imu()) = 1;
  int its = 0;
  if (!prob.newton(x, prob.phase_row(x), a, orbit.param, its, nullptr)) {
    CycleBranch br;
    br.message = "the given orbit did not converge at its parameter";
    return br;
  }
  Eigen::VectorXd e = Eigen::VectorXd::Zero(prob.nv());
  e(prob.imu()) = direction >= 0 ? 1.0 : -1.0;
  Eigen::VectorXd tangent;
  prob.tangent_at(x, e, tangent, its);
  return detail::run_continuation(prob, x, tangent, x, o, false);
}

template <int N>
CycleSolve solve_cycle_at_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& guess,
                                 double param, const CycleOptions& opt) {
  const int n = static_cast<int>(guess.nodes.rows());
  validate(opt, n);
  CycleOptions o = opt;
  o.ncol = guess.ncol;
  const Eigen::Matrix<double, N, 1> scale = detail::scale_array<N>(opt, n);
  detail::CollocationProblem<N> prob(field, o, scale,
                                     opt.period_scale > 0 ? opt.period_scale : guess.period,
                                     guess.ntst());
  prob.set_mesh(guess.mesh);
  Eigen::VectorXd x = prob.pack(guess.nodes, guess.period, guess.param);
  if (opt.ntst != guess.ntst()) {
    std::vector<double> nm = adapted_mesh(guess.mesh, guess.nodes, guess.ncol, opt.ntst, opt.adapt_floor);
    x = prob.remesh(x, nm);
    prob.set_mesh(nm);
  }
  CycleSolve out;
  int its = 0;
  out.converged = detail::walk_to(prob, x, param, its);
  for (int pass = 1; out.converged && pass < 3 && opt.adapt_every != 0; ++pass) {
    // Re-adapt the mesh to the converged orbit and solve again.
    prob.adapt(x, {});
    int pass_its = 0;
    out.converged = prob.resolve_at(x, param, pass_its);
    its += pass_its;
  }
  int crossings = 0;
  double offset = 0;
  if (out.converged) its += prob.align(x, crossings, offset);
  out.orbit = prob.orbit(x);
  out.point = prob.measure(x, true);
  out.point.newton_iterations = its;
  out.point.crossings = crossings;
  out.point.kink_offset = offset;
  if (out.converged) prob.estimate(x, out.point);
  return out;
}

template <int N>
CycleSectionSolve solve_cycle_section_kernel(const CollocationKernel<N>& field, const PeriodicOrbit& base,
                                             const PeriodicOrbit& direction, double s,
                                             const CycleOptions& opt, int adapt_passes,
                                             const PeriodicOrbit* guess) {
  using Vec = Eigen::VectorXd;
  const int n = static_cast<int>(base.nodes.rows());
  validate(opt, n);
  CycleOptions o = opt;
  o.ncol = base.ncol;
  o.switching = nullptr;  // one smooth segment (periodic.hpp, solve_cycle_section)
  const Eigen::Matrix<double, N, 1> scale = detail::scale_array<N>(opt, n);
  detail::CollocationProblem<N> prob(field, o, scale,
                                     opt.period_scale > 0 ? opt.period_scale : base.period,
                                     base.ntst());
  prob.set_mesh(base.mesh);
  CycleSectionSolve out;
  if (direction.nodes.rows() != n || direction.ncol != base.ncol) return out;
  Vec x0 = prob.pack(base.nodes, base.period, base.param);
  const Eigen::MatrixXd dn = direction.mesh == base.mesh
                                 ? direction.nodes
                                 : interpolate_piecewise(direction.mesh, direction.nodes, direction.ncol, base.mesh);
  Vec d = prob.pack(dn, direction.period, direction.param);
  const double norm = prob.norm(d);
  if (!(norm > 0) || !std::isfinite(norm)) return out;
  d /= norm;
  Vec x = x0 + s * d, t = d;
  if (guess && guess->nodes.rows() == n && guess->ncol == base.ncol)
    x = prob.pack(guess->mesh == base.mesh ? guess->nodes
                                           : interpolate_piecewise(guess->mesh, guess->nodes, guess->ncol, base.mesh),
                  guess->period, guess->param);
  int total = 0;
  for (int pass = 0; pass <= adapt_passes; ++pass) {
    if (pass > 0) prob.adapt(x, {&x0, &d, &t});
    const Vec a = prob.weighted(d);
    int its = 0;
    out.converged = prob.newton(x, prob.phase_row(x0), a, a.dot(x0) + s, its, &t);
    total += its;
    if (!out.converged) return out;
  }
  out.orbit = prob.orbit(x);
  out.point = prob.measure(x, true);
  out.point.param_rate = t(prob.imu());
  out.point.newton_iterations = total;
  out.tangent = prob.orbit(t);
  return out;
}

}  // namespace stickslip
