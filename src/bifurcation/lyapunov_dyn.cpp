// first_lyapunov_from for n = Eigen::Dynamic (declared extern in lyapunov.hpp; one dimension per translation
// unit so that the build runs them in parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<Eigen::Dynamic> first_lyapunov_from<Eigen::Dynamic>(const Eigen::MatrixXd&, const LyapunovForms<Eigen::Dynamic>&,
                                                  const LyapunovOptions&);
}  // namespace stickslip
