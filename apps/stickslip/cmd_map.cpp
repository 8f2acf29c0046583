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
#include "stickslip/integrate/basin.hpp"
#include "stickslip/io/results_json.hpp"

namespace stickslip::cli {
namespace {

struct MapArgs {
  std::string x = "sigma2", y = "vb", x_range = "0:200", y_range = "0.0005:0.005";
  std::size_t nx = 41, ny = 31;
  bool log_x = false, log_y = false, cont = false, no_figures = false, resume = false;
  std::vector<std::string> initial;
  double t_end = 500, rtol = 1e-8;
  std::string method = "auto", checkpoint;
  int threads = 0;
};

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "map", "Attractor map: the attractor (kind, amplitude, period, min v_r, stick fraction) at each "
             "cell of a grid of two parameters, with the linear stability boundary of chart; threads, "
             "or MPI processes under mpirun");
  auto opt = std::make_shared<CommonOptions>();
  auto a = std::make_shared<MapArgs>();
  sub->add_option("--x", a->x, "x parameter")->capture_default_str();
  sub->add_option("--x-range", a->x_range, "x range A:B")->capture_default_str();
  add_count_option(*sub, "--nx", a->nx, "Grid points in x (nx * ny <= 100000000)", 2, 100'000);
  sub->add_option("--y", a->y, "y parameter")->capture_default_str();
  sub->add_option("--y-range", a->y_range, "y range C:D")->capture_default_str();
  add_count_option(*sub, "--ny", a->ny, "Grid points in y, the rows (one unit of work each; nx * ny <= 100000000)",
                   2, 100'000);
  sub->add_flag("--log-x", a->log_x, "Logarithmic x axis");
  sub->add_flag("--log-y", a->log_y, "Logarithmic y axis");
  sub->add_flag("--continue", a->cont, "Start each cell from the previous cell's attractor (rows in "
                                       "increasing x): hysteresis shows");
  sub->add_option("--initial", a->initial, "Initial value of one state, NAME=VALUE (repeatable; the "
                                           "others: the model's initial state at the cell)")
      ->take_all();
  add_number_option(*sub, "--t-end", a->t_end, "Simulated time allowed per cell [s]; a cell stops once decided");
  add_number_option(*sub, "--rtol", a->rtol, "Relative tolerance (1e-14 .. 1e-2)");
  sub->add_option("--method", a->method, "auto, explicit (= dopri5), dop853, implicit (= rodas4) or rodas5p")
      ->capture_default_str();
  add_count_option(*sub, "--threads", a->threads, "Threads per process (0: all cores, 1 per process under mpirun)",
                   0, 1024);
  sub->add_option("--checkpoint", a->checkpoint,
                  "Folder that keeps the finished rows (for --resume): new or empty, or this run's (its "
                  "run.key) with --resume; not inside --out");
  sub->add_flag("--resume", a->resume, "Finish the run of --checkpoint, computing only the unfinished rows");
  sub->add_flag("--no-figures", a->no_figures, "Write data only (no matplotlib)");
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    // Every check before any work, on every process (distributed.hpp).
    std::optional<Parameters> p_;
    std::optional<MapPlan> plan_;
    check_on_every_process([&] {
      p_.emplace(resolve(*opt));
      const Parameters& p = *p_;
      const ModelInfo& model = p.model().info();
      const auto [x0, x1] = parse_range(a->x_range, "--x-range");
      const auto [y0, y1] = parse_range(a->y_range, "--y-range");
      MapOptions o;
      o.x = {a->x, x0, x1, a->nx, a->log_x ? Spacing::logarithmic : Spacing::linear};
      o.y = {a->y, y0, y1, a->ny, a->log_y ? Spacing::logarithmic : Spacing::linear};
      o.continue_from_neighbour = a->cont;
      if (!a->initial.empty()) {
        Eigen::VectorXd w = paper_initial_state(p);
        for (const std::string& s : a->initial) {
          const auto eq = s.find('=');
          if (eq == std::string::npos) throw InputError(fmt::format("--initial '{}' is not NAME=VALUE", s));
          w[model.state_index(s.substr(0, eq))] = parse_finite(s.substr(eq + 1), "--initial " + s.substr(0, eq));
        }
        o.w0 = w;
      }
      o.t_end = a->t_end;
      o.integrate.rtol = a->rtol;
      o.integrate.method = method_from_name(a->method);
      o.threads = default_threads(a->threads);
      check_checkpoint_option(a->checkpoint, a->resume, opt->out);
      plan_.emplace(p, o);
    });
    const Parameters& p = *p_;
    const ModelInfo& model = p.model().info();
    const MapPlan& plan = *plan_;
    const MapOptions& o = plan.options();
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
    t.add_column("amplitude", model.states.front().unit, amp);
    t.add_column("period", "s", period);
    t.add_column("min_vr", "m/s", minvr);
    t.add_column("stick_fraction", "", stick);
    t.add_column("linear_label", "", lin);  // the chart's Routh-Hurwitz label, 0: stable
    t.add_column("linear_stable", "", stable);
    t.add_column("decided_at", "s", decided);
    t.add_column("steps", "", steps);
    t.add_column("status", "", status);

    // The chart's traced boundaries on the same ranges, for the figure.
    CsvTable bt;
    std::vector<double> bx, by, bb;
    const StabilityChart ch = stability_chart(p, xr, yr);  // the grid was checked as the chart's (MapPlan)
    for (std::size_t b = 0; b < ch.boundaries.size(); ++b)
      for (const auto& pt : ch.boundaries[b].points) {
        bx.push_back(pt[0]);
        by.push_back(pt[1]);
        bb.push_back(double(b));
      }
    bt.add_column(xr.param, "", bx);
    bt.add_column(yr.param, "", by);
    bt.add_column("branch", "", bb);

    std::size_t counts[3] = {0, 0, 0}, eq_unstable = 0;
    for (const MapCell& c : r.cells) {
      ++counts[c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : 2];
      if (c.result.kind == AttractorKind::equilibrium && c.linear_label != 0) ++eq_unstable;
    }
    nlohmann::json summary = {{"x", {{"param", xr.param}, {"from", xr.from}, {"to", xr.to}, {"n", xr.n},
                                     {"log", xr.spacing == Spacing::logarithmic}}},
                              {"y", {{"param", yr.param}, {"from", yr.from}, {"to", yr.to}, {"n", yr.n},
                                     {"log", yr.spacing == Spacing::logarithmic}}},
                              {"continue", a->cont},
                              {"cells", r.cells.size()},
                              {"equilibrium", counts[0]},
                              {"cycle", counts[1]},
                              {"undecided", counts[2]},
                              {"equilibrium_where_linearly_unstable", eq_unstable},
                              {"t_end", o.t_end},
                              {"rtol", o.integrate.rtol},
                              {"processes", process_count()},
                              {"threads", plan.options().threads}};
    summary["model"] = model_json(model);
    summary["parameters"] = parameters_json(p);
    summary["metadata"] = metadata_json("map", p, argv());
    Outputs out;
    out.add_csv("map.csv", t);
    out.add_csv("boundaries.csv", bt);
    const std::string text = fmt::format("{} cells: {} equilibrium, {} cycle, {} undecided\n", r.cells.size(),
                                         counts[0], counts[1], counts[2]);
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("map", staging, {"attractor_map"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(64, setup);

}  // namespace
}  // namespace stickslip::cli
