// Parameter grids and range checks shared by hopf scans, charts and eigenvalue tracks.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// How a range's samples are spaced: uniform in the value or in its logarithm.
enum class Spacing { linear, logarithmic };

/// A closed interval of one parameter (by name or alias, resolved against the model's set),
/// sampled at n points.
struct ParamRange {
  std::string param = "sigma2";  ///< the parameter's name or alias
  double from = 0;               ///< the first value, in the parameter's unit
  double to = 1;                 ///< the last value (from < to)
  std::size_t n = 2001;          ///< the number of samples, ends included
  Spacing spacing = Spacing::linear;  ///< linear or logarithmic

  /// The i-th sample (i = 0..n-1); logarithmic spacing is uniform in log(value).
  double at(std::size_t i) const;
  std::vector<double> samples() const;  ///< every sample, at(0) .. at(n - 1)
};

/// The most samples of one range (a scan of 1e7 values of Delta takes minutes; more is a typo or
/// a wrapped negative count).
inline constexpr std::size_t max_range_samples = 10'000'000;

/// Checks that the parameter exists in base's model, that the range is finite, non-empty and
/// increasing (from < to), has 2 <= n <= max_range_samples, is positive for logarithmic spacing, and that `base` with
/// the parameter at either end is valid (each parameter's valid set is an interval, so the ends
/// decide). For `needs_equilibrium`, the model must have an isolated equilibrium at both ends;
/// inside the range it may lack one at isolated values (the belt at vb = 0 between the mirror
/// equilibria of vb < 0 and vb > 0): such a sample is a failed sample of the scan, not an error.
/// Returns the parameter's index. @throws InputError naming the option `what` (e.g. "--x-range").
std::size_t validate_range(const ParamRange& r, const Parameters& base, std::string_view what,
                           bool needs_equilibrium);

}  // namespace stickslip
