#include <Eigen/LU>
#include "stickslip/bifurcation/collocation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

Eigen::VectorXd lagrange_values(int m, double tau) {
  Eigen::VectorXd l(m + 1);
  for (int i = 0; i <= m; ++i) {
    double v = 1;
    for (int r = 0; r <= m; ++r)
      if (r != i) v *= (tau - double(r) / m) / (double(i - r) / m);
    l(i) = v;
  }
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
}  // namespace

Eigen::VectorXd evaluate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                   int m, double t) {
  const int j = find_interval(mesh, t);
  const double h = mesh[j + 1] - mesh[j];
  const Eigen::VectorXd l = lagrange_values(m, (t - mesh[j]) / h);
  return nodes.middleCols(j * m, m + 1) * l;
}

Eigen::MatrixXd interpolate_piecewise(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                      int m, const std::vector<double>& new_mesh) {
  const int ntst = int(new_mesh.size()) - 1;
  Eigen::MatrixXd out(nodes.rows(), ntst * m + 1);
  for (int j = 0; j < ntst; ++j)
    for (int i = 0; i < m; ++i) {
      const double t = new_mesh[j] + (new_mesh[j + 1] - new_mesh[j]) * double(i) / m;
      out.col(j * m + i) = evaluate_piecewise(mesh, nodes, m, t);
    }
  out.col(ntst * m) = nodes.col(nodes.cols() - 1);
  return out;
}

std::vector<double> adapted_mesh(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                 int m, int new_ntst, double floor) {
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
  std::vector<double> density(ntst);
  double mean = 0;
  for (int j = 0; j < ntst; ++j) {
    density[j] = std::pow(0.5 * (jump[j] + jump[(j + 1) % ntst]), 1.0 / (m + 1));
    mean += density[j] * (mesh[j + 1] - mesh[j]);
  }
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

Eigen::VectorXd node_integration_weights(const std::vector<double>& mesh,
                                         const CollocationTables& tab) {
  const int ntst = int(mesh.size()) - 1, m = tab.m;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(ntst * m + 1);
  for (int j = 0; j < ntst; ++j)
    w.segment(j * m, m + 1) += (mesh[j + 1] - mesh[j]) * tab.node_weights;
  return w;
}

Eigen::MatrixXd piecewise_extrema(const std::vector<double>& mesh, const Eigen::MatrixXd& nodes,
                                  int m) {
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
        return sign * evaluate_piecewise(mesh, nodes, m, t - std::floor(t))(c);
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
    }
  return out;
}

void condense_interval(const Eigen::MatrixXd& ci, const Eigen::MatrixXd& co,
                       Eigen::HouseholderQR<Eigen::MatrixXd>& qr, Eigen::MatrixXd& elim,
                       Eigen::MatrixXd& reduced, Eigen::MatrixXd& scratch) {
  const Eigen::Index ni = ci.cols();
  qr.compute(ci);
  scratch = co;
  scratch.applyOnTheLeft(qr.householderQ().transpose());
  elim = scratch.topRows(ni);
  qr.matrixQR().topLeftCorner(ni, ni).triangularView<Eigen::Upper>().solveInPlace(elim);
  reduced = scratch.bottomRows(co.rows() - ni);
}

void condense_rhs(const Eigen::HouseholderQR<Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& r,
                  Eigen::VectorXd& top, Eigen::VectorXd& tail, Eigen::VectorXd& scratch) {
  const Eigen::Index ni = qr.matrixQR().cols();
  scratch = r;
  scratch.applyOnTheLeft(qr.householderQ().transpose());
  top = scratch.head(ni);
  qr.matrixQR().topLeftCorner(ni, ni).triangularView<Eigen::Upper>().solveInPlace(top);
  tail = scratch.tail(r.size() - ni);
}

Eigen::MatrixXd interval_transfer(const Eigen::MatrixXd& block, int dim) {
  const Eigen::Index mi = block.cols() - dim;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(block.rightCols(mi));
  return -lu.solve(block.leftCols(dim)).bottomRows(dim);
}

}  // namespace stickslip
