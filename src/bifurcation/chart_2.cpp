// The chart's checks and boundaries on the erased field (model/field.hpp) for n = 2
// (declared extern in chart_impl.hpp; one state size per translation unit so that the build
// runs them in parallel).
#include "stickslip/bifurcation/chart_impl.hpp"

namespace stickslip::generic {
template StabilityChart chart_from_map<Field<2>>(const Field<2>&, const Parameters&,
                                                  const ParamRange&, const ParamRange&,
                                                  const ChartOptions&, std::vector<std::int8_t>);
}  // namespace stickslip::generic
