// The results and options of the Hopf scan (hopf.hpp): the Hopf points, the zeros of
// Delta_(n-1) that are no crossing and the neutral intervals, with the tolerances that decide
// whether an eigenvalue pair is on the imaginary axis.
#pragma once

#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/linear/liu.hpp"

namespace stickslip {

/// |Re lambda| <= crossing_tol * max(1, spectral radius): the pair is on the imaginary axis.
inline constexpr double crossing_tol = 1e-7;
/// |Re lambda| <= neutral_tol * max(1, spectral radius): the pair's real part is rounding noise
/// (the eigenvalues' backward error is ~1e-16 times the matrix norm; a crossing moves Re through
/// this band within one sample on any usable grid). Three such samples in a row: a neutral
/// interval (hopf.hpp's file comment).
inline constexpr double neutral_tol = 1e-12;

/// How a neutral interval ends (NeutralInterval).
enum class NeutralEnd {
  range_end,     ///< the end of the scanned range
  coalescence,   ///< two pairs on the axis meet and leave it as +-a +- i b (Krein collision)
  zero_frequency,  ///< the pair's frequency reaches zero (it becomes a real pair)
  leaves_axis    ///< the pair leaves the axis without meeting another
};
/// "range end", "coalescence of two eigenvalue pairs", "zero frequency", "leaves the axis".
const char* to_string(NeutralEnd e);

/// A stretch of the parameter over which eigenvalue pairs stay on the imaginary axis (file
/// comment). Pairs on the axis over the same stretch are one interval.
struct NeutralInterval {
  /// @var NeutralInterval::from
  /// The parameter at the lower end (see to).
  double from = 0, to = 0;     ///< the parameter at the ends
  /// @var NeutralInterval::from_end
  /// How the interval ends at `from`.
  /// @var NeutralInterval::to_end
  /// How the interval ends at `to`.
  NeutralEnd from_end = NeutralEnd::range_end, to_end = NeutralEnd::range_end;
  int pairs = 1;               ///< pairs on the axis over the interval
  /// @var NeutralInterval::omega_from
  /// Frequency of each pair at the two ends [rad/s] (at a coalescence the common frequency):
  /// at `from`.
  /// @var NeutralInterval::omega_to
  /// The same at `to`.
  std::vector<double> omega_from, omega_to;
};

/// The refinement of the Hopf points of a scan.
struct HopfOptions {
  double rel_tol = 1e-12;  ///< relative tolerance of the refined parameter value
};

/// A zero of Delta_(n-1) of a scan: a Hopf point (a crossing of a complex pair) or a rejected zero,
/// with Liu's verdict, the eigenvalues and l1.
struct HopfPoint {
  std::size_t param = 0;      ///< index of the parameter in the model's set
  std::string param_name;     ///< its name
  double value = 0;           ///< the parameter at the Hopf point
  double omega = 0;           ///< frequency of the critical pair [rad/s]
  double transversality = 0;  ///< dDelta_(n-1)/dmu [units of Delta_(n-1) per unit of mu]
  /// d Re(lambda)/dmu of the critical pair [1/s per unit of mu], from the left and right
  /// eigenvectors and the AD derivative of the Jacobian (well-conditioned for any n). NaN if
  /// there is no crossing.
  double eigen_transversality = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::complex<double>> eigenvalues;  ///< of the Jacobian at the point
  LiuResult liu;              ///< Liu's conditions at the point (liu.hpp)
  bool crossing = false;      ///< a complex pair is on the imaginary axis here
  bool simple = false;        ///< crossing, and every other eigenvalue has Re < 0
  int unstable_others = 0;    ///< eigenvalues besides the pair with Re > 0
  bool liu_trusted = true;    ///< the polynomial's roots agree with the eigenvalues here
  bool liu_agrees = true;     ///< Liu's verdict == simple
  std::string detected_by;    ///< "liu", "eigenvalues" or "both"
  /// First Lyapunov coefficient at the point (lyapunov.hpp: Kuznetsov's formula, <q,q> = 1, raw
  /// state units), NaN when it could not be computed (lyapunov_status says why).
  double first_lyapunov = std::numeric_limits<double>::quiet_NaN();
  double lyapunov_scale = 0;  ///< size of the terms of the formula (degeneracy is judged against it)
  Criticality criticality = Criticality::degenerate;  ///< the sign of l1: sub- or supercritical
  LyapunovStatus lyapunov_status = LyapunovStatus::not_finite;  ///< whether l1 was computed, or why not
};

/// The outcome of a Hopf scan on an interval of one parameter (hopf.hpp).
struct HopfScan {
  std::vector<HopfPoint> points;    ///< crossings of a complex pair, increasing in value
  std::vector<HopfPoint> rejected;  ///< zeros of Delta_(n-1) that are no crossing (liu.reason)
  std::vector<NeutralInterval> neutral;  ///< stretches with pairs on the axis (hopf.hpp)
  std::size_t evaluations = 0;      ///< evaluations of Delta_(n-1)
  std::size_t eigen_evaluations = 0;  ///< eigenvalue decompositions of the scan and refinement
  bool eigen_scan = false;          ///< the eigenvalues were scanned too (n > 3)
  std::size_t failed_samples = 0;   ///< samples without an equilibrium or with non-finite values
  /// Liu's scan of Delta_(n-1) ran: always for n <= 3; for n > 3 only where the polynomial's
  /// roots match the eigenvalues at the ends and the middle of the range (else its zeros would
  /// be rounding noise, and the eigenvalue scan alone is used).
  bool liu_scan = true;
};

}  // namespace stickslip
