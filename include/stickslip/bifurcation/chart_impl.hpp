// The templated chart of chart.hpp: region map and boundary tracing for a model type M (included
// by model/model_impl.hpp, where the type-erased interface instantiates it).
#pragma once

#include <algorithm>
#include <atomic>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <optional>
#include <thread>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/liu.hpp"
#include "stickslip/sweep/staged.hpp"

namespace stickslip {

/// What the boundary tracer needs of a model in the chart's plane: the boundary function F
/// (Delta_(n-1) for a Hopf boundary, a_n for a zero eigenvalue) and its gradient in parameter
/// units at (x, y), whether Liu's side conditions hold there, and l1 along a Hopf branch. The
/// tracer is compiled once, in the library (chart.cpp).
class ChartKernel {
 public:
  struct Eval {
    double f = 0;
    std::array<double, 2> g{0, 0};
  };
  virtual ~ChartKernel() = default;
  virtual Eval eval(const std::array<double, 2>& xy, bool hopf) const = 0;
  virtual double value(const std::array<double, 2>& xy, bool hopf) const = 0;
  virtual bool side_ok(const std::array<double, 2>& xy) const = 0;
  virtual HopfCurve annotate(const std::vector<std::array<double, 2>>& points) const = 0;
};

/// Trace every boundary branch of chart's window (labels already filled) and split the Hopf
/// branches at changes of Liu's side conditions (chart.hpp's file comment).
void trace_boundaries(const ChartKernel& kernel, StabilityChart& chart, const ChartOptions& opt);

namespace generic {

inline std::size_t thread_count(std::size_t requested) {
  if (requested > 0) return requested;
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

template <class M>
class ModelChartKernel final : public ChartKernel {
 public:
  ModelChartKernel(const M& model, const Parameters& base, const ParamRange& x,
                   const ParamRange& y, std::size_t ix, std::size_t iy)
      : model_(model), base_(base), x_(x), y_(y), ix_(ix), iy_(iy) {}
  Eval eval(const std::array<double, 2>& xy, bool hopf) const override {
    using D = Dual<double, 2>;
    auto p = promote(model_, base_.data(), ix_, seed<double, 2>(xy[0], 0));
    p[iy_] = seed<double, 2>(xy[1], 1);
    const auto c = generic::model_coefficients(model_, p.data());
    const Eigen::Index n = c.size() - 1;
    const D v = hopf ? hurwitz_determinants(c)(n - 2) : c(n);
    return {v.val, {v.der[0], v.der[1]}};
  }
  double value(const std::array<double, 2>& xy, bool hopf) const override {
    auto p = promote(model_, base_.data(), ix_, xy[0]);
    p[iy_] = xy[1];
    const auto c = generic::model_coefficients(model_, p.data());
    const Eigen::Index n = c.size() - 1;
    return hopf ? hurwitz_determinants(c)(n - 2) : c(n);
  }
  bool side_ok(const std::array<double, 2>& pt) const override {
    auto p = promote(model_, base_.data(), ix_, pt[0]);
    p[iy_] = pt[1];
    return liu_side_conditions(generic::model_coefficients(model_, p.data()));
  }
  HopfCurve annotate(const std::vector<std::array<double, 2>>& points) const override {
    return generic::annotate_hopf_curve(model_, base_, x_, y_, points, {});
  }

 private:
  const M& model_;
  const Parameters& base_;
  const ParamRange& x_;
  const ParamRange& y_;
  std::size_t ix_, iy_;
};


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

template <class M>
StabilityChart stability_chart(const M& model, const Parameters& base, const ParamRange& x,
                               const ParamRange& y, const ChartOptions& opt) {
  StabilityChart chart;
  chart.x = x;
  chart.y = y;
  chart.labels = generic::region_map(model, base, x, y, opt.threads);
  chart.degree = model.size();
  const auto axes = validate_plane(base, x, y, "chart");
  // Whether the Routh-Hurwitz labels can be believed: the polynomial's roots against the
  // eigenvalues at the corners and the centre.
  for (double ux : {0.0, 0.5, 1.0})
    for (double uy : {0.0, 0.5, 1.0}) {
      if ((ux == 0.5) != (uy == 0.5)) continue;
      std::vector<double> pv = base.values();
      pv[axes[0]] = curve_axis(x).value(ux);
      pv[axes[1]] = curve_axis(y).value(uy);
      StateVec<double, M::dim> we(model.size());
      if (!equilibrium_of(model, pv.data(), we.data())) continue;
      const StateMat<double, M::dim> jac = state_jacobian(model, pv.data(), we.data());
      if (polynomial_root_error(characteristic_polynomial(jac), eigenvalues(jac)) > polynomial_tol)
        chart.polynomial_trusted = false;
    }
  chart.stats.evaluations = x.n * y.n;
  if (!opt.trace_boundaries) return chart;
  const ModelChartKernel<M> kernel(model, base, x, y, axes[0], axes[1]);
  trace_boundaries(kernel, chart, opt);
  return chart;
}

}  // namespace generic
}  // namespace stickslip
