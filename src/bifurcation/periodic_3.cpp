// The collocation code for n = 3 (declared extern in periodic.hpp; one dimension per
// translation unit so that the build runs them in parallel).
#include "cycle_driver.hpp"

namespace stickslip {
template CycleBranch continue_cycles_kernel<3>(const CollocationKernel<3>&, const HopfStart&,
                                                const CycleOptions&);
template CycleBranch continue_cycles_kernel<3>(const CollocationKernel<3>&, const PeriodicOrbit&,
                                                double, const CycleOptions&);
template CycleSolve solve_cycle_at_kernel<3>(const CollocationKernel<3>&, const PeriodicOrbit&,
                                              double, const CycleOptions&);
template CycleSectionSolve solve_cycle_section_kernel<3>(const CollocationKernel<3>&,
                                                            const PeriodicOrbit&, const PeriodicOrbit&,
                                                            double, const CycleOptions&, int,
                                                            const PeriodicOrbit*);
}  // namespace stickslip
