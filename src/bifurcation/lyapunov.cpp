#include "stickslip/bifurcation/lyapunov.hpp"

#include <type_traits>

#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/spectrum.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

std::string to_string(Criticality c) {
  switch (c) {
    case Criticality::supercritical: return "supercritical";
    case Criticality::subcritical: return "subcritical";
    case Criticality::degenerate: return "degenerate";
  }
  return "degenerate";
}

std::string to_string(LyapunovStatus s) {
  switch (s) {
    case LyapunovStatus::ok: return "ok";
    case LyapunovStatus::no_hopf_pair: return "no_hopf_pair";
    case LyapunovStatus::singular: return "singular";
    case LyapunovStatus::not_finite: return "not_finite";
    case LyapunovStatus::nonsmooth: return "nonsmooth";
  }
  return "not_finite";
}

LyapunovResult first_lyapunov(const Parameters& p, const LyapunovOptions& opt) {
  return with_field(p.model(), [&](const auto& f) {
    constexpr int N = std::decay_t<decltype(f)>::dim;
    const StateVec<double, N> w =
        generic::require_equilibrium(f, p.data(), "first Lyapunov coefficient");
    return to_dynamic(generic::first_lyapunov(f, p.data(), w, opt));
  });
}

}  // namespace stickslip
