// stickslip chart: stability chart in a plane of two parameters (paper Fig. 4).
#include <fmt/format.h>

#include "commands.hpp"
#include "stickslip/io/chart_tables.hpp"
#include "stickslip/io/results_json.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "chart", "Stability chart in a plane of two parameters: region map (stable, or which "
               "Routh-Hurwitz condition fails) and every boundary branch, traced by continuation");
  auto opt = std::make_shared<CommonOptions>();
  struct Args {
    std::string x = "sigma2", y = "vb", x_range = "0:200", y_range = "0.001:0.003";
    std::size_t nx = 201, ny = 201, threads = 0;
    bool log_x = false, log_y = false, no_boundaries = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--x", a->x, "Parameter on the x axis")->capture_default_str();
  sub->add_option("--x-range", a->x_range, "x range A:B")->capture_default_str();
  sub->add_option("--y", a->y, "Parameter on the y axis")->capture_default_str();
  sub->add_option("--y-range", a->y_range, "y range A:B")->capture_default_str();
  add_count_option(*sub, "--nx", a->nx, "Grid points in x (nx * ny <= 100000000)", 2, 100'000);
  add_count_option(*sub, "--ny", a->ny, "Grid points in y (nx * ny <= 100000000)", 2, 100'000);
  sub->add_flag("--log-x", a->log_x, "Logarithmic x axis");
  sub->add_flag("--log-y", a->log_y, "Logarithmic y axis");
  add_count_option(*sub, "--threads", a->threads, "Threads for the region map (0: all cores)", 0, 256);
  sub->add_flag("--no-boundaries", a->no_boundaries, "Region map only");
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    const auto [x0, x1] = parse_range(a->x_range, "--x-range");
    const auto [y0, y1] = parse_range(a->y_range, "--y-range");
    constexpr std::size_t max_cells = 100'000'000;
    if (a->nx < 2 || a->ny < 2 || a->nx * a->ny > max_cells)
      throw InputError(fmt::format("--nx {} --ny {}: grid out of range (allowed: nx, ny >= 2 and "
                                   "nx * ny <= {})", a->nx, a->ny, max_cells));
    const ParamRange xr{a->x, x0, x1, a->nx,
                        a->log_x ? Spacing::logarithmic : Spacing::linear};
    const ParamRange yr{a->y, y0, y1, a->ny,
                        a->log_y ? Spacing::logarithmic : Spacing::linear};
    ChartOptions co;
    co.threads = a->threads;
    co.trace_boundaries = !a->no_boundaries;
    start_computation();
    Progress progress("chart", opt->quiet);
    const StabilityChart chart = stability_chart(p, xr, yr, co);
    progress.done();
    nlohmann::json summary = to_json(chart, p.set());
    summary["model"] = model_json(p.model().info());
    summary["parameters"] = parameters_json(p);
    summary["metadata"] = metadata_json("chart", p, argv());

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
