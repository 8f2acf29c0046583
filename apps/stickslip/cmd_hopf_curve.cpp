// stickslip hopf-curve: continue a Hopf point in a second parameter: the Hopf curve in
// a plane of two parameters with omega and the first Lyapunov coefficient at every point, and the
// generalized Hopf (Bautin) points where l1 changes sign (bifurcation/hopf_curve.hpp).
#include <fmt/format.h>

#include <cmath>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/hopf_curve.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "hopf-curve", "Hopf curve through a point of the (x, y) plane by pseudo-arclength "
                    "continuation, with omega and the first Lyapunov coefficient along it and the "
                    "Bautin points (sign changes of l1) refined");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a HopfCurveRequest (requests/hopf_curve.hpp), as Python's
  // arguments (its seed is --seed-x and --seed-y here).
  auto a = std::make_shared<HopfCurveRequest>();
  const auto bound = add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a, bound] {
    const Parameters p = resolve(*opt);
    bound->finish();
    a->validate();
    start_computation();
    const HopfCurve c = a->run(p);

    const nlohmann::json summary = hopf_curve_summary(p, *a, c, argv());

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
    t.add_column(a->x, p.set().info(p.index(a->x)).unit, xs);
    t.add_column(a->y, p.set().info(p.index(a->y)).unit, ys);
    const std::string angular = output_units(p.model().info()).angular;  // none when dimensionless
    t.add_column("omega", angular, om);
    t.add_column("first_lyapunov", "", l1);
    t.add_column("criticality", "", crit);
    Outputs out;
    out.add_csv("hopf_curve.csv", t);
    std::string text = fmt::format("Hopf curve: {} points, {}\n", c.points.size(), to_string(c.ends));
    for (const auto& b : c.bautin)
      text += fmt::format("  bautin point: {} = {}, {} = {} (omega = {}{})\n", a->x, b.param[0],
                          a->y, b.param[1], b.omega, unit_suffix(angular));
    if (c.bautin.empty()) text += "  no sign change of the first Lyapunov coefficient\n";
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(25, setup);

}  // namespace
}  // namespace stickslip::cli
