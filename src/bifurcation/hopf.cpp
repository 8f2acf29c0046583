#include "stickslip/bifurcation/hopf.hpp"

#include <algorithm>
#include <cmath>

#include "stickslip/linear/spectrum.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

const char* to_string(NeutralEnd e) {
  switch (e) {
    case NeutralEnd::range_end: return "range end";
    case NeutralEnd::coalescence: return "coalescence of two eigenvalue pairs";
    case NeutralEnd::zero_frequency: return "zero frequency";
    case NeutralEnd::leaves_axis: return "leaves the axis";
  }
  return "unknown";
}

void classify_candidate(HopfPoint& h) {
  // omega: the critical pair, closest to the imaginary axis with positive imaginary part.
  double best = INFINITY, rho = 1.0;
  for (const auto& e : h.eigenvalues) rho = std::max(rho, std::abs(e));
  const long critical = critical_pair_index(h.eigenvalues);
  const std::size_t k = critical < 0 ? h.eigenvalues.size() : std::size_t(critical);
  if (critical >= 0) {
    best = std::abs(h.eigenvalues[k].real());
    h.omega = h.eigenvalues[k].imag();
  }
  h.crossing = k < h.eigenvalues.size() && eigenvalues_ok(h.eigenvalues) &&
               best <= crossing_tol * rho;
  h.unstable_others = 0;
  if (h.crossing) {
    const std::complex<double> pair = h.eigenvalues[k];
    bool conj_skipped = false;
    for (std::size_t i = 0; i < h.eigenvalues.size(); ++i) {
      if (i == k) continue;
      const auto& e = h.eigenvalues[i];
      if (!conj_skipped && std::abs(e - std::conj(pair)) <= 1e-12 * rho + 1e-300) {
        conj_skipped = true;
        continue;
      }
      if (!(e.real() < 0)) ++h.unstable_others;
    }
  }
  h.simple = h.crossing && h.unstable_others == 0;
  h.liu_agrees = h.liu.hopf == h.simple;
}

std::vector<std::complex<double>> match_eigenvalues(const std::vector<std::complex<double>>& prev,
                                                    std::vector<std::complex<double>> next) {
  const std::size_t n = prev.size();
  if (next.size() != n) return next;
  struct Pair {
    double d;
    std::size_t i, j;
  };
  std::vector<Pair> pairs;
  pairs.reserve(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) pairs.push_back({std::abs(prev[i] - next[j]), i, j});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d < b.d || (a.d == b.d && (a.i < b.i || (a.i == b.i && a.j < b.j)));
  });
  std::vector<char> used_i(n, 0), used_j(n, 0);
  std::vector<std::complex<double>> out(n);
  std::size_t done = 0;
  for (const Pair& p : pairs) {
    if (used_i[p.i] || used_j[p.j]) continue;
    used_i[p.i] = used_j[p.j] = 1;
    out[p.i] = next[p.j];
    if (++done == n) break;
  }
  return out;
}

double hopf_function(const Parameters& base, const std::string& param, double value) {
  const std::size_t which = base.index(param);
  return with_field(base.model(), [&](const auto& f) {
    return generic::hopf_function(f, base.data(), which, value);
  });
}

HopfPoint evaluate_hopf_candidate(const Parameters& base, const std::string& param, double value) {
  const std::size_t which = base.index(param);
  return with_field(base.model(), [&](const auto& f) {
    return generic::evaluate_hopf_candidate(f, base.data(), which, value);
  });
}

HopfScan hopf_points(const Parameters& base, const ParamRange& range, const HopfOptions& opt) {
  return with_field(base.model(),
                    [&](const auto& f) { return generic::hopf_points(f, base, range, opt); });
}

}  // namespace stickslip
