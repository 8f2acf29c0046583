// The Stribeck curve shared by the LuGre-type friction laws (lugre, lugre_vd, elastoplastic):
//
//   g(v) = F_C + (F_S - F_C) exp(-|v / v_s|^delta)        [N]
//
// (Canudas de Wit, Olsson, Astrom & Lischinsky, IEEE TAC 40 (1995) 419-425, Eq. (4); the paper's
// Eq. 1 with delta = 1, docs/model.md). g(0) = F_S (static friction), g(inf) = F_C (Coulomb).
// Written as a function of the ratio r = |v / v_s| >= 0 so that a caller that has r (the
// scaled relative velocity of a contact) does not form it twice.
#pragma once

#include <cmath>

#include "stickslip/core/autodiff.hpp"

namespace stickslip::models {

/// g at the ratio r = |v / v_s| >= 0, with F_C = fc, F_S = fs and the exponent delta.
template <class S, class T>
T stribeck_of_ratio(const S& fc, const S& fs, const S& delta, const T& ratio) {
  using std::exp;
  using std::log;
  // r^delta; delta == 1 (the paper's case) is taken without pow: exact and cheaper. When delta
  // carries derivatives (delta as a continuation or chart parameter), r^delta = r r^(delta - 1)
  // keeps the value's bits and adds d(r^delta)/d delta = r ln r, which the shortcut would drop.
  T shape;
  if (delta == 1.0 && stickslip::is_constant(delta))
    shape = ratio;
  else if (delta == 1.0)
    shape = ratio == 0.0 ? ratio : ratio * exp((delta - 1.0) * log(ratio));
  else if (ratio == 0.0)
    shape = ratio * 0.0;  // 0^delta = 0 for delta > 0 (avoid log(0) in the general branch)
  else
    shape = exp(delta * log(ratio));
  return fc + (fs - fc) * exp(-shape);
}

}  // namespace stickslip::models
