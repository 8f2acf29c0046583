// stickslip reproduce: the paper's figures and numbers, recomputed, side by side with what the
// paper states (report.md). Data are CSV/JSON; figures are drawn by python/stickslip/plot.py
// (matplotlib), the same code a notebook uses.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <tuple>

#include "commands.hpp"
#include "staging.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/io/chart_tables.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/integrate/sweep.hpp"
#include "stickslip/version.hpp"

namespace stickslip::cli {
namespace {

namespace fs = std::filesystem;

// Points of the paper's Hopf study (Sec. 4.2): v_b = 1.75e-3 m/s, sigma2 = 100, 86.76, 50.
constexpr double paper_vb = 1.75e-3;
constexpr double paper_s1 = 100, paper_s2 = 86.76, paper_s3 = 50;

struct Check {
  std::string figure, claim, paper, computed;
  bool agrees;
};

// The files plot.py must have drawn (report.md links them): a plot that exits 0 without them is a
// failure too.
constexpr const char* figure_stems[] = {"fig2_delta1", "fig3_delta2", "fig4_chart",
                                        "fig5_phase_S1", "fig6_phase_S2", "fig7_phase_S3",
                                        "fig8_real", "fig9_imag", "bifurcation_diagram"};

// What the report says about the parameters: the study sets sigma2 and v_b itself (they are the
// axes of the paper's Figs. 2-4 and the points of Sec. 4.2), so a user's values of those two are
// not used; every other parameter is the user's, and those that differ from Table 1 are named.
struct ParameterNote {
  std::string line;                    ///< "paper Table 1" or "paper Table 1 except ..."
  nlohmann::json differ = nlohmann::json::object();    ///< {name: {value, table1}}
  nlohmann::json not_used = nlohmann::json::object();  ///< {name: value} of sigma2 / vb
};

ParameterNote parameter_note(const Parameters& p) {
  ParameterNote n;
  // Table 1 is the default model's defaults; another model's defaults share its values for the
  // parameters they have in common and add their own (docs/models.md).
  const Parameters table1 = p.model().defaults();
  const bool paper = p.model().same_as(default_model());
  std::string except;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = p[i], t = table1[i];
    if (v == t) continue;
    const std::string& name = p.name(i);
    if (name == "sigma2" || name == "vb") {
      n.not_used[name] = v;
      continue;
    }
    n.differ[name] = {{"value", v}, {"table1", t}};
    except += fmt::format("{}{} = {} ({}: {})", except.empty() ? "" : ", ", name,
                          format_double(v), paper ? "Table 1" : "default", format_double(t));
  }
  const std::string base =
      paper ? "paper Table 1" : fmt::format("paper Table 1 as the defaults of model {}", p.model().label());
  n.line = except.empty() ? base : base + " except " + except;
  return n;
}

std::string not_used_text(const ParameterNote& n) {
  std::string s;
  for (const auto& [name, v] : n.not_used.items())
    s += fmt::format("{}{} = {}", s.empty() ? "" : ", ", name, format_double(v.get<double>()));
  return s;
}

// Belt speeds of Figs. 2 and 3: v_s .. 3 v_s in steps of v_s / 10 (paper Sec. 4.1).
std::vector<double> figure_belt_speeds(const Parameters& p) {
  std::vector<double> v;
  for (int i = 10; i <= 30; ++i) v.push_back(p["vs"] * i / 10.0);
  return v;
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
    // The paper's study: its model's parameters by name (the default model; the chain and the
    // other friction laws share them, a model of one's own may not).
    for (const char* name : {"sigma2", "vb", "vs"})
      if (!p.set().find(name))
        throw InputError(fmt::format("reproduce recomputes the paper's study, which needs a model "
                                     "with the parameters sigma2, vb and vs; model {} has no '{}' "
                                     "(its parameters: {})", p.model().label(), name, p.set().names()));
    start_computation();
    // The paper's study sets sigma2 and v_b (the axes of Figs. 2-4; Sec. 4.2 at v_b = 1.75e-3);
    // every other parameter is the user's. A user's sigma2 or v_b is reported as not used.
    const Parameters at_vb = p.with("vb", paper_vb);
    const ParameterNote note = parameter_note(p);
    Progress progress("reproduce", opt->quiet);
    Outputs out;
    std::vector<Check> checks;
    const ParamRange sigma2_axis{"sigma2", 0.0, 200.0, 401, Spacing::linear};

    // Figs. 2 and 3: Delta_1 = l2 and Delta_2 = l1 l2 - l0 against sigma2, one curve per v_b.
    CsvTable fig2, fig3;
    const std::vector<double> s2 = sigma2_axis.samples();
    fig2.add_column("sigma2", "N*s/m", s2);
    fig3.add_column("sigma2", "N*s/m", s2);
    double min_delta1 = INFINITY;
    for (double vb : figure_belt_speeds(p)) {
      std::vector<double> d1, d2;
      for (double s : s2) {
        const Parameters q = p.with("vb", vb).with("sigma2", s);
        const Vector<double> c = q.model().impl().coefficients(q);
        const auto h = hurwitz_determinants(c);
        d1.push_back(h(0));
        d2.push_back(h(1));
        min_delta1 = std::min(min_delta1, h(0));
      }
      fig2.add_column(fmt::format("Delta_1 at vb={}", vb), "1/s", d1);
      fig3.add_column(fmt::format("Delta_2 at vb={}", vb), "1/s^3", d2);
    }
    out.add_csv("fig2_delta1.csv", fig2);
    out.add_csv("fig3_delta2.csv", fig3);
    checks.push_back({"Fig. 2", "Delta_1 = l2 > 0 for every v_b in [v_s, 3 v_s] (paper: all positive)",
                      "> 0", fmt::format("min {:.6g} 1/s", min_delta1), min_delta1 > 0});
    progress.update(0.2);

    // Fig. 4: the stability chart in (sigma2, v_b).
    const ParamRange vb_axis{"vb", p["vs"], 3 * p["vs"], 201, Spacing::linear};
    const ParamRange s2_chart{"sigma2", 0.0, 200.0, 201, Spacing::linear};
    const StabilityChart chart = stability_chart(at_vb, s2_chart, vb_axis);
    out.add_csv("fig4_region_map.csv", region_map_table(chart, p.set()));
    out.add_csv("fig4_boundary.csv", boundary_table(chart, p.set()));
    // The boundary speed v_b,ZP should fall as sigma2 grows (paper Sec. 4.1).
    bool decreasing = !chart.boundaries.empty();
    for (const auto& b : chart.boundaries) {
      if (b.kind != BoundaryKind::hopf) continue;
      const auto& pts = b.points;
      const double sgn = (pts.back()[0] - pts.front()[0]) * (pts.back()[1] - pts.front()[1]);
      for (std::size_t k = 1; k < pts.size(); ++k) {
        const double dx = pts[k][0] - pts[k - 1][0], dy = pts[k][1] - pts[k - 1][1];
        if (dx * dy > 0 && std::abs(dx) > 1e-9 && std::abs(dy) > 1e-12) decreasing = false;
      }
      decreasing = decreasing && sgn < 0;
    }
    checks.push_back({"Fig. 4",
                      "the zero-point curve v_b,ZP(sigma2) falls as sigma2 grows (\"more damping "
                      "pulls the boundary speed down\")",
                      "decreasing",
                      fmt::format("{} branch(es), {}", chart.boundaries.size(),
                                  decreasing ? "monotonically decreasing" : "not monotone"),
                      decreasing});
    progress.update(0.5);

    // S1, S2, S3 (Sec. 4.2) and the Hopf point itself.
    const LinearAnalysis s1 = analyze(at_vb.with("sigma2", paper_s1));
    const LinearAnalysis s3 = analyze(at_vb.with("sigma2", paper_s3));
    checks.push_back({"Sec. 4.2", "S1 (sigma2 = 100, v_b = 1.75e-3) is in the stable zone I", "stable",
                      s1.stable ? "stable" : "unstable", s1.stable});
    checks.push_back({"Sec. 4.2", "S3 (sigma2 = 50, v_b = 1.75e-3) is in the unstable zone II",
                      "unstable", s3.stable ? "stable" : "unstable", !s3.stable});
    const HopfScan hopf = hopf_points(at_vb, {"sigma2", 0.0, 200.0, 2001, Spacing::linear});
    double s2_hopf = NAN, omega = NAN;
    for (const auto& h : hopf.points)
      if (std::isnan(s2_hopf) || std::abs(h.value - paper_s2) < std::abs(s2_hopf - paper_s2)) {
        s2_hopf = h.value;
        omega = h.omega;
      }
    checks.push_back({"Sec. 4.2, Figs. 6, 8",
                      "Hopf point in sigma2 at v_b = 1.75e-3 (Liu's criterion and eigenvalues)",
                      "86.76", fmt::format("{:.10f} ({} Hopf point(s) in [0, 200])", s2_hopf,
                                           hopf.points.size()),
                      std::abs(s2_hopf - paper_s2) < 0.005});
    checks.push_back({"(not in the paper)", "frequency of the critical pair at S2", "-",
                      fmt::format("omega = {:.10f} rad/s, period 2 pi/omega = {:.8f} s", omega,
                                  2 * M_PI / omega),
                      true});
    // The paper's claim that the bifurcation at S2 is supercritical, tested with the first
    // Lyapunov coefficient (issue 4; docs/lyapunov.md). The reproduction reports what it finds.
    for (const auto& h : hopf.points)
      if (h.value == s2_hopf)
        checks.push_back({"(paper's claim)",
                          "the Hopf bifurcation at S2 is supercritical (first Lyapunov coefficient, "
                          "Kuznetsov's formula)",
                          "supercritical",
                          fmt::format("{} (l1 = {:.6e})", to_string(h.criticality),
                                      h.first_lyapunov),
                          h.criticality == Criticality::supercritical});
    progress.update(0.7);

    // Figs. 8, 9: eigenvalues against sigma2 at v_b = 1.75e-3, tracked.
    const EigenTrack track = track_eigenvalues(at_vb, sigma2_axis);
    out.add_csv("fig8_9_eigenvalues.csv", eigen_track_table(track, "sigma2", p.set()));
    // The real root stays negative wherever the other two form a complex pair (Fig. 8).
    double max_real_root = -INFINITY;
    bool crossing_at_hopf = true;
    for (std::size_t k = 0; k < track.values.size(); ++k) {
      const auto& r = track.roots[k];
      for (std::size_t i = 0; i < 3; ++i)
        if (r[i].imag() == 0 && (r[(i + 1) % 3].imag() != 0 || r[(i + 2) % 3].imag() != 0))
          max_real_root = std::max(max_real_root, r[i].real());
      double max_re = -INFINITY;
      for (const auto& z : r) max_re = std::max(max_re, z.real());
      // Unstable below the Hopf point, stable above (within this window).
      if ((track.values[k] < s2_hopf - 1e-9) != (max_re > 0)) crossing_at_hopf = false;
    }
    checks.push_back({"Fig. 8", "the real root stays negative (where the other two are complex)",
                      "< 0", fmt::format("max {:.6g} 1/s", max_real_root), max_real_root < 0});
    checks.push_back({"Figs. 8, 9",
                      "a complex pair crosses the imaginary axis at the Hopf point only: unstable "
                      "for sigma2 < 86.76, stable above (sigma2 in [0, 200])",
                      "one crossing", crossing_at_hopf ? "one crossing, at the Hopf point" : "other",
                      crossing_at_hopf});
    progress.update(0.8);

    // Figs. 5-7: phase trajectories (x - x_e, dx/dt) at S1, S2, S3 from the paper's initial state
    // (x0 = 0.01, y0 = v_b, z0 = 1.1e-5), long enough to show the final state (200 s: S1 decays in
    // a few seconds, the stick-slip cycles have periods of about 3 s).
    nlohmann::json phase = nlohmann::json::array();
    const struct {
      const char* name;
      const char* file;
      double sigma2;
    } phase_points[] = {{"S1", "fig5_phase_S1.csv", paper_s1},
                        {"S2", "fig6_phase_S2.csv", paper_s2},
                        {"S3", "fig7_phase_S3.csv", paper_s3}};
    for (const auto& pp : phase_points) {
      const Parameters ps = at_vb.with("sigma2", pp.sigma2);
      IntegrateOptions io;
      io.rtol = 1e-9;
      io.output = OutputMode::uniform;
      io.output_step = 5e-3;
      AttractorOptions ao;
      ao.stop_when_converged = false;
      const SimulationResult r = simulate(ps, paper_initial_state(ps), 0.0, 200.0, io, ao);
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
      out.add_csv(pp.file, t);
      nlohmann::json j = {{"point", pp.name},
                          {"sigma2", pp.sigma2},
                          {"attractor", std::string(attractor_name(r.attractor))},
                          {"status", r.integration.ok() ? "ok" : r.message}};
      if (r.attractor == AttractorKind::cycle)
        j["cycle"] = {{"period", r.cycle.period},
                      {"amplitude", r.cycle.amplitude},
                      {"min_vr", r.cycle.min_vr},
                      {"stick_fraction", r.cycle.stick_fraction}};
      phase.push_back(j);
      const bool want_cycle = pp.sigma2 != paper_s1;  // paper: S1 spirals in, S2 and S3 end on cycles
      std::string got = std::string(attractor_name(r.attractor));
      if (r.attractor == AttractorKind::cycle)
        got += fmt::format(" (period {:.6f} s, amplitude {:.6e} m, stick fraction {:.3f})",
                           r.cycle.period, r.cycle.amplitude, r.cycle.stick_fraction);
      checks.push_back({fmt::format("Fig. {}", pp.sigma2 == paper_s1 ? 5 : pp.sigma2 == paper_s2 ? 6 : 7),
                        fmt::format("{} (sigma2 = {}) from x0 = 0.01, y0 = v_b, z0 = 1.1e-5 ends on {}",
                                    pp.name, pp.sigma2, want_cycle ? "a limit cycle" : "the equilibrium"),
                        want_cycle ? "cycle" : "equilibrium", got,
                        r.attractor == (want_cycle ? AttractorKind::cycle : AttractorKind::equilibrium)});
    }
    progress.update(0.85);

    // Brute-force bifurcation diagram: amplitude of x against sigma2 at v_b = 1.75e-3, swept up and
    // down (each point starts from the previous attractor), coarse over [40, 120] and fine around
    // the Hopf point, where hysteresis would show a subcritical bifurcation.
    nlohmann::json sweeps = nlohmann::json::array();
    double coexist_lo = INFINITY, coexist_hi = -INFINITY;
    for (const auto& [lo, hi, n, file] :
         {std::tuple{40.0, 120.0, std::size_t{161}, "bifurcation_sweep_coarse.csv"},
          std::tuple{86.5, 87.1, std::size_t{61}, "bifurcation_sweep_fine.csv"}}) {
      SweepOptions so;
      so.param = "sigma2";
      so.from = lo;
      so.to = hi;
      so.n = n;
      so.direction = SweepDirection::both;
      so.duration = 400.0;
      so.integrate.rtol = 1e-8;
      const SweepResult sr = sweep(at_vb, so);
      CsvTable t;
      std::vector<double> value, up, amp, attractor, failed;
      for (const auto* list : {&sr.up, &sr.down})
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
      out.add_csv(file, t);
      // Coexistence: the same sigma2 reached on a cycle going up and at the equilibrium going down.
      for (const auto& u : sr.up)
        for (const auto& d : sr.down)
          if (u.value == d.value && u.attractor != d.attractor &&
              u.attractor != AttractorKind::undecided && d.attractor != AttractorKind::undecided) {
            coexist_lo = std::min(coexist_lo, u.value);
            coexist_hi = std::max(coexist_hi, u.value);
          }
      sweeps.push_back({{"from", lo}, {"to", hi}, {"n", n}, {"file", file}});
    }
    const bool hysteresis = coexist_lo <= coexist_hi;
    checks.push_back(
        {"(paper's claim)",
         "the Hopf bifurcation at S2 is supercritical: cycles grow from zero amplitude, no "
         "hysteresis (brute-force sweeps up and down in sigma2)",
         "supercritical",
         hysteresis ? fmt::format("hysteresis: equilibrium and stick-slip cycle coexist for sigma2 in "
                                  "[{:.4f}, {:.4f}] (grid points); the cycle does not shrink to zero "
                                  "at the Hopf point: subcritical",
                                  coexist_lo, coexist_hi)
                    : "no coexistence found on the sweep grids",
         !hysteresis});
    progress.update(0.9);

    // The branch of periodic orbits from the Hopf point (orthogonal collocation, docs/periodic.md),
    // continued to sigma2 = 50: the independent test of the paper's supercritical claim. A
    // supercritical Hopf point sends stable cycles to the unstable side (sigma2 < 86.76).
    nlohmann::json cycles_json = nlohmann::json(nullptr);
    {
      CycleOptions co;
      co.ntst = 200;
      co.param_end = paper_s3;
      // First step 1e-3 (not the default 1e-2): the first cycle then lies 5e-4 from the Hopf
      // point instead of 0.05, so the drawn branch visibly starts there.
      co.ds = 1e-3;
      const CycleRun bc = cycles(at_vb, "sigma2", paper_s2, co);
      const CycleBranch& br = bc.branch;
      CsvTable t;
      std::vector<double> mu, period, amp, minvr, stable;
      for (const auto& pt : br.points) {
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
      nlohmann::json special = nlohmann::json::array();
      std::string fold_text;
      for (const auto& sp : br.special) {
        special.push_back({{"type", to_string(sp.type)},
                           {"param", "sigma2"},
                           {"value", sp.point.param},
                           {"period", sp.point.period},
                           {"amplitude", cycle_amplitude(sp.point)},
                           {"refined", sp.refined}});
        if (fold_text.empty() && sp.type == CycleEvent::fold)
          fold_text = fmt::format("; fold of cycles near sigma2 = {:.6f}", sp.point.param);
      }
      cycles_json = {{"status", to_string(br.status)},
                     {"steps", br.steps},
                     {"special_points", special},
                     {"hopf", to_json(bc.hopf)}};
      // Direction and stability of the first cycles off the Hopf point.
      bool first_unstable_right = false;
      for (const auto& pt : br.points)
        if (std::abs(pt.param - bc.hopf.value) > 1e-3) {
          first_unstable_right = pt.param > bc.hopf.value && !pt.stable;
          break;
        }
      checks.push_back(
          {"(paper's claim)",
           "the Hopf bifurcation at S2 is supercritical (branch of periodic orbits continued from "
           "the Hopf point, Floquet multipliers)",
           "supercritical",
           fmt::format("{} ({} steps, status {}){}",
                       first_unstable_right
                           ? "subcritical: the cycles born at the Hopf point lie on the stable side "
                             "(sigma2 > 86.7572) and are unstable"
                           : "the first cycles are stable or on the unstable side",
                       br.steps, to_string(br.status), fold_text),
           !first_unstable_right});
    }
    progress.update(0.95);

    nlohmann::json jchecks = nlohmann::json::array();
    std::string table =
        "| figure | claim | paper | stickslip | agrees |\n|---|---|---|---|---|\n";
    for (const auto& c : checks) {
      jchecks.push_back({{"figure", c.figure}, {"claim", c.claim}, {"paper", c.paper},
                         {"computed", c.computed}, {"agrees", c.agrees}});
      table += fmt::format("| {} | {} | {} | {} | {} |\n", c.figure, c.claim, c.paper, c.computed,
                           c.agrees ? "yes" : "**no**");
    }
    nlohmann::json summary = {{"checks", jchecks},
                              {"phase_portraits", phase},
                              {"sweeps", sweeps},
                              {"cycles", cycles_json},
                              {"coexistence", hysteresis ? nlohmann::json{{"from", coexist_lo}, {"to", coexist_hi}}
                                                         : nlohmann::json(nullptr)},
                              {"hopf", to_json(hopf)},
                              {"chart", to_json(chart, p.set())},
                              {"parameters", parameters_json(p)},
                              {"study", {{"parameters", note.line},
                                         {"differ_from_table1", note.differ},
                                         {"set_by_the_study", {"sigma2", "vb"}},
                                         {"not_used", note.not_used},
                                         {"vb_sec_4_2", paper_vb}}},
                              {"metadata", metadata_json("reproduce", p, argv())}};
    const std::string unused = not_used_text(note);
    std::string report = fmt::format(
        "# stickslip reproduction of the paper's linear analysis\n\n"
        "Generated by `stickslip reproduce` (stickslip {}); parameters: {} (see summary.json "
        "for every value).\n\n"
        "sigma2 and v_b are set by the paper's study, not taken from the parameters: Figs. 2-4 span "
        "sigma2 in [0, 200] and v_b in [v_s, 3 v_s]; Sec. 4.2 (S1-S3, the Hopf point, Figs. 5-9), the "
        "sweeps and the cycle branch are at the paper's v_b = 1.75e-3 m/s.{}\n\n"
        "Hurwitz determinants use the standard indexing (Liu 1994): Delta_1 = l2, Delta_2 = l1 l2 - "
        "l0. The paper's figures label these Delta_2 and Delta_3.\n\n"
        "## The paper's numbers, recomputed\n\n{}\n"
        "## Figures\n\n"
        "![Fig. 2](fig2_delta1.png)\n\n![Fig. 3](fig3_delta2.png)\n\n![Fig. 4](fig4_chart.png)\n\n"
        "![Fig. 5](fig5_phase_S1.png)\n\n![Fig. 6](fig6_phase_S2.png)\n\n"
        "![Fig. 7](fig7_phase_S3.png)\n\n"
        "![Fig. 8](fig8_real.png)\n\n![Fig. 9](fig9_imag.png)\n\n"
        "![Bifurcation diagram](bifurcation_diagram.png)\n\n"
        "Data: fig2_delta1.csv, fig3_delta2.csv, fig4_region_map.csv, fig4_boundary.csv, "
        "fig8_9_eigenvalues.csv, fig5_phase_S1.csv, fig6_phase_S2.csv, fig7_phase_S3.csv, "
        "bifurcation_sweep_coarse.csv, bifurcation_sweep_fine.csv, cycle_branch.csv; summary.json.\n",
        stickslip::version, note.line,
        unused.empty() ? std::string()
                       : fmt::format(" Not used: {} (for another belt speed or damping, run hopf, "
                                     "cycles or sweep with --set).", unused),
        table);
    out.add("report.md", report);
    std::string text = fmt::format("parameters: {}{}\n", note.line,
                                   unused.empty() ? "" : "; not used (set by the study): " + unused);
    for (const auto& c : checks)
      text += fmt::format("[{}] {}: {}: paper {}, stickslip {}\n", c.agrees ? "ok" : "DIFFERS",
                          c.figure, c.claim, c.paper, c.computed);
    text += fmt::format("wrote {}/report.md\n", opt->out);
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
