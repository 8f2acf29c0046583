#include "stickslip/bifurcation/hopf_curve.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "stickslip/model/model_concept.hpp"

namespace stickslip {

namespace {

using U = WindowPoint;

std::array<double, 2> param_of(const CurveAxis& ax, const CurveAxis& ay, const U& u) {
  return {ax.value(u[0]), ay.value(u[1])};
}

// l1 as the test function of the Hopf curve's march (continuation.hpp: its zeros, the Bautin
// points, are located during the march). Every result is kept by its point, so that omega and
// the criticality of the listed points and of the located zeros need no second evaluation.
class FirstLyapunovTest final : public PlaneCurveTest {
 public:
  FirstLyapunovTest(const HopfCurveKernel& kernel, double tol) : kernel_(kernel) {
    lambda_tol = tol;
  }
  double value(const U& u) override {
    const LyapunovResult& l = results_.insert_or_assign(u, kernel_.lyapunov(u)).first->second;
    return l.status == LyapunovStatus::ok ? l.l1 : std::numeric_limits<double>::quiet_NaN();
  }
  const LyapunovResult& at(const U& u) const { return results_.at(u); }

 private:
  const HopfCurveKernel& kernel_;
  std::map<U, LyapunovResult> results_;
};

// omega, l1 and the criticality of each point from the test's kept results (NaN and degenerate
// where l1 could not be computed), and the points where l1 is exactly zero as Bautin points too.
void fill_points(const FirstLyapunovTest& l1, const std::vector<U>& us, HopfCurve& c) {
  for (const U& u : us) {
    const LyapunovResult& l = l1.at(u);
    const bool good = l.status == LyapunovStatus::ok;
    c.omega.push_back(good ? l.omega : std::numeric_limits<double>::quiet_NaN());
    c.first_lyapunov.push_back(good ? l.l1 : std::numeric_limits<double>::quiet_NaN());
    c.criticality.push_back(good ? l.criticality : Criticality::degenerate);
  }
}
void add_exact_zeros(const FirstLyapunovTest& l1, const CurveAxis& ax, const CurveAxis& ay,
                     const std::vector<U>& us, HopfCurve& c) {
  for (std::size_t k = 0; k < us.size(); ++k)
    if (c.first_lyapunov[k] == 0) {
      const LyapunovResult& l = l1.at(us[k]);
      c.bautin.push_back({param_of(ax, ay, us[k]), l.omega, 0.0, l.scale, k});
    }
}

// l1, omega and criticality at every given point, and the Bautin points by the march's path
// (continuation.cpp): l1 as the curve's PlaneCurveTest, watched point by point (TestFunctionWatch)
// and each sign change between two consecutive points located on their chord (locate_on_chord).
// A pass over the points, not a march: a chart's boundary comes in pieces split where Liu's side
// conditions change, each piece already on the curve.
void annotate(const HopfCurveKernel& kernel, const CurveAxis& ax, const CurveAxis& ay,
              const HopfCurveOptions& opt, const std::vector<U>& us, HopfCurve& c) {
  c.omega.clear();
  c.first_lyapunov.clear();
  c.criticality.clear();
  c.bautin.clear();
  FirstLyapunovTest l1(kernel, opt.bautin_lambda_tol);
  std::vector<double> values;
  for (const U& u : us) values.push_back(l1.value(u));
  fill_points(l1, us, c);
  TestFunctionWatch watch;
  const ContinuationParams cp = continuation_params(opt);
  for (std::size_t k = 0; k < us.size(); ++k) {
    const auto change = watch.update(values[k], k);
    if (!change || !change->adjacent) continue;
    U at{};
    if (!locate_on_chord(kernel, us[k - 1], us[k], c.first_lyapunov[k - 1], values[k],
                         [&l1](const U& v) { return l1.value(v); }, l1.lambda_tol, cp.newton, at,
                         c.stats))
      continue;
    // The locator's point is that of its last trial, whose result the test keeps.
    const LyapunovResult& z = l1.at(at);
    if (z.status != LyapunovStatus::ok) continue;
    c.bautin.push_back({param_of(ax, ay, at), z.omega, z.l1, z.scale, k - 1});
  }
  add_exact_zeros(l1, ax, ay, us, c);
}

}  // namespace

// Continue the Hopf curve of x' = f(x, p), p = (p1, p2), through (or near) `seed` inside the
// window ax x ay, both ways until it leaves the window or closes, on the continuation engine
// (continuation.hpp). Numerical trouble ends the curve with a status; nothing is thrown.
HopfCurve continue_hopf_curve(const HopfCurveKernel& kernel, const CurveAxis& ax,
                              const CurveAxis& ay, const std::array<double, 2>& seed,
                              const HopfCurveOptions& opt) {
  const ContinuationParams cp = continuation_params(opt);
  HopfCurve c;
  U u{ax.coord(seed[0]), ay.coord(seed[1])};
  if (!correct_seed(kernel, u, cp.newton, c.stats)) {
    c.ends = {CurveEnd::bad_seed, CurveEnd::bad_seed};
    return c;
  }
  FirstLyapunovTest l1(kernel, opt.bautin_lambda_tol);
  PlaneCurve pc = continue_plane_curve(kernel, u, cp, &l1);
  c.stats += pc.stats;
  c.closed = pc.closed;
  c.ends = pc.ends;
  for (const U& p : pc.points) c.points.push_back(param_of(ax, ay, p));
  fill_points(l1, pc.points, c);
  for (const PlaneCurveZero& z : pc.zeros) {
    const LyapunovResult& l = l1.at(z.u);
    if (l.status == LyapunovStatus::ok)
      c.bautin.push_back({param_of(ax, ay, z.u), l.omega, l.l1, l.scale, z.segment});
  }
  add_exact_zeros(l1, ax, ay, pc.points, c);
  return c;
}

// l1 along given points of a Hopf curve (already on Delta = 0, e.g. a chart's boundary branch),
// with the Bautin points between sign changes refined. Returns a HopfCurve whose `points` are
// the input points.
HopfCurve annotate_hopf_curve(const HopfCurveKernel& kernel, const CurveAxis& ax,
                              const CurveAxis& ay, const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt) {
  HopfCurve c;
  c.points = points;
  std::vector<U> us;
  for (const auto& p : points) us.push_back({ax.coord(p[0]), ay.coord(p[1])});
  annotate(kernel, ax, ay, opt, us, c);
  return c;
}

std::array<std::size_t, 2> validate_plane(const Parameters& base, const ParamRange& x,
                                          const ParamRange& y, std::string_view what) {
  const bool chart = what == "chart";
  const std::size_t ix =
      validate_range(x, base, chart ? "--x-range" : fmt::format("{} x range", what), true);
  const std::size_t iy =
      validate_range(y, base, chart ? "--y-range" : fmt::format("{} y range", what), true);
  if (ix == iy)
    throw InputError(fmt::format("{} axes {}are both {} (allowed: two different parameters)",
                                 what, chart ? "--x and --y " : "", base.name(ix)));
  // nx * ny without wrapping (4294967296^2 would wrap to 0 and pass the check).
  if (x.n > max_plane_cells / y.n)
    throw InputError(fmt::format("{} grid {} x {} has too many cells (allowed: nx * ny <= {})",
                                 what, x.n, y.n, max_plane_cells));
  // Every constraint on the parameters of the library's models is linear (e.g. Fs >= Fc), so the
  // corners decide.
  for (double xv : {x.from, x.to})
    for (double yv : {y.from, y.to}) {
      std::vector<double> v = base.values();
      v[ix] = xv;
      v[iy] = yv;
      base.set().validate(v, fmt::format("{} corner ({}={}, {}={})", what, base.name(ix),
                                         format_double(xv), base.name(iy), format_double(yv)));
    }
  return {ix, iy};
}

HopfCurve hopf_curve(const Parameters& base, const ParamRange& x, const ParamRange& y,
                     const std::array<double, 2>& seed, const HopfCurveOptions& opt) {
  return with_field(base.model(),
                    [&](const auto& f) { return generic::hopf_curve(f, base, x, y, seed, opt); });
}

HopfCurve annotate_hopf_curve(const Parameters& base, const ParamRange& x, const ParamRange& y,
                              const std::vector<std::array<double, 2>>& points,
                              const HopfCurveOptions& opt) {
  return with_field(base.model(), [&](const auto& f) {
    return generic::annotate_hopf_curve(f, base, x, y, points, opt);
  });
}

}  // namespace stickslip
