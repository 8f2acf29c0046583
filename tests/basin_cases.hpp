// What the basin tests share (test_basin.cpp, test_basin_records.cpp): a box of initial states
// around the sliding equilibrium.
#pragma once

#include <cstddef>

#include "stickslip/integrate/basin.hpp"
#include "stickslip/linear/analysis.hpp"

namespace stickslip::basin_tests {

inline BasinOptions box_around_equilibrium(double sigma2, std::size_t samples) {
  const LinearAnalysis a = analyze(Parameters().with("sigma2", sigma2));
  BasinOptions o;
  o.samples = samples;
  o.seed = 7;
  // x within +-2e-4 m of the equilibrium (1.3 % of F_S / k), y within +-2e-4 m/s.
  o.boxes = {{"x", a.equilibrium[0] - 2e-4, a.equilibrium[0] + 2e-4}, {"y", -2e-4, 2e-4}};
  o.threads = 2;
  o.t_end = 300;
  return o;
}

}  // namespace stickslip::basin_tests
