#include "stickslip/linear/eigen_track.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

std::vector<std::complex<double>> continue_branches(const std::vector<std::complex<double>>& prev,
                                                    std::vector<std::complex<double>> ev) {
  if (!eigenvalues_ok(prev) || !eigenvalues_ok(ev)) return ev;
  if (ev.size() > 6) return match_eigenvalues(prev, std::move(ev));
  std::vector<std::size_t> perm(ev.size()), best;
  std::iota(perm.begin(), perm.end(), 0);
  double best_cost = INFINITY;
  do {
    double cost = 0;
    for (std::size_t i = 0; i < perm.size(); ++i) cost += std::abs(ev[perm[i]] - prev[i]);
    if (cost < best_cost) {
      best_cost = cost;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::vector<std::complex<double>> ordered(ev.size());
  for (std::size_t i = 0; i < ev.size(); ++i) ordered[i] = ev[best[i]];
  return ordered;
}

EigenTrack track_eigenvalues(const Parameters& base, const ParamRange& range) {
  return with_field(base.model(),
                    [&](const auto& f) { return generic::track_eigenvalues(f, base, range); });
}

}  // namespace stickslip
