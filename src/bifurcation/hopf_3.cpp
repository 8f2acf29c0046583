// The Hopf scan on the erased field (model/field.hpp) for n = 3 (declared extern in hopf.hpp; one
// state size per translation unit so that the build runs them in parallel).
#include "stickslip/bifurcation/hopf.hpp"

namespace stickslip::generic {
template double hopf_function<Field<3>>(const Field<3>&, const double*, std::size_t, double);
template HopfPoint evaluate_hopf_candidate<Field<3>>(const Field<3>&, const double*, std::size_t,
                                                      double);
template HopfScan hopf_points<Field<3>>(const Field<3>&, const Parameters&, const ParamRange&,
                                         const HopfOptions&);
}  // namespace stickslip::generic
