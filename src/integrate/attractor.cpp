#include "stickslip/integrate/attractor.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stickslip/integrate/forced.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

std::string_view attractor_name(AttractorKind k) {
  switch (k) {
    case AttractorKind::equilibrium: return "equilibrium";
    case AttractorKind::cycle: return "cycle";
    case AttractorKind::undecided: return "undecided";
  }
  return "?";
}

Eigen::VectorXd paper_initial_state(const Parameters& p) { return p.model().impl().initial_state(p); }

void validate(const AttractorOptions& a) {
  if (!(a.cycle_tol > 0 && a.cycle_tol < 1))
    throw InputError(fmt::format("cycle tolerance = {} is out of range (allowed: 0 < tol < 1)", a.cycle_tol));
  if (!(a.equilibrium_tol > 0 && a.equilibrium_tol < 1))
    throw InputError(fmt::format("equilibrium tolerance = {} is out of range (allowed: 0 < tol < 1)",
                                 a.equilibrium_tol));
  if (a.max_multiplicity < 1 || a.max_multiplicity > 64)
    throw InputError(fmt::format("max multiplicity = {} is out of range (allowed: 1..64)", a.max_multiplicity));
  if (!(a.transient >= 0) || !std::isfinite(a.transient))
    throw InputError(fmt::format("transient = {} is out of range (allowed: >= 0)", a.transient));
  if (!std::isnan(a.stick_threshold) && !(a.stick_threshold > 0 && std::isfinite(a.stick_threshold)))
    throw InputError(fmt::format("stick threshold = {} is out of range (allowed: > 0)", a.stick_threshold));
}

SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                          const IntegrateOptions& options, const AttractorOptions& a) {
  // A forced model: its response on the stroboscopic map (integrate/forced.hpp).
  if (p.model().info().forced()) return simulate_forced(p, w0, t0, t_end, options, a);
  return p.model().impl().simulate(p, w0, t0, t_end, options, a);
}

}  // namespace stickslip
