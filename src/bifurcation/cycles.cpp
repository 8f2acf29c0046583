#include "stickslip/bifurcation/cycles.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

CycleRun cycles(const Parameters& base, const std::string& param, double near, CycleOptions opt) {
  // The branch stops at param_end: a value outside the parameter's valid set (sigma2 = -5) would
  // continue into parameters the model refuses everywhere else.
  if (!std::isnan(opt.param_end)) {
    std::vector<double> values = base.values();
    values[base.index(param)] = opt.param_end;
    base.set().validate(values, "the end of the cycle branch (--to)");
  }
  const std::size_t which = base.index(param);
  return with_field(base.model(),
                    [&](const auto& f) { return generic::cycles(f, base, which, near, opt); });
}

}  // namespace stickslip
