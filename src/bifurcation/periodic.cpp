#include "stickslip/bifurcation/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace stickslip {

const char* to_string(CycleStatus s) {
  switch (s) {
    case CycleStatus::reached_end: return "reached_end";
    case CycleStatus::parameter_bound: return "parameter_bound";
    case CycleStatus::max_steps: return "max_steps";
    case CycleStatus::step_too_small: return "step_too_small";
    case CycleStatus::period_limit: return "period_limit";
    case CycleStatus::start_failed: return "start_failed";
    case CycleStatus::grazing_stop: return "grazing_stop";
    case CycleStatus::sequence_change: return "sequence_change";
    case CycleStatus::hopf_point: return "hopf_point";
    case CycleStatus::closed: return "closed";
  }
  return "unknown";
}

const char* to_string(CycleEvent e) {
  switch (e) {
    case CycleEvent::fold: return "fold";
    case CycleEvent::period_doubling: return "period_doubling";
    case CycleEvent::torus: return "torus";
    case CycleEvent::grazing: return "grazing";
    case CycleEvent::grazing_sliding: return "grazing_sliding";
    case CycleEvent::sequence_change: return "sequence_change";
    case CycleEvent::crossing_sliding: return "crossing_sliding";
    case CycleEvent::branch_point: return "branch_point";
    case CycleEvent::adding_sliding: return "adding_sliding";
    case CycleEvent::switching_sliding: return "switching_sliding";
  }
  return "unknown";
}

namespace {
void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (!ok)
    throw InputError(name + " " + format_double(value) + " is out of range (allowed: " + allowed + ")");
}
}  // namespace

void validate(const CycleOptions& o, int dim) {
  const ContinuationParams& c = o.continuation;
  // Every step size and tolerance finite: ds = ds_max = inf would make the step halving loop
  // endless.
  for (const auto& [name, v] : {std::pair<const char*, double>{"continuation.first_step", c.first_step},
                                {"continuation.min_step", c.min_step}, {"continuation.max_step", c.max_step},
                                {"continuation.growth", c.growth}, {"continuation.shrink", c.shrink},
                                {"continuation.newton.tolerance", c.newton.tolerance},
                                {"refine_tol", o.refine_tol}, {"trivial_tol", o.trivial_tol},
                                {"fold_noise", o.fold_noise}, {"continuation.min_cos", c.min_cos},
                                {"adapt_floor", o.adapt_floor}, {"param_scale", o.param_scale},
                                {"period_scale", o.period_scale}, {"chord_below", o.chord_below},
                                {"kink_tol", o.kink_tol}})
    require(std::isfinite(v), name, v, "a finite number");
  require(std::isnan(o.param_end) || std::isfinite(o.param_end), "param_end", o.param_end,
          "a finite number, or NaN for no end");
  require(!(o.param_min > o.param_max), "param_min", o.param_min, "<= param_max");
  require(o.ntst >= 2 && o.ntst <= 20000, "ntst", o.ntst, "2..20000");
  require(o.ncol >= 2 && o.ncol <= 7, "ncol", o.ncol, "2..7");
  require(c.min_step > 0, "continuation.min_step", c.min_step, "> 0");
  require(c.max_step >= c.min_step, "continuation.max_step", c.max_step, ">= min_step");
  require(c.first_step >= c.min_step && c.first_step <= c.max_step, "continuation.first_step",
          c.first_step, "min_step..max_step");
  require(c.growth >= 1, "continuation.growth", c.growth, ">= 1");
  require(c.shrink > 0 && c.shrink <= 1, "continuation.shrink", c.shrink, "0 < shrink <= 1");
  require(c.max_steps >= 1, "continuation.max_steps", double(c.max_steps), ">= 1");
  require(c.newton.tolerance > 0 && c.newton.tolerance < 1e-2, "continuation.newton.tolerance",
          c.newton.tolerance, "0 < tol < 1e-2");
  require(c.newton.max_iterations >= 1, "continuation.newton.max_iterations", c.newton.max_iterations,
          ">= 1");
  require(o.chord_below >= 0 && o.chord_below < 1, "chord_below", o.chord_below, "0 <= value < 1");
  require(o.refine_tol > 0 && o.refine_tol < 1, "refine_tol", o.refine_tol, "0 < tol < 1");
  require(o.trivial_tol > 0, "trivial_tol", o.trivial_tol, "> 0");
  require(o.fold_noise >= 0, "fold_noise", o.fold_noise, ">= 0");
  require(c.min_cos > -1 && c.min_cos < 1, "continuation.min_cos", c.min_cos, "-1 < min_cos < 1");
  require(o.adapt_every >= 0, "adapt_every", o.adapt_every, ">= 0");
  require(o.kink_tol > 0, "kink_tol", o.kink_tol, "> 0");
  require(o.kink_passes >= 0 && o.kink_passes <= 100, "kink_passes", o.kink_passes, "0..100");
  require(o.adapt_floor >= 0, "adapt_floor", o.adapt_floor, ">= 0");
  require(o.param_scale > 0, "param_scale", o.param_scale, "> 0");
  require(o.period_scale >= 0, "period_scale", o.period_scale, ">= 0");
  if (!o.state_scale.empty()) {
    require(int(o.state_scale.size()) == dim, "state_scale size", double(o.state_scale.size()),
            std::to_string(dim));
    for (double s : o.state_scale) require(s > 0 && std::isfinite(s), "state_scale", s, "> 0");
  }
}


}  // namespace stickslip
