// Eigenvalues of the Jacobian at the equilibrium against one parameter, tracked continuously
// (paper Figs. 8, 9): at each sample the eigenvalues are ordered so that the sum of distances to
// the previous sample's is least (all n! orderings are tried for n <= 6; above, the greedy
// nearest matching of hopf.hpp), so each column is one continuous branch lambda_i(mu), even where
// real parts cross. A sample without an equilibrium or with a failed eigenvalue solve gives NaN
// eigenvalues there (counted in `failed`).
#pragma once

#include <complex>
#include <fmt/format.h>
#include <vector>

#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/analysis.hpp"

namespace stickslip {

/// The eigenvalues at the equilibrium along a parameter range, ordered into continuous branches.
struct EigenTrack {
  ParamRange range;  ///< the sampled range
  std::vector<double> values;                            ///< parameter samples
  std::vector<std::vector<std::complex<double>>> roots;  ///< roots[k][i]: branch i at sample k
  std::size_t failed = 0;                                ///< samples with NaN eigenvalues
};

/// The most eigenvalues one track holds (samples times the model's dimension).
inline constexpr std::size_t max_track_values = 100'000'000;

/// @throws InputError for a bad range, or more than max_track_values eigenvalues.
EigenTrack track_eigenvalues(const Parameters& base, const ParamRange& range);

/// Order `ev` to continue `prev` (see the file comment).
std::vector<std::complex<double>> continue_branches(const std::vector<std::complex<double>>& prev,
                                                    std::vector<std::complex<double>> ev);

namespace generic {

template <class M>
EigenTrack track_eigenvalues(const M& model, const Parameters& base, const ParamRange& range) {
  const std::size_t which = validate_range(range, base, "eigen range", /*needs_equilibrium=*/true);
  // The track holds n x dim complex numbers: at most 1e8 (1.6 GB; eigen --n 1e8 needed 36 GB).
  if (range.n > max_track_values / static_cast<std::size_t>(model.size()))
    throw InputError(fmt::format("eigen range: {} samples of {} eigenvalues are too many (allowed: "
                                 "samples * dim <= {})", range.n, model.size(), max_track_values));
  EigenTrack t;
  t.range = range;
  t.values = range.samples();
  for (double v : t.values) {
    const auto p = promote(model, base.data(), which, v);
    StateVec<double, M::dim> we(model.size());
    std::vector<std::complex<double>> ev;
    if (equilibrium_of(model, p.data(), we.data()))
      ev = eigenvalues(state_jacobian(model, p.data(), we.data()));
    else
      ev.assign(static_cast<std::size_t>(model.size()), {NAN, NAN});
    if (!eigenvalues_ok(ev)) ++t.failed;
    if (!t.roots.empty()) ev = continue_branches(t.roots.back(), std::move(ev));
    t.roots.push_back(std::move(ev));
  }
  return t;
}

// Compiled once per state size, on the erased field (src/linear/analysis_2.cpp, _3, _dyn).
#define STICKSLIP_EIGEN_TRACK_EXTERN(N)                                                          \
  extern template EigenTrack track_eigenvalues<Field<N>>(const Field<N>&, const Parameters&,      \
                                                         const ParamRange&);
STICKSLIP_EIGEN_TRACK_EXTERN(2)
STICKSLIP_EIGEN_TRACK_EXTERN(3)
STICKSLIP_EIGEN_TRACK_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_EIGEN_TRACK_EXTERN

}  // namespace generic
}  // namespace stickslip
