#include "stickslip/bifurcation/scan.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stickslip/linear/analysis.hpp"

namespace stickslip {

double ParamRange::at(std::size_t i) const {
  if (i + 1 >= n) return to;  // the end exactly, not from + (n-1) h with rounding
  const double t = static_cast<double>(i) / static_cast<double>(n - 1);
  if (spacing == Spacing::logarithmic) {
    // to / from overflows for 1e-300 .. 1e300 (every sample would be inf): logarithms then.
    const double ratio = to / from;
    if (std::isfinite(ratio)) return from * std::pow(ratio, t);
    return std::exp(std::log(from) + (std::log(to) - std::log(from)) * t);
  }
  return from + (to - from) * t;
}

std::vector<double> ParamRange::samples() const {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = at(i);
  return out;
}

std::size_t validate_range(const ParamRange& r, const Parameters& base, std::string_view what,
                           bool needs_equilibrium) {
  std::size_t which;
  try {
    which = base.index(r.param);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
  const std::string& name = base.name(which);
  if (!std::isfinite(r.from) || !std::isfinite(r.to))
    throw InputError(fmt::format("{} for {}: {}:{} is not finite (allowed: finite A < B)", what,
                                 name, format_double(r.from), format_double(r.to)));
  if (!(r.from < r.to))
    throw InputError(fmt::format("{} for {}: {}:{} is empty or inverted (allowed: A < B)", what,
                                 name, format_double(r.from), format_double(r.to)));
  if (r.n < 2 || r.n > max_range_samples)
    throw InputError(fmt::format("{}: number of points {} is out of range (allowed: 2 .. {})", what,
                                 r.n, max_range_samples));
  if (r.spacing == Spacing::logarithmic && !(r.from > 0))
    throw InputError(fmt::format("{} for {}: {}:{} with logarithmic spacing (allowed: 0 < A < B)",
                                 what, name, format_double(r.from), format_double(r.to)));
  const std::string context = fmt::format("{} for {}", what, name);
  for (double v : {r.from, r.to}) {
    std::vector<double> values = base.values();
    values[which] = v;
    base.set().validate(values, context);
    if (needs_equilibrium) require_equilibrium(Parameters(base.model(), values), context);
  }
  return which;
}

}  // namespace stickslip
