// The collocation problem of one cycle branch (periodic.hpp's file comment has the method): the
// class and its small accessors here, its members by job in the headers included at the end:
// collocation_mesh.hpp (the mesh, its anchors and the alignment on the crossings),
// collocation_system.hpp (the collocation residual, its condensed Jacobian and Newton on the
// bordered system, cyclic_solver.hpp), collocation_segments.hpp (the hybrid segments' event rows
// and anchor columns), collocation_monodromy.hpp (the monodromy matrix and the saltation at the
// crossings) and collocation_measures.hpp (the extrema, the multipliers and the error estimates).
// Templated on the state dimension only, with the vector field behind a CollocationKernel;
// compiled in src/bifurcation/periodic_{2,3,dyn}.cpp through cycle_driver.hpp. A private header
// of the library.
//
// Segments: a piecewise-smooth orbit as a multi-segment boundary
// value problem (COCO's hybrid-periodic-orbit toolbox, Dankowicz & Schilder, "Recipes for
// Continuation", SIAM 2013, ch. 4; TC-HAT, Thota & Dankowicz, SIAM J. Appl. Dyn. Syst. 7 (2008) 1283-1322). Past grazing
// the orbit crosses switching surfaces g_c(w, mu) = 0 (v_r = 0 of each contact); there the field's
// Jacobian jumps and a polynomial across the crossing loses the order 2m. The mesh points on the
// S crossings (the anchors, mesh point indices q_1 < ... < q_S) split [0, 1] into S + 1 pieces
// (the first and last are one smooth segment of the orbit, joined through t = 0 = 1); the
// positions a_k = t_(q_k) are unknowns, appended to X after T and mu, and every mesh point
// moves with the anchors of its piece, t_i = a_L + (a_R - a_L) xi_i (xi_i: its fixed fraction of
// the piece), so that each segment has its own mesh and its own duration T (a_R - a_L). The
// equations gain one event condition per anchor,
//     g_(c_k)(u(a_k), mu) = 0                                                  (event)
// (continuity at the segment ends is the shared node value; the periodicity and the integral
// phase condition stay as they are). Newton on the extended system: the bordered collocation
// system J0 in (X, T, mu) as before, bordered again by the anchors' columns U (d residual / d a_k
// = -T f dh_j/da_k on the intervals of the two pieces beside anchor k) and the event rows V,
// solved by block elimination: Z = J0^-1 U (S more solves with J0's factorisation), then the
// S x S Schur complement V Z. V Z is singular exactly at grazing (two crossings merge: the
// orbit's tangency with the surface).
#pragma once

#include <algorithm>
#include <chrono>
#include <initializer_list>

#include "stickslip/bifurcation/cyclic_solver.hpp"
#include "stickslip/bifurcation/floquet.hpp"
#include "stickslip/bifurcation/periodic.hpp"

namespace stickslip {

namespace detail {

/// The collocation problem of one branch: mesh, scaling, Newton on the bordered system.
/// N is the state dimension (Eigen::Dynamic: set at run time, nn() = scale.size()).
template <int N>
class CollocationProblem {
 public:
  using Vec = Eigen::VectorXd;
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  // outer unknowns of an interval: v_j, v_(j+1), T, mu
  static constexpr int kOuter = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N + 2;

  CollocationProblem(const CollocationKernel<N>& field, const CycleOptions& opt, const VecN& scale,
                     double period_scale, int ntst)
      : field_(field), opt_(opt), tab_(collocation_tables(opt.ncol)), m_(opt.ncol),
        n_(static_cast<int>(scale.size())), scale_(scale), ts_(period_scale),
        ms_(opt.param_scale) {
    set_mesh(uniform_mesh(ntst));
  }
  /// The state dimension: N, or the run-time n_ (a constant the compiler folds when N is fixed).
  int nn() const {
    if constexpr (N != Eigen::Dynamic)
      return N;
    else
      return n_;
  }
  int dim() const { return nn(); }

  int ntst() const { return int(mesh_.size()) - 1; }
  int nodes() const { return ntst() * m_ + 1; }
  /// Anchors (mesh points on crossings whose positions are unknowns); 0: one smooth segment.
  int ns() const { return int(anchors_.size()); }
  /// Unknowns (and equations) of the bordered collocation system J0: nodes, T, mu.
  int nb() const { return nodes() * nn() + 2; }
  /// All unknowns: nb() and the anchor positions.
  int nv() const { return nb() + ns(); }
  int it() const { return nodes() * nn(); }
  int imu() const { return nodes() * nn() + 1; }
  const std::vector<double>& mesh() const { return mesh_; }
  int factorizations() const { return factorizations_; }

  /// A new mesh; `anchors` (mesh point indices, increasing, interior) its points on crossings
  /// of the switching surfaces `events` (one component of CycleOptions::switching each), whose
  /// positions become unknowns (the file comment's segments).
  void set_mesh(std::vector<double> mesh, std::vector<int> anchors = {}, std::vector<int> events = {});
  const std::vector<int>& anchors() const { return anchors_; }
  const std::vector<int>& events() const { return events_; }

  /// The mesh of x: the mesh points follow x's anchor positions (the file comment). False if
  /// they are out of order (a Newton update that folded a piece), the mesh then unchanged.
  bool sync(const Vec& x) const;
  /// The anchors dropped, the mesh of the first vector in `carried` (a state) kept as it is
  /// (fixed); it and the others (states or tangents) lose their anchor entries. For a Newton
  /// failure at a grazing, where two anchors merge.
  void drop_anchors(std::initializer_list<Vec*> carried);

  /// Scaled node values as a dim x nodes matrix view of X.
  Eigen::Map<const Eigen::MatrixXd> nodes_of(const Vec& x) const {
    return Eigen::Map<const Eigen::MatrixXd>(x.data(), nn(), nodes());
  }

  PeriodicOrbit orbit(const Vec& x) const;

  Vec pack(const Eigen::MatrixXd& unscaled_nodes, double period, double param) const;

  /// Re-express the state X on a new mesh by interpolation; `new_anchors`: the new mesh's
  /// anchors (their positions are the new X's last entries).
  Vec remesh(const Vec& x, const std::vector<double>& new_mesh, const std::vector<int>& new_anchors = {}) const;
  /// A tangent on a new mesh with `segments` anchors: nodes interpolated, the anchors' rates kept
  /// when their number does not change (else 0: the next Newton finds them).
  Vec remesh_tangent(const Vec& t, const std::vector<double>& new_mesh, int segments) const;

  /// The mesh adapted to x's orbit (the crossings kept as mesh points, and as anchors), with x
  /// and the tangents in `tangents` moved onto it.
  void adapt(Vec& x, std::initializer_list<Vec*> tangents);

  /// The field has switching surfaces (CycleOptions::switching): its crossings are segment ends
  /// (the file comment).
  bool follows_kinks() const { return bool(opt_.switching); }

  /// Times of the orbit's crossings of the switching surfaces (collocation.hpp) and, in
  /// `which`, the component of each; none without CycleOptions::switching.
  std::vector<double> crossings(const Vec& x, std::vector<int>* which = nullptr) const;
  /// The crossings of x: its anchors' positions when it has anchors (they are the crossings, to
  /// the Newton tolerance), else those found along its orbit.
  std::vector<double> kinks(const Vec& x, std::vector<int>* which = nullptr) const;
  /// Whether the crossings (times k, components `which`) are x's anchors: same number, same
  /// surfaces in the same order, each within kink_tol of its anchor.
  bool anchored_on(const Vec& x, const std::vector<double>& k, const std::vector<int>& which) const;

  /// x's mesh anchored on the crossings of its orbit (times k, components `which`, as from
  /// crossings()): when they are not x's anchors already, the mesh is moved so that a mesh point
  /// lies on each crossing (snap_mesh), those points become the anchors, and x is re-solved at
  /// its parameter with the event conditions (the file comment); a re-solve whose crossings are
  /// still off their anchors by more than kink_tol (a segment sequence that changed during the
  /// solve) is followed by another, at most kink_passes in all. No crossings: the anchors are
  /// dropped, x's mesh kept. The states in `states` and tangents in `tangents` (previous point,
  /// tangents) are re-expressed on each new mesh. A failed re-solve keeps the last solution and
  /// its mesh. Returns the Newton iterations spent; `crossings` and `offset` (the largest distance
  /// of a crossing from its anchor at the end) describe the result.
  int align(Vec& x, std::vector<double> k, std::vector<int> which, std::initializer_list<Vec*> states,
            std::initializer_list<Vec*> tangents, int& crossings, double& offset);

  /// align on the crossings of x's own orbit (crossings()), with no other vectors carried.
  int align(Vec& x, int& crossings, double& offset);

  /// The tangent t of the branch at x, oriented along `dir`: the bordered system with the
  /// arclength row <y, dir>_w = <x, dir>_w, solved by Newton from a copy of x (which it leaves
  /// alone). False if that Newton fails.
  bool tangent_at(const Vec& x, const Vec& dir, Vec& t, int& its);

  /// x re-solved at the parameter mu (mu fixed in place of the arclength row; x its own phase
  /// reference).
  bool resolve_at(Vec& x, double mu, int& its);

  /// The error estimates of point p at x (CyclePoint::period_error, ...): x re-solved at its
  /// parameter on the halved mesh, with the crossings kept as mesh points. The mesh is restored.
  void estimate(const Vec& x, CyclePoint& p);
  int estimate_iterations() const { return estimate_iterations_; }

  /// Phase row: integral <v, v_ref'> as a linear form on X (exact: Gauss quadrature of a degree
  /// 2m - 1 polynomial). A forced field: the gradient of T - k T_f(mu) at ref's mu (the row that
  /// replaces it; linearize takes it at the iterate).
  Vec phase_row(const Vec& ref) const;
  /// A forced field (CycleOptions::time_state): its time component, the period's residual
  /// T - k T_f(mu) and its gradient row.
  bool forced() const { return opt_.time_state >= 0; }
  double period_residual(const Vec& x) const;
  Vec forced_row(const Vec& x) const;

  /// The weighted form a with a.y = <y, t>_w for the arclength constraint.
  Vec weighted(const Vec& t) const;
  double norm(const Vec& t) const { return std::sqrt(weighted(t).dot(t)); }

  /// f, df/dv (scaled) and df/dmu at v, mu (the kernel's automatic differentiation).
  void eval(const VecN& v, double mu, VecN& f, MatN& jv, VecN& jmu) const {
    field_.eval(v, mu, scale_, f, jv, jmu);
  }

  /// Residual at x and the factorised Jacobian (phase row, linear constraint (a, b): a.x = b),
  /// by condensation of parameters (AUTO's strategy): on each interval the (m-1) interior nodes are
  /// eliminated by a Householder QR of their collocation columns, leaving dim equations that couple
  /// the interval's two mesh points, T and mu; the phase and constraint rows are reduced the same
  /// way. The reduced bordered system ((N+1) dim + 2 unknowns: cyclic block-bidiagonal plus two
  /// dense rows and columns) is factorised by CyclicBorderedSolver. Returns false on non-finite
  /// values or a singular system.
  bool linearize(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res,
                 Eigen::MatrixXd* /*unused*/ = nullptr);

  /// The anchors' columns U and the event rows V of the extended system (the file comment), the
  /// events' residuals into res, Z = J0^-1 U and the factorised Schur complement V Z.
  bool border_segments(const Vec& x, Vec& res);

  /// Switching function c at the scaled state v and its gradient in v (and in mu, if asked) by
  /// central differences. The switching functions come as doubles (CycleOptions::switching); they
  /// are linear in the state for every model here (v_b - y_i), where the differences are exact
  /// to rounding, and they only enter the Newton Jacobian (the residual is the function itself).
  double switching_gradient(const VecN& v, double mu, int c, VecN& grad, double* dmu) const;

  /// Switching function c at the scaled state v.
  double switching_value(const VecN& v, double mu, int c) const;

  int nt_rows() const { return ntst() * m_ * nn(); }
  int reduced_size() const { return (ntst() + 1) * nn() + 2; }

  /// Solve J dx = rhs with the factorisation of the last linearize (rows ordered as the residual:
  /// J0's, then the events). With anchors by block elimination (the file comment): J0 dx0 + U y =
  /// r0, V dx0 = s gives dx0 = J0^-1 r0 - Z y with (V Z) y = V J0^-1 r0 - s.
  Vec solve(const Vec& rhs);

  /// Solve J0 dx = rhs (the first nb() rows and unknowns).
  Vec solve_base(const Eigen::Ref<const Vec>& rhs);

  /// Monodromy matrix at x (no factorisation). log_det: log |det M| accumulated factor by factor
  /// (det M is exact for the discrete map even when M itself has entries of size 1e12).
  /// With anchors, the saltation matrix of each crossing (floquet.hpp) between the segments'
  /// transfer matrices; the field's one-sided limits there are its values on the two intervals'
  /// polynomials a relative 1e-8 of an interval away from the crossing, and a field continuous to
  /// that resolution (|f+ - f-| below 1e-5 of |f|: LuGre's kink, where the difference is its
  /// Jacobian times that step) has the identity.
  Eigen::MatrixXd monodromy(const Vec& x, double* log_det = nullptr, double* det_sign = nullptr) const;

  /// The scaled field f(s v, mu) / s at the scaled state v, without derivatives.
  void value_scaled(const VecN& v, double mu, VecN& r) const;

  /// The saltation matrix (scaled variables) of anchor k's crossing: see monodromy().
  MatN saltation_at(const Vec& x, int k) const;

  /// Residual only (the rows of linearize, without the Jacobian): for chord iterations.
  bool residual(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res) const;

  /// The last rows of the residual: periodicity v(0) - v(1), the phase and the linear constraint.
  void boundary_rows(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res) const;

  /// Newton on the bordered system from x; on success x is the solution and, if `tangent` is
  /// given, *tangent solves J t = e_last (so a.t = 1: the orientation of the previous tangent)
  /// with J factorised at most one update away from the solution. Chord iterations (see
  /// CycleOptions::chord_below) replace the factorisation by a residual evaluation once the
  /// iterate is close; a chord update that contracts slowly brings the full Jacobian back.
  bool newton(Vec& x, const Vec& phase, const Vec& a, double b, int& iterations, Vec* tangent);

  CyclePoint measure(const Vec& x, bool multipliers) const;

  /// The scaled state at time t in [0, 1] by one Gauss-Legendre step of m stages (order 2m, the
  /// collocation's own scheme; Hairer, Norsett & Wanner, Solving ODEs I, II.7) from the mesh point
  /// t_j before t to t, started from the node value there. At the mesh points the collocation is
  /// superconvergent (error O(h^2m)), between them its polynomial has O(h^(m+1)) only (de Boor &
  /// Swartz, SIAM J. Numer. Anal. 10 (1973) 582-606); a step from t_j of length at most h keeps
  /// the mesh points' order. The interval [t_j, t] is inside one smooth piece when the crossings
  /// are mesh points. Stages by chord iterations on the m n stage equations (the field's Jacobian
  /// from its automatic differentiation, once); false if they do not converge (`out` unchanged).
  bool gauss_step_to(const Vec& x, double t, VecN& out) const;

  double period_scale() const { return ts_; }
  double param_scale() const { return ms_; }

 private:
  int piece_start(int p) const { return p == 0 ? 0 : anchors_[std::size_t(p - 1)]; }
  int piece_end(int p) const { return p == ns() ? ntst() : anchors_[std::size_t(p)]; }

  /// v's nodes interpolated onto new_mesh, then T, mu and `segments` zeros.
  Vec interpolated(const Vec& v, const std::vector<double>& new_mesh, int segments) const;

  /// The indices of the mesh points on the crossings k (each within 1e-12; they are mesh points
  /// of an adapted or halved mesh); empty if one is missing.
  static std::vector<int> points_on(const std::vector<double>& mesh, const std::vector<double>& k);

  /// The largest distance of a crossing in k from its nearest mesh point.
  double off_mesh(const std::vector<double>& k) const;

  const CollocationKernel<N>& field_;
  const CycleOptions& opt_;
  CollocationTables tab_;
  int m_;
  int n_;
  VecN scale_;
  double ts_, ms_;
  // The mesh follows the anchor positions of the state it is used with (sync), hence mutable.
  mutable std::vector<double> mesh_;
  std::vector<int> anchors_;  // mesh points on the orbit's crossings, their positions unknowns
  std::vector<int> events_;   // the switching component of each anchor
  std::vector<double> xi_;    // each mesh point's fraction of its piece
  mutable Eigen::VectorXd weights_;
  mutable Eigen::VectorXd gbuf_;          // switching values
  Eigen::MatrixXd fstore_;                // f at the collocation points (for U)
  Eigen::MatrixXd zcols_, vrows_;         // Z = J0^-1 U and V of the last linearize
  Eigen::FullPivLU<Eigen::MatrixXd> schur_lu_;
  using Solver = CyclicBorderedSolver<N, 2>;
  std::vector<typename Solver::Block> blocks_;  // condensed rows per interval
  Solver solver_;
  std::vector<IntervalQR> qr_;                         // per interval, interior columns
  std::vector<Eigen::MatrixXd> ecoef_;                         // per interval, E of the condensation
  Eigen::MatrixXd scratch_;                            // work space of the condensation
  std::vector<Eigen::VectorXd> top_;                       // work space of solve()
  Eigen::VectorXd tail_, vscratch_;
  Vec phase_, arc_;                                        // rows of the last linearize
  int factorizations_ = 0;
  int estimate_iterations_ = 0;
};

}  // namespace detail

}  // namespace stickslip

// The members, by job (the file comment).
#include "collocation_mesh.hpp"
#include "collocation_system.hpp"
#include "collocation_segments.hpp"
#include "collocation_monodromy.hpp"
#include "collocation_measures.hpp"
