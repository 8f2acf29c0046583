// A consumer of the installed stickslip package: the Hopf point of the paper's Sec. 4.2
// (vb = 1.75e-3 m/s, sigma2 swept; expected sigma2 = 86.76, docs/model.md "What the paper reports"),
// the stability on either side of it, and the JSON form. Exit 0 only if the numbers are right.
#include <cmath>
#include <cstdio>
#include <stickslip/bifurcation/hopf.hpp>
#include <stickslip/io/results_json.hpp>
#include <stickslip/linear/analysis.hpp>
#include <stickslip/version.hpp>

int main() {
  using namespace stickslip;
  const Parameters p = Parameters().with("vb", 1.75e-3);
  const HopfScan scan = hopf_points(p, ParamRange{"sigma2", 0.0, 200.0, 2001});
  if (scan.points.size() != 1) {
    std::printf("expected one Hopf point, found %zu\n", scan.points.size());
    return 1;
  }
  const HopfPoint& h = scan.points.front();
  std::printf("stickslip %s: Hopf point sigma2 = %.12g, omega = %.12g rad/s\n", version, h.value,
              h.omega);
  std::printf("%s\n", to_json(h).dump().c_str());
  // Paper: S2 sigma2 = 86.76 (two decimals); S1 = 100 stable, S3 = 50 unstable.
  const bool ok = std::abs(h.value - 86.76) < 5e-3 && analyze(p.with("sigma2", 100)).stable &&
                  !analyze(p.with("sigma2", 50)).stable;
  std::printf("%s\n", ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
