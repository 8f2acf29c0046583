// first_lyapunov_from, and l1 on the erased field (model/field.hpp), for n = 2 (declared
// extern in lyapunov.hpp; one state size per translation unit so that the build runs them in
// parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<2> first_lyapunov_from<2>(const Eigen::Matrix<double, 2, 2>&, const LyapunovForms<2>&,
                                                  const LyapunovOptions&);
template FirstLyapunov<2> generic::first_lyapunov<Field<2>>(const Field<2>&, const double*,
                                                             const StateVec<double, 2>&,
                                                             const LyapunovOptions&);
}  // namespace stickslip
