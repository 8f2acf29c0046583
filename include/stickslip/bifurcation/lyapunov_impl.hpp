// The definition of first_lyapunov_from (lyapunov.hpp), included by the translation units that
// instantiate it, one per dimension (src/bifurcation/lyapunov_*.cpp).
#pragma once

#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/linear/spectrum.hpp"

namespace stickslip {

template <int N>
FirstLyapunov<N> first_lyapunov_from(const Eigen::Matrix<double, N, N>& a,
                                     const LyapunovForms<N>& forms, const LyapunovOptions& opt) {
  using cd = std::complex<double>;
  using CVec = detail::CVecN<N>;
  using CMat = Eigen::Matrix<cd, N, N>;
  const Eigen::Index n = a.rows();
  FirstLyapunov<N> r;
  if (!a.allFinite()) return r;
  const EigenDecomposition<N> es = eigen_decomposition<N>(a, true);
  if (!es.ok) return r;
  const auto& ev = es.values;
  const Eigen::Index k = critical_pair_index(ev);
  if (k < 0) {
    r.status = LyapunovStatus::no_hopf_pair;
    return r;
  }
  r.omega = ev(k).imag();
  r.critical_real = ev(k).real();
  const CMat vecs = es.vectors;
  CVec q = vecs.col(k);
  q /= q.norm();  // <q, q> = 1
  // Fix the phase (l1 does not depend on it; outputs become reproducible): the largest component
  // of q is real and positive.
  Eigen::Index imax = 0;
  q.cwiseAbs().maxCoeff(&imax);
  q *= std::conj(q(imax)) / std::abs(q(imax));
  // pbar^T is the left eigenvector for the same eigenvalue: pbar^T A = i omega pbar^T, i.e.
  // A^T p = -i omega p. Row k of V^{-1} is that left eigenvector.
  const Eigen::FullPivLU<CMat> vlu(vecs);
  if (!vlu.isInvertible()) {
    r.status = LyapunovStatus::singular;
    return r;
  }
  const Eigen::Matrix<cd, 1, N> left = vlu.inverse().row(k);
  const cd lq = left * q;
  const CVec p = (left / lq).adjoint();  // pbar^T = left / (left q)  =>  <p, q> = 1
  r.q = q;
  r.p = p;
  auto dot = [](const CVec& pp, const CVec& v) { return cd(pp.adjoint() * v); };
  auto finite = [](const CVec& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v(i).real()) || !std::isfinite(v(i).imag())) return false;
    return true;
  };

  const CVec qb = q.conjugate();
  const CVec b_qqb = forms.second(q, qb);  // real up to rounding
  const CVec b_qq = forms.second(q, q);
  const CVec c_qqqb = forms.third(q, q, qb);
  if (!finite(b_qqb) || !finite(b_qq) || !finite(c_qqqb)) return r;

  // h11 = A^{-1} B(q, qbar), h20 = (2 i omega I - A)^{-1} B(q, q) (Kuznetsov Eq. (5.38)).
  const Eigen::FullPivLU<Eigen::Matrix<double, N, N>> alu(a);
  const CMat m20 = cd(0, 2 * r.omega) * CMat::Identity(n, n) - a.template cast<cd>();
  const Eigen::FullPivLU<CMat> mlu(m20);
  if (!alu.isInvertible() || !mlu.isInvertible()) {
    r.status = LyapunovStatus::singular;
    return r;
  }
  const CVec h11 = alu.solve(b_qqb.real()).template cast<cd>();
  const CVec h20 = mlu.solve(b_qq);
  r.terms[0] = dot(p, c_qqqb);
  r.terms[1] = dot(p, forms.second(q, h11));
  r.terms[2] = dot(p, forms.second(qb, h20));
  r.g21 = r.terms[0] - 2.0 * r.terms[1] + r.terms[2];
  r.l1 = r.g21.real() / (2 * r.omega);
  r.radial_cubic = r.omega * r.l1 / 2;
  r.scale = (std::abs(r.terms[0]) + 2 * std::abs(r.terms[1]) + std::abs(r.terms[2])) /
            (2 * r.omega);
  if (!std::isfinite(r.l1) || !std::isfinite(r.scale)) {
    r.status = LyapunovStatus::not_finite;
    return r;
  }
  r.criticality = classify_l1(r.l1, r.scale, opt.degenerate_tol);
  r.status = LyapunovStatus::ok;
  return r;
}

}  // namespace stickslip
