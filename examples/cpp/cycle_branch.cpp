// A cycle branch: the periodic orbits born at the Hopf point S2 (paper Sec. 4.2), by orthogonal
// collocation with Floquet multipliers (bifurcation/belt_cycles.hpp, docs/periodic.md).
//
// From the Hopf point in sigma2 near 86.76 (vb = 1.75e-3 m/s) a short way, to sigma2 = 86.85
// (before the fold of cycles near 86.905). Checks (exit status 1 if one fails): the branch reaches
// its end; its first period is 2 pi / omega of the Hopf point (Hopf theorem); the stability of the
// small cycles agrees with the sign of the first Lyapunov coefficient l1 (l1 > 0, subcritical:
// unstable cycles; l1 < 0, supercritical: stable ones).
#include <cmath>
#include <cstdio>
#include <stickslip/bifurcation/cycles.hpp>

int main() {
  using namespace stickslip;
  const Parameters base;  // paper Table 1, vb = 1.75e-3
  CycleOptions opt;
  opt.ntst = 40;
  opt.param_end = 86.85;
  // A small first step: the period moves fast with the amplitude here (l1 is large), so with the
  // default ds = 1e-2 the first cycle is already 0.05 from the Hopf point and 7 % longer.
  opt.continuation.first_step = 1e-3;
  const CycleRun r = cycles(base, "sigma2", 86.76, opt);
  const HopfPoint& h = r.hopf;
  const CycleBranch& br = r.branch;
  std::printf("Hopf point: sigma2 = %.12g, omega = %.8g rad/s (T = %.8g s), l1 = %.6g (%s)\n",
              h.value, h.omega, 2 * M_PI / h.omega, h.first_lyapunov,
              to_string(h.criticality).c_str());
  std::printf("branch: %zu points, status %s (%s)\n", br.points.size(), to_string(br.status),
              br.message.c_str());
  std::printf("%-16s %-14s %-14s %-14s %s\n", "sigma2", "period [s]", "amplitude [m]",
              "min v_r [m/s]", "stable");
  for (const CyclePoint& p : br.points)
    std::printf("%-16.10g %-14.8g %-14.6g %-14.6g %s\n", p.param, p.period, cycle_amplitude(p),
                p.grazing_value, p.stable ? "yes" : "no");
  for (const CycleSpecialPoint& sp : br.special)
    std::printf("%s at sigma2 = %.10g\n", to_string(sp.type), sp.point.param);

  bool ok = br.status == CycleStatus::reached_end && br.points.size() >= 3;
  if (ok) {
    const double t_hopf = 2 * M_PI / h.omega;
    const bool period_ok = std::abs(br.points.front().period - t_hopf) < 1e-2 * t_hopf;
    const bool stability_ok = br.points[1].stable == (h.first_lyapunov < 0);
    std::printf("first period = 2 pi / omega: %s; small cycles %s as l1 %s 0 says: %s\n",
                period_ok ? "ok" : "WRONG", br.points[1].stable ? "stable" : "unstable",
                h.first_lyapunov < 0 ? "<" : ">", stability_ok ? "ok" : "WRONG");
    ok = period_ok && stability_ok;
  }
  return ok ? 0 : 1;
}
