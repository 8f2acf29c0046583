#include "stickslip/integrate/lcp.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <siconos/numerics/LCP_Solvers.h>
#include <siconos/numerics/LinearComplementarityProblem.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/lcp_cst.h>

namespace stickslip {

LcpSolution solve_lcp(const Eigen::MatrixXd& m, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  LcpSolution out;
  out.z = Eigen::VectorXd::Zero(n);
  out.w = Eigen::VectorXd::Zero(n);
  if (n == 0) {
    out.solved = true;
    return out;
  }
  // Siconos keeps a dense matrix column-major in matrix0, as Eigen does.
  NumericsMatrix* nm = NM_create(NM_DENSE, n, n);
  std::copy(m.data(), m.data() + std::size_t(n) * std::size_t(n), nm->matrix0);
  std::vector<double> qv(q.data(), q.data() + n);
  LinearComplementarityProblem problem{n, nm, qv.data()};
  SolverOptions* options = solver_options_create(SICONOS_LCP_LEMKE);
  out.info = lcp_driver_DenseMatrix(&problem, out.z.data(), out.w.data(), options);
  solver_options_delete(options);
  NM_free(nm);
  if (out.info != 0) return out;
  // The answer is checked here, not trusted: w = M z + q, z >= 0, w >= 0, z_i w_i = 0, to 1e-10
  // of the size of the data.
  const double size = std::max({1e-300, m.cwiseAbs().maxCoeff() * out.z.cwiseAbs().maxCoeff(),
                                q.cwiseAbs().maxCoeff()});
  const Eigen::VectorXd w = m * out.z + q;
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    ok = ok && out.z[i] >= -1e-10 * size && w[i] >= -1e-10 * size &&
         std::min(std::abs(out.z[i]), std::abs(w[i])) <= 1e-10 * size;
  }
  out.w = w;
  out.solved = ok;
  return out;
}

BoxFriction solve_box_friction(const Eigen::MatrixXd& a, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& bound) {
  const Eigen::Index n = q.size();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = a;
  m.topRightCorner(n, n).setIdentity();
  m.bottomLeftCorner(n, n) = -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd qq(2 * n);
  qq.head(n) = q - a * bound;
  qq.tail(n) = 2 * bound;
  const LcpSolution s = solve_lcp(m, qq);
  BoxFriction out;
  out.solved = s.solved;
  if (!s.solved) return out;
  // z = (lambda+, a-), w = (a+, lambda-): F = b - lambda+, a = a+ - a-.
  out.force = bound - s.z.head(n);
  out.accel = s.w.head(n) - s.z.tail(n);
  return out;
}

}  // namespace stickslip
