// first_lyapunov_from, and l1 on the erased field (model/field.hpp), for run-time-size states
// (declared extern in lyapunov.hpp; one state size per translation unit so that the build runs
// them in parallel).
#include "stickslip/bifurcation/lyapunov_impl.hpp"

namespace stickslip {
template FirstLyapunov<Eigen::Dynamic> first_lyapunov_from<Eigen::Dynamic>(const Eigen::MatrixXd&, const LyapunovForms<Eigen::Dynamic>&,
                                                  const LyapunovOptions&);
template FirstLyapunov<Eigen::Dynamic> generic::first_lyapunov<Field<Eigen::Dynamic>>(const Field<Eigen::Dynamic>&, const double*,
                                                             const StateVec<double, Eigen::Dynamic>&,
                                                             const LyapunovOptions&);
}  // namespace stickslip
