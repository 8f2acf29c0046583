#include "stickslip/study/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <tuple>

#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/polynomial.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/version.hpp"

namespace stickslip {

namespace {

// What the report says about the parameters: the study sets sigma2 and v_b itself (they are the
// axes of the paper's Figs. 2-4 and the points of Sec. 4.2), so a user's values of those two are
// not used; every other parameter is the user's, and those that differ from Table 1 are named.
StudyParameters parameter_note(const Parameters& p) {
  StudyParameters n;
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
      n.not_used.push_back({name, v});
      continue;
    }
    n.differ.push_back({name, v, t});
    except += fmt::format("{}{} = {} ({}: {})", except.empty() ? "" : ", ", name,
                          format_double(v), paper ? "Table 1" : "default", format_double(t));
  }
  const std::string base =
      paper ? "paper Table 1" : fmt::format("paper Table 1 as the defaults of model {}", p.model().label());
  n.line = except.empty() ? base : base + " except " + except;
  return n;
}

std::string not_used_text(const StudyParameters& n) {
  // In the order of the names (sigma2 before vb), as the JSON object lists them.
  std::vector<StudyParameters::NotUsed> v = n.not_used;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::string s;
  for (const auto& [name, value] : v)
    s += fmt::format("{}{} = {}", s.empty() ? "" : ", ", name, format_double(value));
  return s;
}

// Belt speeds of Figs. 2 and 3: v_s .. 3 v_s in steps of v_s / 10 (paper Sec. 4.1).
std::vector<double> figure_belt_speeds(const Parameters& p) {
  std::vector<double> v;
  for (int i = 10; i <= 30; ++i) v.push_back(p["vs"] * i / 10.0);
  return v;
}

}  // namespace

void require_paper_parameters(const Parameters& p) {
  // The paper's study: its model's parameters by name (the default model; the chain and the
  // other friction laws share them, a model of one's own may not).
  for (const char* name : {"sigma2", "vb", "vs"})
    if (!p.set().find(name))
      throw InputError(fmt::format("reproduce recomputes the paper's study, which needs a model "
                                   "with the parameters sigma2, vb and vs; model {} has no '{}' "
                                   "(its parameters: {})", p.model().label(), name, p.set().names()));
}

ReproduceStudy reproduce_study(const Parameters& p, const std::function<void(double)>& progress) {
  require_paper_parameters(p);
  auto report = [&](double f) {
    if (progress) progress(f);
  };
  ReproduceStudy s;
  s.params = p;
  const PaperPoints& pp = s.paper;
  // The paper's study sets sigma2 and v_b (the axes of Figs. 2-4; Sec. 4.2 at v_b = 1.75e-3);
  // every other parameter is the user's. A user's sigma2 or v_b is reported as not used.
  const Parameters at_vb = p.with("vb", pp.vb);
  s.note = parameter_note(p);
  std::vector<StudyCheck>& checks = s.checks;
  const ParamRange sigma2_axis{"sigma2", 0.0, 200.0, 401, Spacing::linear};

  // Figs. 2 and 3: Delta_1 = l2 and Delta_2 = l1 l2 - l0 against sigma2, one curve per v_b.
  s.sigma2 = sigma2_axis.samples();
  s.belt_speeds = figure_belt_speeds(p);
  double min_delta1 = INFINITY;
  for (double vb : s.belt_speeds) {
    std::vector<double> d1, d2;
    for (double x : s.sigma2) {
      const Parameters q = p.with("vb", vb).with("sigma2", x);
      const Vector<double> c = with_field(
          q.model(), [&](const auto& f) { return Vector<double>(generic::model_coefficients(f, q.data())); });
      const auto h = hurwitz_determinants(c);
      d1.push_back(h(0));
      d2.push_back(h(1));
      min_delta1 = std::min(min_delta1, h(0));
    }
    s.delta1.push_back(std::move(d1));
    s.delta2.push_back(std::move(d2));
  }
  checks.push_back({"Fig. 2", "Delta_1 = l2 > 0 for every v_b in [v_s, 3 v_s] (paper: all positive)",
                    "> 0", fmt::format("min {:.6g} 1/s", min_delta1), min_delta1 > 0});
  report(0.2);

  // Fig. 4: the stability chart in (sigma2, v_b).
  const ParamRange vb_axis{"vb", p["vs"], 3 * p["vs"], 201, Spacing::linear};
  const ParamRange s2_chart{"sigma2", 0.0, 200.0, 201, Spacing::linear};
  s.chart = stability_chart(at_vb, s2_chart, vb_axis);
  // The boundary speed v_b,ZP should fall as sigma2 grows (paper Sec. 4.1).
  bool decreasing = !s.chart.boundaries.empty();
  for (const auto& b : s.chart.boundaries) {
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
                    fmt::format("{} branch(es), {}", s.chart.boundaries.size(),
                                decreasing ? "monotonically decreasing" : "not monotone"),
                    decreasing});
  report(0.5);

  // S1, S2, S3 (Sec. 4.2) and the Hopf point itself.
  s.s1 = analyze(at_vb.with("sigma2", pp.s1));
  s.s3 = analyze(at_vb.with("sigma2", pp.s3));
  // The claims and the paper's values are the paper's words; what we computed is from the data.
  checks.push_back({"Sec. 4.2", "S1 (sigma2 = 100, v_b = 1.75e-3) is in the stable zone I", "stable",
                    s.s1.stable ? "stable" : "unstable", s.s1.stable});
  checks.push_back({"Sec. 4.2", "S3 (sigma2 = 50, v_b = 1.75e-3) is in the unstable zone II",
                    "unstable", s.s3.stable ? "stable" : "unstable", !s.s3.stable});
  s.hopf = hopf_points(at_vb, {"sigma2", 0.0, 200.0, 2001, Spacing::linear});
  s.s2_hopf = NAN;
  s.omega = NAN;
  for (const auto& h : s.hopf.points)
    if (std::isnan(s.s2_hopf) || std::abs(h.value - pp.s2) < std::abs(s.s2_hopf - pp.s2)) {
      s.s2_hopf = h.value;
      s.omega = h.omega;
    }
  checks.push_back({"Sec. 4.2, Figs. 6, 8",
                    "Hopf point in sigma2 at v_b = 1.75e-3 (Liu's criterion and eigenvalues)",
                    "86.76",
                    fmt::format("{:.10f} ({} Hopf point(s) in [0, 200])", s.s2_hopf, s.hopf.points.size()),
                    std::abs(s.s2_hopf - pp.s2) < 0.005});
  checks.push_back({"(not in the paper)", "frequency of the critical pair at S2", "-",
                    fmt::format("omega = {:.10f} rad/s, period 2 pi/omega = {:.8f} s", s.omega,
                                2 * M_PI / s.omega),
                    true});
  // The paper's claim that the bifurcation at S2 is supercritical, tested with the first
  // Lyapunov coefficient (docs/lyapunov.md). The reproduction reports what it finds.
  for (const auto& h : s.hopf.points)
    if (h.value == s.s2_hopf)
      checks.push_back({"(paper's claim)",
                        "the Hopf bifurcation at S2 is supercritical (first Lyapunov coefficient, "
                        "Kuznetsov's formula)",
                        "supercritical",
                        fmt::format("{} (l1 = {:.6e})", to_string(h.criticality), h.first_lyapunov),
                        h.criticality == Criticality::supercritical});
  report(0.7);

  // Figs. 8, 9: eigenvalues against sigma2 at v_b = 1.75e-3, tracked.
  s.track = track_eigenvalues(at_vb, sigma2_axis);
  // The real root stays negative wherever the other two form a complex pair (Fig. 8).
  double max_real_root = -INFINITY;
  bool crossing_at_hopf = true;
  for (std::size_t k = 0; k < s.track.values.size(); ++k) {
    const auto& r = s.track.roots[k];
    for (std::size_t i = 0; i < 3; ++i)
      if (r[i].imag() == 0 && (r[(i + 1) % 3].imag() != 0 || r[(i + 2) % 3].imag() != 0))
        max_real_root = std::max(max_real_root, r[i].real());
    double max_re = -INFINITY;
    for (const auto& z : r) max_re = std::max(max_re, z.real());
    // Unstable below the Hopf point, stable above (within this window).
    if ((s.track.values[k] < s.s2_hopf - 1e-9) != (max_re > 0)) crossing_at_hopf = false;
  }
  checks.push_back({"Fig. 8", "the real root stays negative (where the other two are complex)",
                    "< 0", fmt::format("max {:.6g} 1/s", max_real_root), max_real_root < 0});
  checks.push_back({"Figs. 8, 9",
                    "a complex pair crosses the imaginary axis at the Hopf point only: unstable "
                    "for sigma2 < 86.76, stable above (sigma2 in [0, 200])",
                    "one crossing", crossing_at_hopf ? "one crossing, at the Hopf point" : "other",
                    crossing_at_hopf});
  report(0.8);

  // Figs. 5-7: phase trajectories (x - x_e, dx/dt) at S1, S2, S3 from the paper's initial state
  // (x0 = 0.01, y0 = v_b, z0 = 1.1e-5), long enough to show the final state (200 s: S1 decays in
  // a few seconds, the stick-slip cycles have periods of about 3 s).
  const struct {
    const char* name;
    const char* file;
    double sigma2;
    int figure;
  } phase_points[] = {{"S1", "fig5_phase_S1.csv", pp.s1, 5},
                      {"S2", "fig6_phase_S2.csv", pp.s2, 6},
                      {"S3", "fig7_phase_S3.csv", pp.s3, 7}};
  for (const auto& ph : phase_points) {
    const Parameters ps = at_vb.with("sigma2", ph.sigma2);
    IntegrateOptions io;
    io.rtol = 1e-9;
    io.output = OutputMode::uniform;
    io.output_step = 5e-3;
    AttractorOptions ao;
    ao.stop_when_converged = false;
    PhasePortrait portrait{ph.name, ph.file, ph.sigma2,
                           simulate(ps, paper_initial_state(ps), 0.0, 200.0, io, ao)};
    const SimulationResult& r = portrait.result;
    const bool want_cycle = ph.sigma2 != pp.s1;  // paper: S1 spirals in, S2 and S3 end on cycles
    std::string got = std::string(attractor_name(r.attractor));
    if (r.attractor == AttractorKind::cycle)
      got += fmt::format(" (period {:.6f} s, amplitude {:.6e} m, stick fraction {:.3f})",
                         r.cycle.period, r.cycle.amplitude, r.cycle.stick_fraction);
    checks.push_back({fmt::format("Fig. {}", ph.figure),
                      fmt::format("{} (sigma2 = {}) from x0 = 0.01, y0 = v_b, z0 = 1.1e-5 ends on {}",
                                  ph.name, ph.sigma2, want_cycle ? "a limit cycle" : "the equilibrium"),
                      want_cycle ? "cycle" : "equilibrium", got,
                      r.attractor == (want_cycle ? AttractorKind::cycle : AttractorKind::equilibrium)});
    s.phase.push_back(std::move(portrait));
  }
  report(0.85);

  // Brute-force bifurcation diagram: amplitude of x against sigma2 at v_b = 1.75e-3, swept up and
  // down (each point starts from the previous attractor), coarse over [40, 120] and fine around
  // the Hopf point, where hysteresis would show a subcritical bifurcation.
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
    BruteForceSweep bs{lo, hi, n, file, sweep(at_vb, so)};
    // Coexistence: the same sigma2 reached on a cycle going up and at the equilibrium going down.
    for (const auto& u : bs.result.up)
      for (const auto& d : bs.result.down)
        if (u.value == d.value && u.attractor != d.attractor &&
            u.attractor != AttractorKind::undecided && d.attractor != AttractorKind::undecided) {
          coexist_lo = std::min(coexist_lo, u.value);
          coexist_hi = std::max(coexist_hi, u.value);
        }
    s.sweeps.push_back(std::move(bs));
  }
  s.hysteresis = coexist_lo <= coexist_hi;
  s.coexist_from = coexist_lo;
  s.coexist_to = coexist_hi;
  checks.push_back(
      {"(paper's claim)",
       "the Hopf bifurcation at S2 is supercritical: cycles grow from zero amplitude, no "
       "hysteresis (brute-force sweeps up and down in sigma2)",
       "supercritical",
       s.hysteresis ? fmt::format("hysteresis: equilibrium and stick-slip cycle coexist for sigma2 in "
                                  "[{:.4f}, {:.4f}] (grid points); the cycle does not shrink to zero "
                                  "at the Hopf point: subcritical",
                                  coexist_lo, coexist_hi)
                    : "no coexistence found on the sweep grids",
       !s.hysteresis});
  report(0.9);

  // The branch of periodic orbits from the Hopf point (orthogonal collocation, docs/periodic.md),
  // continued to sigma2 = 50: the independent test of the paper's supercritical claim. A
  // supercritical Hopf point sends stable cycles to the unstable side (sigma2 < S2).
  CycleOptions co;
  co.ntst = 200;
  co.param_end = pp.s3;
  // First step 1e-3 (not the default 1e-2): the first cycle then lies 5e-4 from the Hopf
  // point instead of 0.05, so the drawn branch visibly starts there.
  co.continuation.first_step = 1e-3;
  s.cycles = cycles(at_vb, "sigma2", pp.s2, co);
  const CycleBranch& br = s.cycles.branch;
  std::string fold_text;
  for (const auto& sp : br.special)
    if (fold_text.empty() && sp.type == CycleEvent::fold)
      fold_text = fmt::format("; fold of cycles near sigma2 = {:.6f}", sp.point.param);
  // Direction and stability of the first cycles off the Hopf point.
  bool first_unstable_right = false;
  const double hopf_value = s.cycles.hopf.value;
  for (const auto& pt : br.points)
    if (std::abs(pt.param - hopf_value) > 1e-3) {
      first_unstable_right = pt.param > hopf_value && !pt.stable;
      break;
    }
  checks.push_back(
      {"(paper's claim)",
       "the Hopf bifurcation at S2 is supercritical (branch of periodic orbits continued from "
       "the Hopf point, Floquet multipliers)",
       "supercritical",
       fmt::format("{} ({} steps, status {}){}",
                   first_unstable_right
                       ? fmt::format("subcritical: the cycles born at the Hopf point lie on the "
                                     "stable side (sigma2 > {:.4f}) and are unstable",
                                     hopf_value)
                       : std::string("the first cycles are stable or on the unstable side"),
                   br.steps, to_string(br.status), fold_text),
       !first_unstable_right});
  report(0.95);

  // Where stick-slip can start inside the region the paper's chart calls stable: the Hopf curve
  // with its sub- and supercritical parts and the fold and grazing curves of cycles around the
  // paper's belt speed (docs/periodic.md, "Curves of cycles in two parameters"). Between the
  // Hopf curve and the fold curve the equilibrium is stable and a stable stick-slip cycle
  // coexists with it; at v_b that window is checked against the sweeps' coexistence.
  {
    const ParamRange xr{"sigma2", 50, 150, 2, Spacing::linear}, yr{"vb", 1.5e-3, 1.85e-3, 2, Spacing::linear};
    if (std::isfinite(s.s2_hopf) && s.s2_hopf > xr.from && s.s2_hopf < xr.to)
      s.hopf_curve = hopf_curve(at_vb, xr, yr, {s.s2_hopf, pp.vb}, {});
    CycleCurveOptions fo;
    fo.x_min = xr.from;
    fo.x_max = xr.to;
    fo.y_min = yr.from;
    fo.y_max = yr.to;
    fo.max_step = 0.1;
    fo.y_marks = {pp.vb};
    fo.cycle.ntst = 200;  // the canard's plateau needs it (ntst 100 does not resolve the fold's cycles)
    auto trace = [&](CycleCurveType type, CycleEvent event, CycleCurve& out) {
      const CycleSpecialPoint* sp = nullptr;
      for (const auto& q : br.special)
        if (!sp && q.type == event) sp = &q;
      if (!sp) {
        s.curves_note += fmt::format("no {} point on the cycle branch; ", to_string(event));
        return;
      }
      fo.type = type;
      try {
        out = cycle_curve(at_vb, "sigma2", "vb", sp->point.param, pp.vb, fo);
      } catch (const InputError& e) {
        s.curves_note += std::string(e.what()) + "; ";
      }
    };
    trace(CycleCurveType::fold, CycleEvent::fold, s.fold_curve);
    trace(CycleCurveType::grazing, CycleEvent::grazing, s.grazing_curve);
    for (const CycleCurvePoint& q : s.fold_curve.points)
      if (q.y == pp.vb) s.window_to = q.x;
    // The window's width along the fold curve: the Hopf point at each point's v_b by a scan of
    // sigma2 just below the fold (the window is at most a few tenths wide here).
    double bautin_y = INFINITY;
    for (const CycleCurveSpecial& c : s.fold_curve.special)
      if (c.type == "bautin") bautin_y = c.y;
    for (const CycleCurvePoint& q : s.fold_curve.points) {
      if (!(q.y >= bautin_y)) continue;
      const HopfScan h = hopf_points(at_vb.with("vb", q.y), {"sigma2", q.x - 1.0, q.x, 201, Spacing::linear});
      double best = NAN;
      for (const HopfPoint& hp : h.points)
        if (!(std::abs(hp.value - q.x) >= std::abs(best - q.x))) best = hp.value;
      if (std::isfinite(best)) s.window.push_back({q.y, best, q.x});
    }
    std::sort(s.window.begin(), s.window.end(), [](const auto& a, const auto& b) { return a.vb < b.vb; });
    s.window_from = s.s2_hopf;
    // The fine sweep's grid step; the sweeps' coexistence must lie inside the curves' window and
    // reach its upper edge (the fold) to a step. Its lower edge stays above the Hopf point: there
    // the equilibrium decays too slowly for a 400 s run to decide it (the decay rate is 0 at the
    // Hopf point).
    double step = INFINITY;
    for (const BruteForceSweep& sw : s.sweeps) step = std::min(step, (sw.to - sw.from) / double(sw.n - 1));
    const bool have = std::isfinite(s.window_to);
    const bool agree = have && s.hysteresis && s.coexist_from >= s.window_from - step &&
                       s.coexist_to <= s.window_to + step && s.window_to - s.coexist_to <= step;
    checks.push_back(
        {"(beyond the paper)",
         "where the chart says stable, stick-slip can start: the bistable window at v_b = 1.75e-3, from the "
         "Hopf point to the fold of cycles (fold curve), against the sweeps' coexistence",
         "(not in the paper)",
         have ? fmt::format("sigma2 in ({:.6f}, {:.6f}) from the curves; the sweeps up and down coexist on [{:.4f}, "
                            "{:.4f}] (grid {:.3g}){}",
                            s.window_from, s.window_to, s.coexist_from, s.coexist_to, step,
                            s.fold_curve.special.empty() ? "" : "; fold curve: " + [&] {
                              std::string t;
                              for (const CycleCurveSpecial& c : s.fold_curve.special)
                                t += fmt::format("{} at ({:.4f}, {:.6g}) ", c.type, c.x, c.y);
                              return t;
                            }())
              : "no fold curve: " + s.curves_note,
         agree});
  }
  report(0.99);
  return s;
}

std::string reproduce_report(const ReproduceStudy& s) {
  std::string table = "| figure | claim | paper | stickslip | agrees |\n|---|---|---|---|---|\n";
  for (const auto& c : s.checks)
    table += fmt::format("| {} | {} | {} | {} | {} |\n", c.figure, c.claim, c.paper, c.computed,
                         c.agrees ? "yes" : "**no**");
  const std::string unused = not_used_text(s.note);
  std::string data;
  for (const char* f : {"fig2_delta1.csv", "fig3_delta2.csv", "fig4_region_map.csv",
                        "fig4_boundary.csv", "fig8_9_eigenvalues.csv"})
    data += fmt::format("{}, ", f);
  for (const auto& ph : s.phase) data += ph.file + ", ";
  for (const auto& sw : s.sweeps) data += sw.file + ", ";
  data += "cycle_branch.csv, hopf_curve.csv, fold_curve.csv, grazing_curve.csv, bistable_window.csv; summary.json";
  return fmt::format(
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
      "![Where stick-slip can start: the Hopf, fold and grazing curves](fig10_bistability.png)\n\n"
      "![Bifurcation diagram](bifurcation_diagram.png)\n\n"
      "Data: {}.\n",
      stickslip::version, s.note.line,
      unused.empty() ? std::string()
                     : fmt::format(" Not used: {} (for another belt speed or damping, run hopf, "
                                   "cycles or sweep with --set).", unused),
      table, data);
}

std::string reproduce_text(const ReproduceStudy& s) {
  const std::string unused = not_used_text(s.note);
  std::string text = fmt::format("parameters: {}{}\n", s.note.line,
                                 unused.empty() ? "" : "; not used (set by the study): " + unused);
  for (const auto& c : s.checks)
    text += fmt::format("[{}] {}: {}: paper {}, stickslip {}\n", c.agrees ? "ok" : "DIFFERS",
                        c.figure, c.claim, c.paper, c.computed);
  return text;
}

}  // namespace stickslip
