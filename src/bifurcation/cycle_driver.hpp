// The driver of a cycle branch (periodic.hpp): pseudo-arclength steps of the collocation problem
// (collocation_problem.hpp) with step control and turn control, the mesh adaptation and the
// alignment with the crossings, the special points (folds, period doublings, tori, grazing) as
// sign changes of their test functions (floquet.hpp) located by an Illinois iteration along the
// arclength, and the parameter end. Compiled in src/bifurcation/periodic_{2,3,dyn}.cpp. A private
// header of the library.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
CycleBranch run_continuation(CollocationProblem<N>& prob, Eigen::VectorXd x,
                             Eigen::VectorXd tangent, Eigen::VectorXd phase_ref,
                             const CycleOptions& opt, bool from_hopf) {
  using Vec = Eigen::VectorXd;
  const auto clock_start = std::chrono::steady_clock::now();
  CycleBranch br;
  double ds = opt.ds;
  tangent /= prob.norm(tangent);
  bool have_point = false;
  int since_adapt = 0;
  std::array<double, 4> tests_prev{};
  std::array<double, 4> ref_value{};
  std::array<int, 4> ref_index{-1, -1, -1, -1};
  std::vector<std::array<double, 4>> point_tests;
  auto finish = [&](CycleStatus s, std::string msg) {
    br.status = s;
    br.message = std::move(msg);
    br.factorizations = prob.factorizations();
    br.estimate_iterations = prob.estimate_iterations();
    br.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    return br;
  };
  // One pseudo-arclength step of size h from (x, tangent); phase reference ref.
  auto step = [&](double h, const Vec& ref, Vec& xn, Vec& tn, int& iters) {
    xn = x + h * tangent;
    const Vec a = prob.weighted(tangent);
    const bool ok = prob.newton(xn, prob.phase_row(ref), a, a.dot(x) + h, iters, &tn);
    br.newton_iterations += iters;
    if (ok) tn /= prob.norm(tn);
    return ok;
  };
  auto point_at = [&](const Vec& xn, const Vec& tn, double h, int iters) {
    CyclePoint p = prob.measure(xn, true);
    p.param_rate = tn(prob.imu());
    p.ds = h;
    p.newton_iterations = iters;
    return p;
  };

  while (br.steps < opt.max_steps) {
    Vec xn, tn;
    int iters = 0;
    const Vec& ref = (from_hopf && !have_point) ? phase_ref : x;
    if (!step(ds, ref, xn, tn, iters) ||
        (have_point && prob.weighted(tn).dot(tangent) < opt.min_cos)) {
      ++br.rejected;
      ds *= 0.5;
      if (ds < opt.ds_min) {
        if (!have_point) return finish(CycleStatus::start_failed, "no first cycle converged");
        br.last = prob.orbit(x);
        return finish(CycleStatus::step_too_small,
                      "continuation step below ds_min at param " + format_double(x(prob.imu())));
      }
      continue;
    }
    ++br.steps;
    // Mesh points onto the new orbit's crossings of the switching surfaces (the previous point
    // and the tangents follow onto the new mesh): the point's digits come back (collocation.hpp).
    int crossings = 0;
    double offset = 0;
    br.newton_iterations += prob.align(xn, {&tn, &x, &tangent}, crossings, offset);
    if (crossings > 0) {
      tn /= prob.norm(tn);
      tangent /= prob.norm(tangent);
    }
    CyclePoint p = point_at(xn, tn, ds, iters);
    p.crossings = crossings;
    p.kink_offset = offset;
    prob.estimate(xn, p);
    const std::array<double, 4> tests = cycle_test_functions(p, opt.trivial_tol);

    // Special points between the previous point and this one (refined on the old mesh). A sign
    // change counts against the last value above the noise floor of its test function (the fold
    // test d mu / ds is at rounding level along nearly vertical stretches, e.g. canard explosions);
    // it is refined by Illinois when that value is the previous point's, else the point of
    // smallest |test| since then is reported, unrefined.
    const std::size_t here = br.points.size();  // index this point will have
    if (opt.detect) {
      for (int e = 0; e < 4; ++e) {
        const double noise = e == 0 ? opt.fold_noise : 0.0;
        if (!std::isfinite(tests[e]) || std::abs(tests[e]) <= noise) continue;
        if (ref_index[e] < 0 || (ref_value[e] > 0) == (tests[e] > 0)) {
          ref_value[e] = tests[e];
          ref_index[e] = int(here);
          continue;
        }
        CyclePoint best = p;
        Vec best_x;  // the state of a refined point (for its error estimate)
        bool refined = false;
        const bool adjacent = ref_index[e] == int(here) - 1;
        if (adjacent) {
          // Illinois on s in [0, ds].
          double s0 = 0, s1 = ds, f0 = tests_prev[e], f1 = tests[e];
          if (std::abs(f0) < std::abs(f1)) best = br.points.back();
          int side = 0;
          for (int k = 0; k < opt.refine_max_iter; ++k) {
            const double s = (s0 * f1 - s1 * f0) / (f1 - f0);
            Vec xs, ts;
            int its = 0;
            if (!step(s, x, xs, ts, its)) break;
            CyclePoint ps = point_at(xs, ts, s, its);
            const double fs = cycle_test_functions(ps, opt.trivial_tol)[e];
            best = ps;
            best_x = xs;
            if (!std::isfinite(fs)) break;
            if (std::abs(fs) < 1e-12 * (std::abs(tests_prev[e]) + std::abs(tests[e])) ||
                std::abs(s1 - s0) < opt.refine_tol * ds) {
              refined = true;
              break;
            }
            if ((fs > 0) == (f1 > 0)) {
              s1 = s;
              f1 = fs;
              if (side == -1) f0 *= 0.5;
              side = -1;
            } else {
              s0 = s;
              f0 = fs;
              if (side == 1) f1 *= 0.5;
              side = 1;
            }
            if (k == opt.refine_max_iter - 1) refined = std::abs(s1 - s0) < 1e3 * opt.refine_tol * ds;
          }
        } else {
          double smallest = std::abs(tests[e]);
          for (std::size_t q = std::size_t(ref_index[e]) + 1; q < here; ++q)
            if (std::abs(point_tests[q][e]) < smallest) {
              smallest = std::abs(point_tests[q][e]);
              best = br.points[q];
            }
        }
        ref_value[e] = tests[e];
        ref_index[e] = int(here);
        const auto type = static_cast<CycleEvent>(e);
        if (type == CycleEvent::torus && !has_complex_nontrivial_pair_on_circle(best)) continue;
        if (best_x.size() > 0) prob.estimate(best_x, best);
        br.special.push_back({type, best, here == 0 ? 0 : here - 1, refined});
      }
    }

    // End of the requested range: a last point exactly at param_end (fixed-parameter Newton).
    // Also on the first step (from the start guess: the Hopf point or the given orbit), which
    // can pass an end close to the start.
    const double mu0 = x(prob.imu()), mu1 = xn(prob.imu());
    if (std::isfinite(opt.param_end) && (mu0 - opt.param_end) * (mu1 - opt.param_end) <= 0 &&
        mu1 != mu0) {
      const double frac = (opt.param_end - mu0) / (mu1 - mu0);
      Vec xe = x + frac * (xn - x);
      Vec a = Vec::Zero(prob.nv());
      a(prob.imu()) = 1;
      int its = 0;
      bool ok = prob.newton(xe, prob.phase_row(have_point ? x : xn), a, opt.param_end, its, nullptr);
      if (!ok) {
        // Interpolating can fail: the start guess is no cycle (at a Hopf point it is the
        // equilibrium plus a small eigenvector ripple), or the step was long and the two orbits
        // differ in shape (e.g. where a stick phase appears), so that even a guess 99% of the
        // way to the new orbit is outside Newton's basin. Start again from the new orbit.
        br.newton_iterations += its;
        xe = xn;
        ok = prob.newton(xe, prob.phase_row(xn), a, opt.param_end, its, nullptr);
      }
      if (ok) {
        br.newton_iterations += its;
        int crossings_e = 0;
        double offset_e = 0;
        br.newton_iterations += prob.align(xe, {}, crossings_e, offset_e);
        CyclePoint pe = prob.measure(xe, true);
        pe.param_rate = tn(prob.imu());
        pe.ds = frac * ds;
        pe.newton_iterations = its;
        pe.crossings = crossings_e;
        pe.kink_offset = offset_e;
        prob.estimate(xe, pe);
        br.points.push_back(pe);
        if (opt.keep_orbits) br.orbits.push_back(prob.orbit(xe));
        br.last = prob.orbit(xe);
        return finish(CycleStatus::reached_end, "reached param_end");
      }
    }

    br.points.push_back(p);
    if (opt.on_point) opt.on_point(p);
    point_tests.push_back(tests);
    if (opt.keep_orbits) br.orbits.push_back(prob.orbit(xn));
    tests_prev = tests;
    have_point = true;
    x = xn;
    tangent = tn;
    if (p.period > opt.period_max) {
      br.last = prob.orbit(x);
      return finish(CycleStatus::period_limit, "period above period_max");
    }
    if (opt.adapt_every > 0 && ++since_adapt >= opt.adapt_every) {
      since_adapt = 0;
      const std::vector<double> nm = prob.adapted(x);
      Vec xa = prob.remesh(x, nm), ta = prob.remesh(tangent, nm);
      prob.set_mesh(nm);
      x = xa;
      tangent = ta / prob.norm(ta);
    }
    if (2 * iters <= opt.newton_max_iter)
      ds = std::min(ds * opt.grow, opt.ds_max);
    else if (4 * iters >= 3 * opt.newton_max_iter)
      ds = std::max(ds * 0.7, opt.ds_min);
  }
  br.last = prob.orbit(x);
  return finish(CycleStatus::max_steps, "max_steps reached");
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
  const Eigen::VectorXd w = prob.weighted(e);
  Eigen::VectorXd tangent;
  Eigen::VectorXd xx = x;
  prob.newton(xx, prob.phase_row(x), w, w.dot(x), its, &tangent);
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
  Eigen::VectorXd a = Eigen::VectorXd::Zero(prob.nv());
  a(prob.imu()) = 1;
  CycleSolve out;
  int its = 0;
  for (int pass = 0; pass < 3; ++pass) {
    const Eigen::VectorXd ref = x;
    out.converged = prob.newton(x, prob.phase_row(ref), a, param, its, nullptr);
    if (!out.converged) break;
    if (pass == 2 || opt.adapt_every == 0) break;
    // Re-adapt the mesh to the converged orbit and solve again.
    std::vector<double> nm = prob.adapted(x);
    x = prob.remesh(x, nm);
    prob.set_mesh(nm);
  }
  int crossings = 0;
  double offset = 0;
  if (out.converged) its += prob.align(x, {}, crossings, offset);
  out.orbit = prob.orbit(x);
  out.point = prob.measure(x, true);
  out.point.newton_iterations = its;
  out.point.crossings = crossings;
  out.point.kink_offset = offset;
  if (out.converged) prob.estimate(x, out.point);
  return out;
}

}  // namespace stickslip
