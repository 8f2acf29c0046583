// first_lyapunov_from for n = 2 (declared extern in lyapunov.hpp; one dimension per translation
// unit so that the build runs them in parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<2> first_lyapunov_from<2>(const Eigen::Matrix<double, 2, 2>&, const LyapunovForms<2>&,
                                                  const LyapunovOptions&);
}  // namespace stickslip
