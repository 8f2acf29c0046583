// Linear complementarity problems, solved by Siconos numerics (lexicographic Lemke), and the one
// the contact modes need: friction at rest with a box bound (integrate/contact_modes.hpp).
//
//   LCP(M, q):  find z >= 0 with w = M z + q >= 0 and z^T w = 0
//   (Cottle, Pang, Stone, "The Linear Complementarity Problem", Academic Press 1992; Lemke's
//   method with lexicographic degeneracy resolution, their sec. 4.4)
//
// Friction at rest (Pfeiffer & Glocker, "Multibody Dynamics with Unilateral Contacts", Wiley
// 1996, ch. 6): contacts i with relative accelerations a = q - A F (A = -W, W_ij = grad v_r,i .
// b_j) and forces F_i in [-b_i, b_i]: a_i > 0 => F_i = b_i, a_i < 0 => F_i = -b_i, |F_i| < b_i =>
// a_i = 0. With F = b - lambda+, a = a+ - a-, lambda- = 2 b - lambda+ this is LCP(M, q') in z =
// (lambda+, a-), w = (a+, lambda-):
//
//   M = [[A, I], [-I, 0]],   q' = (q - A b, 2 b)
//
// M + M^T = diag(2 sym(A), 0) is positive semi-definite when A's symmetric part is (the
// mechanical case: A = G M^-1 G^T), so Lemke's method solves it, and then a and F are unique.
// The library's solver is used, never a hand-written pivoting one (docs/decisions.md).
#pragma once

#include <Eigen/Core>
#include <string>

namespace stickslip {

/// A solution of LCP(M, q) (file comment), as solve_lcp found it.
struct LcpSolution {
  bool solved = false;  ///< Siconos reported success and the complementarity holds
  /// @var LcpSolution::z
  /// z >= 0.
  /// @var LcpSolution::w
  /// w = M z + q >= 0.
  Eigen::VectorXd z, w;
  int info = 0;          ///< Siconos' termination value (0: solved)
};

/// LCP(M, q) by Siconos' lexicographic Lemke (SICONOS_LCP_LEMKE); solved only when Siconos
/// reports success and the complementarity holds to 1e-10 of the data's size. Siconos numerics is
/// loaded at the first call (src/integrate/lcp.cpp says why); info -1: it could not be.
LcpSolution solve_lcp(const Eigen::MatrixXd& m, const Eigen::VectorXd& q);
/// Why Siconos numerics could not be loaded; "" once it is (or before it was needed).
std::string lcp_solver_error();

/// Friction at rest with a box bound (file comment): the forces and the accelerations.
struct BoxFriction {
  bool solved = false;  ///< solve_lcp solved the LCP
  Eigen::VectorXd force;  ///< F, |F_i| <= b_i
  Eigen::VectorXd accel;  ///< a = q - A F
};

/// Friction at rest with bounds b > 0 (file comment) through solve_lcp.
BoxFriction solve_box_friction(const Eigen::MatrixXd& a, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& bound);

}  // namespace stickslip
