// Hopf curves on the erased field (model/field.hpp) for run-time-size states (declared extern in
// hopf_curve.hpp; one state size per translation unit so that the build runs them in parallel).
#include "stickslip/bifurcation/hopf_curve.hpp"

namespace stickslip::generic {
template HopfCurve hopf_curve<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&, const Parameters&, const ParamRange&,
                                         const ParamRange&, const std::array<double, 2>&,
                                         const HopfCurveOptions&);
template HopfCurve annotate_hopf_curve<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&, const Parameters&,
                                                  const ParamRange&, const ParamRange&,
                                                  const std::vector<std::array<double, 2>>&,
                                                  const HopfCurveOptions&);
}  // namespace stickslip::generic
