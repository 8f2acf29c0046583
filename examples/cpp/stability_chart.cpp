// Stability chart in the (sigma2, vb) plane (paper Fig. 4): region labels on a grid (threads) and
// the Hopf boundary vb_ZP(sigma2) traced by continuation. Prints the region counts and a few
// boundary points, and checks the paper's three points: S1 (sigma2 = 100) stable, S3 (50)
// unstable, and the boundary passing through S2 (86.76, 1.75e-3).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stickslip/bifurcation/chart.hpp>

int main() {
  using namespace stickslip;
  const ParamRange x{"sigma2", 0.0, 200.0, 201, Spacing::linear};
  const ParamRange y{"vb", 1e-3, 3e-3, 201, Spacing::linear};
  const StabilityChart c = stability_chart(Parameters(), x, y);

  std::size_t stable = 0;
  for (auto l : c.labels) stable += (l == 0);
  std::printf("%zu x %zu grid: %zu stable cells, %zu unstable\n", x.n, y.n, stable,
              c.labels.size() - stable);
  bool through_s2 = false;
  for (const BoundaryBranch& b : c.boundaries) {
    std::printf("%s boundary: %zu points, %s\n", to_string(b.kind).c_str(), b.points.size(),
                stickslip::to_string(b.ends).c_str());
    for (std::size_t k = 0; k < b.points.size(); k += std::max<std::size_t>(1, b.points.size() / 6))
      std::printf("  sigma2 = %-12.6g vb = %.6g\n", b.points[k][0], b.points[k][1]);
    // The traced curve crosses vb = 1.75e-3 at sigma2 = 86.76 (linear interpolation between the
    // two points that bracket it; the continuation steps are small).
    for (std::size_t k = 1; k < b.points.size(); ++k) {
      const auto& p = b.points[k - 1];
      const auto& q = b.points[k];
      if ((p[1] - 1.75e-3) * (q[1] - 1.75e-3) <= 0 && p[1] != q[1]) {
        const double s = p[0] + (q[0] - p[0]) * (1.75e-3 - p[1]) / (q[1] - p[1]);
        std::printf("  crosses vb = 1.75e-3 at sigma2 = %.6g\n", s);
        through_s2 = through_s2 || std::abs(s - 86.76) < 0.05;
      }
    }
  }
  // Cell of (sigma2, vb = 1.75e-3): y index 75 is vb = 1e-3 + 75 * 1e-5 = 1.75e-3.
  const bool s1 = c.label(100, 75) == 0, s3 = c.label(50, 75) != 0;
  std::printf("S1 (100, 1.75e-3): %s; S3 (50, 1.75e-3): %s\n", label_name(c.label(100, 75), c.degree).c_str(),
              label_name(c.label(50, 75), c.degree).c_str());
  const bool ok = s1 && s3 && through_s2;
  std::printf("%s\n", ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
