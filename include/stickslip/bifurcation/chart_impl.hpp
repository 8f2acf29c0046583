// The templated chart of chart.hpp: the checks of the region map's labels and the boundary
// tracing for a model type M, compiled once per state size on the erased field (model/field.hpp,
// src/bifurcation/chart_2.cpp, _3, _dyn); the region map itself is compiled per model
// (region_map_impl.hpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/bifurcation/region_map_impl.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/liu.hpp"
#include "stickslip/model/field.hpp"

namespace stickslip {

/// What the boundary tracer needs of a model in the chart's plane: the boundary function F
/// (Delta_(n-1) for a Hopf boundary, a_n for a zero eigenvalue) and its gradient in parameter
/// units at (x, y), whether Liu's side conditions hold there, and l1 along a Hopf branch. The
/// tracer is compiled once, in the library (chart.cpp).
class ChartKernel {
 public:
  /// F and its gradient at a point.
  struct Eval {
    double f = 0;                   ///< F(x, y)
    std::array<double, 2> g{0, 0};  ///< (dF/dx, dF/dy) in parameter units
  };
  virtual ~ChartKernel() = default;
  /// F and its gradient at (x, y): Delta_(n-1) if `hopf`, else a_n.
  virtual Eval eval(const std::array<double, 2>& xy, bool hopf) const = 0;
  /// F alone at (x, y).
  virtual double value(const std::array<double, 2>& xy, bool hopf) const = 0;
  /// Liu's side conditions (C) and (D) hold at (x, y) (liu.hpp).
  virtual bool side_ok(const std::array<double, 2>& xy) const = 0;
  /// l1 and the Bautin points along the points of a Hopf branch (hopf_curve.hpp).
  virtual HopfCurve annotate(const std::vector<std::array<double, 2>>& points) const = 0;
};

/// Trace every boundary branch of chart's window (labels already filled) and split the Hopf
/// branches at changes of Liu's side conditions (chart.hpp's file comment).
void trace_boundaries(const ChartKernel& kernel, StabilityChart& chart, const ChartOptions& opt);

namespace generic {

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

/// The chart of the region map `labels` (region_map of the same model and window): whether its
/// labels can be believed, and the boundaries traced.
template <class M>
StabilityChart chart_from_map(const M& model, const Parameters& base, const ParamRange& x,
                              const ParamRange& y, const ChartOptions& opt,
                              std::vector<std::int8_t> labels) {
  StabilityChart chart;
  chart.x = x;
  chart.y = y;
  chart.labels = std::move(labels);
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

template <class M>
StabilityChart stability_chart(const M& model, const Parameters& base, const ParamRange& x,
                               const ParamRange& y, const ChartOptions& opt) {
  return chart_from_map(model, base, x, y, opt, region_map(model, base, x, y, opt.threads));
}

#define STICKSLIP_CHART_EXTERN(N)                                                                \
  extern template StabilityChart chart_from_map<Field<N>>(const Field<N>&, const Parameters&,     \
                                                          const ParamRange&, const ParamRange&,   \
                                                          const ChartOptions&,                    \
                                                          std::vector<std::int8_t>);
STICKSLIP_CHART_EXTERN(2)
STICKSLIP_CHART_EXTERN(3)
STICKSLIP_CHART_EXTERN(Eigen::Dynamic)
#undef STICKSLIP_CHART_EXTERN

}  // namespace generic
}  // namespace stickslip
