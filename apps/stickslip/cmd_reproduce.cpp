// stickslip reproduce: the paper's figures and numbers, recomputed, side by side with what the
// paper states (report.md). The study itself (every figure's data and every check) is
// reproduce_study (study/reproduce.hpp); this command writes its data as CSV/JSON, its report,
// and has python/stickslip/plot.py (matplotlib, the same code a notebook uses) draw the figures.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>

#include "commands.hpp"
#include "staging.hpp"
#include "stickslip/io/chart_tables.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/study/reproduce.hpp"

namespace stickslip::cli {
namespace {

namespace fs = std::filesystem;

// The files plot.py must have drawn (report.md links them): a plot that exits 0 without them is a
// failure too.
constexpr const char* figure_stems[] = {"fig2_delta1", "fig3_delta2", "fig4_chart",
                                        "fig5_phase_S1", "fig6_phase_S2", "fig7_phase_S3",
                                        "fig8_real", "fig9_imag", "bifurcation_diagram",
                                        "fig10_bistability"};

// The study's data as the output's files (one CSV per figure) and summary.json.
void add_study_files(const ReproduceStudy& s, Outputs& out) {
  CsvTable fig2, fig3;
  fig2.add_column("sigma2", "N*s/m", s.sigma2);
  fig3.add_column("sigma2", "N*s/m", s.sigma2);
  for (std::size_t i = 0; i < s.belt_speeds.size(); ++i) {
    fig2.add_column(fmt::format("Delta_1 at vb={}", s.belt_speeds[i]), "1/s", s.delta1[i]);
    fig3.add_column(fmt::format("Delta_2 at vb={}", s.belt_speeds[i]), "1/s^3", s.delta2[i]);
  }
  out.add_csv("fig2_delta1.csv", fig2);
  out.add_csv("fig3_delta2.csv", fig3);
  out.add_csv("fig4_region_map.csv", region_map_table(s.chart, s.params.set()));
  out.add_csv("fig4_boundary.csv", boundary_table(s.chart, s.params.set()));
  out.add_csv("fig8_9_eigenvalues.csv", eigen_track_table(s.track, "sigma2", s.params.set(), output_units(s.params.model().info()).rate));
  for (const PhasePortrait& ph : s.phase) {
    const SimulationResult& r = ph.result;
    CsvTable t;
    std::vector<double> tt, dx, y, z;
    const SampleTable& smp = r.integration.samples;
    for (std::size_t k = 0; k < smp.size(); ++k) {
      tt.push_back(smp.t[k]);
      dx.push_back(smp.component(k, 0) - r.equilibrium[0]);
      y.push_back(smp.component(k, 1));
      z.push_back(smp.component(k, 2));
    }
    t.add_column("t", "s", tt);
    t.add_column("x - x_e", "m", dx);
    t.add_column("dx/dt", "m/s", y);
    t.add_column("z", "m", z);
    out.add_csv(ph.file, t);
  }
  for (const BruteForceSweep& sw : s.sweeps) {
    CsvTable t;
    std::vector<double> value, up, amp, attractor, failed;
    for (const auto* list : {&sw.result.up, &sw.result.down})
      for (const auto& pt : *list) {
        value.push_back(pt.value);
        up.push_back(pt.up ? 1.0 : 0.0);
        amp.push_back(pt.attractor == AttractorKind::cycle ? pt.cycle.amplitude : 0.0);
        attractor.push_back(static_cast<double>(pt.attractor));
        failed.push_back(pt.failed ? 1.0 : 0.0);
      }
    t.add_column("sigma2", "N*s/m", value);
    t.add_column("up", "", up);
    t.add_column("amplitude", "m", amp);
    t.add_column("attractor", "0=equilibrium 1=cycle 2=undecided", attractor);
    t.add_column("failed", "", failed);
    out.add_csv(sw.file, t);
  }
  CsvTable t;
  std::vector<double> mu, period, amp, minvr, stable;
  for (const auto& pt : s.cycles.branch.points) {
    mu.push_back(pt.param);
    period.push_back(pt.period);
    amp.push_back(cycle_amplitude(pt));
    minvr.push_back(pt.grazing_value);
    stable.push_back(pt.stable ? 1.0 : 0.0);
  }
  t.add_column("sigma2", "N*s/m", mu);
  t.add_column("period", "s", period);
  t.add_column("amplitude", "m", amp);
  t.add_column("min_vr", "m/s", minvr);
  t.add_column("stable", "", stable);
  out.add_csv("cycle_branch.csv", t);

  // The Hopf curve (criticality -1 supercritical, +1 subcritical, 0 not computable) and the fold
  // and grazing curves of cycles: fig10_bistability.
  CsvTable hc;
  std::vector<double> hx, hy, hcrit;
  for (std::size_t k = 0; k < s.hopf_curve.points.size(); ++k) {
    hx.push_back(s.hopf_curve.points[k][0]);
    hy.push_back(s.hopf_curve.points[k][1]);
    const double l1 = s.hopf_curve.first_lyapunov[k];
    hcrit.push_back(!std::isfinite(l1) ? 0.0 : l1 > 0 ? 1.0 : -1.0);
  }
  hc.add_column("sigma2", "N*s/m", hx);
  hc.add_column("vb", "m/s", hy);
  hc.add_column("criticality", "", hcrit);
  out.add_csv("hopf_curve.csv", hc);
  CsvTable wt;
  std::vector<double> wv, wh, wf, ww;
  for (const auto& w : s.window) {
    wv.push_back(w.vb);
    wh.push_back(w.hopf);
    wf.push_back(w.fold);
    ww.push_back(w.fold - w.hopf);
  }
  wt.add_column("vb", "m/s", wv);
  wt.add_column("hopf", "N*s/m", wh);
  wt.add_column("fold", "N*s/m", wf);
  wt.add_column("width", "N*s/m", ww);
  out.add_csv("bistable_window.csv", wt);
  for (const auto& [c, file] : {std::pair{&s.fold_curve, "fold_curve.csv"}, std::pair{&s.grazing_curve, "grazing_curve.csv"}}) {
    CsvTable ct;
    std::vector<double> cx, cy, camp;
    for (const CycleCurvePoint& q : c->points) {
      cx.push_back(q.x);
      cy.push_back(q.y);
      camp.push_back(q.amplitude);
    }
    ct.add_column("sigma2", "N*s/m", cx);
    ct.add_column("vb", "m/s", cy);
    ct.add_column("amplitude", "m", camp);
    out.add_csv(file, ct);
  }
}

// A curve of cycles as the summary keeps it: the points' (x, y), the special points and the ends.
// Not the per-point test, stability, period and amplitude of cycle-curve's JSON: on the canard's
// plateau the fold point is any of its cycles (docs/periodic.md), so those are rounding-sensitive;
// its x is not (1e-12). The full curve is `stickslip cycle-curve`'s.
nlohmann::json curve_json(const CycleCurve& c) {
  nlohmann::json pts = nlohmann::json::array(), special = nlohmann::json::array();
  for (const CycleCurvePoint& q : c.points) pts.push_back({{"x", q.x}, {"y", q.y}});
  for (const CycleCurveSpecial& sp : c.special) special.push_back({{"type", sp.type}, {"x", sp.x}, {"y", sp.y}});
  return {{"type", to_string(c.type)}, {"points", pts}, {"special_points", special},
          {"end", c.end_backward + "/" + c.end_forward}};
}

nlohmann::json study_json(const ReproduceStudy& s) {
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : s.checks)
    checks.push_back({{"figure", c.figure}, {"claim", c.claim}, {"paper", c.paper},
                      {"computed", c.computed}, {"agrees", c.agrees}});
  nlohmann::json phase = nlohmann::json::array();
  for (const PhasePortrait& ph : s.phase) {
    const SimulationResult& r = ph.result;
    nlohmann::json j = {{"point", ph.name},
                        {"sigma2", ph.sigma2},
                        {"attractor", std::string(attractor_name(r.attractor))},
                        {"status", r.integration.ok() ? "ok" : r.message}};
    if (r.attractor == AttractorKind::cycle)
      j["cycle"] = {{"period", r.cycle.period},
                    {"amplitude", r.cycle.amplitude},
                    {"min_vr", r.cycle.min_vr},
                    {"stick_fraction", r.cycle.stick_fraction}};
    phase.push_back(j);
  }
  nlohmann::json sweeps = nlohmann::json::array();
  for (const BruteForceSweep& sw : s.sweeps)
    sweeps.push_back({{"from", sw.from}, {"to", sw.to}, {"n", sw.n}, {"file", sw.file}});
  const CycleBranch& br = s.cycles.branch;
  nlohmann::json special = nlohmann::json::array();
  for (const auto& sp : br.special)
    special.push_back({{"type", to_string(sp.type)},
                       {"param", "sigma2"},
                       {"value", sp.point.param},
                       {"period", sp.point.period},
                       {"amplitude", cycle_amplitude(sp.point)},
                       {"refined", sp.refined}});
  nlohmann::json differ = nlohmann::json::object(), not_used = nlohmann::json::object();
  for (const auto& d : s.note.differ) differ[d.name] = {{"value", d.value}, {"table1", d.table1}};
  for (const auto& n : s.note.not_used) not_used[n.name] = n.value;
  return {{"checks", checks},
          {"phase_portraits", phase},
          {"sweeps", sweeps},
          {"cycles", {{"status", to_string(br.status)},
                      {"steps", br.steps},
                      {"special_points", special},
                      {"hopf", to_json(s.cycles.hopf)}}},
          {"cycle_curves", {{"fold", curve_json(s.fold_curve)},
                            {"grazing", curve_json(s.grazing_curve)},
                            {"note", s.curves_note},
                            {"window_at_vb", std::isfinite(s.window_to)
                                                 ? nlohmann::json{{"from", s.window_from}, {"to", s.window_to}}
                                                 : nlohmann::json(nullptr)}}},
          {"hopf_curve", to_json(s.hopf_curve, "sigma2", "vb")},
          {"coexistence", s.hysteresis ? nlohmann::json{{"from", s.coexist_from}, {"to", s.coexist_to}}
                                       : nlohmann::json(nullptr)},
          {"hopf", to_json(s.hopf)},
          {"chart", to_json(s.chart, s.params.set())},
          {"parameters", parameters_json(s.params)},
          {"study", {{"parameters", s.note.line},
                     {"differ_from_table1", differ},
                     {"set_by_the_study", {"sigma2", "vb"}},
                     {"not_used", not_used},
                     {"vb_sec_4_2", s.paper.vb}}}};
}

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "reproduce", "Recompute the paper's Figs. 2-9 and its numbers, and a brute-force bifurcation "
                   "diagram; write data, figures (PNG, SVG) and report.md comparing each number "
                   "and claim with the paper");
  auto opt = std::make_shared<CommonOptions>();
  auto no_figures = std::make_shared<bool>(false);
  sub->add_flag("--no-figures", *no_figures, "Write data and report only (no matplotlib)");
  add_common_options(*sub, *opt);
  sub->callback([opt, no_figures] {
    if (opt->out.empty()) {
      opt->out = "reproduce";
      check_out_folder(opt->out);  // before computing, as for a given --out
    }
    const Parameters p = resolve(*opt);
    require_paper_parameters(p);
    start_computation();
    Progress progress("reproduce", opt->quiet);
    const ReproduceStudy study = reproduce_study(p, [&](double f) { progress.update(f); });
    Outputs out;
    add_study_files(study, out);
    nlohmann::json summary = study_json(study);
    summary["metadata"] = metadata_json("reproduce", p, argv());
    out.add("report.md", reproduce_report(study));
    const std::string text = reproduce_text(study) + fmt::format("wrote {}/report.md\n", opt->out);
    // The data, then the figures drawn from them by plot.py in the same staging folder; the folder
    // replaces --out only when all of it exists (Outputs::commit, staging.hpp).
    progress.update(0.97);
    const bool figures = !*no_figures, quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const fs::path& staging) {
      if (figures) {
        std::vector<std::string> stems(std::begin(figure_stems), std::end(figure_stems));
        draw_figures("reproduce", staging, stems, quiet);
      }
      progress.done();
    });
  });
}

STICKSLIP_COMMAND(90, setup);

}  // namespace
}  // namespace stickslip::cli
