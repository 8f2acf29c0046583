// stickslip hopf-curve: continue a Hopf point in a second parameter: the Hopf curve in
// a plane of two parameters with omega and the first Lyapunov coefficient at every point, and the
// generalized Hopf (Bautin) points where l1 changes sign (bifurcation/hopf_curve.hpp).
#include <fmt/format.h>

#include <cmath>

#include "commands.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "hopf-curve", "Hopf curve through a point of the (x, y) plane by pseudo-arclength "
                    "continuation, with omega and the first Lyapunov coefficient along it and the "
                    "Bautin points (sign changes of l1) refined");
  auto opt = std::make_shared<CommonOptions>();
  struct Args {
    std::string x = "sigma2", y = "vb", x_range = "0:200", y_range = "0.001:0.003";
    double seed_x = 86.7572258123068, seed_y = 1.75e-3;
    bool log_x = false, log_y = false;
    double max_step = 0.01;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--x", a->x, "Parameter on the x axis")->capture_default_str();
  sub->add_option("--x-range", a->x_range, "x window A:B")->capture_default_str();
  sub->add_option("--y", a->y, "Parameter on the y axis")->capture_default_str();
  sub->add_option("--y-range", a->y_range, "y window A:B")->capture_default_str();
  add_number_option(*sub, "--seed-x", a->seed_x, "x of a point on or near the curve (e.g. a Hopf point)");
  add_number_option(*sub, "--seed-y", a->seed_y, "y of that point");
  sub->add_flag("--log-x", a->log_x, "Logarithmic x axis");
  sub->add_flag("--log-y", a->log_y, "Logarithmic y axis");
  add_number_option(*sub, "--max-step", a->max_step, "Largest continuation step in window units");
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    const auto [x0, x1] = parse_range(a->x_range, "--x-range");
    const auto [y0, y1] = parse_range(a->y_range, "--y-range");
    const ParamRange xr{a->x, x0, x1, 2,
                        a->log_x ? Spacing::logarithmic : Spacing::linear};
    const ParamRange yr{a->y, y0, y1, 2,
                        a->log_y ? Spacing::logarithmic : Spacing::linear};
    if (!(a->max_step > 0 && a->max_step <= 0.1))
      throw InputError(fmt::format("--max-step {} is out of range (allowed: 0 < max-step <= 0.1)",
                                   a->max_step));
    auto inside = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
    if (!inside(a->seed_x, x0, x1) || !inside(a->seed_y, y0, y1))
      throw InputError(fmt::format("--seed-x {} --seed-y {}: the seed must lie in the window "
                                   "[{}, {}] x [{}, {}]", a->seed_x, a->seed_y, x0, x1, y0, y1));
    HopfCurveOptions co;
    co.max_step = a->max_step;
    start_computation();
    const HopfCurve c = hopf_curve(p, xr, yr, {a->seed_x, a->seed_y}, co);

    nlohmann::json summary = to_json(c, a->x, a->y);
    summary["model"] = model_json(p.model().info());
    summary["parameters"] = parameters_json(p);
    summary["metadata"] = metadata_json("hopf-curve", p, argv());

    CsvTable t;
    std::vector<double> xs, ys, om, l1, crit;
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      xs.push_back(c.points[k][0]);
      ys.push_back(c.points[k][1]);
      om.push_back(c.omega[k]);
      l1.push_back(c.first_lyapunov[k]);
      // -1 supercritical, +1 subcritical, 0 degenerate or not computable
      crit.push_back(!std::isfinite(c.first_lyapunov[k]) ? 0.0
                     : c.criticality[k] == Criticality::supercritical ? -1.0
                     : c.criticality[k] == Criticality::subcritical ? 1.0 : 0.0);
    }
    t.add_column(a->x, p.set().info(p.index(xr.param)).unit, xs);
    t.add_column(a->y, p.set().info(p.index(yr.param)).unit, ys);
    t.add_column("omega", "rad/s", om);
    t.add_column("first_lyapunov", "", l1);
    t.add_column("criticality", "", crit);
    Outputs out;
    out.add_csv("hopf_curve.csv", t);
    std::string text = fmt::format("Hopf curve: {} points, {}\n", c.points.size(), to_string(c.ends));
    for (const auto& b : c.bautin)
      text += fmt::format("  bautin point: {} = {}, {} = {} (omega = {} rad/s)\n", a->x, b.param[0],
                          a->y, b.param[1], b.omega);
    if (c.bautin.empty()) text += "  no sign change of the first Lyapunov coefficient\n";
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(25, setup);

}  // namespace
}  // namespace stickslip::cli
