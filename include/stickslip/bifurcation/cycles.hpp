// The branch of periodic orbits of a model born at a Hopf point of its equilibrium (periodic.hpp
// applied to the model's vector field with one parameter free).
//
// Scaling of the unknowns (periodic.hpp: u = s v): the model's continuation scales (for the belt
// x by F_C / k [m], the spring stretch of one Coulomb force; y by F_C / sqrt(k m) [m/s], that
// stretch times the natural frequency; z by F_C / sigma0 [m], the bristle deflection of one
// Coulomb force); the parameter by 10% of its Hopf value (or 1 if that is 0). Each is O(1) on the
// whole branch for the paper's parameters.
//
// Measures: amplitude = (max x - min x) / 2 [m] of the first state; min v_r = the smallest
// relative velocity of any contact over the cycle [m/s] (for a contact whose v_r = v_b - y_c, v_b -
// max y_c). Grazing = the first cycle with min v_r = 0 (onset of sticking, where the cycle reaches
// the kink of |v_r| in Eq. 1); past it the vector field is only Lipschitz on the cycle. The mesh
// keeps a point on each crossing of a switching surface (the model's switching functions), which
// gives the collocation its order 2m back (docs/periodic.md).
#pragma once

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/periodic.hpp"

namespace stickslip {

/// Where a branch starts: at a Hopf point of the equilibrium (cycles), or on the cycle that a
/// simulation reaches (cycles_from_simulation).
enum class CycleStart { hopf, simulation };
/// "hopf", "simulation".
const char* to_string(CycleStart s);

/// A cycle branch of a model and where it started.
struct CycleRun {
  CycleStart start = CycleStart::hopf;  ///< a Hopf point or a simulation
  HopfPoint hopf;      ///< the Hopf point the branch starts from (start == hopf)
  /// start == simulation: the simulation's initial state, its cycle's period [s], and the state
  /// and time [s] of the return to its section that the branch started from.
  Eigen::VectorXd initial_state;
  double simulated_period = 0;    ///< the simulated cycle's period [s] (see initial_state)
  Eigen::VectorXd section_state;  ///< the state of the return the branch started from
  double section_time = 0;        ///< the time of that return [s]
  CycleBranch branch;  ///< grazing_value of each point = min v_r
};

/// The simulation a branch starts from (cycles_from_simulation): integrate (integrate/
/// attractor.hpp) from `initial` until the attractor is decided or t_end.
struct SimulationStart {
  Eigen::VectorXd initial;  ///< the initial state, one value per state of the model
  double t_end = 1000.0;    ///< [s] the longest simulation (> 0)
  double rtol = 1e-10;      ///< the simulation's relative tolerance
  double transient = 0.0;   ///< [s] returns before this are not used
};

/// The Hopf point of `param` nearest `near` (searched on [near/2, 3 near/2], or [-1, 1] for 0,
/// within the parameter's valid range), then the branch from it up to opt.param_end. Fills the
/// scales of opt if empty and sets opt.grazing to min v_r. A model with contacts that stick
/// (set-valued friction) stops the pure-slip branch at its grazing and goes on with the hybrid
/// stick-slip cycles from there (hybrid_cycles.hpp; docs/periodic.md, "Hybrid cycles"): the
/// grazing point is then a grazing_sliding special point. @throws InputError if no Hopf point is
/// found or for bad options.
CycleRun cycles(const Parameters& base, const std::string& param, double near, CycleOptions opt);

/// The branch from the cycle that a simulation of base reaches (a stable cycle, or any attractor
/// the return map decides as a cycle): one period from its last section return, sampled on a fine
/// uniform mesh, solved at base's value of `param` on an adapted mesh of opt.ntst intervals with
/// its crossings as segment ends, then continued towards opt.param_end (periodic.hpp). For models
/// and parameters where no Hopf point is at hand. A cycle with stuck contacts (set-valued
/// friction) is a hybrid orbit: its segments from the simulation's mode changes, continued by
/// hybrid_cycles.hpp (and on as pure-slip cycles where its stick segments vanish). @throws
/// InputError when the simulation ends in an equilibrium or undecided, when a hybrid orbit cannot
/// be formed (several contacts change at one instant), or for bad options.
CycleRun cycles_from_simulation(const Parameters& base, const std::string& param,
                                const SimulationStart& start, CycleOptions opt);

/// Amplitude of the first state (x) [m] at a branch point.
inline double cycle_amplitude(const CyclePoint& p) { return 0.5 * (p.max(0) - p.min(0)); }
/// Its error estimate (CyclePoint::max_error, min_error): NaN when not estimated.
inline double cycle_amplitude_error(const CyclePoint& p) {
  if (p.max_error.size() == 0 || p.min_error.size() == 0)
    return std::numeric_limits<double>::quiet_NaN();
  return 0.5 * (p.max_error(0) + p.min_error(0));
}

/// The parameter's typical size: the largest of |near|, |its value in base| and |its default|
/// (1 where all are 0). A Hopf point can sit at a value far below the parameter's own scale
/// (sigma2 = 1.9e-14 where the Stribeck slope at v_b has vanished: Delta_2 is then zero at
/// sigma2 = 0 in exact arithmetic), so widths and steps are taken relative to this, not to |near|.
double parameter_scale(const Parameters& base, std::size_t which, double near);

/// The parameter range where cycles looks for the Hopf point near `near` (see cycles): near +-
/// half of max(|near|, 1e-6 parameter_scale) (near = 0: +-1), kept inside the parameter's valid
/// set.
ParamRange hopf_search_range(const Parameters& base, std::size_t which, double near);

namespace generic {

/// A model's vector field as a function of (state, mu) with parameter `which` = mu, the others
/// from base: the field of continue_cycles.
template <class M>
struct ParamField {
  const M* model;
  ParamStore<double, M::num_params> base;
  std::size_t which;
  template <class V, class T>
  V operator()(const V& w, const T& mu) const {
    const auto ps = promote(*model, base.data(), which, mu);
    V out = w;
    model->rhs(ps.data(), w.data(), out.data());
    return out;
  }
};

/// min over the contacts of the smallest relative velocity on the orbit: for a contact whose
/// switching function is v_b - w[c] (SwitchingInfo::velocity_state = c), its value at the
/// cycle's maxima; otherwise the smallest value of the switching function along the orbit's
/// polynomials: the smallest at the nodes, then Brent's minimisation on the piecewise
/// polynomial between the nodes either side of it (the minimum of the nodes alone is off by
/// O(h^2) g'' and moved the fold_grazing point of a curve by 3e-7 relative).
template <class M>
double min_relative_velocity(const M& model, const double* base, std::size_t which,
                             const PeriodicOrbit& o, const CyclePoint& pt) {
  auto p = promote<double>(model, base);
  p[which] = o.param;
  const ModelInfo& info = model.info();
  std::vector<double> g(std::size_t(model.switching_count()));
  double best = std::numeric_limits<double>::infinity();
  model.switching(p.data(), pt.max.data(), g.data());
  const Eigen::Index cols = o.nodes.cols();
  std::vector<double> gk(g.size());
  for (std::size_t k = 0; k < info.switching.size(); ++k) {
    if (info.switching[k].kind != SwitchingKind::contact) continue;
    if (info.switching[k].velocity_state >= 0) {
      best = std::min(best, g[k]);
      continue;
    }
    auto at = [&](double t) {
      const Eigen::VectorXd w = o.at(t - std::floor(t));
      model.switching(p.data(), w.data(), gk.data());
      return gk[k];
    };
    // The node times: i / ncol of each mesh interval.
    auto node_time = [&](Eigen::Index c) {
      const Eigen::Index j = std::min<Eigen::Index>(c / o.ncol, o.ntst() - 1);
      return o.mesh[std::size_t(j)] +
             (o.mesh[std::size_t(j) + 1] - o.mesh[std::size_t(j)]) * double(c - j * o.ncol) / o.ncol;
    };
    Eigen::Index cmin = 0;
    double gmin = std::numeric_limits<double>::infinity();
    for (Eigen::Index c = 0; c + 1 < cols; ++c) {  // (the last node is the first again)
      const Eigen::VectorXd w = o.nodes.col(c);
      model.switching(p.data(), w.data(), gk.data());
      if (gk[k] < gmin) {
        gmin = gk[k];
        cmin = c;
      }
    }
    if (!std::isfinite(gmin)) continue;
    double lo = cmin > 0 ? node_time(cmin - 1) : node_time(cols - 2) - 1.0;
    double hi = node_time(cmin + 1);
    // Brent's minimiser (Boost.Math) to 40 bits of t: the value is then good to ~2^-80 g''.
    const auto [tm, gm] = boost::math::tools::brent_find_minima(at, lo, hi, 40);
    (void)tm;
    best = std::min({best, gmin, gm});
  }
  return best;
}

/// What every branch of a model takes from it, for a start at `value` of parameter `which`: the
/// state scales (if not given), the parameter's scale (a tenth of |value|, but not below 1e-3 of
/// the parameter's own scale), its valid set as the branch's bounds, min v_r as the grazing
/// measure and the model's switching functions (mesh points on their crossings). Bounds already in
/// opt (param_min, param_max) are kept where they are inside the valid set.
template <class M>
void prepare_cycle_options(const M& model, const Parameters& base, std::size_t which, double value,
                           CycleOptions& opt) {
  if (opt.state_scale.empty()) {
    const auto s = continuation_scales(model, base.data());
    opt.state_scale.assign(s.data(), s.data() + s.size());
  }
  // mu_s: a tenth of the start's value, but not below the parameter's own scale by more than 1e-3
  // (a Hopf point at sigma2 = 1.9e-14 would make every parameter step vanish).
  if (opt.param_scale == 1.0 && value != 0)
    opt.param_scale = 0.1 * std::max(std::abs(value), 1e-3 * parameter_scale(base, which, value));
  // The parameter's valid set bounds the branch (CycleOptions::param_min), within bounds the
  // caller gave (a window, cycle_curve.hpp).
  {
    const ParameterInfo& pi = base.set().info(which);
    if (pi.min >= opt.param_min) {
      opt.param_min = pi.min;
      opt.param_min_open = pi.min_open;
    }
    if (pi.max <= opt.param_max) {
      opt.param_max = pi.max;
      opt.param_max_open = pi.max_open;
    }
  }
  const M* mp = &model;
  const auto pbase = promote<double>(model, base.data());
  if (const auto& forcing = model.info().forcing; forcing && opt.time_state < 0) {
    // A forced field: the time is a state and the period is the forcing's (CycleOptions::
    // time_state); T_f(mu) and dT_f/dmu from the model's period at base with parameter which = mu.
    opt.time_state = forcing->time_state;
    opt.forced_period = [period = forcing->period, pbase, which](double mu, double* dperiod) {
      auto q = pbase;
      q[which] = mu;
      return period(q.data(), which, dperiod);
    };
  }
  opt.grazing = [mp, pbase, which](const PeriodicOrbit& o, const CyclePoint& pt) {
    return min_relative_velocity(*mp, pbase.data(), which, o, pt);
  };
  if (!opt.switching && model.switching_count() > 0)
    // Every switching function of the model (contacts and the friction law's own kinks): the
    // mesh keeps a point on each crossing (periodic.hpp, CycleOptions::switching).
    opt.switching = [mp, pbase, which](const Eigen::VectorXd& w, double mu, Eigen::VectorXd& g) {
      auto q = pbase;
      q[which] = mu;
      g.resize(mp->switching_count());
      mp->switching(q.data(), w.data(), g.data());
    };
}

/// The branch from an orbit near a cycle at guess.param (cycles_from_simulation): solved there on
/// an adapted mesh of opt.ntst intervals (solve_cycle_at), then continued towards opt.param_end,
/// or with the parameter's first step in `direction` (+1, -1; 0: towards opt.param_end).
template <class M>
CycleBranch cycles_from_orbit(const M& model, const Parameters& base, std::size_t which,
                              const PeriodicOrbit& guess, CycleOptions opt, double direction = 0) {
  prepare_cycle_options(model, base, which, guess.param, opt);
  const ParamField<M> field{&model, promote<double>(model, base.data()), which};
  const CycleSolve first = solve_cycle_at<M::dim>(field, guess, guess.param, opt);
  if (!first.converged) {
    CycleBranch br;
    br.status = CycleStatus::start_failed;
    br.message = "the simulated cycle did not converge as a collocation orbit at its parameter";
    return br;
  }
  if (direction == 0) direction = opt.param_end >= guess.param ? 1.0 : -1.0;
  CycleBranch br = continue_cycles<M::dim>(field, first.orbit, direction, opt);
  // The branch's first point is the solved start (continue_cycles records the points after it),
  // which moves every special point's index of the point before it by one.
  br.points.insert(br.points.begin(), first.point);
  for (CycleSpecialPoint& sp : br.special) ++sp.after;
  if (opt.keep_orbits) br.orbits.insert(br.orbits.begin(), first.orbit);
  return br;
}

template <class M>
CycleRun cycles(const M& model, const Parameters& base, std::size_t which, double near,
                CycleOptions opt) {
  const ParamRange range = hopf_search_range(base, which, near);
  const HopfScan scan = generic::hopf_points(model, base, range, HopfOptions{});
  // The simple Hopf points (the rest of the spectrum stable), else any crossing.
  std::vector<const HopfPoint*> candidates;
  for (const auto& h : scan.points)
    if (h.simple) candidates.push_back(&h);
  if (candidates.empty())
    for (const auto& h : scan.points) candidates.push_back(&h);
  if (candidates.empty())
    throw InputError("--from-hopf " + format_double(near) + ": no Hopf point of " +
                     base.name(which) + " on [" + format_double(range.from) + ", " +
                     format_double(range.to) + "]");
  const HopfPoint* best = candidates.front();
  for (const HopfPoint* h : candidates)
    if (std::abs(h->value - near) < std::abs(best->value - near)) best = h;
  CycleRun out;
  out.hopf = *best;

  const auto p = promote(model, base.data(), which, best->value);
  StateVec<double, M::dim> we(model.size());
  equilibrium_of(model, p.data(), we.data());
  const ParamField<M> field{&model, promote<double>(model, base.data()), which};
  const Eigen::VectorXd eq = we;
  const HopfStart start = hopf_start<M::dim>(field, eq, best->value);
  prepare_cycle_options(model, base, which, best->value, opt);
  out.branch = continue_cycles<M::dim>(field, start, opt);
  return out;
}

// Compiled once per state size, on the erased field (src/bifurcation/cycles_2.cpp, _3, _dyn).
extern template CycleRun cycles<Field<2>>(const Field<2>&, const Parameters&, std::size_t, double,
                                          CycleOptions);
extern template CycleRun cycles<Field<3>>(const Field<3>&, const Parameters&, std::size_t, double,
                                          CycleOptions);
extern template CycleRun cycles<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&,
                                                       const Parameters&, std::size_t, double,
                                                       CycleOptions);
extern template CycleBranch cycles_from_orbit<Field<2>>(const Field<2>&, const Parameters&,
                                                        std::size_t, const PeriodicOrbit&,
                                                        CycleOptions, double);
extern template CycleBranch cycles_from_orbit<Field<3>>(const Field<3>&, const Parameters&,
                                                        std::size_t, const PeriodicOrbit&,
                                                        CycleOptions, double);
extern template CycleBranch cycles_from_orbit<Field<Eigen::Dynamic>>(
    const Field<Eigen::Dynamic>&, const Parameters&, std::size_t, const PeriodicOrbit&,
    CycleOptions, double);

}  // namespace generic
}  // namespace stickslip
