// stickslip basin: basin stability (integrate/basin.hpp): sample initial states in a box (or read
// them), integrate each to its attractor, classify, and report each attractor's fraction with its
// standard error, optionally along a parameter. Threads, or MPI processes under mpirun
// (distributed.hpp); --checkpoint/--resume. Writes summary.json, samples.csv and two figures.
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "distributed.hpp"
#include "request_options.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "basin", "Basin stability: sample initial states, integrate each to its attractor, and report "
               "each attractor's fraction with its standard error (optionally along a parameter); "
               "threads, or MPI processes under mpirun");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a BasinRequest (requests/basin.hpp), as Python's arguments;
  // --checkpoint, --resume, --plane and --no-figures are the CLI's own fields there.
  auto a = std::make_shared<BasinRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    // Every check before any work, on every process (distributed.hpp).
    std::optional<Parameters> p_;
    std::optional<BasinPlan> plan_;
    check_on_every_process([&] {
      p_.emplace(resolve(*opt));
      BasinOptions o = a->validate(*p_);
      o.threads = default_threads(a->threads);
      check_checkpoint_option(a->checkpoint, a->resume, opt->out);
      plan_.emplace(a->plan(*p_, o));
      a->plane_states(p_->model().info());  // a bad --plane before any work
    });
    const Parameters& p = *p_;
    const ModelInfo& model = p.model().info();
    const BasinPlan& plan = *plan_;
    const BasinOptions& o = plan.options();
    start_computation();
    const auto chunks = run_plan(plan, "basin", opt->quiet, a->checkpoint, a->resume);
    if (!is_output_rank()) return;  // the other processes of an MPI job write nothing
    const BasinResult r = plan.assemble(chunks);

    // samples.csv: one row per (value, sample): the value, the sample, its initial state, label,
    // kind (0 equilibrium, 1 cycle, 2 undecided), the attractor's measures, how it was decided.
    CsvTable t;
    std::vector<double> value, sample, label, kind, period, amp, stick, minvr, decided, tused, steps, linear, status;
    std::vector<Eigen::VectorXd> w0s;
    for (const BasinPoint& pt : r.points)
      for (std::size_t i = 0; i < pt.results.size(); ++i) {
        const BasinSample& s = pt.results[i];
        value.push_back(pt.param_value);
        sample.push_back(double(i));
        w0s.push_back(r.initial_states[i]);
        label.push_back(s.label);
        kind.push_back(s.kind == AttractorKind::equilibrium ? 0 : s.kind == AttractorKind::cycle ? 1 : 2);
        period.push_back(s.period);
        amp.push_back(s.amplitude);
        stick.push_back(s.stick_fraction);
        minvr.push_back(s.min_vr);
        decided.push_back(s.decided_at);
        tused.push_back(s.t_used);
        steps.push_back(s.steps);
        linear.push_back(s.linear ? 1 : 0);
        status.push_back(double(static_cast<int>(s.status)));
      }
    const std::string pname = o.param.empty() ? "param_value" : plan.options().param;
    const std::string punit = o.param.empty() ? "" : p.set().info(p.index(o.param)).unit;
    t.add_column(pname, punit, value, /*empty_nan=*/o.param.empty());  // no parameter: empty cells
    t.add_column("sample", "", sample);
    add_state_columns(t, model, w0s);
    t.add_column("label", "", label);
    t.add_column("kind", "", kind);
    const OutputUnits u = output_units(model);  // none for a dimensionless model file
    t.add_column("period", u.time, period);
    t.add_column("amplitude", u.amplitude, amp);
    t.add_column("stick_fraction", "", stick);
    t.add_column("min_vr", u.vr, minvr);
    t.add_column("decided_at", u.time, decided);
    t.add_column("t_used", u.time, tused);
    t.add_column("steps", "", steps);
    t.add_column("linear_rule", "", linear);
    t.add_column("status", "", status);

    const nlohmann::json summary = basin_summary(p, *a, plan, r, process_count(), argv());
    Outputs out;
    out.add_csv("samples.csv", t);
    std::string text;
    for (const BasinPoint& pt : r.points) {
      if (!o.param.empty()) text += fmt::format("{} = {}: ", pname, format_double(pt.param_value));
      std::string parts;
      for (const BasinAttractor& at : pt.attractors)
        parts += fmt::format("{}{} {} {:.4f} +- {:.4f}", parts.empty() ? "" : ", ",
                             at.kind == AttractorKind::equilibrium ? "equilibrium" : "cycle", at.label, at.fraction,
                             at.standard_error);
      text += fmt::format("{} samples: {}; undecided {:.4f}\n", pt.samples, parts.empty() ? "none decided" : parts,
                          pt.undecided);
    }
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("basin", staging, {"basin_fractions", "basin_plane"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(62, setup);

}  // namespace
}  // namespace stickslip::cli
