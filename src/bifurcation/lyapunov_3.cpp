// first_lyapunov_from for n = 3 (declared extern in lyapunov.hpp; one dimension per translation
// unit so that the build runs them in parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<3> first_lyapunov_from<3>(const Eigen::Matrix<double, 3, 3>&, const LyapunovForms<3>&,
                                                  const LyapunovOptions&);
}  // namespace stickslip
