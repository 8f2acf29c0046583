// Floquet multipliers of a periodic orbit and the test functions of the special points of a
// cycle branch (periodic.hpp).
//
// classify_multipliers: the multipliers from the monodromy matrix M (the product of the
// collocation's interval maps), the trivial one identified, and stability (every nontrivial
// |m| < 1). For dim <= 3 the nontrivial multipliers are computed by deflating the trivial
// multiplier 1 exactly: dim 2: m = det M; dim 3: m^2 - (tr M - 1) m + det M = 0, with det M from
// log_det / det_sign (the product of the factors' determinants, Liouville's formula for the
// discrete map). That keeps them accurate when M has entries of size 1e12 (canard cycles), where
// the eigenvalues of the formed product lose the small multipliers to rounding; the eigenvalues of
// M are still computed, and |their member nearest 1 - 1| is trivial_error. For dim > 3: the
// eigenvalues of M. Sorted by decreasing modulus.
//
// Test functions (Kuznetsov, Elements of Applied Bifurcation Theory, Sec. 10.3; AUTO-07p's
// manual), indexed by CycleEvent, each changing sign at its special point: fold, d mu / ds (the
// tangent's parameter component); period doubling, prod (m_i + 1); torus (Neimark-Sacker),
// prod_(i<k) (m_i m_k - 1) over the nontrivial multipliers (also zero at a neutral saddle pair,
// hence has_complex_nontrivial_pair_on_circle); grazing, min v_r of the orbit.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>

namespace stickslip {

struct CyclePoint;  // periodic.hpp

/// Fill point.multipliers, point.trivial, point.trivial_error and point.stable from M.
void classify_multipliers(const Eigen::MatrixXd& monodromy, CyclePoint& point,
                          double log_det = std::numeric_limits<double>::quiet_NaN(),
                          double det_sign = 1.0);

/// The same for a forced response (CycleOptions::time_state): M is the monodromy of the states
/// other than the time (the full one's block without the time's row and column, which are e_t),
/// so every eigenvalue counts: trivial = -1, trivial_error = 0. For dim 2 the pair from trace and
/// det M (det from log_det / det_sign), the smaller root from the product: accurate when one is
/// tiny (strong damping, exp(-c T)).
void classify_forced_multipliers(const Eigen::MatrixXd& monodromy, CyclePoint& point,
                                 double log_det = std::numeric_limits<double>::quiet_NaN(),
                                 double det_sign = 1.0);

/// The saltation matrix of a transversal crossing of a switching surface g(w) = 0 (Leine &
/// Nijmeijer, Dynamics and Bifurcations of Non-Smooth Mechanical Systems, Springer 2004, Sec. 3.5;
/// Mueller, J. Sound Vib. 182 (1995)): a perturbation d- of the state just before the crossing is
/// d+ = S d- just after it, with
///     S = I + (f+ - f-) grad_g^T / (grad_g . f-),
/// f- and f+ the field's one-sided limits at the crossing point. S = I where the field is
/// continuous across the surface (LuGre's kink at v_r = 0: only its Jacobian jumps);
/// det S = (grad_g . f+) / (grad_g . f-). The monodromy matrix of a piecewise-smooth orbit is the
/// product of the smooth pieces' transfer matrices with one S per crossing. The inputs may be in
/// scaled variables (f / s, grad_g * s componentwise): S then comes out scaled, D^-1 S D.
Eigen::MatrixXd saltation_matrix(const Eigen::VectorXd& f_minus, const Eigen::VectorXd& f_plus,
                                 const Eigen::VectorXd& grad_g);

/// The four test functions at a branch point (fold, period doubling, torus, grazing; NaN where
/// not defined: no multipliers, an inaccurate trivial multiplier, or one above 1e6).
std::array<double, 4> cycle_test_functions(const CyclePoint& point, double trivial_tol);

/// A nontrivial complex pair within 1e-2 of the unit circle (a torus point, not a neutral saddle).
bool has_complex_nontrivial_pair_on_circle(const CyclePoint& point);

}  // namespace stickslip
