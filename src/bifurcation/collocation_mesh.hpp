// The mesh of the collocation problem (collocation_problem.hpp): mesh points, the anchors on the
// crossings that follow the state's anchor positions, interpolation onto a new mesh, adaptation
// and the alignment of the mesh on the orbit's crossings.
#pragma once

#include "collocation_problem.hpp"

namespace stickslip {

namespace detail {

template <int N>
inline void CollocationProblem<N>::set_mesh(std::vector<double> mesh, std::vector<int> anchors,
                                            std::vector<int> events) {
  mesh_ = std::move(mesh);
  if (!follows_kinks() || events.size() != anchors.size()) anchors.clear();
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

template <int N>
inline bool CollocationProblem<N>::sync(const Vec& x) const {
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

template <int N>
inline void CollocationProblem<N>::drop_anchors(std::initializer_list<Vec*> carried) {
  if (ns() == 0) return;
  if (carried.size() > 0) sync(**carried.begin());
  const int n = nb();
  for (Vec* v : carried)
    if (v->size() == nv()) *v = v->head(n).eval();
  set_mesh(mesh_);
}

template <int N>
inline PeriodicOrbit CollocationProblem<N>::orbit(const Vec& x) const {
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

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::pack(const Eigen::MatrixXd& unscaled_nodes,
                                                                       double period, double param) const {
  Vec x(nv());
  for (int g = 0; g < nodes(); ++g)
    for (int c = 0; c < nn(); ++c) x(g * nn() + c) = unscaled_nodes(c, g) / scale_[c];
  x(it()) = period;
  x(imu()) = param;
  for (int k = 0; k < ns(); ++k) x(nb() + k) = mesh_[anchors_[k]];
  return x;
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::remesh(const Vec& x,
                                                                         const std::vector<double>& new_mesh,
                                                                         const std::vector<int>& new_anchors) const {
  sync(x);
  Vec out = interpolated(x, new_mesh, int(new_anchors.size()));
  const Eigen::Index n0 = out.size() - Eigen::Index(new_anchors.size());
  for (std::size_t k = 0; k < new_anchors.size(); ++k) out(n0 + Eigen::Index(k)) = new_mesh[std::size_t(new_anchors[k])];
  return out;
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::remesh_tangent(const Vec& t,
                                                                                 const std::vector<double>& new_mesh,
                                                                                 int segments) const {
  Vec out = interpolated(t, new_mesh, segments);
  if (segments == ns() && t.size() == nv()) out.tail(segments) = t.tail(segments);
  return out;
}

template <int N>
inline void CollocationProblem<N>::adapt(Vec& x, std::initializer_list<Vec*> tangents) {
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

template <int N>
inline std::vector<double> CollocationProblem<N>::crossings(const Vec& x, std::vector<int>* which) const {
  if (which) which->clear();
  if (!follows_kinks()) return {};
  const PeriodicOrbit o = orbit(x);
  const double mu = o.param;
  return switching_crossings(o.mesh, o.nodes, m_, [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
    opt_.switching(w, mu, g);
  }, which);
}

template <int N>
inline std::vector<double> CollocationProblem<N>::kinks(const Vec& x, std::vector<int>* which) const {
  if (ns() == 0) return crossings(x, which);
  sync(x);
  std::vector<double> k;
  for (int q : anchors_) k.push_back(mesh_[q]);
  if (which) *which = events_;
  return k;
}

template <int N>
inline bool CollocationProblem<N>::anchored_on(const Vec& x, const std::vector<double>& k,
                                               const std::vector<int>& which) const {
  if (int(k.size()) != ns() || which != events_) return false;
  sync(x);
  for (int i = 0; i < ns(); ++i)
    if (std::abs(mesh_[anchors_[i]] - k[i]) > opt_.kink_tol) return false;
  return true;
}

template <int N>
inline int CollocationProblem<N>::align(Vec& x, std::vector<double> k, std::vector<int> which,
                                        std::initializer_list<Vec*> states,
                                        std::initializer_list<Vec*> tangents, int& crossings,
                                        double& offset) {
  crossings = int(k.size());
  offset = 0;
  if (!follows_kinks()) return 0;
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

template <int N>
inline int CollocationProblem<N>::align(Vec& x, int& crossings, double& offset) {
  std::vector<int> which;
  const std::vector<double> k = this->crossings(x, &which);
  return align(x, k, which, {}, {}, crossings, offset);
}

template <int N>
inline typename CollocationProblem<N>::Vec CollocationProblem<N>::interpolated(const Vec& v,
                                                                               const std::vector<double>& new_mesh,
                                                                               int segments) const {
  const Eigen::MatrixXd nd = interpolate_piecewise(mesh_, Eigen::MatrixXd(nodes_of(v)), m_, new_mesh);
  Vec out = Vec::Zero(nd.size() + 2 + segments);
  out.head(nd.size()) = Eigen::Map<const Vec>(nd.data(), nd.size());
  out(nd.size()) = v(it());
  out(nd.size() + 1) = v(imu());
  return out;
}

template <int N>
inline std::vector<int> CollocationProblem<N>::points_on(const std::vector<double>& mesh,
                                                         const std::vector<double>& k) {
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

template <int N>
inline double CollocationProblem<N>::off_mesh(const std::vector<double>& k) const {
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

}  // namespace detail

}  // namespace stickslip
