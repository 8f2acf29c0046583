// stickslip sweep: brute-force bifurcation diagram by simulation with continuation of attractors
// (integrate/sweep.hpp). Writes sweep.csv (one row per point and direction) and summary.json.
#include <cmath>
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/requests/sweep.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "sweep", "Brute-force bifurcation diagram: the attractor at each value of one parameter, each "
               "point starting from the previous attractor (up, down or both; hysteresis)");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a SweepRequest (requests/sweep.hpp), checked by the library
  // exactly as for Python's stickslip.sweep.
  auto a = std::make_shared<SweepRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    const SweepOptions so = a->validate(p);
    start_computation();
    Progress progress("sweep", opt->quiet);
    const SweepResult res = a->run(p, so, [&progress](double f) { progress.update(f); });
    progress.done();

    const ParameterInfo& pinfo = p.set().info(p.index(so.param));
    const std::string pname = pinfo.name;
    const ModelInfo& model = p.model().info();
    const StateInfo& first = model.states.front();
    CsvTable t;
    std::vector<double> value, dir, kind, failed, amp, period, minvr, stick, xmin, xmax, sw, tused, steps;
    int n_failed = 0;
    for (const auto* list : {&res.up, &res.down})
      for (const SweepPoint& pt : *list) {
        const bool cyc = pt.attractor == AttractorKind::cycle;
        value.push_back(pt.value);
        dir.push_back(pt.up ? 1.0 : -1.0);
        kind.push_back(pt.attractor == AttractorKind::equilibrium ? 0.0 : (cyc ? 1.0 : 2.0));
        failed.push_back(pt.failed ? 1.0 : 0.0);
        amp.push_back(cyc ? pt.cycle.amplitude : 0.0);
        period.push_back(cyc ? pt.cycle.period : std::nan(""));
        minvr.push_back(cyc ? pt.cycle.min_vr : std::nan(""));
        stick.push_back(cyc ? pt.cycle.stick_fraction : 0.0);
        xmin.push_back(cyc ? pt.cycle.x_min() : pt.final_state[0]);
        xmax.push_back(cyc ? pt.cycle.x_max() : pt.final_state[0]);
        sw.push_back(cyc ? pt.cycle.switchings : 0);
        tused.push_back(pt.t_end);
        steps.push_back(static_cast<double>(pt.stats.steps));
        n_failed += pt.failed ? 1 : 0;
      }
    t.add_column(pname, pinfo.unit, value);
    t.add_column("direction", "", dir);        // +1 up, -1 down
    t.add_column("attractor", "", kind);       // 0 equilibrium, 1 cycle, 2 undecided
    t.add_column("failed", "", failed);
    const OutputUnits u = output_units(p.model().info());  // none for a dimensionless model file
    t.add_column("amplitude", u.amplitude, amp);
    t.add_column("period", u.time, period);
    t.add_column("min_vr", u.vr, minvr);
    t.add_column("stick_fraction", "", stick);
    t.add_column(first.name + "_min", first.unit, xmin);
    t.add_column(first.name + "_max", first.unit, xmax);
    t.add_column("switchings", "", sw);
    t.add_column("t_used", u.time, tused);
    t.add_column("steps", "", steps);

    const nlohmann::json summary = sweep_summary(p, *a, so, res, argv());
    Outputs out;
    out.add_csv("sweep.csv", t);
    std::string text;
    for (const auto* list : {&res.up, &res.down}) {
      if (list->empty()) continue;
      int ncyc = 0, neq = 0, nund = 0;
      for (const SweepPoint& pt : *list)
        (pt.attractor == AttractorKind::cycle ? ncyc : pt.attractor == AttractorKind::equilibrium ? neq : nund)++;
      text += fmt::format("{}: {} points: {} cycle, {} equilibrium, {} undecided\n",
                          list == &res.up ? "up" : "down", list->size(), ncyc, neq, nund);
    }
    if (n_failed > 0) text += fmt::format("{} points failed (see sweep.csv, column failed)\n", n_failed);
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(60, setup);

}  // namespace
}  // namespace stickslip::cli
