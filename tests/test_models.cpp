// The model layer (model/, models/): the registry, the belt_chain against closed-form oracles,
// the friction laws against facts from their sources, and the Newton path of the equilibrium
// against the closed form.
//
// Oracles:
//   - belt_chain with blocks = 1 is the paper's model (the coupling terms vanish);
//   - the linearisation of belt_chain at its uniform equilibrium splits into N modes, mode j
//     the single block with k replaced by k + kc lambda_j, lambda_j = 2 - 2 cos(pi j / N) the
//     eigenvalues of the free-free path Laplacian (models/belt_chain.hpp): every Hopf point of the
//     chain is one of the single block's at that stiffness;
//   - with kc = 0 the blocks are independent: N copies of one initial state move as N copies of
//     the single block's trajectory;
//   - LuGre: steady state F_ss(v) = sgn(v) g(v) + sigma2 v, z_ss = sgn(v) g(v) / sigma0; at
//     constant v > 0 from z = 0, z(t) = (g / sigma0)(1 - exp(-sigma0 v t / g)) (Canudas de Wit et
//     al. 1995, Eq. (1) with v constant); presliding stiffness dF/dx = sigma0 at rest;
//   - Dahl: steady state sgn(v) Fc + sigma2 v; for alpha = 1 at constant v > 0 from z = 0,
//     F_b(x) = Fc (1 - exp(-sigma0 x / Fc)), x = v t (Dahl 1976, Eq. (2));
//   - elasto-plastic: dz/dt = v exactly for |z| <= zba (no drift under small oscillating
//     motion), steady state as LuGre's (Dupont et al. 2002, Eqs. (9)-(11));
//   - lugre_vd: the same steady state as LuGre, and sigma1(v) -> sigma1 for vd -> inf.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "input_error.hpp"
#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/dahl.hpp"
#include "stickslip/models/elastoplastic.hpp"
#include "stickslip/models/lugre.hpp"
#include "stickslip/models/lugre_vd.hpp"

using namespace stickslip;
using testing_input::error_of;

namespace {

Model chain(int blocks, const std::string& friction = "lugre") {
  return make_model("belt_chain", {{"blocks", std::to_string(blocks)}, {"friction", friction}});
}

// The chain's parameters with the shared names of `p` (the single block's) copied.
Parameters rebind(const Model& m, const Parameters& p) {
  std::vector<double> v = m.parameter_set().defaults();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (const auto j = m.parameter_set().find(p.name(i))) v[*j] = p[i];
  return m.parameters(v);
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

TEST(Registry, ModelsOptionsAndErrors) {
  EXPECT_EQ(default_model().name(), "belt");
  EXPECT_EQ(default_model().label(), "belt(friction=lugre)");
  const Model c = chain(3, "dahl");
  EXPECT_EQ(c.label(), "belt_chain(blocks=3, friction=dahl)");
  EXPECT_EQ(c.dim(), 9);
  EXPECT_EQ(c.info().states[3].name, "x_2");
  EXPECT_EQ(c.info().switching[2].name, "v_r_3");
  // Unknown model, option and value: the valid ones are listed.
  const std::string m = error_of([] { make_model("blok"); });
  EXPECT_NE(m.find("unknown model 'blok' (valid models: belt, belt_chain"), std::string::npos) << m;
  const std::string o = error_of([] { make_model("belt", {{"blocks", "2"}}); });
  EXPECT_NE(o.find("model belt has no option 'blocks' (its options: friction, forcing)"), std::string::npos) << o;
  const std::string f = error_of([] { make_model("belt", {{"friction", "stribeck"}}); });
  EXPECT_NE(f.find("friction = 'stribeck' is unknown (allowed: lugre, lugre_vd, dahl, elastoplastic, "
                   "coulomb)"),
            std::string::npos) << f;
  for (const char* bad : {"0", "-1", "1001", "2.5", "x", "99999999999999999999"}) {
    const std::string b = error_of([&] { chain(1).same_as(make_model("belt_chain", {{"blocks", bad}})); });
    EXPECT_NE(b.find("blocks = '" + std::string(bad) + "' is out of range (allowed: an integer 1 .. 1000)"),
              std::string::npos) << b;
  }
  const std::string twice = error_of([] { make_model("belt", {{"friction", "dahl"}, {"friction", "lugre"}}); });
  EXPECT_NE(twice.find("given twice"), std::string::npos) << twice;
  // A parameter the model does not have.
  const std::string u = error_of([] { default_model().defaults().with("kc", 1.0); });
  EXPECT_NE(u.find("unknown parameter 'kc' (valid names: m, k, sigma0"), std::string::npos) << u;
}

// ---- belt_chain with one block is the paper's model ---------------------------------------------

TEST(BeltChain, OneBlockIsTheBelt) {
  const Parameters b = Parameters().with("sigma2", 50.0);
  const Parameters c = rebind(chain(1), b);
  const LinearAnalysis ab = analyze(b), ac = analyze(c);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ac.equilibrium[i], ab.equilibrium[i], 1e-15 * std::abs(ab.equilibrium[i]) + 1e-300);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(ac.eigenvalues[i].real(), ab.eigenvalues[i].real(), 1e-11 * std::abs(ab.eigenvalues[i]));
    EXPECT_NEAR(ac.eigenvalues[i].imag(), ab.eigenvalues[i].imag(), 1e-11 * std::abs(ab.eigenvalues[i]));
  }
  EXPECT_EQ(ac.stable, ab.stable);
  // Hopf point and l1 (paper S2): to rounding.
  const HopfScan hb = hopf_points(Parameters(), {"sigma2", 0, 200, 2001, Spacing::linear});
  const HopfScan hc = hopf_points(rebind(chain(1), Parameters()), {"sigma2", 0, 200, 2001, Spacing::linear});
  ASSERT_EQ(hb.points.size(), 1u);
  ASSERT_EQ(hc.points.size(), 1u);
  EXPECT_LT(rel(hc.points[0].value, hb.points[0].value), 1e-13);
  EXPECT_LT(rel(hc.points[0].omega, hb.points[0].omega), 1e-12);
  EXPECT_LT(rel(hc.points[0].first_lyapunov, hb.points[0].first_lyapunov), 1e-9);
  // The stick-slip cycle of S3 (a stable cycle, so rounding does not grow): period and amplitude.
  IntegrateOptions io;
  io.rtol = 1e-10;
  const SimulationResult sb = simulate(b, paper_initial_state(b), 0, 100, io, {});
  const SimulationResult sc = simulate(c, paper_initial_state(c), 0, 100, io, {});
  ASSERT_EQ(sb.attractor, AttractorKind::cycle);
  ASSERT_EQ(sc.attractor, AttractorKind::cycle);
  EXPECT_LT(rel(sc.cycle.period, sb.cycle.period), 1e-8);
  EXPECT_LT(rel(sc.cycle.amplitude, sb.cycle.amplitude), 1e-8);
  EXPECT_LT(std::abs(sc.cycle.min_vr - sb.cycle.min_vr), 1e-9 * b["vb"]);
  EXPECT_LT(std::abs(sc.cycle.stick_fraction - sb.cycle.stick_fraction), 1e-6);
}

TEST(BeltChain, OneBlockIsTheBeltInChartsCurvesTracksAndCycles) {
  const Parameters b;
  const Parameters c = rebind(chain(1), b);
  // chart: the same labels, the same boundary to rounding.
  const ParamRange x{"sigma2", 0, 200, 41, Spacing::linear}, y{"vb", 1e-3, 3e-3, 41, Spacing::linear};
  const StabilityChart cb = stability_chart(b, x, y), cc = stability_chart(c, x, y);
  EXPECT_EQ(cc.labels, cb.labels);
  ASSERT_EQ(cc.boundaries.size(), cb.boundaries.size());
  for (std::size_t k = 0; k < cb.boundaries.size(); ++k) {
    ASSERT_EQ(cc.boundaries[k].points.size(), cb.boundaries[k].points.size());
    const auto& pb = cb.boundaries[k].points.back();
    const auto& pc = cc.boundaries[k].points.back();
    EXPECT_LT(rel(pc[0], pb[0]) + rel(pc[1], pb[1]), 1e-10);
  }
  // hopf-curve: the Bautin point.
  const HopfCurve hb = hopf_curve(b, x, y, {86.757, 1.75e-3}), hc = hopf_curve(c, x, y, {86.757, 1.75e-3});
  ASSERT_EQ(hb.bautin.size(), 1u);
  ASSERT_EQ(hc.bautin.size(), 1u);
  EXPECT_LT(rel(hc.bautin[0].param[0], hb.bautin[0].param[0]), 1e-10);
  EXPECT_LT(rel(hc.bautin[0].param[1], hb.bautin[0].param[1]), 1e-10);
  // eigen: the tracked branches.
  const EigenTrack tb = track_eigenvalues(b, {"sigma2", 0, 200, 51, Spacing::linear});
  const EigenTrack tc = track_eigenvalues(c, {"sigma2", 0, 200, 51, Spacing::linear});
  ASSERT_EQ(tb.roots.size(), tc.roots.size());
  for (std::size_t k = 0; k < tb.roots.size(); ++k)
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(tc.roots[k][i] - tb.roots[k][i]), 1e-10 * std::abs(tb.roots[k][i]));
  // cycles: the fold of cycles after the canard explosion, to the collocation's rounding floor.
  CycleOptions opt;
  opt.ntst = 100;
  opt.param_end = 86.5;  // past the fold near 86.905, on the way back
  const CycleRun rb = cycles(b, "sigma2", 86.76, opt), rc = cycles(c, "sigma2", 86.76, opt);
  auto fold_of = [](const CycleRun& r) {
    for (const auto& sp : r.branch.special)
      if (sp.type == CycleEvent::fold) return sp.point.param;
    return std::nan("");
  };
  EXPECT_NEAR(fold_of(rc), fold_of(rb), 1e-8);
  EXPECT_NEAR(rc.branch.points.back().period, rb.branch.points.back().period,
              1e-8 * rb.branch.points.back().period);
}

// ---- the chain's modes ------------------------------------------------------------------------------

// Every Hopf point of an N-block chain in sigma2 is the single block's at k + kc lambda_j.
void expect_modal_hopf_points(int blocks, double kc) {
  const Model m = chain(blocks);
  const Parameters cp = rebind(m, Parameters()).with("kc", kc);
  const ParamRange range{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan scan = hopf_points(cp, range);
  std::vector<double> expected, omegas;
  for (int j = 0; j < blocks; ++j) {
    const double lambda = 2 - 2 * std::cos(std::numbers::pi * j / blocks);
    const HopfScan single = hopf_points(Parameters().with("k", 100 + kc * lambda), range);
    ASSERT_EQ(single.points.size(), 1u) << "mode " << j;
    expected.push_back(single.points[0].value);
    omegas.push_back(single.points[0].omega);
  }
  ASSERT_EQ(scan.points.size(), std::size_t(blocks)) << "N = " << blocks << ", kc = " << kc;
  int simple = 0;
  for (int j = 0; j < blocks; ++j) {
    // The chain's point nearest mode j's.
    const HopfPoint* best = nullptr;
    for (const HopfPoint& h : scan.points)
      if (!best || std::abs(h.value - expected[j]) < std::abs(best->value - expected[j])) best = &h;
    EXPECT_LT(rel(best->value, expected[j]), 1e-10) << "N " << blocks << " mode " << j;
    EXPECT_LT(rel(best->omega, omegas[j]), 1e-9) << "N " << blocks << " mode " << j;
    // Only the mode that crosses last (the largest sigma2: j = 0, the uniform mode) has the rest
    // of the spectrum stable: Liu's simple Hopf point.
    simple += best->simple;
    EXPECT_EQ(best->simple, j == 0) << "N " << blocks << " mode " << j;
  }
  EXPECT_EQ(simple, 1);
}

TEST(BeltChain, HopfPointsAreTheSingleBlocksAtModalStiffness) {
  expect_modal_hopf_points(2, 20.0);
  // kc = 1: the modes' stiffnesses lie in [100, 104], and their Hopf points within 1e-2 (down to
  // ~1e-4) of each other, several in one sample interval of the scan.
  expect_modal_hopf_points(5, 1.0);
  expect_modal_hopf_points(10, 1.0);
}

TEST(BeltChain, UncoupledBlocksMoveAsCopiesOfOne) {
  const int blocks = 4;
  const Parameters one = rebind(chain(1), Parameters().with("sigma2", 50.0));
  const Parameters many = rebind(chain(blocks), Parameters().with("sigma2", 50.0)).with("kc", 0.0);
  const Eigen::VectorXd w1 = paper_initial_state(one);
  const Eigen::VectorXd wn = paper_initial_state(many);
  ASSERT_EQ(wn.size(), 3 * blocks);
  IntegrateOptions io;
  io.rtol = 1e-10;
  const IntegrationResult r1 = integrate(one, w1, 0, 20, io);
  const IntegrationResult rn = integrate(many, wn, 0, 20, io);
  ASSERT_TRUE(r1.ok());
  ASSERT_TRUE(rn.ok());
  const Eigen::VectorXd s = physical_scales(one);
  for (int b = 0; b < blocks; ++b)
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(rn.w[3 * b + i] - r1.w[i]) / s[i], 1e-7) << "block " << b << " state " << i;
}

// ---- friction laws against their sources ------------------------------------------------------------

namespace {
// A law's rates at relative velocity v and internal state z, parameters of the belt with that law.
template <class L>
struct LawProbe {
  using B = models::Belt<L>;
  Parameters p = make_model("belt", {{"friction", L::name}}).defaults();
  void rates(double v, double z, double& dz, double& f) const {
    B::Law::rates(p.data(), v, &z, &dz, f);
  }
  // z(t) under dz/dt = rates(v(t), z) by RK4 with step h (an oracle integrator for 1-d laws).
  template <class V>
  double evolve(double z, double t_end, double h, V&& v) const {
    double t = 0, dz, f;
    for (; t < t_end - 1e-15; t += h) {
      const double hh = std::min(h, t_end - t);
      double k1, k2, k3, k4;
      rates(v(t), z, k1, f);
      rates(v(t + hh / 2), z + hh / 2 * k1, k2, f);
      rates(v(t + hh / 2), z + hh / 2 * k2, k3, f);
      rates(v(t + hh), z + hh * k3, k4, f);
      z += hh / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      (void)dz;
    }
    return z;
  }
};
double g_of(const Parameters& p, double v) {
  return p["Fc"] + (p["Fs"] - p["Fc"]) * std::exp(-std::pow(std::abs(v / p["vs"]), p["delta"]));
}
}  // namespace

template <class L>
void expect_lugre_type_steady_state() {
  LawProbe<L> law;
  const Parameters& p = law.p;
  for (double v : {2e-4, 1.75e-3, 1e-2, -1.3e-3, -5e-3}) {
    double z[1], force;
    models::Belt<L>::Law::steady(p.data(), v, z, force);
    const double g = g_of(p, v);
    EXPECT_NEAR(z[0], (v > 0 ? 1 : -1) * g / p["sigma0"], 1e-15 * g / p["sigma0"]) << L::name << " v " << v;
    EXPECT_NEAR(force, (v > 0 ? 1 : -1) * g + p["sigma2"] * v, 1e-12 * g) << L::name << " v " << v;
    double dz, f;
    law.rates(v, z[0], dz, f);
    EXPECT_NEAR(dz, 0.0, 1e-15 * std::abs(v)) << L::name;
  }
}

TEST(FrictionLaws, SteadyStateCurves) {
  expect_lugre_type_steady_state<models::LuGre>();
  expect_lugre_type_steady_state<models::LuGreVd>();
  expect_lugre_type_steady_state<models::ElastoPlastic>();
  // Dahl: Coulomb's curve.
  LawProbe<models::Dahl> dahl;
  for (double v : {1e-4, 2e-3, -3e-3}) {
    double z[1], force;
    models::Belt<models::Dahl>::Law::steady(dahl.p.data(), v, z, force);
    EXPECT_NEAR(force, (v > 0 ? 1 : -1) * dahl.p["Fc"] + dahl.p["sigma2"] * v, 1e-14);
  }
}

TEST(FrictionLaws, LuGreTransientAtConstantVelocity) {
  // dz/dt = v - sigma0 v z / g at constant v > 0: z(t) = (g / sigma0)(1 - exp(-sigma0 v t / g)).
  LawProbe<models::LuGre> law;
  const Parameters& p = law.p;
  const double v = 1.2e-3, g = g_of(p, v);
  for (double t : {1e-3, 5e-3, 2e-2}) {
    const double z = law.evolve(0.0, t, 1e-6, [v](double) { return v; });
    const double want = g / p["sigma0"] * (1 - std::exp(-p["sigma0"] * v * t / g));
    EXPECT_NEAR(z, want, 1e-12 * g / p["sigma0"]) << "t " << t;
  }
}

TEST(FrictionLaws, PreslidingStiffnessIsSigma0) {
  // At rest (z = 0) a small displacement dx at small velocity moves the bristles by dx (dz/dt =
  // v to first order), so dF/dx = sigma0 for every bristle law (LuGre, Canudas de Wit et al.
  // 1995, Sec. II; Dahl 1968; Dupont et al. 2002).
  auto check = [](auto law, double sigma0) {
    // v small enough that the bristle damping's share of dF, sigma1 sigma0 |v| z / g per
    // sigma0 z, i.e. sigma1 v / g ~ 2e-8, is below the tolerance.
    const double v = 1e-10, dx = 1e-14;
    double dz, f0, f1;
    law.rates(v, 0.0, dz, f0);
    const double z1 = law.evolve(0.0, dx / v, dx / v / 100, [v](double) { return v; });
    law.rates(v, z1, dz, f1);
    EXPECT_NEAR((f1 - f0) / dx, sigma0, 1e-6 * sigma0);
  };
  check(LawProbe<models::LuGre>{}, 1e5);
  check(LawProbe<models::LuGreVd>{}, 1e5);
  check(LawProbe<models::Dahl>{}, 1e5);
  check(LawProbe<models::ElastoPlastic>{}, 1e5);
}

TEST(FrictionLaws, DahlTransient) {
  // alpha = 1: F_b(x) = Fc (1 - exp(-sigma0 x / Fc)) with x = v t.
  LawProbe<models::Dahl> law;
  const Parameters& p = law.p;
  const double v = 2e-3;
  for (double x : {2e-6, 1e-5, 5e-5}) {
    const double z = law.evolve(0.0, x / v, 1e-6, [v](double) { return v; });
    const double want = p["Fc"] * (1 - std::exp(-p["sigma0"] * x / p["Fc"]));
    EXPECT_NEAR(p["sigma0"] * z, want, 1e-10 * p["Fc"]) << "x " << x;
  }
}

TEST(FrictionLaws, ElastoPlasticStickRegionHasNoDrift) {
  // A small oscillating motion x(t) = A sin(w t), |z| <= zba throughout: dz/dt = v exactly, so z
  // returns to its start after every period (the presliding displacement is purely elastic),
  // while LuGre's bristles creep (dz/dt = v - sigma0 |v| z / g != v), the drift that Dupont et
  // al. (2002) built the model to remove.
  LawProbe<models::ElastoPlastic> ep;
  LawProbe<models::LuGre> lg;
  const double amp = 0.5 * ep.p["zba"], w = 50.0, T = 2 * std::numbers::pi / w;
  auto v = [&](double t) { return amp * w * std::cos(w * t); };
  const double z0 = 1e-7;
  const double zep = ep.evolve(z0, 5 * T, T / 20000, v);
  const double zlg = lg.evolve(z0, 5 * T, T / 20000, v);
  EXPECT_NEAR(zep, z0, 1e-13);
  EXPECT_GT(std::abs(zlg - z0), 1e-9) << "LuGre drifts";
  // Beyond z_max = g / sigma0 (plastic): the LuGre rates.
  double dz1, f1, dz2, f2;
  const double zbig = 1.2 * g_of(ep.p, 1e-3) / ep.p["sigma0"];
  ep.rates(1e-3, zbig, dz1, f1);
  lg.rates(1e-3, zbig, dz2, f2);
  EXPECT_DOUBLE_EQ(dz1, dz2);
  // Its parameter range: zba < Fc / sigma0.
  const std::string e = error_of([&] { ep.p.with("zba", 1e-5); });
  EXPECT_NE(e.find("parameter zba = 1e-05 is out of range (allowed: zba < Fc / sigma0 = 1e-05 m)"),
            std::string::npos) << e;
}

TEST(FrictionLaws, VelocityDependentDampingTendsToLuGre) {
  // sigma1(v) = sigma1 exp(-(v/vd)^2) -> sigma1 as vd -> inf: the Jacobians agree.
  const Parameters vd = make_model("belt", {{"friction", "lugre_vd"}}).defaults().with("vd", 1e6);
  const LinearAnalysis a = analyze(vd), b = analyze(Parameters());
  EXPECT_LT((a.jacobian - b.jacobian).norm(), 1e-12 * b.jacobian.norm());
  // And at vd = vs the bristle damping at v_b is sigma1 e^-(vb/vd)^2: j22 = (sigma1(vb) j32 +
  // sigma1'(vb) ... ) / m differs from LuGre's; the Hopf point moves (a smaller effective sigma1).
  const Parameters vd1 = make_model("belt", {{"friction", "lugre_vd"}}).defaults();
  const HopfScan s = hopf_points(vd1, {"sigma2", 0, 200, 2001, Spacing::linear});
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_NE(s.points[0].value, 86.75722581230696);
}

TEST(FrictionLaws, ElastoPlasticEquilibriumIsOnAKink) {
  // Its steady state lies on |z| = z_max, where alpha is only C^1: l1 is reported as not
  // computable (status nonsmooth), never as a number.
  const Parameters p = make_model("belt", {{"friction", "elastoplastic"}}).defaults();
  const HopfScan s = hopf_points(p, {"sigma2", 0, 200, 2001, Spacing::linear});
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.points[0].lyapunov_status, LyapunovStatus::nonsmooth);
  EXPECT_TRUE(std::isnan(s.points[0].first_lyapunov));
  // Its Jacobian there is LuGre's (alpha' = 0 on both sides of the kink).
  EXPECT_LT((analyze(p).jacobian - analyze(Parameters()).jacobian).norm(),
            1e-12 * analyze(Parameters()).jacobian.norm());
}

// ---- the equilibrium by Newton equals the closed form -----------------------------------------------

namespace {
// The paper's model with its closed form hidden: the library finds the equilibrium by Newton
// from a guess, and its parameter derivatives by the implicit function theorem.
struct NewtonBelt : models::Belt<models::LuGre> {
  static constexpr bool closed_form_equilibrium = false;
  void equilibrium_guess(const double* p, double* w) const {
    w[0] = p[i_k] > 0 ? p[Law::fs] / p[i_k] : 0.0;  // a rough guess: Fs / k, z at Fs / sigma0
    w[1] = 0.0;
    w[2] = p[Law::fs] / p[Law::sigma0];
  }
};
}  // namespace

TEST(Equilibrium, NewtonPathEqualsTheClosedForm) {
  const Model newton = make_model<NewtonBelt>();
  for (double s2 : {50.0, 86.76, 100.0}) {
    const Parameters pn = newton.defaults().with("sigma2", s2);
    const Parameters pc = Parameters().with("sigma2", s2);
    const Eigen::VectorXd wn = equilibrium(pn), wc = equilibrium(pc);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(wn[i], wc[i], 1e-14 * std::abs(wc[i]) + 1e-20);
  }
  // The Hopf point uses d(equilibrium)/d(sigma2) (Liu's transversality) and l1 its second and
  // third derivatives at a fixed point: both as with the closed form.
  const ParamRange r{"sigma2", 0, 200, 2001, Spacing::linear};
  const HopfScan hn = hopf_points(newton.defaults(), r), hc = hopf_points(Parameters(), r);
  ASSERT_EQ(hn.points.size(), 1u);
  ASSERT_EQ(hc.points.size(), 1u);
  EXPECT_LT(rel(hn.points[0].value, hc.points[0].value), 1e-12);
  EXPECT_LT(rel(hn.points[0].transversality, hc.points[0].transversality), 1e-8);
  EXPECT_LT(rel(hn.points[0].first_lyapunov, hc.points[0].first_lyapunov), 1e-7);
  // In the (sigma2, vb) plane the derivatives with respect to both parameters come through too.
  const ParamRange x{"sigma2", 0, 200, 81, Spacing::linear}, y{"vb", 1e-3, 3e-3, 81, Spacing::linear};
  const StabilityChart cn = stability_chart(newton.defaults(), x, y), cc = stability_chart(Parameters(), x, y);
  EXPECT_EQ(cn.labels, cc.labels);
  ASSERT_EQ(cn.boundaries.size(), cc.boundaries.size());
}
