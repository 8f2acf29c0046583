// stickslip cycle-curve: a curve of special points of cycles (fold, grazing, period doubling,
// torus) in a plane of two parameters, with the codimension-two points on it: Bautin ends,
// cusps of cycles, where fold and grazing meet (bifurcation/cycle_curve.hpp).
#include <fmt/format.h>

#include <cmath>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"
#include "stickslip/requests/cycle_curve.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "cycle-curve", "Curve of folds of cycles (or grazing, period doublings, tori) in the (x, y) plane: the "
                     "one-parameter branch in x at the seed's y, its special point of that type, followed in "
                     "y, with Bautin ends and cusps of cycles (docs/periodic.md)");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a CycleCurveRequest (requests/cycle_curve.hpp), as Python's
  // arguments (its seed is --seed-x and --seed-y here).
  auto a = std::make_shared<CycleCurveRequest>();
  const auto bound = add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a, bound] {
    const Parameters p = resolve(*opt);
    bound->finish();
    CycleCurveOptions co = a->validate();
    Progress progress("cycle-curve", opt->quiet);
    // Progress: the share of the y window the curve has covered on either side of the seed.
    double lo = a->seed.second, hi = a->seed.second;
    const double height = a->y_range.second - a->y_range.first;
    co.on_point = [&](double y) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
      progress.update((hi - lo) / height);
    };
    start_computation();
    const CycleCurve c = a->run(p, co);
    progress.done();

    const nlohmann::json summary = cycle_curve_summary(p, *a, c, argv());
    const std::string xunit = p.set().info(p.index(a->x)).unit, yunit = p.set().info(p.index(a->y)).unit;
    CsvTable t;
    std::vector<double> xs, ys, period, amp, minvr, test, stable;
    for (const CycleCurvePoint& q : c.points) {
      xs.push_back(q.x);
      ys.push_back(q.y);
      period.push_back(q.period);
      amp.push_back(q.amplitude);
      minvr.push_back(q.min_vr);
      test.push_back(q.test);
      stable.push_back(q.stable ? 1.0 : 0.0);
    }
    t.add_column(a->x, xunit, xs);
    t.add_column(a->y, yunit, ys);
    const OutputUnits u = output_units(p.model().info());  // none for a dimensionless model file
    t.add_column("period", u.time, period);
    t.add_column("amplitude", u.amplitude, amp);
    t.add_column("min_vr", u.vr, minvr);
    t.add_column("test", "", test);
    t.add_column("stable", "", stable);
    CsvTable sp;
    // The type as a code (CSV is numeric): 0 bautin, 1 cusp, 2 fold_grazing, 10 + q resonance_1_q;
    // the names are in summary.json.
    std::vector<double> sx, sy, after, code;
    for (const CycleCurveSpecial& s : c.special) {
      code.push_back(s.type == "bautin" ? 0.0 : s.type == "cusp" ? 1.0 : s.type == "fold_grazing" ? 2.0
                                                                    : 10.0 + double(s.type.back() - '0'));
      sx.push_back(s.x);
      sy.push_back(s.y);
      after.push_back(double(s.after));
    }
    Outputs out;
    const std::string stem = std::string(to_string(c.type)) + "_curve";
    out.add_csv(stem + ".csv", t);
    sp.add_column("type", "", code);
    sp.add_column(a->x, xunit, sx);
    sp.add_column(a->y, yunit, sy);
    sp.add_column("after", "", after);
    std::string text = fmt::format("{} curve: {} points, ends: {} (decreasing {}), {} (increasing {})\n",
                                   to_string(c.type), c.points.size(), c.end_backward, a->y, c.end_forward, a->y);
    text += fmt::format("  seed: the {} point of the branch at {} = {}: {} = {}\n", to_string(c.seed.type), a->y,
                        a->seed.second, a->x, c.seed.point.param);
    for (const CycleCurveSpecial& s : c.special)
      text += fmt::format("  {}: {} = {}, {} = {}{}\n", s.type, a->x, s.x, a->y, s.y,
                          s.spread > 0 ? fmt::format(" (to {:.1e} in {})", s.spread, a->y) : "");
    for (double m : co.y_marks)
      for (const CycleCurvePoint& q : c.points)
        if (q.y == m)
          text += fmt::format("  at {} = {}: {} = {} (T = {}{})\n", a->y, m, a->x, q.x, q.period, unit_suffix(u.time));
    text += fmt::format("  {} cycle solves, {:.2f} s\n", c.evaluations, c.seconds);
    if (!c.special.empty()) out.add_csv("special_points.csv", sp);
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("cycle_curve", staging, {stem}, quiet);
    });
  });
}

STICKSLIP_COMMAND(72, setup);

}  // namespace
}  // namespace stickslip::cli
