// stickslip chart: stability chart in a plane of two parameters (paper Fig. 4).
#include <fmt/format.h>

#include <filesystem>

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
    // A map folder to draw under the chart: checked before anything is computed.
    std::filesystem::path map_dir;
    if (a->map_dir) {
      map_dir = std::filesystem::absolute(*a->map_dir);
      if (!std::filesystem::is_regular_file(map_dir / "map.csv"))
        fail<ChartRequest>({{"map_dir", *a->map_dir}}, "has no map.csv (a folder written by `stickslip map --out`)");
    }
    const StabilityChart chart = a->run(p);
    ChartRequest::Cycles cyc;
    if (a->cycles) cyc = a->run_cycles(p, chart, [&](double f) { progress.update(f); });
    progress.done();
    nlohmann::json summary = chart_summary(p, chart, argv());
    if (a->cycles)
      summary["cycle_curves"] = {
          {"fold", cyc.fold.points.empty() ? nlohmann::json(nullptr) : to_json(cyc.fold, a->x, a->y)["curves"][0]},
          {"grazing", cyc.grazing.points.empty() ? nlohmann::json(nullptr) : to_json(cyc.grazing, a->x, a->y)["curves"][0]},
          {"note", cyc.note}};
    if (a->map_dir) summary["map_dir"] = map_dir.string();

    Outputs out;
    out.add_csv("region_map.csv", region_map_table(chart, p.set()));
    out.add_csv("boundaries.csv", boundary_table(chart, p.set()));
    const std::string xunit = p.set().info(p.index(a->x)).unit, yunit = p.set().info(p.index(a->y)).unit;
    for (const auto& [c, file] : {std::pair{&cyc.fold, "fold_curve.csv"}, std::pair{&cyc.grazing, "grazing_curve.csv"}}) {
      if (c->points.empty()) continue;
      CsvTable ct;
      std::vector<double> cx, cy;
      for (const CycleCurvePoint& q : c->points) {
        cx.push_back(q.x);
        cy.push_back(q.y);
      }
      ct.add_column(a->x, xunit, cx);
      ct.add_column(a->y, yunit, cy);
      out.add_csv(file, ct);
    }

    std::string text = fmt::format("{} boundary branch(es)\n", chart.boundaries.size());
    for (const auto& b : chart.boundaries)
      text += fmt::format("  {}: {} points, from ({}, {}) to ({}, {}), {}\n", to_string(b.kind),
                          b.points.size(), b.points.front()[0], b.points.front()[1],
                          b.points.back()[0], b.points.back()[1], to_string(b.ends));
    for (const auto& sp : chart.special_points)
      text += fmt::format("  {} point: {} = {}, {} = {} (omega = {}{})\n", to_string(sp.type), a->x, sp.x,
                          a->y, sp.y, sp.omega, unit_suffix(output_units(p.model().info()).angular));
    for (const auto& r : summary["regions"])
      text += fmt::format("  {} cells: {}\n", r["cells"].get<std::size_t>(),
                          r["name"].get<std::string>());
    if (a->cycles) {
      for (const auto& [c, name] : {std::pair{&cyc.fold, "fold"}, std::pair{&cyc.grazing, "grazing"}})
        if (!c->points.empty())
          text += fmt::format("  {} curve of cycles: {} points, ends {}/{}\n", name, c->points.size(), c->end_backward,
                              c->end_forward);
      for (const CycleCurveSpecial& sp : cyc.fold.special)
        text += fmt::format("  {} of the fold curve: {} = {}, {} = {}\n", sp.type, a->x, sp.x, a->y, sp.y);
      if (!cyc.note.empty()) text += "  " + cyc.note + "\n";
    }
    const bool figure = (a->cycles || a->map_dir) && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figure) draw_figures("chart", staging, {"stability_chart"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(30, setup);

}  // namespace
}  // namespace stickslip::cli
