// stickslip cycles: the branch of periodic orbits born at a Hopf point, by orthogonal collocation
// (bifurcation/periodic.hpp, docs/periodic.md), with Floquet multipliers and special points.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/cycles.hpp"
#include "stickslip/integrate/forced.hpp"
#include "stickslip/io/integrate_json.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "cycles", "Branch of periodic orbits from the Hopf point nearest --from-hopf, or from the "
                "cycle a simulation reaches (--from-simulation), to --to: orthogonal collocation "
                "with mesh adaptation; period, amplitude, min v_r, Floquet multipliers, stability; "
                "folds, period doublings, tori, grazing (onset of sticking); with friction=coulomb the "
                "stick-slip cycles as hybrid orbits (stick and slip segments, grazing-sliding)");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a CyclesRequest (requests/cycles.hpp), as Python's arguments.
  auto a = std::make_shared<CyclesRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    // Required, but checked after the config's [cycles] table is applied (it may give it);
    // validate() asks for one of --from-hopf and --from-simulation.
    require_given(*opt, "--to");
    const std::size_t which = p.index(a->param);
    CycleOptions cyc = a->validate();
    Progress progress("cycles", opt->quiet);
    double start = a->from_hopf ? *a->from_hopf : p.values()[which];
    cyc.on_point = [&](const CyclePoint& pt) {
      const double span = std::abs(a->to - start);
      progress.update(span > 0 ? 1.0 - std::abs(pt.param - a->to) / span : 1.0);
    };
    start_computation();
    const CycleRun r = a->run(p, cyc);
    progress.done();
    const CycleBranch& br = r.branch;

    CsvTable t;
    const std::string unit = p.set().info(which).unit;
    // One multiplier per state; a forced model's time adds none (docs/periodic.md "Forced responses").
    const std::size_t nm = std::size_t(p.model().dim() - (p.model().info().forced() ? 1 : 0));
    std::vector<double> mu, period, amp, minvr, stable, triv, iters, ntst;
    std::vector<double> period_err, amp_err, minvr_err, crossings, kink_offset;
    std::vector<double> nseg, stick_time, zeros;
    // segments.csv (hybrid cycles): one row per segment of each point.
    CsvTable st;
    std::vector<double> seg_point, seg_index, seg_duration;
    const int ncontacts = br.points.empty() || br.points.front().segments.empty()
                              ? 0
                              : int(br.points.front().segments.front().modes.size());
    std::vector<std::vector<double>> seg_modes(std::size_t(std::max(ncontacts, 0)));
    bool hybrid = false;
    std::vector<std::vector<double>> re(nm), im(nm), mod(nm);
    for (const auto& pt : br.points) {
      mu.push_back(pt.param);
      period.push_back(pt.period);
      amp.push_back(cycle_amplitude(pt));
      minvr.push_back(pt.grazing_value);
      stable.push_back(pt.stable ? 1.0 : 0.0);
      triv.push_back(pt.trivial_error);
      iters.push_back(pt.newton_iterations);
      ntst.push_back(pt.ntst);
      period_err.push_back(pt.period_error);
      amp_err.push_back(cycle_amplitude_error(pt));
      minvr_err.push_back(pt.grazing_error);
      crossings.push_back(pt.crossings);
      kink_offset.push_back(pt.kink_offset);
      nseg.push_back(double(pt.segments.size()));
      double stuck = 0;
      for (std::size_t k = 0; k < pt.segments.size(); ++k) {
        const CycleSegment& sg = pt.segments[k];
        hybrid = true;
        if (std::find(sg.modes.begin(), sg.modes.end(), ContactMode::stick) != sg.modes.end()) stuck += sg.duration;
        seg_point.push_back(double(&pt - br.points.data()));
        seg_index.push_back(double(k));
        seg_duration.push_back(sg.duration);
        for (std::size_t c = 0; c < seg_modes.size(); ++c)
          seg_modes[c].push_back(c < sg.modes.size() ? double(static_cast<int>(sg.modes[c])) : NAN);
      }
      stick_time.push_back(stuck);
      zeros.push_back(pt.zero_multipliers);
      for (std::size_t i = 0; i < nm; ++i) {
        const std::complex<double> m = i < pt.multipliers.size() ? pt.multipliers[i] : NAN;
        re[i].push_back(m.real());
        im[i].push_back(m.imag());
        mod[i].push_back(std::abs(m));
      }
    }
    const OutputUnits u = output_units(p.model().info());  // none for a dimensionless model file
    const std::string ts = unit_suffix(u.time), as = unit_suffix(u.amplitude), vrs = unit_suffix(u.vr);
    t.add_column(p.name(which), unit, mu);
    t.add_column("period", u.time, period);
    t.add_column("amplitude", u.amplitude, amp);
    t.add_column("min_vr", u.vr, minvr);
    for (std::size_t i = 0; i < nm; ++i) {
      t.add_column(fmt::format("multiplier{}_re", i + 1), "", re[i]);
      t.add_column(fmt::format("multiplier{}_im", i + 1), "", im[i]);
      t.add_column(fmt::format("multiplier{}_abs", i + 1), "", mod[i]);
    }
    t.add_column("stable", "", stable);
    t.add_column("trivial_multiplier_error", "", triv);
    t.add_column("newton_iterations", "", iters);
    t.add_column("ntst", "", ntst);
    // Error estimates (the point re-solved on the halved mesh, docs/periodic.md) and the
    // alignment of the mesh with the crossings of v_r = 0.
    t.add_column("period_error", u.time, period_err);
    t.add_column("amplitude_error", u.amplitude, amp_err);
    t.add_column("min_vr_error", u.vr, minvr_err);
    t.add_column("crossings", "", crossings);
    t.add_column("kink_offset", "", kink_offset);
    // Hybrid cycles (contacts that stick): the number of segments, the time with a contact stuck
    // and the multipliers that are exactly zero (0, 0, 0 for a smooth cycle).
    t.add_column("segments", "", nseg);
    t.add_column("stick_time", u.time, stick_time);
    t.add_column("zero_multipliers", "", zeros);
    if (hybrid) {
      st.add_column("point", "", seg_point);
      st.add_column("segment", "", seg_index);
      st.add_column("duration", u.time, seg_duration);
      for (std::size_t c = 0; c < seg_modes.size(); ++c)
        st.add_column(fmt::format("mode_{}", c + 1), "", seg_modes[c]);
    }

    const nlohmann::json summary = cycles_summary(p, *a, cyc, r, argv());
    Outputs out;
    out.add_csv("cycles.csv", t);
    if (hybrid) out.add_csv("segments.csv", st);
    // special_points.csv: one row per special point (type as the CycleEvent code: 0 fold, 1
    // period_doubling, 2 torus, 3 grazing, 4 grazing_sliding, 5 sequence_change, 6
    // crossing_sliding, 7 branch_point, 8 adding_sliding, 9 switching_sliding; docs/cli.md).
    if (!br.special.empty()) {
      CsvTable sp;
      std::vector<double> type, value, sp_period, sp_amp, sp_minvr, sp_stable, refined;
      for (const auto& s : br.special) {
        type.push_back(double(static_cast<int>(s.type)));
        value.push_back(s.point.param);
        sp_period.push_back(s.point.period);
        sp_amp.push_back(cycle_amplitude(s.point));
        sp_minvr.push_back(s.point.grazing_value);
        sp_stable.push_back(s.point.stable ? 1.0 : 0.0);
        refined.push_back(s.refined ? 1.0 : 0.0);
      }
      sp.add_column("type", "", type);
      sp.add_column(p.name(which), unit, value);
      sp.add_column("period", u.time, sp_period);
      sp.add_column("amplitude", u.amplitude, sp_amp);
      sp.add_column("min_vr", u.vr, sp_minvr);
      sp.add_column("stable", "", sp_stable);
      sp.add_column("refined", "", refined);
      out.add_csv("special_points.csv", sp);
    }

    std::string text;
    if (r.start == CycleStart::hopf) {
      text = fmt::format("Hopf point: {} = {} (omega = {}{}, T = {}{})\n", a->param, r.hopf.value,
                         r.hopf.omega, unit_suffix(u.angular), 2 * M_PI / r.hopf.omega, ts);
    } else if (p.model().info().forced()) {
      const long k = std::lround(r.simulated_period / forcing_period(p));
      text = fmt::format("simulated periodic response: {} = {}, T = {}{} ({} forcing period{}; the strobe "
                         "time t = {}{})\n", a->param, p.values()[which], r.simulated_period, ts, k,
                         k == 1 ? "" : "s", r.section_time, ts);
    } else {
      text = fmt::format("simulated cycle: {} = {}, T = {}{} (the return at t = {}{})\n", a->param,
                         p.values()[which], r.simulated_period, ts, r.section_time, ts);
    }
    text += fmt::format("branch: {} points, status {} ({}), {} steps, {:.3f} s\n", br.points.size(),
                        to_string(br.status), br.message, br.steps, br.seconds);
    if (!br.points.empty()) {
      const auto& f = br.points.front();
      if (r.start == CycleStart::hopf)
        text += fmt::format("first cycle: {} = {}, {} (the Hopf bifurcation is {})\n", a->param,
                            f.param, f.stable ? "stable" : "unstable",
                            (f.param - r.hopf.value) * r.hopf.transversality < 0
                                ? (f.stable ? "supercritical" : "subcritical?")
                                : (f.stable ? "supercritical?" : "subcritical"));
      else
        text += fmt::format("first cycle: {} = {}, T = {}{} (+- {:.1e}), {}\n", a->param, f.param,
                            f.period, ts, f.period_error, f.stable ? "stable" : "unstable");
      const auto& l = br.points.back();
      text += fmt::format("last cycle: {} = {}, T = {}{} (+- {:.1e}), amplitude = {}{} (+- {:.1e}), "
                          "min v_r = {}{} (+- {:.1e}), {}\n",
                          a->param, l.param, l.period, ts, l.period_error, cycle_amplitude(l), as,
                          cycle_amplitude_error(l), l.grazing_value, vrs, l.grazing_error,
                          l.stable ? "stable" : "unstable");
    }
    for (const auto& sp : br.special)
      text += fmt::format("{}: {} = {}, T = {}{}, amplitude = {}{}{}\n", to_string(sp.type),
                          a->param, sp.point.param, sp.point.period, ts, cycle_amplitude(sp.point), as,
                          sp.refined ? "" : " (not refined)");
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("cycles", staging, {"cycle_branch"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(70, setup);

}  // namespace
}  // namespace stickslip::cli
