// stickslip simulate: one trajectory from an initial state, with the attractor it settles on.
// Writes timeseries.csv (t, the model's states, each contact's v_r and friction force, the stick
// flag), events.csv (v_r = 0 crossings, other kinks and Poincare section returns), for models with
// set-valued contacts (friction=coulomb) transitions.csv (every change of a contact's mode), and
// summary.json (docs/integration.md).
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {

namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "simulate",
      "Integrate one trajectory (adaptive dop853 / dopri5 / rodas4 / rodas5p, landing on v_r = 0; with "
      "friction=coulomb each contact in stick or slip modes, transitions in transitions.csv) and classify "
      "its attractor (equilibrium, cycle, undecided) by the return map on x = x_e");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a SimulateRequest (requests/simulate.hpp), checked by the
  // library exactly as for Python's stickslip.simulate.
  auto a = std::make_shared<SimulateRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    const SimulateSetup setup = a->validate(p);
    start_computation();
    const int user_sections = setup.user_sections;
    const SimulationResult r = a->run(p, setup);
    const IntegrationResult& ir = r.integration;
    const double thr = setup.stick_threshold;
    const ModelInfo& model = p.model().info();
    const OutputUnits units = output_units(model);  // none for a dimensionless model file
    int contacts = 0;
    for (const SwitchingInfo& sw : model.switching)
      if (sw.kind == SwitchingKind::contact) ++contacts;

    CsvTable series;
    {
      const std::size_t rows = ir.samples.size();
      std::vector<double> t(ir.samples.t), stick(rows);
      std::vector<std::vector<double>> vr(static_cast<std::size_t>(contacts), std::vector<double>(rows));
      std::vector<std::vector<double>> force(static_cast<std::size_t>(contacts), std::vector<double>(rows));
      std::vector<Eigen::VectorXd> states(rows);
      Eigen::MatrixXd c_vr, c_force;
      p.model().impl().sample_contacts(p, ir.samples, c_vr, c_force);
      for (std::size_t k = 0; k < rows; ++k) {
        states[k] = ir.samples.state(k);
        // Set-valued contacts: stuck is the mode; otherwise |v_r| below the stick threshold.
        const ContactMode* modes = ir.samples.modes_at(k);
        bool sticking = false;
        for (int c = 0; c < contacts; ++c) {
          const Eigen::Index kk = Eigen::Index(k);
          vr[std::size_t(c)][k] = c_vr(kk, c);
          force[std::size_t(c)][k] = c_force(kk, c);
          sticking = sticking || (modes ? modes[c] == ContactMode::stick : std::abs(c_vr(kk, c)) < thr);
        }
        stick[k] = sticking ? 1.0 : 0.0;
      }
      series.add_column("t", units.time, t);
      add_state_columns(series, model, states);
      // One contact (the belt): v_r, friction_force; several (a chain): v_r_i, friction_force_i.
      for (int c = 0; c < contacts; ++c) {
        const std::string suffix = contacts == 1 ? "" : "_" + std::to_string(c + 1);
        const std::string vr_unit = std::size_t(c) < model.switching.size() ? model.switching[std::size_t(c)].unit : "";
        series.add_column("v_r" + suffix, vr_unit, vr[std::size_t(c)]);  // a header drops "1"
        series.add_column("friction_force" + suffix, units.force, force[std::size_t(c)]);
      }
      series.add_column("stick", "", stick);
    }
    CsvTable events;
    {
      std::vector<double> t, kind, index, dir;
      std::vector<Eigen::VectorXd> states;
      for (const Event& e : ir.events) {
        t.push_back(e.t);
        // 0: v_r = 0 crossing, 1: return to x = x_e upward (attractor section), 2: user section,
        // 3: another kink of the field
        kind.push_back(event_kind(e, user_sections, contacts));
        index.push_back(e.kind == EventKind::section && e.index < user_sections ? e.index : -1);
        dir.push_back(e.direction);
        states.push_back(e.w);
      }
      events.add_column("t", units.time, t);
      events.add_column("kind", "", kind);
      events.add_column("section", "", index);  // user section index (order of --section), else -1
      events.add_column("direction", "", dir);
      add_state_columns(events, model, states);
    }

    // Set-valued contacts: every change of a contact's mode (contact 1-based, modes -1 slip-, 0
    // stick, +1 slip+).
    CsvTable transitions;
    const bool modal = ir.samples.contacts > 0 || !ir.final_modes.empty();
    if (modal) {
      std::vector<double> t, contact, from, to;
      for (const ModeTransition& m : ir.transitions) {
        t.push_back(m.t);
        contact.push_back(m.contact + 1);
        from.push_back(static_cast<int>(m.from));
        to.push_back(static_cast<int>(m.to));
      }
      transitions.add_column("t", units.time, t);
      transitions.add_column("contact", "", contact);
      transitions.add_column("from", "", from);
      transitions.add_column("to", "", to);
    }

    const nlohmann::json summary = simulate_summary(p, *a, setup, r, argv());

    Outputs out;
    out.add_csv("timeseries.csv", series);
    out.add_csv("events.csv", events);
    if (modal) out.add_csv("transitions.csv", transitions);
    const std::string ts = unit_suffix(units.time);
    std::string text = fmt::format("status: {} at t = {}{}\nattractor: {}{}\n", status_name(ir.status), ir.t, ts,
                                   attractor_name(r.attractor), r.message.empty() ? "" : " (" + r.message + ")");
    if (r.attractor == AttractorKind::cycle && model.forced())
      // A forced model's response on the stroboscopic map (docs/integration.md, "Forced models").
      text += fmt::format("periodic response of {} forcing period{} (k = {}{}): period {}{}, amplitude {}{}, "
                          "min v_r {}{}, stick fraction {}\n",
                          r.cycle.multiplicity, r.cycle.multiplicity == 1 ? "" : "s", r.cycle.multiplicity,
                          r.cycle.multiplicity == 1 ? "" : ", a subharmonic", r.cycle.period, ts, r.cycle.amplitude,
                          unit_suffix(units.amplitude), r.cycle.min_vr, unit_suffix(units.vr), r.cycle.stick_fraction);
    else if (r.attractor == AttractorKind::cycle)
      text += fmt::format("cycle: period {}{}, amplitude {}{}, min v_r {}{}, stick fraction {}\n", r.cycle.period, ts,
                          r.cycle.amplitude, unit_suffix(units.amplitude), r.cycle.min_vr, unit_suffix(units.vr),
                          r.cycle.stick_fraction);
    text += "final state: " + state_text(ir.w, model) + "\n";
    text += fmt::format("steps {} (rejected {}, landings {}), f evals {}, Jacobians {}, events {}\n",
                        ir.stats.steps, ir.stats.rejected, ir.stats.landings, ir.stats.f_evals,
                        ir.stats.jacobian_evals, ir.stats.events);
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(50, setup);

}  // namespace
}  // namespace stickslip::cli
