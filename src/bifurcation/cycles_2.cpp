// The cycle branches (from a Hopf point, from an orbit) on the erased field (model/field.hpp)
// for n = 2 (declared extern in cycles.hpp; one state size per translation unit so that the
// build runs them in parallel).
#include "stickslip/bifurcation/cycles.hpp"

namespace stickslip::generic {
template CycleRun cycles<Field<2>>(const Field<2>&, const Parameters&, std::size_t, double,
                                    CycleOptions);
template CycleBranch cycles_from_orbit<Field<2>>(const Field<2>&, const Parameters&, std::size_t,
                                                const PeriodicOrbit&, CycleOptions, double);
}  // namespace stickslip::generic
