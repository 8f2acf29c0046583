// What a trajectory of a forced model settles on, read on its stroboscopic map (docs/
// integration.md "Forced models"): a periodic response of k forcing periods (k = 1: the period-1
// response; k > 1: a subharmonic), or none decided (quasi-periodic, chaotic, or a transient longer
// than the run).
//
// A forced model (ForcingInfo, model/parameters.hpp) has a field periodic in the time t with
// period T(p). Its trajectory is sampled at the strobe times t_j = t0 + j T (from each accepted
// step's dense output, so one integration carries the samples, events and output as for any
// model), S_j = w(t_j) without the time. A period-k response: d_(j,k) = max_i |S_j,i - S_(j-k),i|
// / s_i (s: the model's physical scales) and d_(j-1,k) below cycle_tol, and the extrapolated
// drift d r / (1 - r), r = d_(j,k) / d_(j-1,k), below it too; the smallest such k <= max_
// multiplicity is reported. Measures over the last k periods (the SimulationResult's cycle, with
// period k T and multiplicity k): the extremes of every state (zeros of the dense output's
// derivative, located in every step), min v_r over the contacts (switching functions of kind
// contact), the fraction of the time some |v_r| is below the stick threshold, the contact
// crossings; section_state is S_j at the last strobe time, section_time t_j.
#pragma once

#include <Eigen/Core>

#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// The forcing period T of p's model at p. @throws InputError if the model is not forced, or T
/// is not finite and positive there (naming the period's expression and the parameters).
double forcing_period(const Parameters& p);

/// Integrate a forced model from (t0, w0) to t_end and classify its response on the stroboscopic
/// map (file comment). simulate() calls it for a forced model. @throws InputError as simulate().
SimulationResult simulate_forced(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                                 const IntegrateOptions& options, const AttractorOptions& attractor);

}  // namespace stickslip
