#include "stickslip/bifurcation/chart.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>

#include "stickslip/bifurcation/chart_impl.hpp"

#include "stickslip/linear/polynomial.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

namespace {

using U = WindowPoint;

/// One boundary of the chart (Delta_(n-1) = 0 or l0 = 0 in the window) as the continuation
/// engine's problem (continuation.hpp): the kernel's gradient in parameters times d(value)/du.
class BoundaryProblem final : public PlaneCurveProblem {
 public:
  BoundaryProblem(const ChartKernel& kernel, const ParamRange& x, const ParamRange& y,
                  BoundaryKind kind)
      : k_(kernel), ax_(curve_axis(x)), ay_(curve_axis(y)), hopf_(kind == BoundaryKind::hopf) {}

  Eval eval(const U& u) const override {
    const ChartKernel::Eval e = k_.eval(param(u), hopf_);
    return {e.f, {e.g[0] * ax_.dvalue(u[0]), e.g[1] * ay_.dvalue(u[1])}};
  }
  double value(const U& u) const { return k_.value(param(u), hopf_); }
  std::array<double, 2> param(const U& u) const { return {ax_.value(u[0]), ay_.value(u[1])}; }

 private:
  const ChartKernel& k_;
  CurveAxis ax_, ay_;
  bool hopf_;
};

}  // namespace

void trace_boundaries(const ChartKernel& kernel, StabilityChart& chart, const ChartOptions& opt) {
  const ParamRange& x = chart.x;
  const ParamRange& y = chart.y;

  // Seed grid: the map's resolution, at most 401 per axis.
  const std::size_t ns_x = std::min<std::size_t>(x.n, 401), ns_y = std::min<std::size_t>(y.n, 401);
  for (BoundaryKind kind : {BoundaryKind::hopf, BoundaryKind::zero_eigenvalue}) {
    const BoundaryProblem problem(kernel, x, y, kind);
    const ContinuationParams cp = continuation_params(opt);
    std::vector<double> grid(ns_x * ns_y);
    auto uat = [](std::size_t i, std::size_t n) { return static_cast<double>(i) / double(n - 1); };
    for (std::size_t j = 0; j < ns_y; ++j)
      for (std::size_t i = 0; i < ns_x; ++i)
        grid[j * ns_x + i] = problem.value({uat(i, ns_x), uat(j, ns_y)});
    chart.stats.evaluations += ns_x * ns_y;
    std::vector<char> covered((ns_x - 1) * (ns_y - 1), 0);
    auto cell_of = [&](const U& u) {
      const auto ci = std::min<std::size_t>(ns_x - 2, std::size_t(std::max(0.0, u[0]) * double(ns_x - 1)));
      const auto cj = std::min<std::size_t>(ns_y - 2, std::size_t(std::max(0.0, u[1]) * double(ns_y - 1)));
      return cj * (ns_x - 1) + ci;
    };
    auto mark = [&](const std::vector<U>& pts) {
      for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        const double len = std::hypot(pts[k + 1][0] - pts[k][0], pts[k + 1][1] - pts[k][1]);
        const int sub = 1 + static_cast<int>(len * 2.0 * double(std::max(ns_x, ns_y)));
        for (int s = 0; s <= sub; ++s) {
          const double a = double(s) / sub;
          covered[cell_of({pts[k][0] + a * (pts[k + 1][0] - pts[k][0]),
                           pts[k][1] + a * (pts[k + 1][1] - pts[k][1])})] = 1;
        }
      }
    };
    auto try_seed = [&](U a, U b, double fa, double fb) {
      if (fa == 0 || fb == 0 || std::signbit(fa) == std::signbit(fb)) return;
      // Refine the crossing on the grid edge, then trace from it unless a branch already passes.
      const int c = (a[0] != b[0]) ? 0 : 1;
      auto f1 = [&](double s) {
        U u = a;
        u[c] = s;
        ++chart.stats.evaluations;
        return problem.value(u);
      };
      std::uintmax_t it = 100;
      const auto [lo, hi] = boost::math::tools::toms748_solve(
          f1, a[c], b[c], fa, fb, boost::math::tools::eps_tolerance<double>(45), it);
      U s = a;
      s[c] = 0.5 * (lo + hi);
      // Covered: a traced branch passes through this cell or one of its 8 neighbours (a chord
      // of the polyline can miss the cell the curve itself crosses).
      {
        const std::size_t c0 = cell_of(s), ci = c0 % (ns_x - 1), cj = c0 / (ns_x - 1);
        for (std::size_t dj = (cj > 0 ? cj - 1 : 0); dj <= std::min(cj + 1, ns_y - 2); ++dj)
          for (std::size_t di = (ci > 0 ? ci - 1 : 0); di <= std::min(ci + 1, ns_x - 2); ++di)
            if (covered[dj * (ns_x - 1) + di]) return;
      }
      const PlaneCurve pc = continue_plane_curve(problem, s, cp);
      chart.stats += pc.stats;
      if (pc.points.size() < 2) {
        covered[cell_of(s)] = 1;
        return;
      }
      mark(pc.points);
      BoundaryBranch br;
      br.kind = kind;
      br.closed = pc.closed;
      br.ends = pc.ends;
      for (const U& p : pc.points) br.points.push_back(problem.param(p));
      chart.boundaries.push_back(std::move(br));
    };
    for (std::size_t j = 0; j < ns_y; ++j)
      for (std::size_t i = 0; i + 1 < ns_x; ++i)
        try_seed({uat(i, ns_x), uat(j, ns_y)}, {uat(i + 1, ns_x), uat(j, ns_y)},
                 grid[j * ns_x + i], grid[j * ns_x + i + 1]);
    for (std::size_t i = 0; i < ns_x; ++i)
      for (std::size_t j = 0; j + 1 < ns_y; ++j)
        try_seed({uat(i, ns_x), uat(j, ns_y)}, {uat(i, ns_x), uat(j + 1, ns_y)},
                 grid[j * ns_x + i], grid[(j + 1) * ns_x + i]);
  }
  // A zero of Delta_(n-1) is a Hopf point only where Liu's other conditions hold (coefficients
  // and Delta_1 .. Delta_(n-2) positive, liu.hpp). Split every traced Delta_(n-1) branch into runs
  // where they hold (kind hopf) and runs where they fail (neutral_saddle); neighbouring runs share
  // their end point so the curve stays connected.
  {
    std::vector<BoundaryBranch> split;
    for (BoundaryBranch& br : chart.boundaries) {
      if (br.kind != BoundaryKind::hopf || br.points.empty()) {
        split.push_back(std::move(br));
        continue;
      }
      auto side_ok = [&](const std::array<double, 2>& pt) { return kernel.side_ok(pt); };
      std::vector<char> ok(br.points.size());
      for (std::size_t k = 0; k < br.points.size(); ++k) ok[k] = side_ok(br.points[k]);
      std::size_t start = 0;
      const bool whole = std::all_of(ok.begin(), ok.end(), [&](char v) { return v == ok[0]; });
      for (std::size_t k = 1; k <= br.points.size(); ++k) {
        if (k < br.points.size() && ok[k] == ok[start]) continue;
        BoundaryBranch piece;
        piece.kind = ok[start] ? BoundaryKind::hopf : BoundaryKind::neutral_saddle;
        const std::size_t last = std::min(k, br.points.size() - 1);
        piece.points.assign(br.points.begin() + static_cast<std::ptrdiff_t>(start),
                            br.points.begin() + static_cast<std::ptrdiff_t>(last) + 1);
        piece.closed = whole && br.closed;
        piece.ends = whole ? br.ends : CurveEnds{CurveEnd::split, CurveEnd::split};
        if (piece.points.size() >= 2) split.push_back(std::move(piece));
        start = k;
      }
    }
    chart.boundaries = std::move(split);
  }
  if (opt.lyapunov) {
    // l1 along every Hopf branch; Bautin points where it changes sign (hopf_curve.hpp).
    for (std::size_t b = 0; b < chart.boundaries.size(); ++b) {
      BoundaryBranch& br = chart.boundaries[b];
      if (br.kind != BoundaryKind::hopf) continue;
      const HopfCurve a = kernel.annotate(br.points);
      br.first_lyapunov = a.first_lyapunov;
      br.criticality = a.criticality;
      for (const BautinPoint& bp : a.bautin)
        chart.special_points.push_back({ChartPointType::bautin, bp.param[0], bp.param[1], bp.omega, b});
    }
  }
}



std::string to_string(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::hopf: return "hopf";
    case BoundaryKind::zero_eigenvalue: return "zero_eigenvalue";
    case BoundaryKind::neutral_saddle: return "neutral_saddle";
  }
  return "unknown";
}

const char* to_string(ChartPointType t) {
  switch (t) {
    case ChartPointType::bautin: return "bautin";
  }
  return "unknown";
}

std::string label_name(int label, int degree) {
  if (label == 0) return "stable";
  if (label < 0) return "undefined: no equilibrium or not finite";
  return "unstable: " + condition_name(label - 1, degree) + " fails";
}

std::vector<std::int8_t> region_map(const Parameters& base, const ParamRange& x,
                                    const ParamRange& y, std::size_t threads) {
  return base.model().impl().region_map(base, x, y, threads);
}

StabilityChart stability_chart(const Parameters& base, const ParamRange& x, const ParamRange& y,
                               const ChartOptions& opt) {
  std::vector<std::int8_t> labels = base.model().impl().region_map(base, x, y, opt.threads);
  return with_field(base.model(), [&](const auto& f) {
    return generic::chart_from_map(f, base, x, y, opt, std::move(labels));
  });
}

}  // namespace stickslip
