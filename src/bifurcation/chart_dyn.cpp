// The chart's checks and boundaries on the erased field (model/field.hpp) for run-time-size states
// (declared extern in chart_impl.hpp; one state size per translation unit so that the build
// runs them in parallel).
#include "stickslip/bifurcation/chart_impl.hpp"

namespace stickslip::generic {
template StabilityChart chart_from_map<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&, const Parameters&,
                                                  const ParamRange&, const ParamRange&,
                                                  const ChartOptions&, std::vector<std::int8_t>);
}  // namespace stickslip::generic
