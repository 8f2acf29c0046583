// The collocation code for n = 2 (declared extern in periodic.hpp; one dimension per
// translation unit so that the build runs them in parallel).
#include "cycle_driver.hpp"

namespace stickslip {
template CycleBranch continue_cycles_kernel<2>(const CollocationKernel<2>&, const HopfStart&,
                                                const CycleOptions&);
template CycleBranch continue_cycles_kernel<2>(const CollocationKernel<2>&, const PeriodicOrbit&,
                                                double, const CycleOptions&);
template CycleSolve solve_cycle_at_kernel<2>(const CollocationKernel<2>&, const PeriodicOrbit&,
                                              double, const CycleOptions&);
template CycleSectionSolve solve_cycle_section_kernel<2>(const CollocationKernel<2>&,
                                                            const PeriodicOrbit&, const PeriodicOrbit&,
                                                            double, const CycleOptions&, int,
                                                            const PeriodicOrbit*);
}  // namespace stickslip
