// The engine's pseudo-arclength continuation (PALC, BifurcationKit's PALC()) of a problem with a
// vector of unknowns, on the engine's march (continuation.hpp): the engine owns the current point
// and its tangent, the trial (tangent_predictor, the problem's corrector under the arclength
// constraint, one retry after a failed corrector), the turn control, the order of the acceptance
// and the events (a TestFunctionWatch per test function, each zero located by locate_zero along
// the step length from the previous point). The problem supplies what only it knows: its corrector,
// its norm, the finalisation of an accepted point (the cycle branches' alignment with the crossings
// and mesh adaptation), its measures and test functions, and its ends. The cycle branches
// (src/bifurcation/cycle_driver.hpp) are the problem on it.
#pragma once

#include "stickslip/bifurcation/continuation.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace stickslip {

/// A PALC problem (Vector: the unknowns, e.g. Eigen::VectorXd; Point: a measured point; the type
/// End, why the march stopped; K test functions):
///   bool correct(const Vector& x, const Vector& t, double h, bool start, Vector& y, Vector& ty,
///                int& its)     y, the prediction x + h t, corrected under the arclength
///                              constraint <y - x, t> = h; ty its tangent (any length); start: the
///                              first step, before any accepted point. False: no convergence
///   bool retry(Vector& x, Vector& t, int& its)
///                              after a failed corrector: change the problem so that the step may
///                              converge (x and t may change), true to try the step once more
///   double norm(const Vector& t), double cosine(const Vector& a, const Vector& b)
///                              the problem's norm and the inner product of unit tangents
///   Point point(const Vector& y, const Vector& ty, double h, int its)
///                              a corrected point measured for its test functions
///   std::array<double, K> tests(const Point& p); std::array<double, K> noise();
///   bool detect()              whether the events are watched
///   LocatorParams locator(double h)   the locator's settings for a step of length h
///   bool watch_before_finalise(const Vector& y)
///                              true: the finalisation changes the point's unknowns (a cycle's
///                              anchors): its events are watched on it as corrected, before it
///   void finalise(Vector& y, Vector& ty, Vector& x, Vector& t)
///                              the accepted point's hook (x, t follow y onto new unknowns)
///   Point measured(const Vector& y, const Vector& ty, double h, int its)   the point recorded
///   std::optional<End> boundary(const Vector& x, const Vector& y, const Vector& ty, double h,
///                               bool have_point)    a boundary event between x and y ends it
///   void record(const Point& p, const Vector& y)    the point kept (the problem's output)
///   const Point& recorded(std::size_t q)            the q-th point recorded
///   std::optional<End> accepted(Vector& x, Vector& t, const Point& p)
///                              after y became the current point (its ends, mesh adaptation)
///   void event(std::size_t e, Point best, const Vector& best_y, std::size_t segment, bool refined)
///                              a zero of test e near best (best_y empty unless located), between
///                              the recorded points segment and segment + 1
///   End collapsed(const Vector& x, bool have_point); End out_of_steps(const Vector& x)
template <class Problem, class Vector>
class PalcMarch {
 public:
  /// The march of `problem` (kept by reference) from the point x along the tangent t (any length:
  /// normalised in the problem's norm).
  PalcMarch(Problem& problem, Vector x, Vector t)
      : problem_(problem), x_(std::move(x)), t_(std::move(t)) {
    t_ /= problem_.norm(t_);
    const auto noise = problem_.noise();
    for (double n : noise) watch_.emplace_back(n);
  }

  /// The march's trial (continuation.hpp): the step of length h from the current point predicted
  /// and corrected, once more after the problem's retry if the corrector fails; false: no
  /// convergence. `iterations`: the corrector's, in all.
  bool trial(double h, int& iterations) {
    if (step(h, !have_point_, yn_, tn_, iterations)) return true;
    int more = 0;
    if (!problem_.retry(x_, t_, more)) return false;
    iterations += more;
    more = 0;
    const bool ok = step(h, false, yn_, tn_, more);
    iterations += more;
    return ok;
  }
  /// The cosine between the trial's tangent and the current one (+inf before the first accepted
  /// point).
  double turn_cos() const {
    return have_point_ ? problem_.cosine(tn_, t_) : std::numeric_limits<double>::infinity();
  }
  auto collapsed() { return problem_.collapsed(x_, have_point_); }  ///< the problem's End: step collapse
  auto out_of_steps() { return problem_.out_of_steps(x_); }  ///< the problem's End: max_steps taken

  /// The trial becomes the current point: its events watched and located, the problem's
  /// finalisation, boundary events and record, then its accepted() hook; an End stops the march.
  std::optional<typename Problem::End> accept(double h, int iterations) {
    const bool before = problem_.watch_before_finalise(yn_);
    if (before && problem_.detect()) {
      const auto p0 = problem_.point(yn_, tn_, h, iterations);
      watch(p0, problem_.tests(p0), h);
    }
    problem_.finalise(yn_, tn_, x_, t_);
    const auto p = problem_.measured(yn_, tn_, h, iterations);
    const auto tests = problem_.tests(p);
    if (problem_.detect() && !before) watch(p, tests, h);
    if (auto end = problem_.boundary(x_, yn_, tn_, h, have_point_)) return end;
    problem_.record(p, yn_);
    point_tests_.push_back(std::vector<double>(tests.begin(), tests.end()));
    have_point_ = true;
    x_ = yn_;
    t_ = tn_;
    return problem_.accepted(x_, t_, p);
  }

 private:
  // One pseudo-arclength step of length h from (x_, t_): the prediction corrected, its unit tangent.
  bool step(double h, bool start, Vector& y, Vector& ty, int& iterations) {
    y = tangent_predictor(x_, t_, h);
    const bool ok = problem_.correct(x_, t_, h, start, y, ty, iterations);
    if (ok) ty /= problem_.norm(ty);
    return ok;
  }

  // The events between the last recorded point and p. A sign change is counted against the last
  // value above the noise floor of its test function (TestFunctionWatch); when that value is the
  // last recorded point's, the zero is located by locate_zero on the step length s in [0, h],
  // each trial a step of length s from that point; else the point of smallest |test| since then
  // is reported, unlocated.
  template <class Point, class Tests>
  void watch(const Point& p, const Tests& tests, double h) {
    const std::size_t here = point_tests_.size();  // the index p will have
    for (std::size_t e = 0; e < tests.size(); ++e) {
      const auto change = watch_[e].update(tests[e], here);
      if (!change) continue;
      Point best = p;
      Vector best_y;
      bool refined = false;
      if (change->adjacent) {
        const double previous = point_tests_.back()[e];
        if (std::abs(previous) < std::abs(tests[e])) best = problem_.recorded(here - 1);
        auto trial = [&](double s) -> std::optional<double> {
          Vector ys, ts;
          int its = 0;
          if (!step(s, false, ys, ts, its)) return std::nullopt;
          best = problem_.point(ys, ts, s, its);
          best_y = ys;
          return problem_.tests(best)[e];
        };
        refined = locate_zero(trial, 0.0, h, previous, tests[e], problem_.locator(h)).refined;
      } else {
        double smallest = std::abs(tests[e]);
        for (std::size_t q = change->since + 1; q < here; ++q)
          if (std::abs(point_tests_[q][e]) < smallest) {
            smallest = std::abs(point_tests_[q][e]);
            best = problem_.recorded(q);
          }
      }
      problem_.event(e, std::move(best), best_y, here == 0 ? 0 : here - 1, refined);
    }
  }

  Problem& problem_;
  Vector x_, t_, yn_, tn_;
  bool have_point_ = false;
  std::vector<TestFunctionWatch> watch_;
  std::vector<std::vector<double>> point_tests_;  // the test values of each recorded point
};

/// The locator's settings of a PALC problem's events for a step of length h: at most
/// `max_iterations` trials, down to a bracket of width_fraction h (the cycle branches:
/// CycleOptions::refine_max_iter and refine_tol).
inline LocatorParams step_locator(int max_iterations, double width_fraction, double h) {
  LocatorParams lp;
  lp.max_iterations = max_iterations;
  lp.width_tol = width_fraction * h;
  return lp;
}

/// PALC of `problem` from the point x along the tangent t (any length) under params: the march's
/// end (Problem::End). Counts accepted and rejected steps into stats.
template <class Problem, class Vector>
auto palc_continuation(Problem& problem, Vector x, Vector t, const ContinuationParams& params,
                       ContinuationStats& stats) {
  PalcMarch<Problem, Vector> m(problem, std::move(x), std::move(t));
  return march(m, params, stats);
}

}  // namespace stickslip
