// The collocation problem of one cycle branch (periodic.hpp's file comment has the method): the
// mesh, the scaling, the collocation residual and its Jacobian, Newton on the bordered system
// (cyclic_solver.hpp), the monodromy matrix, the segments between the crossings of the switching
// surfaces, and the error estimates. Templated on the state dimension only, with the vector field
// behind a CollocationKernel; compiled in src/bifurcation/periodic_{2,3,dyn}.cpp through
// cycle_driver.hpp. A private header of the library.
//
// Segments (CycleOptions::segments; without it the mesh points on the crossings are put there by
// a fixed-point iteration, align_mesh): a piecewise-smooth orbit as a multi-segment boundary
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
  /// (Without CycleOptions::segments the anchors are only hints for the next alignment, whose
  /// fixed-point iteration moves the mesh itself: they are no unknowns then.)
  void set_mesh(std::vector<double> mesh, std::vector<int> anchors = {}, std::vector<int> events = {}) {
    mesh_ = std::move(mesh);
    hints_ = anchors;
    if (!segmented() || events.size() != anchors.size()) anchors.clear();
    anchors_ = std::move(anchors);
    events_ = std::move(events);
    events_.resize(anchors_.size());
    // Each mesh point's fraction of its piece (pieces between 0, the anchors and 1).
    xi_.assign(mesh_.size(), 0.0);
    for (int p = 0; p <= ns(); ++p) {
      const int lo = piece_start(p), hi = piece_end(p);
      for (int i = lo; i <= hi; ++i) xi_[std::size_t(i)] = (mesh_[i] - mesh_[lo]) / (mesh_[hi] - mesh_[lo]);
    }
    weights_ = node_integration_weights(mesh_, tab_);
  }
  const std::vector<int>& anchors() const { return anchors_; }
  const std::vector<int>& events() const { return events_; }

  /// The mesh of x: the mesh points follow x's anchor positions (the file comment). False if
  /// they are out of order (a Newton update that folded a piece), the mesh then unchanged.
  bool sync(const Vec& x) const {
    if (ns() == 0 || x.size() != nv()) return ns() == 0 || x.size() == nv();
    bool same = true;
    double prev = 0;
    for (int k = 0; k < ns(); ++k) {
      const double a = x(nb() + k);
      if (!(a > prev) || !(a < 1)) return false;
      prev = a;
      same = same && a == mesh_[anchors_[k]];
    }
    if (same) return true;
    for (int p = 0; p <= ns(); ++p) {
      const int lo = piece_start(p), hi = piece_end(p);
      const double a0 = p == 0 ? 0.0 : x(nb() + p - 1), a1 = p == ns() ? 1.0 : x(nb() + p);
      for (int i = lo; i <= hi; ++i) mesh_[i] = a0 + (a1 - a0) * xi_[std::size_t(i)];
      mesh_[lo] = a0;
      mesh_[hi] = a1;
    }
    weights_ = node_integration_weights(mesh_, tab_);
    return true;
  }
  /// The anchors dropped, the mesh of the first vector in `carried` (a state) kept as it is
  /// (fixed); it and the others (states or tangents) lose their anchor entries. For a Newton
  /// failure at a grazing, where two anchors merge.
  void drop_anchors(std::initializer_list<Vec*> carried) {
    if (ns() == 0) return;
    if (carried.size() > 0) sync(**carried.begin());
    const int n = nb();
    for (Vec* v : carried)
      if (v->size() == nv()) *v = v->head(n).eval();
    set_mesh(mesh_);
  }

  /// Scaled node values as a dim x nodes matrix view of X.
  Eigen::Map<const Eigen::MatrixXd> nodes_of(const Vec& x) const {
    return Eigen::Map<const Eigen::MatrixXd>(x.data(), nn(), nodes());
  }

  PeriodicOrbit orbit(const Vec& x) const {
    sync(x);
    PeriodicOrbit o;
    o.mesh = mesh_;
    o.ncol = m_;
    o.nodes = nodes_of(x);
    for (int c = 0; c < nn(); ++c) o.nodes.row(c) *= scale_[c];
    o.period = x(it());
    o.param = x(imu());
    return o;
  }

  Vec pack(const Eigen::MatrixXd& unscaled_nodes, double period, double param) const {
    Vec x(nv());
    for (int g = 0; g < nodes(); ++g)
      for (int c = 0; c < nn(); ++c) x(g * nn() + c) = unscaled_nodes(c, g) / scale_[c];
    x(it()) = period;
    x(imu()) = param;
    for (int k = 0; k < ns(); ++k) x(nb() + k) = mesh_[anchors_[k]];
    return x;
  }

  /// Re-express the state X on a new mesh by interpolation; `new_anchors`: the new mesh's
  /// anchors (their positions are the new X's last entries).
  Vec remesh(const Vec& x, const std::vector<double>& new_mesh, const std::vector<int>& new_anchors = {}) const {
    sync(x);
    Vec out = interpolated(x, new_mesh, int(new_anchors.size()));
    const Eigen::Index n0 = out.size() - Eigen::Index(new_anchors.size());
    for (std::size_t k = 0; k < new_anchors.size(); ++k) out(n0 + Eigen::Index(k)) = new_mesh[std::size_t(new_anchors[k])];
    return out;
  }
  /// A tangent on a new mesh with `segments` anchors: nodes interpolated, the anchors' rates kept
  /// when their number does not change (else 0: the next Newton finds them).
  Vec remesh_tangent(const Vec& t, const std::vector<double>& new_mesh, int segments) const {
    Vec out = interpolated(t, new_mesh, segments);
    if (segments == ns() && t.size() == nv()) out.tail(segments) = t.tail(segments);
    return out;
  }

  /// The mesh adapted to x's orbit (the crossings kept as mesh points, and as anchors), with x
  /// and the tangents in `tangents` moved onto it.
  void adapt(Vec& x, std::initializer_list<Vec*> tangents) {
    sync(x);
    std::vector<double> nm;
    std::vector<int> na;
    if (follows_kinks()) {
      std::vector<int> which;
      const std::vector<double> k = kinks(x, &which);
      nm = adapted_mesh(mesh_, Eigen::MatrixXd(nodes_of(x)), m_, ntst(), opt_.adapt_floor, k);
      if (ns() > 0) na = points_on(nm, k);
    } else {
      nm = adapted_mesh(mesh_, Eigen::MatrixXd(nodes_of(x)), m_, ntst(), opt_.adapt_floor);
    }
    const int segments = na.size() == anchors_.size() ? int(na.size()) : 0;
    if (segments == 0) na.clear();
    for (Vec* t : tangents) *t = remesh_tangent(*t, nm, segments);
    x = remesh(x, nm, na);
    set_mesh(nm, na, segments > 0 ? events_ : std::vector<int>{});
  }

  bool follows_kinks() const { return opt_.follow_kinks && bool(opt_.switching); }
  /// The crossings as segment ends with event conditions (CycleOptions::segments), rather than
  /// mesh points moved onto them by a fixed-point iteration.
  bool segmented() const { return opt_.segments && follows_kinks(); }

  /// Times of the orbit's crossings of the switching surfaces (collocation.hpp) and, in
  /// `which`, the component of each; none without CycleOptions::switching.
  std::vector<double> crossings(const Vec& x, std::vector<int>* which = nullptr) const {
    if (which) which->clear();
    if (!follows_kinks()) return {};
    const PeriodicOrbit o = orbit(x);
    const double mu = o.param;
    return switching_crossings(o.mesh, o.nodes, m_, [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
      opt_.switching(w, mu, g);
    }, which);
  }
  /// The crossings of x: its anchors' positions when it has anchors (they are the crossings, to
  /// the Newton tolerance), else those found along its orbit.
  std::vector<double> kinks(const Vec& x, std::vector<int>* which = nullptr) const {
    if (ns() == 0) return crossings(x, which);
    sync(x);
    std::vector<double> k;
    for (int q : anchors_) k.push_back(mesh_[q]);
    if (which) *which = events_;
    return k;
  }
  /// Whether the crossings (times k, components `which`) are x's anchors: same number, same
  /// surfaces in the same order, each within kink_tol of its anchor.
  bool anchored_on(const Vec& x, const std::vector<double>& k, const std::vector<int>& which) const {
    if (int(k.size()) != ns() || which != events_) return false;
    sync(x);
    for (int i = 0; i < ns(); ++i)
      if (std::abs(mesh_[anchors_[i]] - k[i]) > opt_.kink_tol) return false;
    return true;
  }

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
            std::initializer_list<Vec*> tangents, int& crossings, double& offset) {
    crossings = int(k.size());
    offset = 0;
    if (!follows_kinks()) return 0;
    if (!segmented()) return align_mesh(x, std::move(k), states, tangents, crossings, offset);
    int total = 0;
    for (int pass = 0;; ++pass) {
      if (anchored_on(x, k, which)) {
        for (int i = 0; i < ns(); ++i) offset = std::max(offset, std::abs(mesh_[anchors_[i]] - k[i]));
        return total;
      }
      if (k.empty()) {
        drop_anchors({&x});
        for (Vec* v : states) *v = v->head(std::min<Eigen::Index>(v->size(), nb())).eval();
        for (Vec* v : tangents) *v = v->head(std::min<Eigen::Index>(v->size(), nb())).eval();
        return total;
      }
      if (pass >= opt_.kink_passes) {
        offset = off_mesh(k);
        return total;
      }
      sync(x);
      const std::vector<double> old = mesh_;
      const std::vector<int> old_anchors = anchors_, old_events = events_;
      std::vector<int> anchors = anchors_;
      const std::vector<double> nm = snap_mesh(mesh_, k, nullptr, &anchors);
      std::vector<int> ev;
      for (int q : anchors)
        for (std::size_t i = 0; i < k.size(); ++i)
          if (nm[std::size_t(q)] == k[i]) ev.push_back(which[i]);
      if (anchors.size() != k.size() || ev.size() != k.size()) {
        // Two crossings closer than the mesh (at a grazing): no segment for each; the crossings
        // stay off the mesh for this point.
        offset = off_mesh(k);
        return total;
      }
      Vec xa = remesh(x, nm, anchors);
      std::vector<Vec> moved;
      for (const Vec* v : states) moved.push_back(remesh(*v, nm, anchors));
      for (const Vec* v : tangents) moved.push_back(remesh_tangent(*v, nm, int(anchors.size())));
      const double mu = x(imu());
      set_mesh(nm, anchors, ev);
      int its = 0;
      const bool ok = resolve_at(xa, mu, its);
      total += its;
      if (!ok) {
        set_mesh(old, old_anchors, old_events);
        sync(x);
        offset = off_mesh(k);
        return total;
      }
      x = std::move(xa);
      std::size_t i = 0;
      for (Vec* v : states) *v = std::move(moved[i++]);
      for (Vec* v : tangents) *v = std::move(moved[i++]);
      k = this->crossings(x, &which);
      crossings = int(k.size());
    }
  }

  /// align on the crossings of x's own orbit (crossings()), with no other vectors carried.
  int align(Vec& x, int& crossings, double& offset) {
    std::vector<int> which;
    const std::vector<double> k = this->crossings(x, &which);
    return align(x, k, which, {}, {}, crossings, offset);
  }

  /// The tangent t of the branch at x, oriented along `dir`: the bordered system with the
  /// arclength row <y, dir>_w = <x, dir>_w, solved by Newton from a copy of x (which it leaves
  /// alone). False if that Newton fails.
  bool tangent_at(const Vec& x, const Vec& dir, Vec& t, int& its) {
    const Vec a = weighted(dir);
    Vec xx = x;
    return newton(xx, phase_row(x), a, a.dot(x), its, &t);
  }

  /// x re-solved at the parameter mu (mu fixed in place of the arclength row; x its own phase
  /// reference).
  bool resolve_at(Vec& x, double mu, int& its) {
    Vec a = Vec::Zero(nv());
    a(imu()) = 1;
    const Vec ref = x;
    return newton(x, phase_row(ref), a, mu, its, nullptr);
  }

  /// Without segments: mesh points onto the crossings k (snap_mesh) and x re-solved at its
  /// parameter, until no mesh point moves by more than kink_tol or kink_passes solves are spent
  /// (a fixed-point iteration: the crossings move 1e-6, 1e-9, 1e-13 in successive re-solves away
  /// from grazing). A failed re-solve keeps the last solution and its mesh.
  int align_mesh(Vec& x, std::vector<double> k, std::initializer_list<Vec*> states,
                 std::initializer_list<Vec*> tangents, int& crossings, double& offset) {
    int total = 0;
    for (int pass = 0;; ++pass) {
      if (pass > 0) k = this->crossings(x);
      crossings = int(k.size());
      if (k.empty()) return total;
      std::vector<int> anchors = hints_;
      const std::vector<double> nm = snap_mesh(mesh_, k, &offset, &anchors);
      if (offset <= opt_.kink_tol || pass >= opt_.kink_passes) return total;
      Vec xa = remesh(x, nm);
      std::vector<Vec> moved;
      for (const Vec* v : tangents) moved.push_back(remesh(*v, nm));
      for (const Vec* v : states) moved.push_back(remesh(*v, nm));
      const std::vector<double> old = mesh_;
      const std::vector<int> old_hints = hints_;
      const double mu = x(imu());
      set_mesh(nm, anchors);
      int its = 0;
      const bool ok = resolve_at(xa, mu, its);
      total += its;
      if (!ok) {
        set_mesh(old, old_hints);
        return total;
      }
      x = std::move(xa);
      std::size_t i = 0;
      for (Vec* v : tangents) *v = std::move(moved[i++]);
      for (Vec* v : states) *v = std::move(moved[i++]);
    }
  }

  /// The error estimates of point p at x (CyclePoint::period_error, ...): x re-solved at its
  /// parameter on the halved mesh, with the crossings kept as mesh points. The mesh is restored.
  void estimate(const Vec& x, CyclePoint& p) {
    if (!opt_.error_estimate || ntst() < 4) return;
    sync(x);
    const std::vector<double> fine = mesh_;
    const std::vector<int> fine_anchors = hints_, fine_events = events_;
    const std::vector<double> fine_xi = xi_;  // (set_mesh would recompute it to within an ulp)
    const std::vector<double> k = kinks(x);
    const std::vector<double> coarse = halved_mesh(mesh_, k);
    const double mu = x(imu());  // (imu() moves with the mesh size)
    // The coarse problem has the same segments (its anchors on the same crossings) when x has.
    std::vector<int> ca = ns() > 0 ? points_on(coarse, k) : std::vector<int>{};
    if (ca.size() != anchors_.size()) ca.clear();
    Vec xc = remesh(x, coarse, ca);
    set_mesh(coarse, ca, ca.empty() ? std::vector<int>{} : fine_events);
    Vec a = Vec::Zero(nv());
    a(imu()) = 1;
    // One Newton step from the fine solution: the fine and coarse solutions differ by d (the
    // coarse error, small), so one step lands within O(d^2) of the coarse solution, and the
    // change it makes is d to relative O(d). (Newton to convergence cost 3.7 factorisations per
    // point here, for the same estimate to 1e-3 of itself.)
    const Vec ref = xc;
    Vec res;
    bool ok = linearize(xc, phase_row(ref), a, mu, res, nullptr);
    if (ok) {
      const Vec dx = solve(res);
      ok = dx.allFinite();
      if (ok) xc -= dx;
    }
    const int its = 1;
    if (ok && xc(it()) > 0) {
      const CyclePoint q = measure(xc, false);
      p.period_error = std::abs(q.period - p.period);
      p.max_error = (q.max - p.max).cwiseAbs();
      p.min_error = (q.min - p.min).cwiseAbs();
      p.grazing_error = std::abs(q.grazing_value - p.grazing_value);
    }
    estimate_iterations_ += its;
    set_mesh(fine, fine_anchors, fine_events);
    xi_ = fine_xi;  // the estimate leaves the branch alone, to the bit
  }
  int estimate_iterations() const { return estimate_iterations_; }

  /// Phase row: integral <v, v_ref'> as a linear form on X (exact: Gauss quadrature of a degree
  /// 2m - 1 polynomial).
  Vec phase_row(const Vec& ref) const {
    Vec p = Vec::Zero(nv());
    const auto vr = nodes_of(ref);
    for (int j = 0; j < ntst(); ++j) {
      // h_j (1/h_j) cancels: sum_k w_k l_i(c_k) sum_r l_r'(c_k) v_ref,r
      const Eigen::MatrixXd dref = vr.middleCols(j * m_, m_ + 1) * tab_.lder.transpose();  // nn() x m
      for (int i = 0; i <= m_; ++i) {
        VecN acc = VecN::Zero(nn());
        for (int k = 0; k < m_; ++k) acc += tab_.gauss_weights(k) * tab_.lval(k, i) * dref.col(k);
        p.template segment<N>((j * m_ + i) * nn(), nn()) += acc;
      }
    }
    return p;
  }

  /// The weighted form a with a.y = <y, t>_w for the arclength constraint.
  Vec weighted(const Vec& t) const {
    Vec a(nv());
    for (int g = 0; g < nodes(); ++g) a.template segment<N>(g * nn(), nn()) = weights_(g) * t.template segment<N>(g * nn(), nn());
    a(it()) = t(it()) / (ts_ * ts_);
    a(imu()) = t(imu()) / (ms_ * ms_);
    a.tail(ns()).setZero();  // the anchors follow the orbit: no weight of their own
    return a;
  }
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
                 Eigen::MatrixXd* /*unused*/ = nullptr) {
    if (!sync(x)) return false;
    const int n = nv(), nt = ntst();
    const int ni = (m_ - 1) * nn(), no = 2 * nn() + 2;
    res.resize(n);
    res.tail(ns()).setZero();  // the events' rows: border_segments
    const double period = x(it()), mu = x(imu());
    const auto v = nodes_of(x);
    qr_.resize(nt);
    ecoef_.resize(nt);
    phase_ = phase;
    arc_ = a;
    Eigen::MatrixXd ci(m_ * nn(), ni);
    Eigen::MatrixXd co(m_ * nn(), no);
    Eigen::MatrixXd reduced;
    VecN f(nn()), jmu(nn());
    MatN jv(nn(), nn());
    const int red = reduced_size();
    blocks_.resize(std::size_t(nt));
    if (ns() > 0) fstore_.resize(nn(), nt * m_);
    Vec rphase = Vec::Zero(red), rarc = Vec::Zero(red);
    for (int j = 0; j < nt; ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      const auto vj = v.middleCols(j * m_, m_ + 1);
      co.setZero();
      for (int k = 0; k < m_; ++k) {
        const VecN vk = vj * tab_.lval.row(k).transpose();
        const VecN dk = vj * tab_.lder.row(k).transpose();
        eval(vk, mu, f, jv, jmu);
        res.template segment<N>((j * m_ + k) * nn(), nn()) = dk - h * period * f;
        if (ns() > 0) fstore_.col(j * m_ + k) = f;
        for (int i = 0; i <= m_; ++i) {
          const MatN blk =
              tab_.lder(k, i) * MatN::Identity(nn(), nn()) -
              (h * period * tab_.lval(k, i)) * jv;
          if (i == 0)
            co.template block<N, N>(k * nn(), 0, nn(), nn()) = blk;
          else if (i == m_)
            co.template block<N, N>(k * nn(), nn(), nn(), nn()) = blk;
          else
            ci.template block<N, N>(k * nn(), (i - 1) * nn(), nn(), nn()) = blk;
        }
        co.col(2 * nn()).template segment<N>(k * nn(), nn()) = -h * f;
        co.col(2 * nn() + 1).template segment<N>(k * nn(), nn()) = -h * period * jmu;
      }
      // Interior nodes: dI = R^-1 (Q^T r)_top - E dO with E = R^-1 (Q^T C_O)_top; the condensed
      // rows of interval j, on the columns v_j, v_(j+1), T, mu (collocation.hpp).
      condense_interval(ci, co, qr_[j], ecoef_[j], reduced, scratch_);
      blocks_[std::size_t(j)] = reduced;
      const int cols[4] = {j * nn(), (j + 1) * nn(), red - 2, red - 1};
      // Phase and constraint rows: the interior part folded onto the outer unknowns.
      const Eigen::Matrix<double, kOuter, 1> pe = -(ecoef_[j].transpose() * phase.segment((j * m_ + 1) * nn(), ni));
      const Eigen::Matrix<double, kOuter, 1> ae = -(ecoef_[j].transpose() * a.segment((j * m_ + 1) * nn(), ni));
      for (int c = 0; c < 2 * nn(); ++c) {
        rphase(cols[c / nn()] + c % nn()) += pe(c);
        rarc(cols[c / nn()] + c % nn()) += ae(c);
      }
      rphase(red - 2) += pe(2 * nn());
      rphase(red - 1) += pe(2 * nn() + 1);
      rarc(red - 2) += ae(2 * nn());
      rarc(red - 1) += ae(2 * nn() + 1);
    }
    for (int jm = 0; jm <= nt; ++jm) {
      rphase.template segment<N>(jm * nn(), nn()) += phase.template segment<N>(jm * m_ * nn(), nn());
      rarc.template segment<N>(jm * nn(), nn()) += a.template segment<N>(jm * m_ * nn(), nn());
    }
    rphase(red - 2) += phase(it());
    rphase(red - 1) += phase(imu());
    rarc(red - 2) += a(it());
    rarc(red - 1) += a(imu());
    // Boundary conditions v(0) - v(1) = 0.
    boundary_rows(x, phase, a, b, res);
    if (!res.allFinite() || !rphase.allFinite() || !rarc.allFinite()) return false;
    typename Solver::Block closing = Solver::Block::Zero(nn(), 2 * nn() + 2);
    closing.template leftCols<N>(nn()).setIdentity();
    closing.template middleCols<N>(nn(), nn()) = -MatN::Identity(nn(), nn());
    typename Solver::Border border(2, red);
    border.row(0) = rphase.transpose();
    border.row(1) = rarc.transpose();
    ++factorizations_;
    if (!solver_.factorize(blocks_, closing, border)) return false;
    return ns() == 0 || border_segments(x, res);
  }

  /// The anchors' columns U and the event rows V of the extended system (the file comment), the
  /// events' residuals into res, Z = J0^-1 U and the factorised Schur complement V Z.
  bool border_segments(const Vec& x, Vec& res) {
    const int S = ns(), n0 = nb();
    const double period = x(it()), mu = x(imu());
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n0, S);
    for (int p = 0; p <= S; ++p)
      for (int j = piece_start(p); j < piece_end(p); ++j) {
        // h_j = (a_R - a_L) (xi_(j+1) - xi_j): d h_j / d a_R = dxi, d h_j / d a_L = -dxi; the
        // collocation rows dk - h_j T f have d/dh_j = -T f.
        // (xi_ of a piece's last point is 0, the start of the next piece: its own fraction is 1.)
        const double dxi = (j + 1 == piece_end(p) ? 1.0 : xi_[std::size_t(j + 1)]) - xi_[std::size_t(j)];
        for (int k = 0; k < m_; ++k) {
          const VecN col = -period * dxi * fstore_.col(j * m_ + k);
          if (p > 0) u.col(p - 1).template segment<N>((j * m_ + k) * nn(), nn()) -= col;
          if (p < S) u.col(p).template segment<N>((j * m_ + k) * nn(), nn()) += col;
        }
      }
    zcols_.resize(n0, S);
    for (int k = 0; k < S; ++k) zcols_.col(k) = solve_base(u.col(k));
    vrows_ = Eigen::MatrixXd::Zero(S, n0);
    const auto v = nodes_of(x);
    VecN grad(nn());
    for (int k = 0; k < S; ++k) {
      const int q = anchors_[k] * m_;
      double dmu = 0;
      res(n0 + k) = switching_gradient(v.col(q), mu, events_[k], grad, &dmu);
      vrows_.row(k).template segment<N>(q * nn(), nn()) = grad.transpose();
      vrows_(k, imu()) = dmu;
    }
    const Eigen::MatrixXd schur = vrows_ * zcols_;
    if (!schur.allFinite() || !res.tail(S).allFinite()) return false;
    schur_lu_.compute(schur);
    return schur_lu_.isInvertible();
  }

  /// Switching function c at the scaled state v and its gradient in v (and in mu, if asked) by
  /// central differences. The switching functions come as doubles (CycleOptions::switching); they
  /// are linear in the state for every model here (v_b - y_i), where the differences are exact
  /// to rounding, and they only enter the Newton Jacobian (the residual is the function itself).
  double switching_gradient(const VecN& v, double mu, int c, VecN& grad, double* dmu) const {
    auto g = [&](const VecN& vv, double m) { return switching_value(vv, m, c); };
    VecN vp = v;
    for (int i = 0; i < nn(); ++i) {
      const double d = 1e-6 * std::max(1.0, std::abs(v[i]));
      vp[i] = v[i] + d;
      const double gp = g(vp, mu);
      vp[i] = v[i] - d;
      const double gm = g(vp, mu);
      vp[i] = v[i];
      grad[i] = (gp - gm) / (2 * d);
    }
    if (dmu) {
      const double d = 1e-6 * std::max(1.0, std::abs(mu));
      *dmu = (g(v, mu + d) - g(v, mu - d)) / (2 * d);
    }
    return g(v, mu);
  }

  /// Switching function c at the scaled state v.
  double switching_value(const VecN& v, double mu, int c) const {
    Eigen::VectorXd w(nn());
    for (int i = 0; i < nn(); ++i) w[i] = scale_[i] * v[i];
    opt_.switching(w, mu, gbuf_);
    return gbuf_(c);
  }

  int nt_rows() const { return ntst() * m_ * nn(); }
  int reduced_size() const { return (ntst() + 1) * nn() + 2; }

  /// Solve J dx = rhs with the factorisation of the last linearize (rows ordered as the residual:
  /// J0's, then the events). With anchors by block elimination (the file comment): J0 dx0 + U y =
  /// r0, V dx0 = s gives dx0 = J0^-1 r0 - Z y with (V Z) y = V J0^-1 r0 - s.
  Vec solve(const Vec& rhs) {
    if (ns() == 0) return solve_base(rhs);
    const Vec a0 = solve_base(rhs.head(nb()));
    const Eigen::VectorXd y = schur_lu_.solve(vrows_ * a0 - rhs.tail(ns()));
    Vec dx(nv());
    dx.head(nb()) = a0 - zcols_ * y;
    dx.tail(ns()) = y;
    return dx;
  }

  /// Solve J0 dx = rhs (the first nb() rows and unknowns).
  Vec solve_base(const Eigen::Ref<const Vec>& rhs) {
    const int nt = ntst(), ni = (m_ - 1) * nn(), red = reduced_size();
    const int bc = nt * m_ * nn();
    Vec rr(red);
    std::vector<Eigen::VectorXd>& top = top_;  // reused: no allocation per call
    top.resize(static_cast<std::size_t>(nt));
    double phase_rhs = rhs(bc + nn()), arc_rhs = rhs(bc + nn() + 1);
    for (int j = 0; j < nt; ++j) {
      condense_rhs(qr_[j], rhs.segment(j * m_ * nn(), m_ * nn()), top[j], tail_, vscratch_);
      rr.template segment<N>(j * nn(), nn()) = tail_;
      phase_rhs -= phase_.segment((j * m_ + 1) * nn(), ni).dot(top[j]);
      arc_rhs -= arc_.segment((j * m_ + 1) * nn(), ni).dot(top[j]);
    }
    rr.template segment<N>(nt * nn(), nn()) = rhs.segment(bc, nn());
    rr(red - 2) = phase_rhs;
    rr(red - 1) = arc_rhs;
    const Vec d = solver_.solve(rr);
    Vec dx(nb());
    for (int jm = 0; jm <= nt; ++jm) dx.template segment<N>(jm * m_ * nn(), nn()) = d.template segment<N>(jm * nn(), nn());
    dx(it()) = d(red - 2);
    dx(imu()) = d(red - 1);
    Eigen::Matrix<double, kOuter, 1> outer(2 * nn() + 2);
    for (int j = 0; j < nt; ++j) {
      outer << d.template segment<N>(j * nn(), nn()), d.template segment<N>((j + 1) * nn(), nn()), d(red - 2), d(red - 1);
      dx.segment((j * m_ + 1) * nn(), ni) = top[j] - ecoef_[j] * outer;
    }
    return dx;
  }

  /// Monodromy matrix at x (no factorisation). log_det: log |det M| accumulated factor by factor
  /// (det M is exact for the discrete map even when M itself has entries of size 1e12).
  /// With anchors, the saltation matrix of each crossing (floquet.hpp) between the segments'
  /// transfer matrices; the field's one-sided limits there are its values on the two intervals'
  /// polynomials a relative 1e-8 of an interval away from the crossing, and a field continuous to
  /// that resolution (|f+ - f-| below 1e-5 of |f|: LuGre's kink, where the difference is its
  /// Jacobian times that step) has the identity.
  Eigen::MatrixXd monodromy(const Vec& x, double* log_det = nullptr, double* det_sign = nullptr) const {
    sync(x);
    double ld = 0, sg = 1;
    int next_anchor = 0;
    const double period = x(it()), mu = x(imu());
    const auto v = nodes_of(x);
    MatN mono = MatN::Identity(nn(), nn());
    Eigen::MatrixXd block(m_ * nn(), (m_ + 1) * nn());
    VecN f(nn()), jmu(nn());
    MatN jv(nn(), nn());
    for (int j = 0; j < ntst(); ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      const auto vj = v.middleCols(j * m_, m_ + 1);
      if (next_anchor < ns() && anchors_[next_anchor] == j) {
        const MatN salt = saltation_at(x, next_anchor++);
        const double ds = salt.determinant();
        ld += std::log(std::abs(ds));
        if (ds < 0) sg = -sg;
        mono = salt * mono;
      }
      for (int k = 0; k < m_; ++k) {
        const VecN vk = vj * tab_.lval.row(k).transpose();
        eval(vk, mu, f, jv, jmu);
        for (int i = 0; i <= m_; ++i)
          block.template block<N, N>(k * nn(), i * nn(), nn(), nn()) =
              tab_.lder(k, i) * MatN::Identity(nn(), nn()) -
              (h * period * tab_.lval(k, i)) * jv;
      }
      const MatN gj = interval_transfer(block, nn());
      const double dj = gj.determinant();
      ld += std::log(std::abs(dj));
      if (dj < 0) sg = -sg;
      mono = gj * mono;
    }
    if (log_det) *log_det = ld;
    if (det_sign) *det_sign = sg;
    return mono;
  }

  /// The scaled field f(s v, mu) / s at the scaled state v, without derivatives.
  void value_scaled(const VecN& v, double mu, VecN& r) const {
    VecN u(nn());
    for (int c = 0; c < nn(); ++c) u[c] = scale_[c] * v(c);
    field_.value(u, mu, r);
    for (int c = 0; c < nn(); ++c) r[c] /= scale_[c];
  }

  /// The saltation matrix (scaled variables) of anchor k's crossing: see monodromy().
  MatN saltation_at(const Vec& x, int k) const {
    const int q = anchors_[k];
    const double mu = x(imu());
    const auto v = nodes_of(x);
    constexpr double eps = 1e-8;
    auto field_at = [&](int j, double tau) {
      const VecN vt = v.middleCols(j * m_, m_ + 1) * lagrange_values(m_, tau);
      VecN r(nn());
      value_scaled(vt, mu, r);
      return r;
    };
    const VecN fm = field_at(q - 1, 1 - eps), fp = field_at(q, eps);
    if ((fp - fm).norm() <= 1e-5 * (fm.norm() + fp.norm())) return MatN::Identity(nn(), nn());
    VecN grad(nn());
    switching_gradient(v.col(q * m_), mu, events_[k], grad, nullptr);
    return saltation_matrix(fm, fp, grad);
  }

  /// Residual only (the rows of linearize, without the Jacobian): for chord iterations.
  bool residual(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res) const {
    if (!sync(x)) return false;
    const int nt = ntst();
    res.resize(nv());
    const double period = x(it()), mu = x(imu());
    const auto v = nodes_of(x);
    for (int j = 0; j < nt; ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      const auto vj = v.middleCols(j * m_, m_ + 1);
      for (int k = 0; k < m_; ++k) {
        const VecN vk = vj * tab_.lval.row(k).transpose();
        const VecN dk = vj * tab_.lder.row(k).transpose();
        VecN u(nn()), r(nn());
        for (int c = 0; c < nn(); ++c) u[c] = scale_[c] * vk(c);
        field_.value(u, mu, r);
        for (int c = 0; c < nn(); ++c)
          res((j * m_ + k) * nn() + c) = dk(c) - h * period * r[c] / scale_[c];
      }
    }
    boundary_rows(x, phase, a, b, res);
    for (int k = 0; k < ns(); ++k) {
      res(nb() + k) = switching_value(v.col(anchors_[k] * m_), mu, events_[k]);
    }
    return res.allFinite();
  }

  /// The last rows of the residual: periodicity v(0) - v(1), the phase and the linear constraint.
  void boundary_rows(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res) const {
    const int bc = ntst() * m_ * nn();
    for (int c = 0; c < nn(); ++c) res(bc + c) = x(c) - x((nodes() - 1) * nn() + c);
    res(bc + nn()) = phase.dot(x);
    res(bc + nn() + 1) = a.dot(x) - b;
  }

  /// Newton on the bordered system from x; on success x is the solution and, if `tangent` is
  /// given, *tangent solves J t = e_last (so a.t = 1: the orientation of the previous tangent)
  /// with J factorised at most one update away from the solution. Chord iterations (see
  /// CycleOptions::chord_below) replace the factorisation by a residual evaluation once the
  /// iterate is close; a chord update that contracts slowly brings the full Jacobian back.
  bool newton(Vec& x, const Vec& phase, const Vec& a, double b, int& iterations, Vec* tangent) {
    Vec res;
    double previous = INFINITY;
    bool reuse = false;  // use the last factorisation for this iteration
    bool fresh = false;  // the factorisation is at the iterate before the last update
    for (iterations = 1; iterations <= opt_.newton_max_iter; ++iterations) {
      if (reuse) {
        if (!residual(x, phase, a, b, res)) return false;
        fresh = false;
      } else {
        if (!linearize(x, phase, a, b, res, nullptr)) return false;
        fresh = true;
      }
      Vec dx = solve(res);
      if (!dx.allFinite()) return false;
      // An anchor may not move by more than half the distance to its neighbours (the pieces
      // keep their order): the update is shortened as a whole (damped Newton; at a shallow
      // crossing the anchor is ill-determined, |d t| = |d g| / |g'|, and the first updates can
      // overshoot).
      for (int k = 0; k < ns(); ++k) {
        const double lo = k == 0 ? 0.0 : x(nb() + k - 1), hi = k + 1 == ns() ? 1.0 : x(nb() + k + 1);
        const double room = 0.5 * std::min(x(nb() + k) - lo, hi - x(nb() + k));
        if (std::abs(dx(nb() + k)) > room) dx *= room / std::abs(dx(nb() + k));
      }
      x -= dx;
      const double size = std::max({dx.head(it()).template lpNorm<Eigen::Infinity>(),
                                    std::abs(dx(it())) / ts_, std::abs(dx(imu())) / ms_,
                                    ns() > 0 ? dx.tail(ns()).template lpNorm<Eigen::Infinity>() : 0.0});
      // Converged when the update, or the next one predicted from the observed contraction
      // rate (the test of SUNDIALS' Newton solvers), is below the tolerance.
      const double rate = std::isfinite(previous) ? size / previous : 1.0;
      if (size * std::min(1.0, rate) < opt_.newton_tol) {
        if (tangent) {
          if (!fresh && !linearize(x, phase, a, b, res, nullptr)) return false;
          Vec e = Vec::Zero(nv());
          e(nb() - 1) = 1;  // the arclength row
          *tangent = solve(e);
        }
        return x(it()) > 0 && sync(x);
      }
      if (iterations > 2 && size > 2 * previous) return false;  // diverging
      reuse = size < opt_.chord_below && size < 0.1 * previous;
      previous = size;
    }
    return false;
  }

  CyclePoint measure(const Vec& x, bool multipliers) const {
    CyclePoint p;
    const PeriodicOrbit o = orbit(x);
    p.param = o.param;
    p.period = o.period;
    // The extrema's times from the polynomials, their values by a Gauss step from the mesh point
    // before each (gauss_step_to): order 2m, not the polynomials' m + 1 between mesh points.
    Eigen::MatrixXd where;
    Eigen::MatrixXd ext = piecewise_extrema(o.mesh, o.nodes, o.ncol, &where);
    VecN u(nn());
    for (int c = 0; c < nn(); ++c)
      for (int e = 0; e < 2; ++e)
        if (gauss_step_to(x, where(c, e), u)) ext(c, e) = scale_[c] * u[c];
    p.max = ext.col(0);
    p.min = ext.col(1);
    p.ntst = ntst();
    if (multipliers) {
      double ld = 0, sg = 1;
      const Eigen::MatrixXd mono = monodromy(x, &ld, &sg);
      classify_multipliers(mono, p, ld, sg);
    }
    if (opt_.grazing) p.grazing_value = opt_.grazing(o, p);
    return p;
  }

  /// The scaled state at time t in [0, 1] by one Gauss-Legendre step of m stages (order 2m, the
  /// collocation's own scheme; Hairer, Norsett & Wanner, Solving ODEs I, II.7) from the mesh point
  /// t_j before t to t, started from the node value there. At the mesh points the collocation is
  /// superconvergent (error O(h^2m)), between them its polynomial has O(h^(m+1)) only (de Boor &
  /// Swartz, SIAM J. Numer. Anal. 10 (1973) 582-606); a step from t_j of length at most h keeps
  /// the mesh points' order. The interval [t_j, t] is inside one smooth piece when the crossings
  /// are mesh points. Stages by chord iterations on the m n stage equations (the field's Jacobian
  /// from its automatic differentiation, once); false if they do not converge (`out` unchanged).
  bool gauss_step_to(const Vec& x, double t, VecN& out) const {
    const auto v = nodes_of(x);
    const double period = x(it()), mu = x(imu());
    const int n = nn();
    int j = int(std::upper_bound(mesh_.begin(), mesh_.end(), t) - mesh_.begin()) - 1;
    j = std::clamp(j, 0, ntst() - 1);
    const double tau = t - mesh_[j], hj = mesh_[j + 1] - mesh_[j];
    const VecN u0 = v.col(j * m_);
    if (!(tau > 0)) {
      out = u0;
      return true;
    }
    const Eigen::VectorXd& c = tab_.gauss;
    const Eigen::VectorXd& w = tab_.gauss_weights;  // the Butcher weights b
    const Eigen::MatrixXd& A = tab_.gauss_butcher;
    const double step = tau * period;  // dv/dt = T f in the mesh's time (residual: dk - h T f)
    Eigen::MatrixXd Y(n, m_), F(n, m_);
    for (int i = 0; i < m_; ++i)  // the start: the collocation polynomial at the stages
      Y.col(i) = v.middleCols(j * m_, m_ + 1) * lagrange_values(m_, tau * c[i] / hj);
    VecN f(n), jmu(n);
    MatN jv(n, n);
    // Chord iterations: the stage Jacobian I - step (A kron J) once, at the start (within
    // O(h^(m+1)) of the stages, so the iterations contract fast); then values only.
    Eigen::MatrixXd G = Eigen::MatrixXd::Identity(n * m_, n * m_);
    for (int k = 0; k < m_; ++k) {
      const VecN yk = Y.col(k);
      eval(yk, mu, f, jv, jmu);
      F.col(k) = f;
      for (int i = 0; i < m_; ++i) G.block(i * n, k * n, n, n) -= step * A(i, k) * jv;
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(G);
    Eigen::VectorXd R(n * m_);
    for (int iter = 0; iter < 20; ++iter) {
      for (int i = 0; i < m_; ++i)
        R.segment(i * n, n) = Y.col(i) - u0 - step * F * A.row(i).transpose();
      const Eigen::VectorXd d = lu.solve(R);
      if (!d.allFinite()) return false;
      for (int i = 0; i < m_; ++i) Y.col(i) -= d.segment(i * n, n);
      for (int k = 0; k < m_; ++k) {
        value_scaled(Y.col(k), mu, f);
        F.col(k) = f;
      }
      if (d.lpNorm<Eigen::Infinity>() <= 1e-13 * (1 + Y.lpNorm<Eigen::Infinity>())) {
        out = u0 + step * F * w;
        return out.allFinite();
      }
    }
    return false;
  }

  double period_scale() const { return ts_; }
  double param_scale() const { return ms_; }

 private:
  int piece_start(int p) const { return p == 0 ? 0 : anchors_[std::size_t(p - 1)]; }
  int piece_end(int p) const { return p == ns() ? ntst() : anchors_[std::size_t(p)]; }

  /// v's nodes interpolated onto new_mesh, then T, mu and `segments` zeros.
  Vec interpolated(const Vec& v, const std::vector<double>& new_mesh, int segments) const {
    const Eigen::MatrixXd nd = interpolate_piecewise(mesh_, Eigen::MatrixXd(nodes_of(v)), m_, new_mesh);
    Vec out = Vec::Zero(nd.size() + 2 + segments);
    out.head(nd.size()) = Eigen::Map<const Vec>(nd.data(), nd.size());
    out(nd.size()) = v(it());
    out(nd.size() + 1) = v(imu());
    return out;
  }

  /// The indices of the mesh points on the crossings k (each within 1e-12; they are mesh points
  /// of an adapted or halved mesh); empty if one is missing.
  static std::vector<int> points_on(const std::vector<double>& mesh, const std::vector<double>& k) {
    std::vector<int> out;
    for (const double t : k) {
      const auto it = std::lower_bound(mesh.begin(), mesh.end(), t);
      int q = int(it - mesh.begin());
      if (q > 0 && (q == int(mesh.size()) || std::abs(mesh[std::size_t(q - 1)] - t) < std::abs(mesh[std::size_t(q)] - t))) --q;
      if (q <= 0 || q >= int(mesh.size()) - 1 || std::abs(mesh[std::size_t(q)] - t) > 1e-12 ||
          (!out.empty() && q <= out.back()))
        return {};
      out.push_back(q);
    }
    return out;
  }

  /// The largest distance of a crossing in k from its nearest mesh point.
  double off_mesh(const std::vector<double>& k) const {
    double worst = 0;
    for (const double t : k) {
      const auto it = std::lower_bound(mesh_.begin(), mesh_.end(), t);
      double d = INFINITY;
      if (it != mesh_.end()) d = *it - t;
      if (it != mesh_.begin()) d = std::min(d, t - *(it - 1));
      worst = std::max(worst, d);
    }
    return worst;
  }

  const CollocationKernel<N>& field_;
  const CycleOptions& opt_;
  CollocationTables tab_;
  int m_;
  int n_;
  VecN scale_;
  double ts_, ms_;
  // The mesh follows the anchor positions of the state it is used with (sync), hence mutable.
  mutable std::vector<double> mesh_;
  std::vector<int> hints_;    // mesh points on the orbit's crossings (align)
  std::vector<int> anchors_;  // the same, when their positions are unknowns (segmented())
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
  std::vector<Eigen::HouseholderQR<Eigen::MatrixXd>> qr_;  // per interval, interior columns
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
