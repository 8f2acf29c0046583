// The collocation problem of one cycle branch (periodic.hpp's file comment has the method): the
// mesh, the scaling, the collocation residual and its Jacobian, Newton on the bordered system
// (cyclic_solver.hpp), the monodromy matrix, the alignment of mesh points with the crossings of
// the switching surfaces, and the error estimates. Templated on the state dimension only, with
// the vector field behind a CollocationKernel; compiled in src/bifurcation/periodic_{2,3,dyn}.cpp
// through cycle_driver.hpp. A private header of the library.
#pragma once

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
  int nv() const { return nodes() * nn() + 2; }
  int it() const { return nodes() * nn(); }
  int imu() const { return nodes() * nn() + 1; }
  const std::vector<double>& mesh() const { return mesh_; }
  int factorizations() const { return factorizations_; }

  /// A new mesh (its anchors on the crossings, if known: align()).
  void set_mesh(std::vector<double> mesh, std::vector<int> anchors = {}) {
    mesh_ = std::move(mesh);
    anchors_ = std::move(anchors);
    weights_ = node_integration_weights(mesh_, tab_);
  }

  /// Scaled node values as a dim x nodes matrix view of X.
  Eigen::Map<const Eigen::MatrixXd> nodes_of(const Vec& x) const {
    return Eigen::Map<const Eigen::MatrixXd>(x.data(), nn(), nodes());
  }

  PeriodicOrbit orbit(const Vec& x) const {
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
    return x;
  }

  /// Re-express X (and a tangent) on a new mesh by interpolation.
  Vec remesh(const Vec& x, const std::vector<double>& new_mesh) const {
    const Eigen::MatrixXd nn = interpolate_piecewise(mesh_, Eigen::MatrixXd(nodes_of(x)), m_, new_mesh);
    Vec out(nn.size() + 2);
    out.head(nn.size()) = Eigen::Map<const Vec>(nn.data(), nn.size());
    out(nn.size()) = x(it());
    out(nn.size() + 1) = x(imu());
    return out;
  }

  std::vector<double> adapted(const Vec& x) const {
    if (follows_kinks())
      return adapted_mesh(mesh_, Eigen::MatrixXd(nodes_of(x)), m_, ntst(), opt_.adapt_floor,
                          crossings(x));
    return adapted_mesh(mesh_, Eigen::MatrixXd(nodes_of(x)), m_, ntst(), opt_.adapt_floor);
  }

  bool follows_kinks() const { return opt_.follow_kinks && bool(opt_.switching); }

  /// Times of the orbit's crossings of the switching surfaces (collocation.hpp); none without
  /// CycleOptions::switching.
  std::vector<double> crossings(const Vec& x) const {
    if (!follows_kinks()) return {};
    const PeriodicOrbit o = orbit(x);
    const double mu = o.param;
    return switching_crossings(o.mesh, o.nodes, m_, [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
      opt_.switching(w, mu, g);
    });
  }

  /// Mesh points onto the crossings of x's orbit with the switching surfaces (snap_mesh) and x
  /// re-solved at its parameter, until no mesh point moves by more than kink_tol or kink_passes
  /// solves are spent. The vectors in `carried` (previous point, tangents) are re-expressed on
  /// each new mesh. A failed re-solve keeps the last solution and its mesh. Returns the Newton
  /// iterations spent; `crossings` and `offset` (the last move) describe the result.
  int align(Vec& x, std::initializer_list<Vec*> carried, int& crossings, double& offset) {
    crossings = 0;
    offset = 0;
    if (!follows_kinks()) return 0;
    int total = 0;
    for (int pass = 0;; ++pass) {
      const std::vector<double> k = this->crossings(x);
      crossings = int(k.size());
      if (k.empty()) return total;
      std::vector<int> anchors = anchors_;
      const std::vector<double> nm = snap_mesh(mesh_, k, &offset, &anchors);
      if (offset <= opt_.kink_tol || pass >= opt_.kink_passes) return total;
      Vec xa = remesh(x, nm);
      std::vector<Vec> moved;
      for (const Vec* v : carried) moved.push_back(remesh(*v, nm));
      const std::vector<double> old = mesh_;
      const std::vector<int> old_anchors = anchors_;
      const double mu = x(imu());
      set_mesh(nm, anchors);
      Vec a = Vec::Zero(nv());
      a(imu()) = 1;
      int its = 0;
      const Vec ref = xa;
      const bool ok = newton(xa, phase_row(ref), a, mu, its, nullptr);
      total += its;
      if (!ok) {
        set_mesh(old, old_anchors);
        return total;
      }
      x = std::move(xa);
      std::size_t i = 0;
      for (Vec* v : carried) *v = std::move(moved[i++]);
    }
  }

  /// The error estimates of point p at x (CyclePoint::period_error, ...): x re-solved at its
  /// parameter on the halved mesh, with the crossings kept as mesh points. The mesh is restored.
  void estimate(const Vec& x, CyclePoint& p) {
    if (!opt_.error_estimate || ntst() < 4) return;
    const std::vector<double> fine = mesh_;
    const std::vector<int> fine_anchors = anchors_;
    const std::vector<double> coarse = halved_mesh(mesh_, crossings(x));
    const double mu = x(imu());  // (imu() moves with the mesh size)
    Vec xc = remesh(x, coarse);
    set_mesh(coarse);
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
    set_mesh(fine, fine_anchors);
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
    const int n = nv(), nt = ntst();
    const int ni = (m_ - 1) * nn(), no = 2 * nn() + 2;
    res.resize(n);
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
    return solver_.factorize(blocks_, closing, border);
  }

  int reduced_size() const { return (ntst() + 1) * nn() + 2; }

  /// Solve J dx = rhs with the factorisation of the last linearize (rows ordered as the residual).
  Vec solve(const Vec& rhs) {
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
    Vec dx(nv());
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
  Eigen::MatrixXd monodromy(const Vec& x, double* log_det = nullptr, double* det_sign = nullptr) const {
    double ld = 0, sg = 1;
    const double period = x(it()), mu = x(imu());
    const auto v = nodes_of(x);
    MatN mono = MatN::Identity(nn(), nn());
    Eigen::MatrixXd block(m_ * nn(), (m_ + 1) * nn());
    VecN f(nn()), jmu(nn());
    MatN jv(nn(), nn());
    for (int j = 0; j < ntst(); ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      const auto vj = v.middleCols(j * m_, m_ + 1);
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

  /// Residual only (the rows of linearize, without the Jacobian): for chord iterations.
  bool residual(const Vec& x, const Vec& phase, const Vec& a, double b, Vec& res) const {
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
      const Vec dx = solve(res);
      if (!dx.allFinite()) return false;
      x -= dx;
      const double size = std::max({dx.head(it()).template lpNorm<Eigen::Infinity>(),
                                    std::abs(dx(it())) / ts_, std::abs(dx(imu())) / ms_});
      // Converged when the update, or the next one predicted from the observed contraction
      // rate (the test of SUNDIALS' Newton solvers), is below the tolerance.
      const double rate = std::isfinite(previous) ? size / previous : 1.0;
      if (size * std::min(1.0, rate) < opt_.newton_tol) {
        if (tangent) {
          if (!fresh && !linearize(x, phase, a, b, res, nullptr)) return false;
          Vec e = Vec::Zero(nv());
          e(nv() - 1) = 1;
          *tangent = solve(e);
        }
        return x(it()) > 0;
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
    const Eigen::MatrixXd ext = piecewise_extrema(o.mesh, o.nodes, o.ncol);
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

  double period_scale() const { return ts_; }
  double param_scale() const { return ms_; }

 private:
  const CollocationKernel<N>& field_;
  const CycleOptions& opt_;
  CollocationTables tab_;
  int m_;
  int n_;
  VecN scale_;
  double ts_, ms_;
  std::vector<double> mesh_;
  std::vector<int> anchors_;  // indices of the mesh points on the orbit's crossings (align)
  Eigen::VectorXd weights_;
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
