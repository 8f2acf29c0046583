#include <Eigen/LU>
#include "stickslip/bifurcation/collocation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

namespace {
// lagrange_values into l (of size m + 1): the loops that sample a polynomial many times (the
// crossings, the extrema, remeshing) reuse one buffer instead of allocating per sample.
void lagrange_into(int m, double tau, Eigen::VectorXd& l) {
  for (int i = 0; i <= m; ++i) {
    double v = 1;
    for (int r = 0; r <= m; ++r)
      if (r != i) v *= (tau - double(r) / m) / (double(i - r) / m);
    l(i) = v;
  }
}
}  // namespace

Eigen::VectorXd lagrange_values(int m, double tau) {
  Eigen::VectorXd l(m + 1);
  lagrange_into(m, tau, l);
  return l;
}

Eigen::VectorXd lagrange_derivatives(int m, double tau) {
  // d/dtau prod_(r != i) (tau - tau_r) / (tau_i - tau_r) = sum_(s != i) prod_(r != i, s) ...
  Eigen::VectorXd d(m + 1);
  for (int i = 0; i <= m; ++i) {
    double denom = 1;
    for (int r = 0; r <= m; ++r)
      if (r != i) denom *= double(i - r) / m;
    double sum = 0;
    for (int s = 0; s <= m; ++s) {
      if (s == i) continue;
      double prod = 1;
      for (int r = 0; r <= m; ++r)
        if (r != i && r != s) prod *= tau - double(r) / m;
      sum += prod;
    }
    d(i) = sum / denom;
  }
  return d;
}

CollocationTables collocation_tables(int m) {
  if (m < 2 || m > 7)
    throw InputError("collocation degree ncol " + std::to_string(m) +
                     " is out of range (allowed: 2..7)");
  CollocationTables t;
  t.m = m;
  // Golub-Welsch: the Gauss-Legendre points on [-1, 1] are the eigenvalues of the Jacobi matrix
  // with off-diagonal k / sqrt(4k^2 - 1); the weights are 2 (first eigenvector component)^2.
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(m, m);
  for (int k = 1; k < m; ++k) jac(k, k - 1) = jac(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(jac);
  t.gauss.resize(m);
  t.gauss_weights.resize(m);
  for (int k = 0; k < m; ++k) {
    t.gauss(k) = 0.5 * (es.eigenvalues()(k) + 1.0);
    t.gauss_weights(k) = es.eigenvectors()(0, k) * es.eigenvectors()(0, k);  // 2 v^2 / 2
  }
  t.lval.resize(m, m + 1);
  t.lder.resize(m, m + 1);
  for (int k = 0; k < m; ++k) {
    t.lval.row(k) = lagrange_values(m, t.gauss(k)).transpose();
    t.lder.row(k) = lagrange_derivatives(m, t.gauss(k)).transpose();
  }
  // Integral of l_i: Gauss with m points is exact for degree 2m - 1 >= m.
  t.node_weights = t.lval.transpose() * t.gauss_weights;
  // Butcher matrix A_ik = integral over [0, c_i] of the Lagrange basis L_k on the Gauss points
  // (m-point Gauss quadrature on [0, c_i]: exact for L_k's degree m - 1).
  auto basis = [&](int k, double s) {
    double r = 1;
    for (int l = 0; l < m; ++l)
      if (l != k) r *= (s - t.gauss[l]) / (t.gauss[k] - t.gauss[l]);
    return r;
  };
  t.gauss_butcher.resize(m, m);
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < m; ++k) {
      double sum = 0;
      for (int q = 0; q < m; ++q) sum += t.gauss_weights[q] * basis(k, t.gauss[i] * t.gauss[q]);
      t.gauss_butcher(i, k) = t.gauss[i] * sum;
    }
  return t;
}

std::vector<double> uniform_mesh(int ntst) {
  std::vector<double> mesh(ntst + 1);
  for (int j = 0; j <= ntst; ++j) mesh[j] = double(j) / ntst;
  return mesh;
}

namespace {
int find_interval(const std::vector<double>& mesh, double t) {
  const int ntst = int(mesh.size()) - 1;
  const auto it = std::upper_bound(mesh.begin(), mesh.end(), t);
  return std::clamp(int(it - mesh.begin()) - 1, 0, ntst - 1);
}

// evaluate_piecewise into u (sized), with l (m + 1) as the basis buffer: no allocation.
void evaluate_into(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes, int m, double t,
                   Eigen::VectorXd& l, Eigen::VectorXd& u) {
  const int j = find_interval(mesh, t);
  const double h = mesh[j + 1] - mesh[j];
  lagrange_into(m, (t - mesh[j]) / h, l);
  u.noalias() = nodes.middleCols(j * m, m + 1) * l;
}
}  // namespace

Eigen::VectorXd evaluate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                   int m, double t) {
  Eigen::VectorXd l(m + 1), u(nodes.rows());
  evaluate_into(mesh, nodes, m, t, l, u);
  return u;
}

Eigen::MatrixXd interpolate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                      int m, const std::vector<double>& new_mesh) {
  const int ntst = int(new_mesh.size()) - 1;
  Eigen::MatrixXd out(nodes.rows(), ntst * m + 1);
  Eigen::VectorXd l(m + 1), u(nodes.rows());
  for (int j = 0; j < ntst; ++j)
    for (int i = 0; i < m; ++i) {
      const double t = new_mesh[j] + (new_mesh[j + 1] - new_mesh[j]) * double(i) / m;
      evaluate_into(mesh, nodes, m, t, l, u);
      out.col(j * m + i) = u;
    }
  out.col(ntst * m) = nodes.col(nodes.cols() - 1);
  return out;
}

namespace {
// The error density per interval (file comment): the (1/(m+1))-th power of the (m+1)-th derivative
// estimated from the jumps of the m-th derivative at the mesh points. A jump flagged in `skip`
// (at a crossing, or at the ends of an interval that holds one) measures the kink, not the
// interpolation error: it is replaced by the nearest unflagged jumps on either side (the larger).
std::vector<double> error_density(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                  int m, const std::vector<char>& skip) {
  const int ntst = int(mesh.size()) - 1;
  // m-th derivative on interval j: m-th forward difference of the nodes over (h/m)^m.
  std::vector<double> binom(m + 1, 1.0);
  for (int i = 1; i <= m; ++i) binom[i] = binom[i - 1] * (m - i + 1) / i;
  Eigen::MatrixXd dm(nodes.rows(), ntst);
  for (int j = 0; j < ntst; ++j) {
    Eigen::VectorXd diff = Eigen::VectorXd::Zero(nodes.rows());
    for (int i = 0; i <= m; ++i)
      diff += (((m - i) % 2) ? -1.0 : 1.0) * binom[i] * nodes.col(j * m + i);
    dm.col(j) = diff / std::pow((mesh[j + 1] - mesh[j]) / m, m);
  }
  // (m+1)-th derivative at mesh point j (between intervals j-1 and j, periodic).
  std::vector<double> jump(ntst);
  for (int j = 0; j < ntst; ++j) {
    const int jm = (j + ntst - 1) % ntst;
    const double hl = mesh[jm + 1] - mesh[jm], hr = mesh[j + 1] - mesh[j];
    jump[j] = (dm.col(j) - dm.col(jm)).norm() / (0.5 * (hl + hr));
  }
  if (!skip.empty()) {
    std::vector<double> filled = jump;
    for (int j = 0; j < ntst; ++j) {
      if (!skip[j]) continue;
      double best = 0;
      for (int dir : {-1, 1})
        for (int d = 1; d < ntst; ++d) {
          const int q = ((j + dir * d) % ntst + ntst) % ntst;
          if (!skip[q]) {
            best = std::max(best, jump[q]);
            break;
          }
        }
      filled[j] = best;
    }
    jump = filled;
  }
  std::vector<double> density(ntst);
  for (int j = 0; j < ntst; ++j)
    density[j] = std::pow(0.5 * (jump[j] + jump[(j + 1) % ntst]), 1.0 / (m + 1));
  return density;
}
}  // namespace

std::vector<double> adapted_mesh(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                 int m, int new_ntst, double floor) {
  const int ntst = int(mesh.size()) - 1;
  const std::vector<double> density = error_density(mesh, nodes, m, {});
  double mean = 0;
  for (int j = 0; j < ntst; ++j) mean += density[j] * (mesh[j + 1] - mesh[j]);
  if (!(mean > 0) || !std::isfinite(mean)) return uniform_mesh(new_ntst);
  std::vector<double> cum(ntst + 1, 0.0);
  for (int j = 0; j < ntst; ++j)
    cum[j + 1] = cum[j] + (density[j] + floor * mean) * (mesh[j + 1] - mesh[j]);
  std::vector<double> out(new_ntst + 1);
  out[0] = 0;
  out[new_ntst] = 1;
  int j = 0;
  for (int k = 1; k < new_ntst; ++k) {
    const double target = cum[ntst] * k / new_ntst;
    while (j < ntst - 1 && cum[j + 1] < target) ++j;
    const double frac = (target - cum[j]) / (cum[j + 1] - cum[j]);
    out[k] = mesh[j] + frac * (mesh[j + 1] - mesh[j]);
  }
  return out;
}

std::vector<double> adapted_mesh(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                 int m, int new_ntst, double floor,
                                 const std::vector<double>& kinks) {
  // Piece boundaries: 0, the crossings (at least 1e-12 apart), 1.
  std::vector<double> b{0.0};
  for (const double k : kinks)
    if (k > b.back() + 1e-12 && k < 1 - 1e-12) b.push_back(k);
  b.push_back(1.0);
  const int pieces = int(b.size()) - 1;
  if (pieces == 1 || 4 * (pieces - 1) > new_ntst)
    return adapted_mesh(mesh, nodes, m, new_ntst, floor);
  const int ntst = int(mesh.size()) - 1;
  // Jumps that measure a kink: at a crossing on a mesh point (the intervals beside it are smooth),
  // else at both ends of the interval that holds the crossing (its m-th derivative is spoilt).
  std::vector<char> skip(ntst, 0);
  for (int q = 1; q < pieces; ++q) {
    const int j = find_interval(mesh, b[q]);
    const double h = mesh[j + 1] - mesh[j];
    if (b[q] - mesh[j] <= 1e-9 * h) {
      skip[j] = 1;
    } else if (mesh[j + 1] - b[q] <= 1e-9 * h) {
      skip[(j + 1) % ntst] = 1;
    } else {
      skip[j] = 1;
      skip[(j + 1) % ntst] = 1;
    }
  }
  const std::vector<double> density = error_density(mesh, nodes, m, skip);
  double mean = 0;
  for (int j = 0; j < ntst; ++j) mean += density[j] * (mesh[j + 1] - mesh[j]);
  std::vector<double> cum(ntst + 1, 0.0);
  const double flat = (mean > 0 && std::isfinite(mean)) ? floor * mean : 1.0;
  for (int j = 0; j < ntst; ++j) {
    const double d = (mean > 0 && std::isfinite(mean)) ? density[j] : 0.0;
    cum[j + 1] = cum[j] + (d + flat) * (mesh[j + 1] - mesh[j]);
  }
  // The cumulative density and its inverse (piecewise linear on the old mesh).
  auto cdf = [&](double t) {
    const int j = find_interval(mesh, t);
    return cum[j] + (cum[j + 1] - cum[j]) * (t - mesh[j]) / (mesh[j + 1] - mesh[j]);
  };
  auto inverse = [&](double c) {
    int j = int(std::lower_bound(cum.begin(), cum.end(), c) - cum.begin()) - 1;
    j = std::clamp(j, 0, ntst - 1);
    return mesh[j] + (c - cum[j]) / (cum[j + 1] - cum[j]) * (mesh[j + 1] - mesh[j]);
  };
  // Intervals per piece: a minimum each, the rest by largest remainders of the mass shares. The
  // minimum is 3 where the mesh is large enough (2 interior jumps, so that a short piece, e.g. a
  // stick phase, has a density of its own in the next adaptation), else 1.
  std::vector<double> mass(pieces);
  for (int q = 0; q < pieces; ++q) mass[q] = cdf(b[q + 1]) - cdf(b[q]);
  const int least = 6 * pieces <= new_ntst ? 3 : 1;
  const int spare = new_ntst - least * pieces;
  std::vector<int> count(pieces, least);
  std::vector<std::pair<double, int>> remainder;
  int given = 0;
  for (int q = 0; q < pieces; ++q) {
    const double share = mass[q] / cum[ntst] * spare;
    const int whole = int(share);
    count[q] += whole;
    given += whole;
    remainder.push_back({share - whole, q});
  }
  std::sort(remainder.begin(), remainder.end(), [](const auto& a, const auto& c) {
    return a.first != c.first ? a.first > c.first : a.second < c.second;
  });
  for (int r = 0; r < spare - given; ++r) ++count[remainder[std::size_t(r)].second];
  std::vector<double> out{0.0};
  out.reserve(std::size_t(new_ntst) + 1);
  for (int q = 0; q < pieces; ++q) {
    const double c0 = cdf(b[q]);
    for (int k = 1; k < count[q]; ++k) out.push_back(inverse(c0 + mass[q] * k / count[q]));
    out.push_back(b[q + 1]);
  }
  return out;
}

std::vector<double> switching_crossings(const std::vector<double>& mesh,
                                        const Eigen::MatrixXd& nodes, int m,
                                        const SwitchingValues& g, std::vector<int>* which) {
  std::vector<std::pair<double, int>> out;
  const int ntst = int(mesh.size()) - 1;
  const int per = 4 * m;
  std::vector<Eigen::VectorXd> basis(per + 1);
  for (int s = 0; s <= per; ++s) basis[s] = lagrange_values(m, double(s) / per);
  Eigen::VectorXd g0, g1, gc, last;
  Eigen::VectorXd u(nodes.rows()), l(m + 1);  // the sample and its basis, reused
  for (int j = 0; j < ntst; ++j) {
    const auto block = nodes.middleCols(j * m, m + 1);
    u.noalias() = block * basis[0];
    g(u, g0);
    // A crossing exactly on the mesh point (an anchor of a segmented orbit: g there is ~1e-19):
    // the two intervals' polynomials evaluate the shared node to rounding, possibly with
    // opposite signs, so neither interval sees a change of sign. Compare across the mesh point.
    if (j > 0)
      for (Eigen::Index c = 0; c < g0.size(); ++c)
        if ((last(c) < 0) != (g0(c) < 0)) out.push_back({mesh[j], int(c)});
    for (int s = 1; s <= per; ++s) {
      u.noalias() = block * basis[s];
      g(u, g1);
      for (Eigen::Index c = 0; c < g1.size(); ++c) {
        if ((g0(c) < 0) == (g1(c) < 0)) continue;
        // Bisection on the interval's polynomial: tau in [a, b] of this sample pair.
        double a = double(s - 1) / per, bb = double(s) / per;
        const bool left_negative = g0(c) < 0;
        for (int it = 0; it < 60 && bb - a > 1e-17; ++it) {
          const double mid = 0.5 * (a + bb);
          lagrange_into(m, mid, l);
          u.noalias() = block * l;
          g(u, gc);
          if ((gc(c) < 0) == left_negative)
            a = mid;
          else
            bb = mid;
        }
        const double t = mesh[j] + (mesh[j + 1] - mesh[j]) * 0.5 * (a + bb);
        if (t > 0 && t < 1) out.push_back({t, int(c)});
      }
      std::swap(g0, g1);
    }
    last = g0;  // the interval's value at its end (after the swap)
  }
  std::sort(out.begin(), out.end());
  // One crossing found from both sides of a mesh point (a value of exactly 0 there).
  out.erase(std::unique(out.begin(), out.end(),
                        [](const auto& a, const auto& c) {
                          return a.second == c.second && std::abs(a.first - c.first) < 1e-14;
                        }),
            out.end());
  std::vector<double> times;
  if (which) which->clear();
  for (const auto& [t, c] : out) {
    times.push_back(t);
    if (which) which->push_back(c);
  }
  return times;
}

std::vector<double> snap_mesh(const std::vector<double>& mesh, const std::vector<double>& kinks,
                              double* moved, std::vector<int>* anchors) {
  const int ntst = int(mesh.size()) - 1;
  // The mesh point that goes onto each crossing: the previous anchors when there are as many (the
  // crossings moved, perhaps by more than an interval), else the nearest free interior point.
  std::vector<int> pick(kinks.size(), -1);
  // Anchors are trusted only for moves well below the gaps between the crossings (cyclic) and a
  // twentieth of the period: a crossing that wrapped around t = 0, or a set of crossings that
  // changed, would otherwise drag the mesh across the orbit.
  bool trust = anchors && anchors->size() == kinks.size() && !kinks.empty();
  if (trust) {
    double gap = 1.0 - kinks.back() + kinks.front();
    for (std::size_t i = 1; i < kinks.size(); ++i) gap = std::min(gap, kinks[i] - kinks[i - 1]);
    for (std::size_t i = 0; i < kinks.size() && trust; ++i) {
      const int q = (*anchors)[i];
      trust = q > 0 && q < ntst && std::abs(mesh[q] - kinks[i]) <= std::min(0.5 * gap, 0.05);
    }
  }
  if (trust) {
    pick = *anchors;
  } else {
    std::vector<char> used(mesh.size(), 0);
    used[0] = used[std::size_t(ntst)] = 1;  // t = 0 and 1 stay (the periodicity condition)
    for (std::size_t i = 0; i < kinks.size(); ++i) {
      const double k = kinks[i];
      const int j = find_interval(mesh, k);
      const int near = (k - mesh[j] <= mesh[j + 1] - k) ? j : j + 1;
      const int other = near == j ? j + 1 : j;
      pick[i] = !used[std::size_t(near)] ? near : (!used[std::size_t(other)] ? other : -1);
      if (pick[i] >= 0) used[std::size_t(pick[i])] = 1;
    }
  }
  // Knots of a monotone piecewise-linear map of [0, 1] onto itself: 0 -> 0, mesh[pick] -> kink,
  // 1 -> 1 (pairs out of order in either coordinate are dropped). Every mesh point is mapped, so
  // each smooth piece keeps its intervals and their proportions.
  std::vector<double> from{0.0}, to{0.0};
  std::vector<int> kept;
  double largest = 0;
  for (std::size_t i = 0; i < kinks.size(); ++i) {
    const int q = pick[i];
    if (q <= 0 || q >= ntst || !(mesh[q] > from.back()) || !(kinks[i] > to.back()) ||
        !(kinks[i] < 1.0))
      continue;
    from.push_back(mesh[q]);
    to.push_back(kinks[i]);
    kept.push_back(q);
    largest = std::max(largest, std::abs(mesh[q] - kinks[i]));
  }
  from.push_back(1.0);
  to.push_back(1.0);
  std::vector<double> out(mesh.size());
  std::size_t seg = 0;
  for (int g = 0; g <= ntst; ++g) {
    const double t = mesh[g];
    while (seg + 2 < from.size() && t > from[seg + 1]) ++seg;
    out[g] = to[seg] + (to[seg + 1] - to[seg]) * (t - from[seg]) / (from[seg + 1] - from[seg]);
  }
  for (std::size_t i = 0; i < kept.size(); ++i) out[kept[i]] = to[i + 1];  // exactly on them
  out[0] = 0.0;
  out[std::size_t(ntst)] = 1.0;
  if (moved) *moved = largest;
  if (anchors) *anchors = kept;
  return out;
}

std::vector<double> halved_mesh(const std::vector<double>& mesh, const std::vector<double>& kinks) {
  std::vector<double> out;
  const int ntst = int(mesh.size()) - 1;
  for (int j = 0; j < ntst; j += 2) out.push_back(mesh[j]);
  out.push_back(1.0);
  return snap_mesh(out, kinks, nullptr, nullptr);
}

Eigen::VectorXd node_integration_weights(const std::vector<double>& mesh,
                                         const CollocationTables& tab) {
  const int ntst = int(mesh.size()) - 1, m = tab.m;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(ntst * m + 1);
  for (int j = 0; j < ntst; ++j)
    w.segment(j * m, m + 1) += (mesh[j + 1] - mesh[j]) * tab.node_weights;
  return w;
}

Eigen::MatrixXd piecewise_extrema(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                  int m, Eigen::MatrixXd* where) {
  const int ntst = int(mesh.size()) - 1;
  const int per = 4 * m;
  const int samples = ntst * per;
  const Eigen::Index dim = nodes.rows();
  // Sample values at local points s/per of each interval.
  std::vector<Eigen::VectorXd> basis(per);
  for (int s = 0; s < per; ++s) basis[s] = lagrange_values(m, double(s) / per);
  Eigen::MatrixXd vals(dim, samples);
  std::vector<double> times(samples);
  for (int j = 0; j < ntst; ++j)
    for (int s = 0; s < per; ++s) {
      vals.col(j * per + s) = nodes.middleCols(j * m, m + 1) * basis[s];
      times[j * per + s] = mesh[j] + (mesh[j + 1] - mesh[j]) * double(s) / per;
    }
  Eigen::MatrixXd out(dim, 2);
  Eigen::VectorXd l(m + 1), u(dim);  // buffers of the golden-section search
  if (where) where->resize(dim, 2);
  for (Eigen::Index c = 0; c < dim; ++c)
    for (int which = 0; which < 2; ++which) {
      const double sign = which == 0 ? 1.0 : -1.0;
      Eigen::Index best = 0;
      (sign * vals.row(c)).maxCoeff(&best);
      // Golden-section search of the polynomial on the two sample intervals around the best
      // sample (the extremum is interior there; the value error is then ~ (width / phi^40)^2).
      const int b = int(best), bl = (b + samples - 1) % samples, br = (b + 1) % samples;
      double lo = times[bl], hi = times[br];
      if (bl > b) lo -= 1.0;
      if (br < b) hi += 1.0;
      auto value = [&](double t) {
        evaluate_into(mesh, nodes, m, t - std::floor(t), l, u);
        return sign * u(c);
      };
      constexpr double invphi = 0.6180339887498949;
      double t1 = hi - invphi * (hi - lo), t2 = lo + invphi * (hi - lo);
      double f1 = value(t1), f2 = value(t2);
      for (int it = 0; it < 40; ++it) {
        if (f1 > f2) {
          hi = t2; t2 = t1; f2 = f1; t1 = hi - invphi * (hi - lo); f1 = value(t1);
        } else {
          lo = t1; t1 = t2; f1 = f2; t2 = lo + invphi * (hi - lo); f2 = value(t2);
        }
      }
      const double best_value = std::max({sign * vals(c, b), f1, f2});
      out(c, which) = sign * best_value;
      if (where) {
        const double t = best_value == f1 ? t1 : best_value == f2 ? t2 : times[std::size_t(b)];
        (*where)(c, which) = t - std::floor(t);
      }
    }
  return out;
}

Eigen::MatrixXd interval_transfer(const Eigen::MatrixXd& block, int dim) {
  const Eigen::Index mi = block.cols() - dim;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(block.rightCols(mi));
  return -lu.solve(block.leftCols(dim)).bottomRows(dim);
}

}  // namespace stickslip
