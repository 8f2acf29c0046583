// The paper's study, recomputed (what `stickslip reproduce` writes): every figure's data and every
// check of a claim or number of the paper against ours, as data; the report's text is rendered
// from them (reproduce_report), and the figures are drawn from the CSV files by
// python/stickslip/plot.py, one function per figure.
//
// The study (the paper, Secs. 4.1, 4.2; docs/model.md, "What the paper reports"):
//   Figs. 2, 3  Delta_1 = l2 and Delta_2 = l1 l2 - l0 against sigma2 in [0, 200] (401 samples),
//               one curve per v_b = v_s .. 3 v_s in steps of v_s / 10;
//   Fig. 4      the stability chart in (sigma2, v_b), [0, 200] x [v_s, 3 v_s], 201 x 201;
//   Sec. 4.2    S1, S3 (sigma2 = 100, 50) analysed at v_b = 1.75e-3 m/s; the Hopf point near the
//               paper's S2 = 86.76 (Liu's criterion on [0, 200], 2001 samples), its omega and l1;
//   Figs. 8, 9  the tracked eigenvalues against sigma2 at v_b = 1.75e-3;
//   Figs. 5-7   phase portraits at S1, S2, S3 from x0 = 0.01, y0 = v_b, z0 = 1.1e-5 over 200 s;
//   and what the paper could not do: brute-force sweeps of sigma2 up and down (hysteresis), and the
//   branch of periodic orbits from the Hopf point to sigma2 = 50 (its stability and fold): two
//   independent tests of the paper's "supercritical".
// sigma2 and v_b are set by the study; every other parameter is the caller's (the report names
// those that differ from Table 1).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/cycle_curve.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/sweep.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"

namespace stickslip {

/// One claim or number of the paper against ours.
struct StudyCheck {
  std::string figure;    ///< where the paper says it ("Fig. 4", "Sec. 4.2", "(paper's claim)")
  std::string claim;     ///< what is checked
  std::string paper;     ///< the paper's value or verdict
  std::string computed;  ///< ours, with the numbers that decide it
  bool agrees = false;   ///< ours agrees with the paper
};

/// The points of the paper's Hopf study (Sec. 4.2).
struct PaperPoints {
  double vb = 1.75e-3;   ///< [m/s]
  /// @var PaperPoints::s1
  /// sigma2 of S1, stable [N s/m].
  /// @var PaperPoints::s2
  /// sigma2 of S2, on the boundary [N s/m].
  double s1 = 100, s2 = 86.76, s3 = 50;  ///< sigma2 of S1 (stable), S2 (boundary), S3 (unstable)
};

/// What the study takes from the caller's parameters.
struct StudyParameters {
  std::string line;  ///< "paper Table 1", or "paper Table 1 except k = 120 (Table 1: 100)"
  /// A parameter whose value differs from Table 1.
  struct Differ {
    std::string name;  ///< the parameter
    /// @var Differ::value
    /// The caller's value.
    /// @var Differ::table1
    /// Table 1's value.
    double value, table1;
  };
  std::vector<Differ> differ;  ///< parameters that differ from Table 1 (the model's defaults)
  /// A parameter of the caller's that the study sets itself.
  struct NotUsed {
    std::string name;  ///< the parameter (sigma2 or vb)
    double value;      ///< the caller's value
  };
  std::vector<NotUsed> not_used;  ///< the caller's sigma2 and v_b, which the study sets itself
};

/// A phase portrait of Figs. 5-7: one simulation at one of the paper's points.
struct PhasePortrait {
  std::string name;  ///< "S1", "S2", "S3"
  std::string file;  ///< its CSV file, "fig5_phase_S1.csv", ...
  double sigma2 = 0;  ///< the point's sigma2 [N s/m]
  SimulationResult result;  ///< uniform samples every 5 ms over 200 s
};

/// A brute-force sweep of sigma2 up and down at the paper's v_b.
struct BruteForceSweep {
  /// @var BruteForceSweep::from
  /// The grid's first sigma2 [N s/m].
  /// @var BruteForceSweep::to
  /// The grid's last sigma2 [N s/m].
  double from = 0, to = 0;
  std::size_t n = 0;  ///< grid points
  std::string file;  ///< its CSV file
  SweepResult result;  ///< the points up and down
};

/// The paper's study, recomputed (see the file comment): every figure's data and every check.
struct ReproduceStudy {
  Parameters params;  ///< the caller's
  PaperPoints paper;  ///< the points of the paper's Hopf study
  StudyParameters note;  ///< how the caller's parameters differ from Table 1
  // Figs. 2, 3
  std::vector<double> sigma2;       ///< the axis (401 samples on [0, 200])
  std::vector<double> belt_speeds;  ///< one curve each
  /// @var ReproduceStudy::delta1
  /// Delta_1 = l2 of Fig. 2, [speed][sample].
  /// @var ReproduceStudy::delta2
  /// Delta_2 = l1 l2 - l0 of Fig. 3, [speed][sample].
  std::vector<std::vector<double>> delta1, delta2;  ///< [speed][sample]
  StabilityChart chart;             ///< Fig. 4
  /// @var ReproduceStudy::s1
  /// The linear analysis at S1 (Sec. 4.2).
  /// @var ReproduceStudy::s3
  /// The linear analysis at S3 (Sec. 4.2).
  LinearAnalysis s1, s3;            ///< Sec. 4.2
  HopfScan hopf;                    ///< in sigma2 on [0, 200] at v_b
  /// @var ReproduceStudy::s2_hopf
  /// The Hopf point nearest the paper's S2 (sigma2 [N s/m]).
  /// @var ReproduceStudy::omega
  /// Its omega [rad/s].
  double s2_hopf = 0, omega = 0;    ///< the Hopf point nearest the paper's S2 and its omega
  EigenTrack track;                 ///< Figs. 8, 9
  std::vector<PhasePortrait> phase;  ///< Figs. 5-7
  std::vector<BruteForceSweep> sweeps;  ///< coarse [40, 120] and fine around the Hopf point
  bool hysteresis = false;          ///< equilibrium and cycle coexist on a sweep grid
  /// @var ReproduceStudy::coexist_from
  /// The smallest sigma2 of the sweeps' grids where they coexist [N s/m] (+inf: nowhere).
  /// @var ReproduceStudy::coexist_to
  /// The largest such sigma2 (-inf: nowhere).
  double coexist_from = 0, coexist_to = 0;  ///< where (grid points)
  CycleRun cycles;                  ///< the branch from the Hopf point to sigma2 = 50
  /// Where stick-slip can start in the stable region: the Hopf curve and the fold and grazing
  /// curves of cycles in sigma2 in [50, 150], v_b in [1.5e-3, 1.85e-3] (cycle_curve.hpp), with a
  /// point of each curve at the paper's v_b; a curve that could not be traced (a model without
  /// that special point on its branch) is empty, with the reason in curves_note.
  HopfCurve hopf_curve;
  /// @var ReproduceStudy::fold_curve
  /// The fold curve of cycles (see hopf_curve).
  /// @var ReproduceStudy::grazing_curve
  /// The grazing curve of cycles (see hopf_curve).
  CycleCurve fold_curve, grazing_curve;
  std::string curves_note;  ///< why a curve is empty (empty when every curve was traced)
  /// @var ReproduceStudy::window_from
  /// The bistable window at the paper's v_b, its lower end: the Hopf point s2_hopf.
  /// @var ReproduceStudy::window_to
  /// Its upper end: the fold curve's sigma2 at the paper's v_b (NaN: not traced).
  double window_from = NAN, window_to = NAN;  ///< the bistable window at the paper's v_b (curves)
  /// The window along the fold curve above its Bautin end: at each of its points' v_b the Hopf
  /// point in sigma2 (a Hopf scan there) and the fold's sigma2.
  struct WindowRow {
    /// @var WindowRow::vb
    /// The point's v_b [m/s].
    /// @var WindowRow::hopf
    /// The Hopf point's sigma2 there [N s/m].
    /// @var WindowRow::fold
    /// The fold's sigma2 there [N s/m].
    double vb, hopf, fold;
  };
  std::vector<WindowRow> window;  ///< the rows, in increasing v_b
  std::vector<StudyCheck> checks;   ///< in the report's order
};

/// @throws InputError unless p's model has the parameters sigma2, vb and vs (the study's axes).
void require_paper_parameters(const Parameters& p);

/// Compute the study for the caller's parameters p (a model with sigma2, v_b and v_s).
/// progress(f), f in [0, 1], after each part. @throws InputError if the model lacks them.
ReproduceStudy reproduce_study(const Parameters& p, const std::function<void(double)>& progress = {});

/// report.md: the parameters used, the table of checks and the figures, every number from the
/// study.
std::string reproduce_report(const ReproduceStudy& s);

/// The checks as the console lines of `stickslip reproduce` ("[ok] Fig. 2: ...").
std::string reproduce_text(const ReproduceStudy& s);

}  // namespace stickslip
