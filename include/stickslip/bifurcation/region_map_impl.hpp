// The region map of chart.hpp for a model type M: the Routh-Hurwitz label of every point of a
// grid, the model's arithmetic recorded once and replayed per row (sweep/staged.hpp). Compiled
// for each model (model/model_impl.hpp): the recording runs the model's own rhs in the traced
// scalar, which no erased field (model/field.hpp) offers.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>
#include <vector>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"  // validate_plane
#include "stickslip/linear/analysis.hpp"
#include "stickslip/sweep/staged.hpp"

namespace stickslip::generic {

inline std::size_t thread_count(std::size_t requested) {
  if (requested > 0) return requested;
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

template <class M>
std::vector<std::int8_t> region_map(const M& model, const Parameters& base, const ParamRange& x,
                                    const ParamRange& y, std::size_t threads) {
  const auto axes = validate_plane(base, x, y, "chart");
  std::vector<std::int8_t> labels(x.n * y.n);
  const std::vector<double> xs = x.samples();
  const std::size_t ix = axes[0], iy = axes[1];
  const int n = model.size();
  // Label of one point the direct way: 1 + the first failing Routh-Hurwitz condition (a point
  // without an equilibrium, or with non-finite coefficients, fails the first condition).
  auto direct = [&model](const std::vector<double>& p) {
    const auto c = generic::model_coefficients(model, p.data());
    if (!c.allFinite()) return std::int8_t{-1};
    const auto d = hurwitz_determinants(c);
    return static_cast<std::int8_t>(first_failed_condition(c, d) + 1);
  };
  // The same chain (belt_rhs -> equilibrium -> AD Jacobian -> coefficients -> Hurwitz
  // determinants), recorded once so that what depends on the row parameter y alone is evaluated
  // once per row (sweep/staged.hpp).
  std::vector<double> p0 = base.values();
  p0[ix] = xs[0];
  p0[iy] = y.at(0);
  // Models whose equilibrium is found by Newton cannot be traced (iterations depend on values):
  // every point is evaluated directly.
  constexpr bool traced = closed_form_equilibrium<M>;
  std::optional<StagedProgram> program;
  if constexpr (traced)
    program = StagedProgram::record(
        [&model, n](const Staged* p) {
          // Outputs: the values of the Routh-Hurwitz conditions in the order of
          // first_failed_condition (l_j = a_(n-j) for j < n, then Delta_k for k = 2..n-1).
          const auto c = generic::model_coefficients(model, p);
          const auto d = hurwitz_determinants(c);
          std::vector<Staged> out;
          for (int j = 0; j < n; ++j) out.push_back(c(n - j));
          for (int k = 2; k <= n - 1; ++k) out.push_back(d(k - 1));
          return out;
        },
        p0, ix, iy);
  std::vector<std::size_t> cond_output(program ? program->outputs() : 0);
  for (std::size_t c = 0; c < cond_output.size(); ++c) cond_output[c] = c;

  // Rows are handed out in chunks from a shared counter, so a thread that gets less CPU (a
  // shared machine) does less of the map instead of holding up the others.
  constexpr std::size_t chunk = 8;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    constexpr std::size_t bs = StagedProgram::block_size;
    StagedProgram::Workspace ws;
    std::vector<const double*> outs(cond_output.size());
    std::vector<std::size_t> stride(cond_output.size());
    std::vector<double> p = base.values();
    for (std::size_t j0; (j0 = next.fetch_add(chunk)) < y.n;)
    for (std::size_t j = j0; j < std::min(j0 + chunk, y.n); ++j) {
      const double yv = y.at(j);
      p[iy] = yv;
      std::int8_t* out = labels.data() + j * x.n;
      if (!program || !program->begin_row(yv, ws)) {  // a branch of the model differs on this row
        for (std::size_t i = 0; i < x.n; ++i) {
          p[ix] = xs[i];
          out[i] = direct(p);
        }
        continue;
      }
      for (std::size_t i0 = 0; i0 < x.n; i0 += bs) {
        const std::size_t nb = std::min(bs, x.n - i0);
        const std::size_t failed =
            program->eval_block(xs.data() + i0, nb, ws, outs.data(), stride.data());
        std::int8_t* lab = out + i0;
        StagedProgram::first_not_positive(cond_output, outs.data(), stride.data(), nb, lab);
        for (std::size_t i = 0; failed > 0 && i < nb; ++i)
          if (!ws.ok[i]) {  // a branch differs at this point
            p[ix] = xs[i0 + i];
            lab[i] = direct(p);
          }
      }
    }
  };
  const std::size_t nt = std::min(thread_count(threads), y.n);
  if (nt <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < nt; ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  return labels;
}

}  // namespace stickslip::generic
