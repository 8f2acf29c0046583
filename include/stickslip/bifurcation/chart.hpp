// Stability chart of the equilibrium of a model in a plane of two parameters (paper Fig. 4: the
// belt oscillator with x = sigma2, y = v_b).
//
// Region map: every cell of an nx x ny grid is labelled by the Routh-Hurwitz test (polynomial.hpp),
// -1 where there is no equilibrium or the coefficients are not finite:
// 0 = stable, 1 + i = unstable because condition i fails first (condition_name(i, n): for n = 3
// "l0 > 0", "l1 > 0", "l2 > 0", "Delta_2 > 0"). Rows are split over threads. The polynomial's
// coefficients are ill-conditioned for n in the tens: the map is the Routh-Hurwitz labelling, and
// `polynomial_trusted` says whether the polynomial's roots matched the eigenvalues at the corners
// and the centre of the window (so whether the labels can be believed).
//
// Boundaries: every branch of the zero set of Delta_(n-1) (the Hopf boundary, Delta_2 = l1 l2 - l0)
// and of l0 (a real eigenvalue through 0) inside the window, traced by pseudo-arclength
// continuation in window coordinates u in [0,1]^2 (linear or logarithmic per axis; the engine of
// continuation.hpp, the one the Hopf curves use), so folds of the curve, where it turns back in x
// or in y, are followed. Seeds are the sign changes of the
// grid; each branch is traced both ways from its seed until it leaves the window (the end point is
// placed on the window edge) or closes on itself. Gradients come from automatic differentiation.
//
// Criticality: at every point of a Hopf branch the first Lyapunov coefficient l1
// (lyapunov.hpp) is computed, so the branch can be drawn sub- (l1 > 0) and supercritical (l1 < 0)
// differently; where l1 changes sign between two points the generalized Hopf (Bautin) point is
// refined (hopf_curve.hpp) and listed in special_points.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "stickslip/bifurcation/continuation.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/scan.hpp"

namespace stickslip {

/// A stability chart: threads, the boundaries' tracing and l1 along the Hopf branches.
struct ChartOptions {
  std::size_t threads = 0;     ///< 0: all hardware threads
  bool trace_boundaries = true;  ///< trace the boundaries (false: the region map only)
  double max_step = 0.01;      ///< largest continuation step, in window units
  double min_step = 1e-7;      ///< smallest step before a branch is given up
  std::size_t max_points = 100000;  ///< per branch
  bool lyapunov = true;        ///< l1 along Hopf branches and Bautin points
};

/// hopf: Delta_(n-1) = 0 where Liu's other conditions hold (a pair +-i omega, the others stable);
/// neutral_saddle: Delta_(n-1) = 0 where they do not (for n = 3 a real pair +-sqrt(-l1), or an
/// unstable remainder): not a stability boundary; zero_eigenvalue: l0 = 0.
enum class BoundaryKind { hopf, zero_eigenvalue, neutral_saddle };
/// "hopf", "zero_eigenvalue", "neutral_saddle".
std::string to_string(BoundaryKind k);

/// One traced branch of a chart's boundary.
struct BoundaryBranch {
  BoundaryKind kind = BoundaryKind::hopf;  ///< what zero set it is on
  std::vector<std::array<double, 2>> points;  ///< (x, y) in parameter units
  bool closed = false;                         ///< a closed curve inside the window
  CurveEnds ends;                              ///< why tracing stopped at each end (continuation.hpp)
  /// Hopf branches: l1 at each point (aligned with points; NaN where not computable, e.g. a
  /// neutral saddle). Empty for other kinds or when ChartOptions::lyapunov is false.
  std::vector<double> first_lyapunov;
  std::vector<Criticality> criticality;        ///< aligned with first_lyapunov
};

/// The codimension-two points a chart locates on its boundaries.
enum class ChartPointType {
  bautin  ///< l1 = 0 on a Hopf branch (generalized Hopf)
};
const char* to_string(ChartPointType t);  ///< "bautin"

/// A codimension-two point found on a boundary.
struct ChartSpecialPoint {
  ChartPointType type = ChartPointType::bautin;  ///< what kind of point
  /// @var ChartSpecialPoint::x
  /// The x parameter's value (see y).
  double x = 0, y = 0; ///< parameter values
  double omega = 0;    ///< [rad/s]
  std::size_t branch = 0;  ///< index into StabilityChart::boundaries
};

/// A stability chart: the region map of the grid, the traced boundaries and their special points.
struct StabilityChart {
  /// @var StabilityChart::x
  /// The grid's x axis.
  /// @var StabilityChart::y
  /// The grid's y axis.
  ParamRange x, y;
  int degree = 3;                   ///< n, the degree of the characteristic polynomial
  bool polynomial_trusted = true;   ///< see the file comment
  std::vector<std::int8_t> labels;  ///< y-major: labels[j * x.n + i] at (x.at(i), y.at(j))
  std::vector<BoundaryBranch> boundaries;  ///< every traced branch
  std::vector<ChartSpecialPoint> special_points;  ///< the Bautin points on the Hopf branches
  /// The boundary functions' evaluations (region map, seed grid, seeds and tracing), the tracing's
  /// Newton iterations, steps and rejections (continuation.hpp), all branches.
  ContinuationStats stats;
  /// The label at (x.at(i), y.at(j)).
  std::int8_t label(std::size_t i, std::size_t j) const { return labels[j * x.n + i]; }
};

/// Name of a region label for a polynomial of degree n ("stable", or "unstable: Delta_2 > 0
/// fails").
std::string label_name(int label, int degree = 3);

/// Region map only (the fast path): labels for every cell of p's model. @throws InputError for
/// bad ranges.
std::vector<std::int8_t> region_map(const Parameters& base, const ParamRange& x,
                                    const ParamRange& y, std::size_t threads = 0);

/// Region map and traced boundaries. @throws InputError for bad ranges or equal axes.
StabilityChart stability_chart(const Parameters& base, const ParamRange& x, const ParamRange& y,
                               const ChartOptions& opt = {});

}  // namespace stickslip
