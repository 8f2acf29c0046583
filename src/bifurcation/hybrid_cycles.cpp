// Hybrid periodic orbits: the multi-segment collocation, its Newton solve, the multipliers with
// saltation matrices, the sequence checks and the continuation on the engine's PALC march
// (include/stickslip/bifurcation/hybrid_cycles.hpp has the method).
#include "stickslip/bifurcation/hybrid_cycles.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <limits>
#include <initializer_list>
#include <optional>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/palc.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

double HybridOrbit::period() const {
  double t = 0;
  for (const auto& s : segments) t += s.duration;
  return t;
}

PeriodicOrbit HybridOrbit::joined() const {
  PeriodicOrbit o;
  o.ncol = ncol;
  o.param = param;
  o.period = period();
  if (segments.empty()) return o;
  const Eigen::Index n = segments.front().nodes.rows();
  int total = 0;
  for (const auto& s : segments) total += s.ntst();
  o.nodes.resize(n, Eigen::Index(total) * ncol + 1);
  o.mesh.reserve(std::size_t(total) + 1);
  double t0 = 0;
  Eigen::Index col = 0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const HybridSegment& s = segments[k];
    const double frac = o.period > 0 ? s.duration / o.period : 0;
    for (int j = 0; j < s.ntst(); ++j) o.mesh.push_back(t0 + frac * s.mesh[std::size_t(j)]);
    const Eigen::Index take = Eigen::Index(s.ntst()) * ncol;
    o.nodes.middleCols(col, take) = s.nodes.leftCols(take);
    col += take;
    t0 += frac;
  }
  o.mesh.push_back(1.0);
  o.nodes.col(col) = segments.front().nodes.col(0);
  return o;
}

int changed_contact(const HybridSegment& a, const HybridSegment& b) {
  int c = -1;
  for (std::size_t i = 0; i < a.modes.size(); ++i)
    if (a.modes[i] != b.modes[i]) {
      if (c >= 0) return -1;
      c = int(i);
    }
  return c;
}

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Sparse = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

/// The collocation system of one segment sequence (the header's equations) in scaled unknowns:
/// node values v = u / s, durations T_k = T_s theta_k, the parameter mu = mu_s eta.
class HybridSystem {
 public:
  HybridSystem(const HybridSetup& setup, const HybridOrbit& shape, const CycleOptions& opt)
      : su_(setup), opt_(opt), tab_(collocation_tables(shape.ncol)), m_(shape.ncol),
        n_(int(setup.state_scale.size())), scale_(setup.state_scale), p_(setup.base) {
    S_ = int(shape.segments.size());
    for (const auto& s : shape.segments) {
      modes_.push_back(s.modes);
      meshes_.push_back(s.mesh);
    }
    offset_.push_back(0);
    for (int k = 0; k < S_; ++k) offset_.push_back(offset_.back() + (ntst(k) * m_ + 1) * n_);
    ts_ = std::max(shape.period(), 1e-300);
    ms_ = opt.param_scale > 0 ? opt.param_scale : 1.0;
    for (int k = 0; k < S_; ++k) {
      const int c = changed_contact(shape.segments[std::size_t(k)], shape.segments[std::size_t((k + 1) % S_)]);
      if (c < 0)
        throw InputError(fmt::format("hybrid cycle: segments {} and {} differ in no contact's mode or "
                                     "in several (one contact changes at each event)", k, (k + 1) % S_));
      event_contact_.push_back(c);
      event_kind_stuck_.push_back(shape.segments[std::size_t(k)].modes[std::size_t(c)] == ContactMode::stick);
    }
    // Node weights of the arclength inner product: the integral of |v|^2 over the orbit, so that
    // the states, the durations and the parameter count alike.
    weights_ = Vec::Ones(nv());
    const double per_node = 1.0 / double(offset_.back() / n_);
    weights_.head(offset_.back()).setConstant(per_node);
  }

  int ntst(int k) const { return int(meshes_[std::size_t(k)].size()) - 1; }
  int nv() const { return offset_.back() + S_ + 1; }
  int itheta(int k) const { return offset_.back() + k; }
  int imu() const { return offset_.back() + S_; }
  const Vec& weights() const { return weights_; }
  double weighted(const Vec& a, const Vec& b) const { return (a.array() * b.array() * weights_.array()).sum(); }

  Vec pack(const HybridOrbit& o) const {
    Vec x(nv());
    for (int k = 0; k < S_; ++k) {
      const Mat& nd = o.segments[std::size_t(k)].nodes;
      for (Eigen::Index g = 0; g < nd.cols(); ++g)
        for (int i = 0; i < n_; ++i) x(offset_[std::size_t(k)] + int(g) * n_ + i) = nd(i, g) / scale_[i];
      x(itheta(k)) = o.segments[std::size_t(k)].duration / ts_;
    }
    x(imu()) = o.param / ms_;
    return x;
  }
  HybridOrbit unpack(const Vec& x, int ncol) const {
    HybridOrbit o;
    o.ncol = ncol;
    o.param = x(imu()) * ms_;
    for (int k = 0; k < S_; ++k) {
      HybridSegment s;
      s.modes = modes_[std::size_t(k)];
      s.mesh = meshes_[std::size_t(k)];
      s.duration = x(itheta(k)) * ts_;
      const int nodes = ntst(k) * m_ + 1;
      s.nodes.resize(n_, nodes);
      for (int g = 0; g < nodes; ++g)
        for (int i = 0; i < n_; ++i) s.nodes(i, g) = x(offset_[std::size_t(k)] + g * n_ + i) * scale_[i];
      o.segments.push_back(std::move(s));
    }
    return o;
  }

  /// Each segment's mesh adapted to x's orbit (the same number of intervals: the unknowns keep
  /// their layout), x and the tangents in `also` moved onto the new meshes.
  void adapt(Vec& x, std::initializer_list<Vec*> also) {
    for (int k = 0; k < S_; ++k) {
      const int nodes = ntst(k) * m_ + 1, base = offset_[std::size_t(k)];
      auto block = [&](const Vec& v) {
        return Mat(Eigen::Map<const Mat>(v.data() + base, n_, nodes));
      };
      const Mat nd = block(x);
      const std::vector<double> mesh = adapted_mesh(meshes_[std::size_t(k)], nd, m_, ntst(k), opt_.adapt_floor);
      auto move = [&](Vec& v) {
        const Mat moved = interpolate_piecewise(meshes_[std::size_t(k)], block(v), m_, mesh);
        Eigen::Map<Mat>(v.data() + base, n_, nodes) = moved;
      };
      move(x);
      for (Vec* t : also) move(*t);
      meshes_[std::size_t(k)] = mesh;
    }
  }

  void set_param(double mu) {
    p_[su_.which] = mu;
    su_.field->set_parameters(p_);
  }

  /// The event of segment k's end at the unscaled state u (field's modes: segment k's).
  double event_value(int k, const double* u) const {
    const int c = event_contact_[std::size_t(k)];
    if (!event_kind_stuck_[std::size_t(k)]) return su_.field->relative_velocity(u, c) / su_.vr_scale;
    std::vector<double> f(static_cast<std::size_t>(su_.field->contacts()));
    su_.field->forces(u, f.data());
    const double b = su_.field->bound(c);
    return (b - std::abs(f[std::size_t(c)])) / b;
  }

  /// The gradient of segment k's end event in the unscaled state at u (central differences, step
  /// 1e-7 of the state's scale or of |u_a| where that is larger; the field's modes: segment k's).
  Vec event_gradient(int k, const Vec& u) const {
    Vec grad(n_);
    for (int a = 0; a < n_; ++a) {
      const double d = 1e-7 * std::max(scale_[a], std::abs(u[a]));
      Vec up = u, um = u;
      up[a] += d;
      um[a] -= d;
      grad[a] = (event_value(k, up.data()) - event_value(k, um.data())) / (2 * d);
    }
    return grad;
  }

  /// The nv - 1 equations at x (mu = x's): values into r, the Jacobian's entries (all columns but
  /// the parameter's) into trip when given.
  void equations(const Vec& x, Vec& r, std::vector<Triplet>* trip) {
    set_param(x(imu()) * ms_);
    r.resize(nv() - 1);
    int row = 0;
    Vec u(n_), f(n_);
    Mat jac(n_, n_);
    for (int k = 0; k < S_; ++k) {
      su_.field->set_modes(modes_[std::size_t(k)]);
      const double theta = x(itheta(k)), tk = theta * ts_;
      const int base = offset_[std::size_t(k)];
      const auto& mesh = meshes_[std::size_t(k)];
      for (int j = 0; j < ntst(k); ++j) {
        const double h = mesh[std::size_t(j + 1)] - mesh[std::size_t(j)];
        const int g0 = base + j * m_ * n_;
        for (int q = 0; q < m_; ++q) {
          Vec vc = Vec::Zero(n_), dv = Vec::Zero(n_);
          for (int l = 0; l <= m_; ++l) {
            vc += tab_.lval(q, l) * x.segment(g0 + l * n_, n_);
            dv += tab_.lder(q, l) * x.segment(g0 + l * n_, n_);
          }
          u = vc.cwiseProduct(scale_);
          su_.field->jacobian(u.data(), f.data(), jac.data());
          const Vec fs = f.cwiseQuotient(scale_);
          r.segment(row, n_) = dv - h * tk * fs;
          if (trip) {
            // d/dv_l = lder I - h T diag(1/s) J diag(s) lval
            const Mat js = scale_.cwiseInverse().asDiagonal() * jac * scale_.asDiagonal();
            for (int l = 0; l <= m_; ++l) {
              const int col = g0 + l * n_;
              for (int a = 0; a < n_; ++a) {
                trip->emplace_back(row + a, col + a, tab_.lder(q, l));
                for (int b = 0; b < n_; ++b) {
                  const double v = -h * tk * tab_.lval(q, l) * js(a, b);
                  if (v != 0.0) trip->emplace_back(row + a, col + b, v);
                }
              }
            }
            for (int a = 0; a < n_; ++a) trip->emplace_back(row + a, itheta(k), -h * ts_ * fs[a]);
          }
          row += n_;
        }
      }
      // Continuity with the next segment's first node (periodicity for the last).
      const int last = base + ntst(k) * m_ * n_;
      const int next = offset_[std::size_t((k + 1) % S_)];
      r.segment(row, n_) = x.segment(last, n_) - x.segment(next, n_);
      if (trip)
        for (int a = 0; a < n_; ++a) {
          trip->emplace_back(row + a, last + a, 1.0);
          trip->emplace_back(row + a, next + a, -1.0);
        }
      row += n_;
      // The event at the end (modes: this segment's).
      u = x.segment(last, n_).cwiseProduct(scale_);
      r(row) = event_value(k, u.data());
      if (trip) {
        // d g / d v_a = s_a d g / d u_a (v = u / s).
        const Vec grad = event_gradient(k, u);
        for (int a = 0; a < n_; ++a) trip->emplace_back(row, last + a, grad[a] * scale_[a]);
      }
      ++row;
    }
  }

  /// Newton on the equations and one more row `extra` . (x - x0) = rhs (the arclength condition,
  /// or mu fixed: extra = e_mu). False when it does not converge.
  bool newton(Vec& x, const Vec& extra, const Vec& x0, double rhs, int& iterations, Vec* tangent) {
    Vec r;
    singular_ = false;
    const int maxit = std::max(opt_.continuation.newton.max_iterations, 8) + 4;
    const double tol = std::min(opt_.continuation.newton.tolerance, 1e-10);
    double last_step = std::numeric_limits<double>::infinity();
    for (int it = 0; it < maxit; ++it) {
      if (!factor(x, extra, r)) return false;
      Vec rhs_full(nv());
      rhs_full.head(nv() - 1) = -r;
      rhs_full(nv() - 1) = rhs - extra.dot(x - x0);
      const Vec dx = lu_.solve(rhs_full);

      if (!dx.allFinite()) return false;
      x += dx;
      ++iterations;
      const double step = dx.cwiseAbs().maxCoeff();
      // Steps of order 1 at a residual at rounding level: the Jacobian is singular there.
      singular_ = it >= 3 && step > 1e-3 && r.cwiseAbs().maxCoeff() < 1e-8;
      // Converged below the tolerance, or at the rounding floor (the step no longer shrinks).
      if (step < tol || (step < 1e3 * tol && step > 0.5 * last_step)) {
        if (tangent) {
          if (!factor(x, extra, r)) return false;
          Vec e = Vec::Zero(nv());
          e(nv() - 1) = 1.0;
          *tangent = lu_.solve(e);
        }
        return true;
      }
      if (step > 1e3) return false;
      last_step = step;
    }
    return false;
  }

  /// Monodromy matrix, multipliers and the zero count at the unscaled orbit o.
  void multipliers(const HybridOrbit& o, CyclePoint& pt) {
    set_param(o.param);
    Mat mono = Mat::Identity(n_, n_);
    Vec f(n_), fm(n_), fp(n_);
    Mat jac(n_, n_);
    for (int k = 0; k < S_; ++k) {
      const HybridSegment& s = o.segments[std::size_t(k)];
      su_.field->set_modes(s.modes);
      for (int j = 0; j < s.ntst(); ++j) {
        const double h = s.mesh[std::size_t(j + 1)] - s.mesh[std::size_t(j)];
        // B d_(1..m) + C d_0 = 0 on the interval; G = -(B^-1 C)'s last block row.
        Mat B = Mat::Zero(m_ * n_, m_ * n_), C = Mat::Zero(m_ * n_, n_);
        for (int q = 0; q < m_; ++q) {
          Vec uc = Vec::Zero(n_);
          for (int l = 0; l <= m_; ++l) uc += tab_.lval(q, l) * s.nodes.col(j * m_ + l);
          su_.field->jacobian(uc.data(), f.data(), jac.data());
          for (int l = 0; l <= m_; ++l) {
            const Mat blk = tab_.lder(q, l) * Mat::Identity(n_, n_) - h * s.duration * tab_.lval(q, l) * jac;
            if (l == 0)
              C.block(q * n_, 0, n_, n_) = blk;
            else
              B.block(q * n_, (l - 1) * n_, n_, n_) = blk;
          }
        }
        const Mat sol = B.partialPivLu().solve(-C);
        mono = sol.bottomRows(n_) * mono;
      }
      // Saltation at the end of segment k.
      const Vec ue = s.nodes.col(s.nodes.cols() - 1);
      su_.field->field(ue.data(), fm.data());
      su_.field->set_modes(o.segments[std::size_t((k + 1) % S_)].modes);
      su_.field->field(ue.data(), fp.data());
      su_.field->set_modes(s.modes);
      const Vec grad = event_gradient(k, ue);
      const double denom = grad.dot(fm);
      Mat salt = Mat::Identity(n_, n_);
      if (denom != 0.0) salt += (fp - fm) * grad.transpose() / denom;
      mono = salt * mono;
    }
    Eigen::EigenSolver<Mat> es(mono);
    std::vector<std::complex<double>> ev(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) ev[std::size_t(i)] = es.eigenvalues()(i);
    std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    const Eigen::JacobiSVD<Mat> svd(mono);
    const Vec sv = svd.singularValues();
    int zeros = 0;
    for (int i = 0; i < n_; ++i)
      if (sv[i] <= 1e-10 * sv[0]) ++zeros;
    for (int i = 0; i < zeros; ++i) ev[std::size_t(n_ - 1 - i)] = 0.0;
    pt.multipliers = ev;
    pt.zero_multipliers = zeros;
    int trivial = 0;
    for (int i = 1; i < n_; ++i)
      if (std::abs(ev[std::size_t(i)] - 1.0) < std::abs(ev[std::size_t(trivial)] - 1.0)) trivial = i;
    pt.trivial = trivial;
    pt.trivial_error = std::abs(ev[std::size_t(trivial)] - 1.0);
    pt.stable = true;
    for (int i = 0; i < n_; ++i)
      if (i != trivial && std::abs(ev[std::size_t(i)]) >= 1.0) pt.stable = false;
  }

 private:
  bool factor(const Vec& x, const Vec& extra, Vec& r) {
    std::vector<Triplet> trip;
    trip.reserve(std::size_t(nv()) * std::size_t(2 * n_ * (m_ + 1) + 2));
    equations(x, r, &trip);
    if (!r.allFinite()) return false;
    // The parameter column by central differences of the equations.
    const double d = 1e-6 * std::max(1.0, std::abs(x(imu())));
    Vec xp = x, xm = x, rp, rm;
    xp(imu()) += d;
    xm(imu()) -= d;
    equations(xp, rp, nullptr);
    equations(xm, rm, nullptr);
    set_param(x(imu()) * ms_);
    const Vec dmu = (rp - rm) / (2 * d);
    for (int i = 0; i < nv() - 1; ++i)
      if (dmu[i] != 0.0) trip.emplace_back(i, imu(), dmu[i]);
    for (int i = 0; i < nv(); ++i)
      if (extra[i] != 0.0) trip.emplace_back(nv() - 1, i, extra[i]);
    Sparse a(nv(), nv());
    a.setFromTriplets(trip.begin(), trip.end());
    lu_.compute(a);
    return lu_.info() == Eigen::Success;
  }

  HybridSetup su_;
  const CycleOptions& opt_;
  CollocationTables tab_;
  int m_, n_, S_ = 0;
  Vec scale_;
  std::vector<double> p_;
  std::vector<std::vector<ContactMode>> modes_;
  std::vector<std::vector<double>> meshes_;
  std::vector<int> offset_;
  std::vector<int> event_contact_;
  std::vector<char> event_kind_stuck_;
  double ts_ = 1, ms_ = 1;
  Vec weights_;
  Eigen::SparseLU<Sparse, Eigen::COLAMDOrdering<int>> lu_;

 public:
  /// The last Newton failed with its residual at rounding level and its steps of order 1: the
  /// orbit is not isolated (a neutral direction), not merely a bad guess.
  bool singular_ = false;
};

/// The measures of a converged orbit: period, extrema, segments, multipliers.
CyclePoint measure(HybridSystem& sys, const HybridSetup& su, const HybridOrbit& o) {
  CyclePoint pt;
  sys.multipliers(o, pt);  // also sets the field's parameters to o's
  pt.param = o.param;
  pt.period = o.period();
  const Eigen::Index n = o.segments.front().nodes.rows();
  pt.max = Vec::Constant(n, -std::numeric_limits<double>::infinity());
  pt.min = Vec::Constant(n, std::numeric_limits<double>::infinity());
  int ntst = 0;
  for (const HybridSegment& s : o.segments) {
    const Mat e = piecewise_extrema(s.mesh, s.nodes, o.ncol);
    pt.max = pt.max.cwiseMax(e.col(0));
    pt.min = pt.min.cwiseMin(e.col(1));
    pt.segments.push_back({s.modes, s.duration});
    ntst += s.ntst();
  }
  pt.ntst = ntst;
  // min v_r over the orbit (0 where a contact sticks).
  double vr = std::numeric_limits<double>::infinity();
  for (const HybridSegment& s : o.segments) {
    su.field->set_modes(s.modes);
    for (Eigen::Index g = 0; g < s.nodes.cols(); ++g)
      for (int c = 0; c < su.field->contacts(); ++c)
        vr = std::min(vr, s.modes[std::size_t(c)] == ContactMode::stick
                              ? 0.0
                              : double(int(s.modes[std::size_t(c)])) *
                                    su.field->relative_velocity(s.nodes.col(g).data(), c));
  }
  pt.grazing_value = vr;
  return pt;
}

}  // namespace

SequenceCheck check_sequence(const HybridSetup& su, const HybridOrbit& o) {
  SequenceCheck out;
  out.value = std::numeric_limits<double>::infinity();
  auto consider = [&](double v, std::string what, CycleEvent kind) {
    if (v < out.value) {
      out.value = v;
      out.what = what;
      out.kind = kind;
      out.worst = out.values.size();
    }
    out.values.push_back(v);
    out.whats.push_back(std::move(what));
    out.kinds.push_back(kind);
  };
  constexpr CycleEvent grazing = CycleEvent::grazing_sliding, other = CycleEvent::sequence_change;
  std::vector<double> p = su.base;
  p[su.which] = o.param;
  su.field->set_parameters(p);
  const double period = o.period();
  const int nc = su.field->contacts();
  std::vector<double> force(static_cast<std::size_t>(nc));
  for (std::size_t k = 0; k < o.segments.size(); ++k) {
    const HybridSegment& s = o.segments[k];
    bool any_stuck = false;
    for (ContactMode m : s.modes) any_stuck = any_stuck || m == ContactMode::stick;
    // A segment whose duration reaches 0 is a grazing-sliding point where it is one contact's
    // stick phase inside the same motion of the others (the modes before and after it equal:
    // slip, stick, slip); otherwise two events merge (two contacts change at one instant).
    const std::size_t nk = o.segments.size();
    const bool inserted = nk >= 2 && o.segments[(k + nk - 1) % nk].modes == o.segments[(k + 1) % nk].modes;
    consider(s.duration / period,
             inserted ? fmt::format("the duration of segment {}", k)
                      : fmt::format("the duration of segment {} (the events at its ends merge)", k),
             any_stuck && inserted ? grazing : other);
    su.field->set_modes(s.modes);
    // Inside the segment: slips keep their sign, stuck contacts their force below the bound. The
    // first and last mesh intervals are left out: a slip that starts at a breakaway where the
    // kinetic curve is continuous starts tangentially (v_r ~ t^2), and its first nodes' v_r is
    // at rounding level; a new touching of v_r = 0 happens inside.
    // A segment about to vanish (below 1e-3 of the period) is watched by its duration alone: its
    // interior then shrinks onto its tangential start.
    const Eigen::Index mc = o.ncol;
    const Eigen::Index last = s.duration > 1e-3 * period ? s.nodes.cols() : 0;
    for (Eigen::Index g = mc + 1; g + mc + 1 < last; ++g) {
      const double* w = s.nodes.col(g).data();
      bool forces_done = false;
      for (int c = 0; c < nc; ++c) {
        const ContactMode m = s.modes[std::size_t(c)];
        if (m != ContactMode::stick) {
          consider(double(int(m)) * su.field->relative_velocity(w, c) / su.vr_scale,
                   fmt::format("contact {}'s relative velocity inside segment {}", c, k), grazing);
        } else {
          if (!forces_done) su.field->forces(w, force.data());
          forces_done = true;
          const double b = su.field->bound(c);
          consider((b - std::abs(force[std::size_t(c)])) / b,
                   fmt::format("contact {}'s force against its static bound inside segment {}", c, k),
                   other);
        }
      }
    }
    // A reversal at the end of the segment (contact c from slip s to slip -s at v_r = 0) is a
    // crossing only while the force that would hold c there exceeds its bound.
    const HybridSegment& next = o.segments[(k + 1) % nk];
    const int c = changed_contact(s, next);
    if (c >= 0 && s.modes[std::size_t(c)] != ContactMode::stick && next.modes[std::size_t(c)] != ContactMode::stick) {
      std::vector<ContactMode> held = s.modes;
      held[std::size_t(c)] = ContactMode::stick;
      su.field->set_modes(held);
      su.field->forces(s.nodes.col(s.nodes.cols() - 1).data(), force.data());
      const double b = su.field->bound(c);
      consider((std::abs(force[std::size_t(c)]) - b) / b,
               fmt::format("contact {}'s required force at its reversal after segment {} against its static bound", c, k),
               CycleEvent::crossing_sliding);
    }
  }
  return out;
}

HybridSolve solve_hybrid_at(const HybridSetup& su, const HybridOrbit& guess, double param,
                            const CycleOptions& opt, int adapt_passes) {
  HybridSolve out;
  HybridSystem sys(su, guess, opt);
  HybridOrbit g = guess;
  g.param = param;
  Vec x = sys.pack(g);
  Vec extra = Vec::Zero(sys.nv());
  extra(sys.imu()) = 1.0;
  int its = 0;
  const Vec x0 = x;
  if (!sys.newton(x, extra, x0, 0.0, its, nullptr)) {
    out.message = sys.singular_
                      ? "the hybrid system is singular at this cycle: it is not isolated (a family of "
                        "cycles with a neutral direction, e.g. chain blocks whose slips may shift "
                        "against each other)"
                      : "Newton's method did not converge on the hybrid cycle";
    return out;
  }
  // The meshes adapted to the solved orbit (a slip that starts at a tangency with v_r = 0 has a
  // fast phase where the Stribeck slope drives it), then solved again.
  for (int pass = 0; pass < adapt_passes; ++pass) {
    sys.adapt(x, {});
    if (!sys.newton(x, extra, x0, 0.0, its, nullptr)) {
      out.message = "Newton's method did not converge on the hybrid cycle's adapted mesh";
      return out;
    }
  }
  out.converged = true;
  out.orbit = sys.unpack(x, guess.ncol);
  out.point = measure(sys, su, out.orbit);
  out.point.newton_iterations = its;
  return out;
}

namespace {

/// The hybrid branch as a problem of the engine's PALC march (palc.hpp).
class HybridPalc {
 public:
  using End = CycleStatus;
  HybridPalc(HybridSystem& sys, const HybridSetup& su, const CycleOptions& opt, HybridBranch& out, int ncol)
      : sys_(sys), su_(su), opt_(opt), out_(out), ncol_(ncol) {}

  bool correct(const Vec& x, const Vec& t, double h, bool, Vec& y, Vec& ty, int& its) {
    const Vec extra = (t.array() * sys_.weights().array()).matrix();
    Vec tn;
    if (!sys_.newton(y, extra, x, h, its, &tn)) return false;
    if (sys_.weighted(tn, t) < 0) tn = -tn;
    ty = tn;
    return true;
  }
  bool retry(Vec&, Vec&, int&) { return false; }
  double norm(const Vec& t) const { return std::sqrt(sys_.weighted(t, t)); }
  double cosine(const Vec& a, const Vec& b) const { return sys_.weighted(a, b) / (norm(a) * norm(b)); }
  CyclePoint point(const Vec& y, const Vec& ty, double h, int its) {
    CyclePoint p = measure(sys_, su_, sys_.unpack(y, ncol_));
    p.param_rate = ty(sys_.imu());
    p.ds = h;
    p.newton_iterations = its;
    return p;
  }
  std::array<double, 1> tests(const CyclePoint& p) const { return {p.param_rate}; }
  std::array<double, 1> noise() const { return {opt_.fold_noise}; }
  bool detect() const { return opt_.detect; }
  LocatorParams locator(double h) const { return step_locator(opt_.refine_max_iter, opt_.refine_tol, h); }
  bool watch_before_finalise(const Vec&) const { return false; }
  void finalise(Vec&, Vec&, Vec&, Vec&) {}
  CyclePoint measured(const Vec& y, const Vec& ty, double h, int its) { return point(y, ty, h, its); }

  // The parameter's end and the sequence checks between the current point x and the new y.
  std::optional<End> boundary(const Vec& x, const Vec& y, const Vec& ty, double h, bool) {
    (void)ty;
    (void)h;
    const double ms = opt_.param_scale > 0 ? opt_.param_scale : 1.0;
    const double mu0 = x(sys_.imu()) * ms, mu1 = y(sys_.imu()) * ms;
    const HybridOrbit oy = sys_.unpack(y, ncol_);
    const SequenceCheck cy = check_sequence(su_, oy);
    if (cy.value < 0) return sequence_change(x, y, cy);
    auto crossed = [&](double v) { return std::isfinite(v) && (mu0 - v) * (mu1 - v) < 0; };
    std::optional<std::pair<double, End>> end;
    if (crossed(opt_.param_end)) end = {{opt_.param_end, CycleStatus::reached_end}};
    for (double b : {opt_.param_min, opt_.param_max})
      if (crossed(b) && (!end || std::abs(b - mu0) < std::abs(end->first - mu0))) end = {{b, CycleStatus::parameter_bound}};
    if (!end) return std::nullopt;
    // The last point exactly at the end: the hybrid system at fixed mu from the chord's point.
    const double f = (end->first - mu0) / (mu1 - mu0);
    HybridOrbit guess = sys_.unpack(x + f * (y - x), ncol_);
    const HybridSolve s = solve_hybrid_at(su_, guess, end->first, opt_, 0);
    if (s.converged) {
      record(s.point, sys_.pack(s.orbit));
      out_.last_orbit = s.orbit;
    }
    out_.branch.status = end->second;
    out_.branch.message = end->second == CycleStatus::reached_end ? "" : "the parameter's valid set ends there";
    return end->second;
  }
  void record(const CyclePoint& p, const Vec& y) {
    out_.branch.points.push_back(p);
    if (opt_.on_point) opt_.on_point(p);
    if (opt_.keep_orbits) out_.branch.orbits.push_back(sys_.unpack(y, ncol_).joined());
    out_.last_orbit = sys_.unpack(y, ncol_);
  }
  const CyclePoint& recorded(std::size_t q) const { return out_.branch.points[q]; }
  std::optional<End> accepted(Vec& x, Vec& t, const CyclePoint& p) {
    if (p.period > opt_.period_max) return finish(CycleStatus::period_limit, "period above period_max");
    if (opt_.adapt_every > 0 && ++since_adapt_ >= opt_.adapt_every) {
      since_adapt_ = 0;
      sys_.adapt(x, {&t});
      t /= norm(t);
    }
    return std::nullopt;
  }
  void event(std::size_t, CyclePoint best, const Vec&, std::size_t segment, bool refined) {
    out_.branch.special.push_back({CycleEvent::fold, std::move(best), segment, refined});
  }
  End collapsed(const Vec& x, bool have_point) {
    if (!have_point) return finish(CycleStatus::start_failed, "no first hybrid cycle converged");
    return finish(CycleStatus::step_too_small,
                  "continuation step below ds_min at param " + format_double(x(sys_.imu()) * opt_.param_scale));
  }
  End out_of_steps(const Vec&) { return finish(CycleStatus::max_steps, "max_steps reached"); }

 private:
  End finish(CycleStatus s, std::string msg) {
    out_.branch.status = s;
    out_.branch.message = std::move(msg);
    return s;
  }

  // Where the check of y fails, between x (holds) and y: a secant on mu of the failing measure,
  // each trial the hybrid system at fixed mu from the chord's point.
  End sequence_change(const Vec& x, const Vec& y, const SequenceCheck& cy) {
    const double ms = opt_.param_scale > 0 ? opt_.param_scale : 1.0;
    const HybridOrbit ox = sys_.unpack(x, ncol_);
    // The measure that fails at y, followed along the step (the same sequence: the same list).
    const std::size_t q = cy.worst;
    auto value_of = [&](const SequenceCheck& c) {
      return q < c.values.size() ? c.values[q] : std::numeric_limits<double>::quiet_NaN();
    };
    const SequenceCheck cx = check_sequence(su_, ox);
    double a = 0, b = 1, fa = value_of(cx), fb = cy.value;
    HybridOrbit best = ox;
    CyclePoint best_pt;
    bool have = false;
    // Where the hybrid system turns singular at the change (a stick segment of duration 0 at a
    // tangency with v_r = 0), the trials next to it may not converge: the point before the step
    // is the change when its test is already at 1e-6.
    if (std::abs(fa) < 1e-6) {
      best_pt = measure(sys_, su_, ox);
      have = true;
    }
    double best_value = have ? std::abs(fa) : std::numeric_limits<double>::infinity();
    // The chord's direction in the march's inner product, and its length.
    const double chord = norm(y - x);
    const Vec extra = ((y - x).array() * sys_.weights().array()).matrix() / chord;
    int side = 0;
    const double mu1 = y(sys_.imu()) * ms;
    for (int it = 0; it < 60 && fa > 0 && fb < 0; ++it) {
      double c = b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      // The trial: the point at arclength c L along the chord from x, corrected under that
      // arclength condition (a fixed-parameter solve would be singular where the branch is
      // vertical in mu, as on the canard next to the paper's grazing point).
      Vec z = x + c * (y - x);
      int its = 0;
      if (!sys_.newton(z, extra, x, c * chord, its, nullptr)) break;
      const HybridOrbit oz = sys_.unpack(z, ncol_);
      const SequenceCheck cc = check_sequence(su_, oz);
      const double fc = value_of(cc);
      if (!std::isfinite(fc)) break;
      if (std::abs(fc) < best_value) {
        best_value = std::abs(fc);
        best = oz;
        best_pt = measure(sys_, su_, oz);
        best_pt.newton_iterations = its;
        have = true;
      }
      // Converged in the test, or in the position along the step (not in mu alone: on a canard the
      // parameter hardly moves while the orbit, and the test, change by O(1)).
      if (std::abs(fc) < 1e-12 || std::abs(b - a) < 1e-12) break;
      // Illinois: halve the kept end's value when the same end is replaced twice running.
      if (fc > 0) {
        a = c;
        fa = fc;
        if (side == 1) fb *= 0.5;
        side = 1;
      } else {
        b = c;
        fb = fc;
        if (side == -1) fa *= 0.5;
        side = -1;
      }
    }
    if (have) {
      best_pt.param_rate = 0;
      out_.branch.points.push_back(best_pt);
      if (opt_.on_point) opt_.on_point(best_pt);
      if (opt_.keep_orbits) out_.branch.orbits.push_back(best.joined());
      out_.last_orbit = best;
      out_.branch.special.push_back({cy.kind, best_pt, out_.branch.points.size() - 1, true});
    }
    return finish(CycleStatus::sequence_change,
                  fmt::format("the segment sequence changes near param {} ({} reaches 0)",
                              format_double(have ? best.param : mu1), cy.what));
  }

  HybridSystem& sys_;
  const HybridSetup& su_;
  const CycleOptions& opt_;
  HybridBranch& out_;
  int ncol_;
  int since_adapt_ = 0;
};

}  // namespace

HybridBranch continue_hybrid(const HybridSetup& su, const HybridOrbit& start, const CycleOptions& opt,
                             double direction) {
  const auto t0 = std::chrono::steady_clock::now();
  HybridBranch out;
  const HybridSolve first = solve_hybrid_at(su, start, start.param, opt);
  if (!first.converged) {
    out.branch.status = CycleStatus::start_failed;
    out.branch.message = "the hybrid cycle did not converge at its parameter (" + first.message + ")";
    return out;
  }
  out.branch.points.push_back(first.point);
  if (opt.on_point) opt.on_point(first.point);
  if (opt.keep_orbits) out.branch.orbits.push_back(first.orbit.joined());
  out.last_orbit = first.orbit;
  HybridSystem sys(su, first.orbit, opt);
  Vec x = sys.pack(first.orbit);
  // The first tangent: the solve's tangent with the parameter's row, oriented towards param_end.
  Vec extra = Vec::Zero(sys.nv());
  extra(sys.imu()) = 1.0;
  Vec t;
  int its = 0;
  Vec xc = x;
  if (!sys.newton(xc, extra, xc, 0.0, its, &t)) {
    out.branch.status = CycleStatus::start_failed;
    out.branch.message = "no tangent at the first hybrid cycle";
    return out;
  }
  if (direction == 0) direction = !std::isnan(opt.param_end) && opt.param_end < start.param ? -1.0 : 1.0;
  if (t(sys.imu()) * direction < 0) t = -t;
  HybridPalc problem(sys, su, opt, out, start.ncol);
  // The start is recorded: the march's first recorded point is the first step's.
  ContinuationStats stats;
  palc_continuation(problem, x, t, opt.continuation, stats);
  out.branch.steps = int(stats.steps);
  out.branch.rejected = int(stats.rejected);
  out.branch.newton_iterations = int(stats.newton_iterations);
  out.branch.last = out.last_orbit.joined();
  out.branch.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

HybridOrbit hybrid_orbit_from_simulation(const Parameters& p, const Eigen::VectorXd& w0,
                                         double period, int ntst, int ncol, double rtol,
                                         std::string& why) {
  HybridOrbit o;
  o.ncol = ncol;
  IntegrateOptions io;
  io.rtol = rtol;
  // Up to four periods: the return map's period may be a part of the mode changes' own (the
  // blocks of a chain exchanging their roles from one return to the next).
  const IntegrationResult r = integrate(p, w0, 0.0, 4.2 * period, io, StepObserver{});
  const auto& tr = r.transitions;
  if (tr.empty()) {
    why = "the simulated cycle has no change of a contact's mode";
    return o;
  }
  // The modes before the first transition: each contact's `from` at its first change, else the
  // sign of its relative velocity at w0.
  const auto cf = p.model().impl().contact_field(p);
  const int nc = cf->contacts();
  std::vector<ContactMode> before(static_cast<std::size_t>(nc), ContactMode::slip_positive);
  for (int c = 0; c < nc; ++c) {
    auto it = std::find_if(tr.begin(), tr.end(), [&](const ModeTransition& m) { return m.contact == c; });
    if (it != tr.end())
      before[std::size_t(c)] = it->from;
    else {
      const double v = cf->relative_velocity(w0.data(), c);
      before[std::size_t(c)] = v > 0 ? ContactMode::slip_positive : v < 0 ? ContactMode::slip_negative : ContactMode::stick;
    }
  }
  // One period from the first transition: up to the same transition k periods later (k = 1 .. 4,
  // the first whose segments close: the modes before it are those before the first).
  const std::size_t i0 = 0;
  std::vector<double> starts;
  for (int k = 1; k <= 4 && o.segments.empty(); ++k) {
    std::size_t i1 = tr.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = i0 + 1; i < tr.size(); ++i)
      if (tr[i].contact == tr[i0].contact && tr[i].from == tr[i0].from && tr[i].to == tr[i0].to) {
        const double d = std::abs(tr[i].t - tr[i0].t - k * period);
        if (d < best) {
          best = d;
          i1 = i;
        }
      }
    if (i1 == tr.size() || best > 1e-3 * period) continue;
    std::vector<ContactMode> modes = before;
    modes[std::size_t(tr[i0].contact)] = tr[i0].to;
    std::vector<HybridSegment> segs;
    starts.clear();
    for (std::size_t i = i0; i < i1; ++i) {
      if (i > i0) {
        if (tr[i].t - tr[i - 1].t <= 1e-12 * period) {
          why = "several contacts change their modes at one instant (not supported by the hybrid cycles)";
          return HybridOrbit{};
        }
        modes[std::size_t(tr[i].contact)] = tr[i].to;
      }
      HybridSegment sg;
      sg.modes = modes;
      sg.duration = (i + 1 < i1 ? tr[i + 1].t : tr[i1].t) - tr[i].t;
      segs.push_back(std::move(sg));
      starts.push_back(tr[i].t);
    }
    if (segs.size() >= 2 && changed_contact(segs.back(), segs.front()) == tr[i0].contact)
      o.segments = std::move(segs);
  }
  if (o.segments.empty()) {
    why = "the simulation's mode changes do not repeat within four periods of the cycle";
    return o;
  }
  const double t_stop = starts.front() + o.period();
  // Intervals: a segment where every contact sticks is a rigid motion with the belts (for the
  // belt block a polynomial of degree 1): a twentieth of ntst; the others share the rest in
  // proportion to their durations (the mesh adaptation then moves them within each segment).
  auto all_stuck = [](const HybridSegment& s) {
    return std::all_of(s.modes.begin(), s.modes.end(), [](ContactMode m) { return m == ContactMode::stick; });
  };
  double moving = 0;
  int rigid = 0;
  for (const auto& s : o.segments) {
    if (all_stuck(s))
      ++rigid;
    else
      moving += s.duration;
  }
  const int rigid_share = std::max(4, ntst / 20);
  const int left = std::max(4, ntst - rigid * rigid_share);
  for (auto& s : o.segments) {
    const int share = all_stuck(s) ? rigid_share
                                   : std::max(4, int(std::lround(double(left) * s.duration / moving)));
    s.mesh = uniform_mesh(share);
    s.nodes.resize(w0.size(), share * ncol + 1);
  }
  // The nodes from the dense output of every step (steps end at the events).
  struct Request {
    double t;
    std::size_t seg;
    Eigen::Index col;
  };
  std::vector<Request> req;
  for (std::size_t k = 0; k < o.segments.size(); ++k) {
    const HybridSegment& s = o.segments[k];
    const Eigen::Index cols = s.nodes.cols();
    for (Eigen::Index g = 0; g < cols; ++g)
      req.push_back({starts[k] + s.duration * double(g) / double(cols - 1), k, g});
  }
  std::stable_sort(req.begin(), req.end(), [](const Request& a, const Request& b) { return a.t < b.t; });
  std::size_t next = 0;
  auto observer = [&](const StepView& v) {
    const double te = v.dense.t0 + v.dense.h;
    for (; next < req.size(); ++next) {
      if (req[next].t > te) break;
      const double th = v.dense.h > 0 ? std::clamp((req[next].t - v.dense.t0) / v.dense.h, 0.0, 1.0) : 1.0;
      o.segments[req[next].seg].nodes.col(req[next].col) = v.dense.at_theta(th);
    }
    return true;
  };
  const IntegrationResult r2 = integrate(p, w0, 0.0, t_stop, io, observer);
  for (; next < req.size(); ++next) o.segments[req[next].seg].nodes.col(req[next].col) = r2.w;
  o.param = 0;  // set by the caller
  return o;
}

}  // namespace stickslip
