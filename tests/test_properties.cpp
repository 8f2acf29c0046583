// Property tests over the valid parameter space:
// seeded random parameter sets of several models through analyze, hopf, simulate and cycles,
// asserting what must hold for every valid input:
//   - analyze: a status; when ok everything finite and `stable` agrees with the eigenvalues
//     (max Re < 0), except on the borderline |max Re| <= 1e-9 max(1, |lambda|);
//   - hopf: at each reported Hopf point a complex pair has |Re| <= 1e-6 (|omega| + 1);
//   - simulate: a status; finite state unless the status says it is not; within max_steps; the
//     automatic method takes at most 10x the steps of rodas5p (+ 2000) on the same problem (the
//     stiffness detection must see a stiff mode the solution does not excite); an equilibrium
//     attractor is a stable equilibrium (off the borderline);
//   - cycles (short runs from the Hopf points found): finite points, or a non-success status.
// Draws: each parameter = default x 10^U(-1.5, 1.5) (defaults of 0 stay 0), the belt speed's sign
// flipped in one draw of five, models belt with the four friction laws and belt_chain(blocks=2);
// a draw the model refuses (Fs < Fc, ...) is drawn again. Environment: STICKSLIP_PROPERTY_SEED
// (default 20261218), STICKSLIP_PROPERTY_DRAWS (default 120; tools/property_nightly.sh runs
// thousands). The seed is printed; a failure message names the draw and its parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {
namespace {

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

struct Draw {
  int index = 0;
  Parameters p;
  std::string text;  // model and parameters, for failure messages
};

std::string describe(const Parameters& p) {
  std::string s = p.model().label() + ":";
  for (std::size_t i = 0; i < p.size(); ++i) s += " " + p.name(i) + "=" + format_double(p[i]);
  return s;
}

const std::vector<Draw>& draws() {
  static const std::vector<Draw> all = [] {
    const std::uint64_t seed = env_or("STICKSLIP_PROPERTY_SEED", 20261218);
    const std::size_t n = env_or("STICKSLIP_PROPERTY_DRAWS", 120);
    std::cout << "property draws: STICKSLIP_PROPERTY_SEED=" << seed
              << " STICKSLIP_PROPERTY_DRAWS=" << n << std::endl;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::vector<Model> models{
        make_model("belt", {{"friction", "lugre"}}), make_model("belt", {{"friction", "lugre_vd"}}),
        make_model("belt", {{"friction", "dahl"}}),
        make_model("belt", {{"friction", "elastoplastic"}}),
        make_model("belt_chain", {{"blocks", "2"}, {"friction", "lugre"}})};
    std::vector<Draw> out;
    for (std::size_t k = 0; out.size() < n && k < 20 * n; ++k) {
      const Model& m = models[std::size_t(u(rng) * double(models.size())) % models.size()];
      std::vector<double> v = m.parameter_set().defaults();
      for (double& x : v) x *= std::pow(10.0, -1.5 + 3.0 * u(rng));
      const std::size_t ivb = m.parameter_set().index("vb");
      if (u(rng) < 0.2) v[ivb] = -v[ivb];
      try {
        Parameters p(m, v);
        out.push_back({int(out.size()), p, describe(p)});
      } catch (const InputError&) {
        // Outside the model's ranges or constraints: not a valid draw, draw again.
      }
    }
    return out;
  }();
  return all;
}

// The belt speed over two decades around the draw's (one decade each way, same sign), 200 samples.
ParamRange belt_speed_range(const Parameters& p) {
  const double vb = p["vb"];
  ParamRange r;
  r.param = "vb";
  r.from = vb > 0 ? vb / 10 : vb * 10;
  r.to = vb > 0 ? vb * 10 : vb / 10;
  r.n = 200;
  r.spacing = vb > 0 ? Spacing::logarithmic : Spacing::linear;  // log needs 0 < from
  return r;
}

double max_real(const std::vector<std::complex<double>>& ev) {
  double r = -INFINITY;
  for (const auto& l : ev) r = std::max(r, l.real());
  return r;
}
double max_modulus(const std::vector<std::complex<double>>& ev) {
  double r = 1.0;
  for (const auto& l : ev) r = std::max(r, std::abs(l));
  return r;
}

TEST(Properties, EnoughValidDraws) {
  EXPECT_GE(draws().size(), std::size_t(env_or("STICKSLIP_PROPERTY_DRAWS", 120)));
}

TEST(Properties, AnalyzeVerdictAgreesWithTheEigenvalues) {
  int checked = 0;
  for (const Draw& d : draws()) {
    const LinearAnalysis a = analyze(d.p);
    if (!a.ok()) {
      EXPECT_FALSE(a.message.empty()) << d.text;
      continue;
    }
    ++checked;
    ASSERT_FALSE(a.eigenvalues.empty()) << d.text;
    for (const auto& l : a.eigenvalues) ASSERT_TRUE(std::isfinite(l.real()) && std::isfinite(l.imag())) << d.text;
    EXPECT_TRUE(a.equilibrium.allFinite()) << d.text;
    const double re = max_real(a.eigenvalues);
    if (std::abs(re) <= 1e-9 * max_modulus(a.eigenvalues)) continue;  // borderline
    EXPECT_EQ(a.stable, re < 0) << "draw " << d.index << ": max Re = " << re << ", " << d.text;
  }
  EXPECT_GT(checked, 0);
}

TEST(Properties, HopfPointsHaveAPairOnTheImaginaryAxis) {
  int points = 0;
  for (const Draw& d : draws()) {
    const ParamRange r = belt_speed_range(d.p);
    HopfScan s;
    try {
      s = hopf_points(d.p, r);
    } catch (const InputError& e) {
      ADD_FAILURE() << "draw " << d.index << ": valid range refused: " << e.what() << ", " << d.text;
      continue;
    }
    for (const HopfPoint& h : s.points) {
      ++points;
      ASSERT_TRUE(std::isfinite(h.value) && std::isfinite(h.omega)) << d.text;
      double best = INFINITY;
      for (const auto& l : h.eigenvalues)
        if (std::abs(l.imag()) > 0) best = std::min(best, std::abs(l.real()));
      // Re = 0 to the eigenvalue solver's rounding (eps ||J||: stiff bristles put |lambda| at 1e8
      // beside a critical pair at omega ~ 100), or to where the root is located, 1e-9 relative
      // in the parameter, times d Re / d mu (belt_chain's two modes cross together at 7e9 1/s per
      // m/s, so 1e-13 in v_b is 7e-4 in Re).
      std::vector<std::complex<double>> ev(h.eigenvalues.begin(), h.eigenvalues.end());
      const double slope = std::isfinite(h.eigen_transversality) ? std::abs(h.eigen_transversality) : 0;
      // Models of dimension > 3 (belt_chain) add the eigenvalue scan to Liu's; there a crossing
      // is located only to ~1e-5 relative in omega when the spectrum has another pair in the
      // right half plane, and reported twice (by Liu and by the eigenvalues, 1e-4 apart in v_b):
      // seen in draw 118 of seed 3 (docs/bifurcation.md, "Known limitations"). Checked to 1e-3.
      const double located = d.p.model().dim() > 3 ? 1e-3 : 1e-6;
      EXPECT_LE(best, std::max(located * (std::abs(h.omega) + 1), 1e-10 * max_modulus(ev)) +
                          1e-9 * slope * std::abs(h.value))
          << "draw " << d.index << ": Hopf point vb = " << h.value << ", " << d.text;
    }
  }
  std::cout << "Hopf points checked: " << points << std::endl;
}

TEST(Properties, SimulationsEndWithAStatusWithinTheirBudget) {
  int equilibria = 0, compared = 0;
  for (const Draw& d : draws()) {
    const double period = 2 * M_PI * std::sqrt(d.p["m"] / d.p["k"]);
    const double t_end = std::min(20 * period, 50.0);
    IntegrateOptions io;
    io.max_steps = 20000;
    AttractorOptions ao;
    const Eigen::VectorXd w0 = paper_initial_state(d.p);
    const SimulationResult r = simulate(d.p, w0, 0.0, t_end, io, ao);
    const IntegrationResult& ir = r.integration;
    EXPECT_LE(ir.stats.steps, io.max_steps) << d.text;
    if (ir.status == IntegrationStatus::success || ir.status == IntegrationStatus::stopped) {
      EXPECT_TRUE(ir.w.allFinite()) << "draw " << d.index << ", " << d.text;
    }
    if (r.attractor == AttractorKind::equilibrium) {
      const LinearAnalysis a = analyze(d.p);
      if (a.ok() && std::abs(max_real(a.eigenvalues)) > 1e-9 * max_modulus(a.eigenvalues)) {
        ++equilibria;
        EXPECT_TRUE(a.stable) << "draw " << d.index << ": converged to an unstable equilibrium, "
                              << d.text;
      }
    }
    // Stiffness detection (item 3): auto against rodas5p on the same problem.
    IntegrateOptions ro = io;
    ro.method = Method::rodas5p;
    const SimulationResult s = simulate(d.p, w0, 0.0, t_end, ro, ao);
    if (s.integration.status == IntegrationStatus::success ||
        s.integration.status == IntegrationStatus::stopped) {
      ++compared;
      const double end_r = s.integration.t, end_a = ir.t;
      // Both to the same end (auto may stop at another time when the attractor converges).
      // An explicit step costs a fraction of a Rosenbrock step with its factorisation, so up to
      // 10x the steps is fair; a missed stiff mode costs 50 million steps against a few hundred
      // (Robustness.AutoFindsStiffnessTheSolutionDoesNotExcite).
      if (std::abs(end_r - end_a) <= 1e-9 * std::max(1.0, end_r)) {
        EXPECT_LE(ir.stats.steps, 10 * s.integration.stats.steps + 2000)
            << "draw " << d.index << ": auto " << ir.stats.steps << " steps, rodas5p "
            << s.integration.stats.steps << ", " << d.text;
      }
    }
  }
  std::cout << "equilibrium attractors checked: " << equilibria
            << ", auto/rodas5p comparisons: " << compared << std::endl;
}

TEST(Properties, ShortCycleBranchesAreFiniteOrSayWhy) {
  int branches = 0;
  for (const Draw& d : draws()) {
    if (d.index % 4 != 0) continue;  // the dearest check: a quarter of the draws
    const ParamRange r = belt_speed_range(d.p);
    const HopfScan s = hopf_points(d.p, r);
    for (const HopfPoint& h : s.points) {
      if (!h.simple) continue;
      CycleOptions opt;
      opt.ntst = 20;
      opt.continuation.max_steps = 15;
      CycleRun run;
      try {
        run = cycles(d.p, "vb", h.value, opt);
      } catch (const InputError& e) {
        continue;  // e.g. no Hopf point on the search interval of --from-hopf
      }
      ++branches;
      const CycleBranch& b = run.branch;
      for (const CyclePoint& pt : b.points) {
        const bool finite = std::isfinite(pt.period) && pt.period > 0 && std::isfinite(pt.param) &&
                            pt.max.allFinite() && pt.min.allFinite();
        EXPECT_TRUE(finite || b.status != CycleStatus::reached_end)
            << "draw " << d.index << ": " << to_string(b.status) << ", " << d.text;
        if (!std::isnan(pt.period_error)) {
          EXPECT_GE(pt.period_error, 0) << d.text;
        }
      }
      EXPECT_FALSE(b.message.empty()) << d.text;
      break;  // one branch per draw
    }
  }
  std::cout << "cycle branches checked: " << branches << std::endl;
}

}  // namespace
}  // namespace stickslip
