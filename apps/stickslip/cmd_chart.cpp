// stickslip chart: stability chart in a plane of two parameters (paper Fig. 4).
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/chart.hpp"
#include "stickslip/io/chart_tables.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "chart", "Stability chart in a plane of two parameters: region map (stable, or which "
               "Routh-Hurwitz condition fails) and every boundary branch, traced by continuation");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a ChartRequest (requests/chart.hpp), as Python's arguments.
  auto a = std::make_shared<ChartRequest>();
  const auto bound = add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a, bound] {
    const Parameters p = resolve(*opt);
    bound->finish();
    a->validate();
    start_computation();
    Progress progress("chart", opt->quiet);
    const StabilityChart chart = a->run(p);
    progress.done();
    const nlohmann::json summary = chart_summary(p, chart, argv());

    Outputs out;
    out.add_csv("region_map.csv", region_map_table(chart, p.set()));
    out.add_csv("boundaries.csv", boundary_table(chart, p.set()));

    std::string text = fmt::format("{} boundary branch(es)\n", chart.boundaries.size());
    for (const auto& b : chart.boundaries)
      text += fmt::format("  {}: {} points, from ({}, {}) to ({}, {}), {}\n", to_string(b.kind),
                          b.points.size(), b.points.front()[0], b.points.front()[1],
                          b.points.back()[0], b.points.back()[1], to_string(b.ends));
    for (const auto& sp : chart.special_points)
      text += fmt::format("  {} point: {} = {}, {} = {} (omega = {} rad/s)\n", to_string(sp.type), a->x, sp.x,
                          a->y, sp.y, sp.omega);
    for (const auto& r : summary["regions"])
      text += fmt::format("  {} cells: {}\n", r["cells"].get<std::size_t>(),
                          r["name"].get<std::string>());
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(30, setup);

}  // namespace
}  // namespace stickslip::cli
