// The linear analysis and the eigenvalue track on the erased field (model/field.hpp) for
// n = 2 (declared extern in analysis.hpp and eigen_track.hpp; one state size per
// translation unit so that the build runs them in parallel).
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"

namespace stickslip::generic {
template LinearAnalysis analyze<Field<2>>(const Field<2>&, const double*);
template EigenTrack track_eigenvalues<Field<2>>(const Field<2>&, const Parameters&,
                                                 const ParamRange&);
}  // namespace stickslip::generic
