// first_lyapunov_from, and l1 on the erased field (model/field.hpp), for n = 3 (declared
// extern in lyapunov.hpp; one state size per translation unit so that the build runs them in
// parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<3> first_lyapunov_from<3>(const Eigen::Matrix<double, 3, 3>&, const LyapunovForms<3>&,
                                                  const LyapunovOptions&);
template FirstLyapunov<3> generic::first_lyapunov<Field<3>>(const Field<3>&, const double*,
                                                             const StateVec<double, 3>&,
                                                             const LyapunovOptions&);
}  // namespace stickslip
