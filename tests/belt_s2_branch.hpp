// The cycle branch several test files check: the paper's belt (Table 1) from its subcritical Hopf
// point S2 (sigma2 = 86.7572, docs/model.md, "What the paper reports") down in sigma2, through the
// fold of cycles at the canard explosion (86.905) and past grazing to S3 (sigma2 = 50); and the
// vector field with sigma2 as its parameter, for solving single cycles on it (solve_cycle_at).
#pragma once

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip::testing_belt {

using BeltLuGre = models::Belt<models::LuGre>;  // the default model's type

/// A guess of the Hopf point near S2; cycles() corrects it (86.7572).
inline constexpr double s2_hopf_guess = 86.76;

/// The branch from S2 with options opt (ntst, param_end, keep_orbits, ...).
inline CycleRun branch_from_s2(const CycleOptions& opt) {
  return cycles(Parameters(), "sigma2", s2_hopf_guess, opt);
}

/// The belt's field at Table 1 with sigma2 as the continuation parameter.
struct Sigma2Field {
  Sigma2Field() = default;
  Sigma2Field(const Sigma2Field&) = delete;  // field points at model
  BeltLuGre model;
  Parameters base;
  std::size_t which = base.index("sigma2");
  generic::ParamField<BeltLuGre> field{&model, promote<double>(model, base.data()), which};
};

}  // namespace stickslip::testing_belt
