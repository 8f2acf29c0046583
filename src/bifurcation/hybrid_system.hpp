// The collocation system of one segment sequence of a hybrid periodic orbit (bifurcation/
// hybrid_cycles.hpp has the equations): its unknowns, Newton solve, mesh adaptation and the
// multipliers with the saltation matrices, and the measures of a converged orbit. A private
// header of src/bifurcation/hybrid_cycles.cpp (single solves, the sequence checks) and
// hybrid_continuation.cpp (the branch on the engine's PALC march).
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <initializer_list>
#include <limits>
#include <optional>

#include "stickslip/bifurcation/collocation.hpp"
#include "stickslip/bifurcation/hybrid_cycles.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip::hybrid_detail {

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
      // A forced field's time does not come back: over the period it advances by k T_f(mu) (the
      // parameter's column by the differences below, through T_f).
      if (k == S_ - 1 && su_.time_state >= 0)
        r(row + su_.time_state) -= su_.period_multiple * su_.forced_period(x(imu()) * ms_, nullptr) /
                                   scale_[su_.time_state];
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

  /// Monodromy matrix, multipliers and the zero count at the unscaled orbit o. A segment of
  /// duration 0 (vanished_fraction of the period or less: the located point of a change where it
  /// vanishes) is left out with its two transitions, the saltation at the end of the segment
  /// before it taken into the one after it (none where their modes are equal): the multipliers
  /// of the new sequence, the limit from its side. Through the vanished segment the saltations divide by
  /// the rate of an event function that is tangent there (v_r at a graze, the force at its
  /// bound at a slip excursion's birth): 1.9e6 on Den Hartog's oscillator.
  void multipliers(const HybridOrbit& o, CyclePoint& pt) {
    set_param(o.param);
    Mat mono = Mat::Identity(n_, n_);
    Vec f(n_), fm(n_), fp(n_);
    Mat jac(n_, n_);
    const double vanish = vanished_fraction * o.period();
    for (int k = 0; k < S_; ++k) {
      const HybridSegment& s = o.segments[std::size_t(k)];
      if (s.duration <= vanish) continue;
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
      // Saltation at the end of segment k, into the next segment that has not vanished.
      int next = (k + 1) % S_;
      for (int skipped = 0; skipped < S_ && o.segments[std::size_t(next)].duration <= vanish; ++skipped)
        next = (next + 1) % S_;
      if (next != (k + 1) % S_ && o.segments[std::size_t(next)].modes == s.modes) continue;
      const Vec ue = s.nodes.col(s.nodes.cols() - 1);
      su_.field->field(ue.data(), fm.data());
      su_.field->set_modes(o.segments[std::size_t(next)].modes);
      su_.field->field(ue.data(), fp.data());
      su_.field->set_modes(s.modes);
      const Vec grad = event_gradient(k, ue);
      const double denom = grad.dot(fm);
      Mat salt = Mat::Identity(n_, n_);
      if (denom != 0.0) salt += (fp - fm) * grad.transpose() / denom;
      mono = salt * mono;
    }
    // A forced field: the time's row of M is e_t (every field has dt/dt = 1, the saltations leave
    // it), so M's eigenvalues are 1 (the time's) and those of the other states' block: the
    // response's multipliers, without a trivial one.
    const bool forced = su_.time_state >= 0;
    const int nm = forced ? n_ - 1 : n_;
    Mat red = mono;
    if (forced) {
      red.resize(nm, nm);
      for (int a = 0, ra = 0; a < n_; ++a) {
        if (a == su_.time_state) continue;
        for (int b = 0, rb = 0; b < n_; ++b)
          if (b != su_.time_state) red(ra, rb++) = mono(a, b);
        ++ra;
      }
    }
    Eigen::EigenSolver<Mat> es(red);
    std::vector<std::complex<double>> ev(static_cast<std::size_t>(nm));
    for (int i = 0; i < nm; ++i) ev[std::size_t(i)] = es.eigenvalues()(i);
    std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    const Eigen::JacobiSVD<Mat> svd(red);
    const Vec sv = svd.singularValues();
    int zeros = 0;
    for (int i = 0; i < nm; ++i)
      if (sv[i] <= 1e-10 * sv[0]) ++zeros;
    for (int i = 0; i < zeros; ++i) ev[std::size_t(nm - 1 - i)] = 0.0;
    pt.multipliers = ev;
    pt.zero_multipliers = zeros;
    int trivial = -1;
    if (!forced) {
      trivial = 0;
      for (int i = 1; i < nm; ++i)
        if (std::abs(ev[std::size_t(i)] - 1.0) < std::abs(ev[std::size_t(trivial)] - 1.0)) trivial = i;
    }
    pt.trivial = trivial;
    pt.trivial_error = trivial >= 0 ? std::abs(ev[std::size_t(trivial)] - 1.0) : 0.0;
    pt.stable = true;
    for (int i = 0; i < nm; ++i)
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
    a.makeCompressed();
    // The symbolic analysis (COLAMD ordering, elimination tree) again only where the pattern
    // changed: from one Newton iteration, step and locator trial to the next the matrix keeps its
    // nonzeros (the same sequence and mesh), and the analysis was a fifth of the factorisation's
    // time on the Coulomb belt's branch.
    const bool same = analysed_ && std::size_t(a.nonZeros()) == pattern_inner_.size() &&
                      std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, pattern_outer_.begin()) &&
                      std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), pattern_inner_.begin());
    if (!same) {
      lu_.analyzePattern(a);
      pattern_outer_.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
      pattern_inner_.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
      analysed_ = true;
    }
    lu_.factorize(a);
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
  bool analysed_ = false;                     // lu_ holds the analysis of the pattern below
  std::vector<int> pattern_outer_, pattern_inner_;  // the analysed matrix's column starts and rows

 public:
  /// The last Newton failed with its residual at rounding level and its steps of order 1: the
  /// orbit is not isolated (a neutral direction), not merely a bad guess.
  bool singular_ = false;
};

/// The measures of a converged orbit: period, extrema, segments, multipliers.
inline CyclePoint measure(HybridSystem& sys, const HybridSetup& su, const HybridOrbit& o) {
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

}  // namespace stickslip::hybrid_detail
