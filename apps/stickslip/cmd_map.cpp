// stickslip map: the attractor at each cell of a grid of two parameters (integrate/basin.hpp,
// MapPlan), from a fixed initial state or (--continue) from the previous cell's attractor along
// each row; the chart's linear stability label of each cell and its traced boundaries beside it.
// Threads, or MPI processes under mpirun (distributed.hpp); --checkpoint/--resume. Writes
// map.csv (one row per cell), boundaries.csv, summary.json and a figure.
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "distributed.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "request_options.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "map", "Attractor map: the attractor (kind, amplitude, period, min v_r, stick fraction) at each "
             "cell of a grid of two parameters, with the linear stability boundary of chart; threads, "
             "or MPI processes under mpirun");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a MapRequest (requests/basin.hpp), as Python's arguments;
  // --checkpoint, --resume and --no-figures are the CLI's own fields there.
  auto a = std::make_shared<MapRequest>();
  const auto bound = add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a, bound] {
    // Every check before any work, on every process (distributed.hpp).
    std::optional<Parameters> p_;
    std::optional<MapPlan> plan_;
    check_on_every_process([&] {
      p_.emplace(resolve(*opt));
      bound->finish();
      MapOptions o = a->validate(*p_);
      o.threads = default_threads(a->threads);
      check_checkpoint_option(a->checkpoint, a->resume, opt->out);
      plan_.emplace(a->plan(*p_, o));
    });
    const Parameters& p = *p_;
    const ModelInfo& model = p.model().info();
    const MapPlan& plan = *plan_;
    start_computation();
    const auto chunks = run_plan(plan, "map", opt->quiet, a->checkpoint, a->resume);
    if (!is_output_rank()) return;
    const MapResult r = plan.assemble(chunks);
    const ParamRange& xr = plan.options().x;
    const ParamRange& yr = plan.options().y;

    CsvTable t;
    std::vector<double> xs, ys, kind, amp, period, minvr, stick, lin, stable, decided, steps, status;
    for (std::size_t j = 0; j < r.ny; ++j)
      for (std::size_t i = 0; i < r.nx; ++i) {
        const MapCell& c = r.cells[j * r.nx + i];
        xs.push_back(xr.at(i));
        ys.push_back(yr.at(j));
        kind.push_back(c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : 2);
        amp.push_back(c.result.amplitude);
        period.push_back(c.result.period);
        minvr.push_back(c.result.min_vr);
        stick.push_back(c.result.stick_fraction);
        lin.push_back(c.linear_label);
        stable.push_back(c.linear_label == 0 ? 1 : 0);
        decided.push_back(c.result.decided_at);
        steps.push_back(c.result.steps);
        status.push_back(double(static_cast<int>(c.result.status)));
      }
    t.add_column(xr.param, p.set().info(p.index(xr.param)).unit, xs);
    t.add_column(yr.param, p.set().info(p.index(yr.param)).unit, ys);
    t.add_column("kind", "", kind);  // 0 equilibrium, 1 cycle, 2 undecided
    const OutputUnits u = output_units(model);  // none for a dimensionless model file
    t.add_column("amplitude", u.amplitude, amp);
    t.add_column("period", u.time, period);
    t.add_column("min_vr", u.vr, minvr);
    t.add_column("stick_fraction", "", stick);
    t.add_column("linear_label", "", lin);  // the chart's Routh-Hurwitz label, 0: stable
    t.add_column("linear_stable", "", stable);
    t.add_column("decided_at", u.time, decided);
    t.add_column("steps", "", steps);
    t.add_column("status", "", status);

    // The chart's traced boundaries on the same ranges, for the figure.
    CsvTable bt;
    std::vector<double> bx, by, bb;
    // A forced model has no equilibrium, hence no chart: no boundaries.
    const StabilityChart ch = model.forced() ? StabilityChart{} : stability_chart(p, xr, yr);  // grid checked (MapPlan)
    for (std::size_t b = 0; b < ch.boundaries.size(); ++b)
      for (const auto& pt : ch.boundaries[b].points) {
        bx.push_back(pt[0]);
        by.push_back(pt[1]);
        bb.push_back(double(b));
      }
    bt.add_column(xr.param, "", bx);
    bt.add_column(yr.param, "", by);
    bt.add_column("branch", "", bb);

    const nlohmann::json summary = map_summary(p, *a, plan, r, process_count(), argv());
    Outputs out;
    out.add_csv("map.csv", t);
    out.add_csv("boundaries.csv", bt);
    const std::string text = fmt::format("{} cells: {} equilibrium, {} cycle, {} undecided\n", r.cells.size(),
                                         summary["equilibrium"].get<std::size_t>(),
                                         summary["cycle"].get<std::size_t>(), summary["undecided"].get<std::size_t>());
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("map", staging, {"attractor_map"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(64, setup);

}  // namespace
}  // namespace stickslip::cli
