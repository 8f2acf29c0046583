// The collocation code for n = Eigen::Dynamic (declared extern in periodic.hpp; one dimension per
// translation unit so that the build runs them in parallel).
#include "cycle_driver.hpp"

namespace stickslip {
template CycleBranch continue_cycles_kernel<Eigen::Dynamic>(const CollocationKernel<Eigen::Dynamic>&, const HopfStart&,
                                                const CycleOptions&);
template CycleBranch continue_cycles_kernel<Eigen::Dynamic>(const CollocationKernel<Eigen::Dynamic>&, const PeriodicOrbit&,
                                                double, const CycleOptions&);
template CycleSolve solve_cycle_at_kernel<Eigen::Dynamic>(const CollocationKernel<Eigen::Dynamic>&, const PeriodicOrbit&,
                                              double, const CycleOptions&);
template CycleSectionSolve solve_cycle_section_kernel<Eigen::Dynamic>(const CollocationKernel<Eigen::Dynamic>&,
                                                            const PeriodicOrbit&, const PeriodicOrbit&,
                                                            double, const CycleOptions&, int,
                                                            const PeriodicOrbit*);
}  // namespace stickslip
