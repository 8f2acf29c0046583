// Tables and mesh tools of orthogonal collocation for periodic orbits (the AUTO-07p discretisation;
// Doedel, Keller & Kernevez, Int. J. Bifurcation and Chaos 1 (1991) 493-520 and 745-772; Doedel,
// "Lecture notes on numerical analysis of nonlinear equations", 2007, sections on collocation).
//
// A periodic orbit with time rescaled to t in [0, 1] is represented on a mesh
// 0 = t_0 < t_1 < ... < t_N = 1 by one polynomial of degree m per interval [t_(j-1), t_j]; each
// polynomial is given by its values at the m + 1 equally spaced nodes t_(j-1) + i h_j / m, i = 0..m,
// neighbouring intervals sharing their end node. Node g = j m + i (j = 0..N-1, i = 0..m) is stored
// as column g of a dim x (N m + 1) matrix. The collocation points are the m Gauss-Legendre points
// of each interval (superconvergence O(h^(2m)) at mesh points; de Boor & Swartz, SIAM J. Numer.
// Anal. 10 (1973) 582-606).
//
// Mesh adaptation (AUTO's strategy, Russell & Christiansen, SIAM J. Numer. Anal. 15 (1978) 59-80):
// the m-th derivative of the polynomial is constant on each interval; its jumps between
// neighbouring intervals estimate the (m+1)-th derivative, whose (1/(m+1))-th power is the density
// of the local error of degree-m interpolation. The new mesh equidistributes that density.
//
// Kinks (a non-smooth field, e.g. |v_r| in LuGre's Eq. 1): where the orbit crosses a switching
// surface the solution is only C^1 (u'' jumps), and a polynomial across the crossing loses the
// order 2m (to about 2: docs/periodic.md). With a mesh point on each crossing every interval is
// smooth again and the order is restored. The crossings are the sign changes of the switching
// functions along the piecewise polynomial (switching_crossings); adapted_mesh with crossings makes
// them mesh points and equidistributes the density on each smooth piece separately, without the
// density's jump across a crossing (it measures the kink, not the interpolation error, and would
// pull every point onto it); snap_mesh moves the nearest mesh point onto each crossing (for the
// small moves of the crossings from one Newton solve to the next).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <functional>
#include <vector>

namespace stickslip {

/// Collocation tables of degree m on the reference interval [0, 1].
struct CollocationTables {
  int m = 4;                      ///< the degree m
  Eigen::VectorXd gauss;          ///< m Gauss-Legendre points in (0, 1)
  Eigen::VectorXd gauss_weights;  ///< their quadrature weights (sum 1)
  Eigen::MatrixXd lval;           ///< m x (m+1): l_i(c_k), Lagrange basis on the nodes i/m
  Eigen::MatrixXd lder;           ///< m x (m+1): l_i'(c_k) (derivative in the reference coordinate)
  Eigen::VectorXd node_weights;   ///< m+1: integral of l_i over [0, 1] (closed Newton-Cotes)
  /// m x m: the Gauss-Legendre Runge-Kutta matrix, A_ik = integral over [0, c_i] of L_k, the
  /// Lagrange basis on the Gauss points (its weights are gauss_weights; order 2m).
  Eigen::MatrixXd gauss_butcher;
};

/// Tables for 2 <= m <= 7 (Newton-Cotes weights stay positive up to 7). @throws InputError.
CollocationTables collocation_tables(int m);

/// Lagrange basis values l_i(tau), i = 0..m, on the nodes i/m.
Eigen::VectorXd lagrange_values(int m, double tau);
/// Their derivatives with respect to tau.
Eigen::VectorXd lagrange_derivatives(int m, double tau);

/// Value at t in [0, 1] of the piecewise polynomial (nodes: dim x (N m + 1)).
Eigen::VectorXd evaluate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                   int m, double t);

/// Node values on new_mesh of the piecewise polynomial given on mesh.
Eigen::MatrixXd interpolate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                      int m, const std::vector<double>& new_mesh);

/// A mesh of new_ntst intervals that equidistributes the error density (see the file comment).
/// `floor` (0..1) is added to the density as a fraction of its mean so that smooth stretches keep
/// some points and the mesh ratio stays bounded.
std::vector<double> adapted_mesh(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                 int m, int new_ntst, double floor = 0.05);
/// The same with the crossings `kinks` (sorted, in (0, 1)) as mesh points: each smooth piece
/// between two crossings gets at least one interval and a share of the new_ntst intervals in
/// proportion to its integral of the density, equidistributed inside it; the density's jumps at
/// the crossings are left out (replaced by the nearest ones beside them). Without kinks, or when
/// there are more than new_ntst / 4 of them, the plain adapted_mesh.
std::vector<double> adapted_mesh(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                 int m, int new_ntst, double floor,
                                 const std::vector<double>& kinks);

/// The switching functions at a state: g(w, out), out resized by the callee.
using SwitchingValues = std::function<void(const Eigen::VectorXd& w, Eigen::VectorXd& out)>;

/// Times t in (0, 1), sorted, where a component of g(u(t)) changes sign along the piecewise
/// polynomial: sign changes between 4m samples per interval, each bisected to rounding on the
/// interval's polynomial. A tangency without a sign change is no crossing. `which` (if given):
/// the component of g that changes sign at each crossing.
std::vector<double> switching_crossings(const std::vector<double>& mesh,
                                        const Eigen::MatrixXd& nodes, int m,
                                        const SwitchingValues& g, std::vector<int>* which = nullptr);

/// `mesh` moved so that a mesh point lies on each crossing in `kinks` (sorted, in (0, 1)): the
/// mesh points in `anchors` (one per crossing, when there are as many), else the nearest free
/// interior points, go onto the crossings, and every other point moves with the monotone
/// piecewise-linear map of [0, 1] that this defines (0 and 1 stay), so that each smooth piece keeps
/// its intervals. `moved`: the largest move of an anchor (0: aligned); `anchors` (in and out): the
/// indices of the mesh points on the crossings.
std::vector<double> snap_mesh(const std::vector<double>& mesh, const std::vector<double>& kinks,
                              double* moved, std::vector<int>* anchors);

/// Every other mesh point (and the last), with the crossings snapped on again: the coarse mesh of
/// the error estimate, same family as `mesh` (ntst >= 4).
std::vector<double> halved_mesh(const std::vector<double>& mesh, const std::vector<double>& kinks);

/// Uniform mesh of ntst intervals.
std::vector<double> uniform_mesh(int ntst);

/// Per-node weights of the integral over [0, 1] (Newton-Cotes on each interval, summed at shared
/// nodes): integral of phi ~= sum_g w_g phi(t_g).
Eigen::VectorXd node_integration_weights(const std::vector<double>& mesh,
                                         const CollocationTables& tab);

/// Maximum and minimum of each component of the piecewise polynomial over [0, 1], from a dense
/// sampling (4m points per interval) refined by a golden-section search around the best sample.
/// Returns a dim x 2 matrix (column 0: max, column 1: min); `where`, if given, gets their times
/// in [0, 1) (same layout).
Eigen::MatrixXd piecewise_extrema(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                  int m, Eigen::MatrixXd* where = nullptr);

/// The Householder QR of one interval's interior columns, packed as Eigen's HouseholderQR (and
/// LAPACK's dgeqrf) leave it: R on and above the diagonal, the reflectors' essential parts below,
/// their coefficients in `h`. Kept per interval for the right-hand sides (condense_rhs).
struct IntervalQR {
  Eigen::MatrixXd qr;  ///< R and the reflectors' essential parts, packed
  Eigen::VectorXd h;   ///< the reflectors' coefficients
};

/// Condensation of one interval (AUTO's condensation of parameters): the interior columns `ci`
/// (rows x ni) are factorised by a Householder QR (into `qr`); with Q^T co = [T; B],
/// `elim` = R^-1 T (the interior unknowns are dI = R^-1 (Q^T r)_top - elim dO) and `reduced` = B,
/// the rows left on the outer unknowns. Non-template so that Eigen's Householder code is compiled
/// once, in the library. The shapes of 2 and 3 states at m = 4 (8 x 6 and 12 x 9 interior
/// columns) run on fixed-size matrices: the same Householder algorithm, to the bit, at about half
/// the time of the run-time-sized one in isolation (tests/test_condensation.cpp compares them).
/// `scratch` is work space (kept by the caller so that nothing is allocated per interval).
void condense_interval(const Eigen::MatrixXd& ci, const Eigen::MatrixXd& co, IntervalQR& qr,
                       Eigen::MatrixXd& elim, Eigen::MatrixXd& reduced, Eigen::MatrixXd& scratch);
/// The same transformation applied to a right-hand side r of the interval: top = R^-1 (Q^T r)_top,
/// tail = (Q^T r)_bottom.
void condense_rhs(const IntervalQR& qr, const Eigen::Ref<const Eigen::VectorXd>& r,
                  Eigen::VectorXd& top, Eigen::VectorXd& tail, Eigen::VectorXd& scratch);
/// -A_I^-1 A_O restricted to its last `dim` rows: the interval's transfer matrix of the
/// linearised collocation equations [A_O A_I] (A_O: the first dim columns), by partial-pivot LU.
Eigen::MatrixXd interval_transfer(const Eigen::MatrixXd& block, int dim);

}  // namespace stickslip
