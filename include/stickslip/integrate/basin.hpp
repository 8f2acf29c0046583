// Basin stability and attractor maps: many independent simulations (integrate/attractor.hpp),
// each classified, split into chunks that any number of threads or processes compute in any order
// with the same result (docs/basin.md).
//
// Basin stability (Menck, Heitzig, Marwan, Kurths, Nature Physics 9 (2013) 89-92): sample N
// initial states w_i, integrate each to its attractor, and report each attractor's fraction
// f = n_a / N with its binomial standard error sqrt(f (1 - f) / N). Sample i is uniform in the
// box given per state (other states at the model's initial state), its coordinates drawn from a
// counter-based generator of (seed, i, state) alone (SplitMix64), so a sample is the same on any
// process, thread or chunk, and the same at every value of a parameter study (common random
// numbers: the fractions along the study vary by the dynamics, not by the draw).
//
// Classification: simulate()'s, with the linear rule on (AttractorOptions::linear_rate_decides): a
// trajectory in the linear regime of a stable equilibrium whose section returns decay at the rate
// the leading eigenvalue predicts is decided without integrating to the tolerance. Distinct cycles
// are told apart by period and amplitude: two cycles are the same attractor when both differ by
// less than match_tol relatively (default 1e-3: a thousand times simulate's agreement of returns,
// 1e-6, and far below the differences of coexisting cycles, O(1) for the stick-slip cycle and a
// Hopf cycle). Distinct equilibria (simulate finds the others than the model's by Newton from
// where trajectories settle) are told apart by their states: the same attractor when
// max_i |w_i - w'_i| / s_i < match_tol (the physical scales). Labels follow the attractors along a
// parameter study: a cycle at value k gets the label of the nearest cycle at value k - 1 within
// 10 % in period and amplitude (the cycles of one branch move continuously), else a new one; the
// model's equilibrium is label 0, another equilibrium gets the label of the nearest one at value
// k - 1 within 0.1 in the scaled distance, else a new one (the same counter as the cycles').
//
// Attractor map: the attractor at each cell of a grid of two parameters, from a fixed initial
// state or (continue_from_neighbour) from the attractor of the previous cell of its row, so that
// hysteresis shows; a row is one chunk (its cells depend on each other).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/integrate/attractor.hpp"

namespace stickslip {

/// The most samples of a basin run, samples times values of the study (the master keeps 88 bytes
/// of each: 8.8 GB), the bound of --samples.
inline constexpr std::size_t max_basin_samples = 100'000'000;
/// Grid points per axis of a map: 2 .. this, and nx * ny <= max_plane_cells (the chart's rule,
/// bifurcation/hopf_curve.hpp: the map's region map is the chart's).
inline constexpr std::size_t max_map_axis = 100'000;

/// A state's sampling interval: uniform on [lo, hi].
struct BasinBox {
  std::string state;  ///< the state's name
  /// @var BasinBox::lo
  /// The lower end, in the state's unit.
  /// @var BasinBox::hi
  /// The upper end, in the state's unit.
  double lo = 0, hi = 0;
};

/// A basin stability run: the samples, the parameter study, the simulations and the chunks (see
/// the file comment).
struct BasinOptions {
  std::size_t samples = 1000;      ///< N per parameter value (ignored with initial_states)
  std::uint64_t seed = 1;          ///< the generator's seed: sample i's draw depends on it and i alone
  std::vector<BasinBox> boxes;     ///< unboxed states start at the model's initial state
  std::vector<Eigen::VectorXd> initial_states;  ///< given: these instead of random samples
  std::string param;               ///< parameter study: empty for none
  /// @var BasinOptions::from
  /// The study's first value, in the parameter's unit.
  /// @var BasinOptions::to
  /// The study's last value, in the parameter's unit.
  double from = 0, to = 0;
  std::size_t n = 1;               ///< values of the study (linear from..to)
  double t_end = 500;              ///< [s] simulated time allowed per sample
  IntegrateOptions integrate;      ///< the integration of every sample
  AttractorOptions attractor;      ///< linear_rate_decides is set by basin_stability
  double match_tol = 1e-3;         ///< relative tolerance telling cycles apart (file comment)
  std::size_t chunk = 32;          ///< samples per chunk (a unit of work and of a checkpoint)
  int threads = 2;                 ///< threads of run() (sweep/chunks.hpp)
};

/// How a sample ended (stored per sample; AttractorKind plus the integrator's status).
struct BasinSample {
  AttractorKind kind = AttractorKind::undecided;  ///< equilibrium, cycle or undecided
  int label = -1;                  ///< the attractor's label (-1: undecided)
  double period = std::numeric_limits<double>::quiet_NaN();      ///< [s]
  double amplitude = std::numeric_limits<double>::quiet_NaN();   ///< of the first state
  /// A cycle's share of the period with some |v_r| below the stick threshold.
  double stick_fraction = std::numeric_limits<double>::quiet_NaN();
  double min_vr = std::numeric_limits<double>::quiet_NaN();  ///< a cycle's min v_r [m/s]
  double decided_at = 0;           ///< [s]; 0 when undecided
  double t_used = 0;               ///< [s] simulated
  double steps = 0;                ///< accepted integration steps (a count)
  IntegrationStatus status = IntegrationStatus::success;  ///< how the integration ended
  bool linear = false;             ///< decided by the linear rule
  Eigen::VectorXd equilibrium;     ///< the equilibrium reached (kind == equilibrium), else empty
};

/// One attractor at one value of a basin run: its samples' share (file comment).
struct BasinAttractor {
  int label = 0;  ///< the label, followed along the study (0: the model's equilibrium)
  AttractorKind kind = AttractorKind::equilibrium;  ///< an equilibrium or a cycle
  std::size_t count = 0;  ///< n_a, the samples that reached it
  /// @var BasinAttractor::fraction
  /// f = n_a / N.
  /// @var BasinAttractor::standard_error
  /// The binomial standard error sqrt(f (1 - f) / N).
  double fraction = 0, standard_error = 0;
  double period = std::numeric_limits<double>::quiet_NaN();     ///< mean over its samples
  double amplitude = std::numeric_limits<double>::quiet_NaN();  ///< a cycle's, mean over its samples
  /// A cycle's stick fraction, mean over its samples.
  double stick_fraction = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd state;           ///< an equilibrium's state (its first sample's), else empty
};

/// The outcome of a basin run at one value of its study.
struct BasinPoint {
  double param_value = std::numeric_limits<double>::quiet_NaN();  ///< the study's value (NaN: none)
  std::size_t samples = 0;         ///< N
  double undecided = 0;            ///< fraction undecided
  std::size_t undecided_count = 0;  ///< samples undecided
  std::vector<BasinAttractor> attractors;  ///< the attractors reached
  std::vector<BasinSample> results;  ///< per sample, in sample order
};

/// The outcome of a basin run: one point per value of the study.
struct BasinResult {
  std::vector<BasinPoint> points;  ///< in the study's order
  std::vector<Eigen::VectorXd> initial_states;  ///< per sample (the same at every point)
  std::size_t chunks = 0;  ///< the chunks assembled
};

/// A checked plan: the options, the base parameters with the study's values, the samples.
class BasinPlan {
 public:
  /// @throws InputError for bad options (counts, boxes naming no state or with lo > hi, a study
  /// parameter unknown or out of range at any of its values, more than max_basin_samples in all,
  /// bad integration or attractor options): everything a chunk could fail on.
  BasinPlan(const Parameters& base, const BasinOptions& options);
  const BasinOptions& options() const { return o_; }  ///< the options, as checked
  std::size_t points() const { return values_.size(); }  ///< values of the study (1 without one)
  std::size_t samples() const { return n_samples_; }  ///< samples per value
  std::size_t chunks() const { return chunks_per_point_ * values_.size(); }  ///< chunks in all
  double value(std::size_t point) const { return values_[point]; }  ///< the study's value (NaN: none)
  Parameters parameters(std::size_t point) const;  ///< the base parameters at that point's value
  Eigen::VectorXd initial_state(std::size_t sample) const;  ///< the initial state of that sample
  /// Compute one chunk: its samples' results in order, serialized (bytes identical on every
  /// machine of the same build).
  std::string compute_chunk(std::size_t chunk) const;
  /// Check a chunk's bytes as they are decoded: its size (the chunk's number of samples) and every
  /// enum and count of each sample (kind, status, flags, steps). @throws InputError naming the
  /// sample and what is wrong (a checkpoint's ChunkCheck, sweep/chunks.hpp).
  void check_chunk(std::size_t chunk, const std::string& bytes) const;
  /// All chunks' bytes (in chunk order) into the result, with attractors and labels.
  /// @throws InputError if a chunk fails check_chunk (naming the chunk).
  BasinResult assemble(const std::vector<std::string>& chunks) const;
  /// A key of everything the results depend on (checkpoints refuse another run's chunks): the
  /// version, the model (its label and its field at two states, so that two model files of one
  /// name differ), the parameters, the options, the samples and the study's values.
  std::string key() const;

 private:
  /// The samples of one chunk, checked; `where` prefixes messages with the chunk (empty: none).
  std::vector<BasinSample> decode(std::size_t chunk, const std::string& bytes, const char* where) const;

  Parameters base_;
  BasinOptions o_;
  std::vector<double> values_;
  std::size_t n_samples_ = 0, chunks_per_point_ = 0;
  std::vector<int> box_state_;
};

/// Run every chunk of the plan on its options' threads (sweep/chunks.hpp), no checkpoint.
BasinResult run(const BasinPlan& plan, const std::function<void(double)>& progress = {});
/// run(BasinPlan(base, options)).
BasinResult basin_stability(const Parameters& base, const BasinOptions& options,
                            const std::function<void(double)>& progress = {});

/// {"points": [{"param_value", "samples", "undecided", "attractors": [{"label", "kind",
/// "fraction", "standard_error", "count", "period", "amplitude", "stick_fraction", and for an
/// equilibrium "state": {state name: value}}]}]}.
nlohmann::json basin_json(const BasinResult& r, const BasinPlan& plan);

// ---- attractor maps ------------------------------------------------------------------------

/// An attractor map: the grid of two parameters, the initial states and the simulations.
struct MapOptions {
  /// @var MapOptions::x
  /// The grid's x axis (linear or logarithmic).
  /// @var MapOptions::y
  /// The grid's y axis (linear or logarithmic).
  ParamRange x, y;
  bool continue_from_neighbour = false;  ///< each cell from the previous cell's attractor
  std::optional<Eigen::VectorXd> w0;     ///< the fixed initial state (default the model's)
  double t_end = 500;                    ///< [s] simulated time allowed per cell
  IntegrateOptions integrate;            ///< the integration of every cell
  /// How every cell's attractor is decided (MapPlan turns on linear_rate_decides and
  /// stop_when_converged).
  AttractorOptions attractor;
  int threads = 2;                       ///< threads of run() (sweep/chunks.hpp)
};

/// One cell of an attractor map: the simulation's outcome and the linear analysis' label.
struct MapCell {
  BasinSample result;               ///< kind, period, amplitude, min v_r, stick fraction, ...
  std::int8_t linear_label = -1;    ///< the chart's Routh-Hurwitz label (0: stable)
};

/// An attractor map: every cell of the grid.
struct MapResult {
  std::vector<MapCell> cells;       ///< y-major: cells[j * nx + i] at (x.at(i), y.at(j))
  /// @var MapResult::nx
  /// Grid points on the x axis.
  /// @var MapResult::ny
  /// Grid points on the y axis.
  std::size_t nx = 0, ny = 0;
};

/// A checked attractor map: the options and the base parameters; one chunk per row of the grid.
class MapPlan {
 public:
  /// @throws InputError for a grid the chart refuses (nx, ny from 2 to max_map_axis, nx * ny <=
  /// max_plane_cells, ranges A < B with valid parameters and an equilibrium at their ends, valid
  /// parameters at the corners), equal axes, or bad integration or attractor options: everything
  /// a row or the region map of assemble() could fail on.
  MapPlan(const Parameters& base, const MapOptions& options);
  const MapOptions& options() const { return o_; }  ///< the options, as checked
  std::size_t chunks() const { return o_.y.n; }  ///< one row each
  /// Compute one row: its cells' results in order, serialized (as BasinPlan::compute_chunk).
  std::string compute_chunk(std::size_t row) const;
  /// Check a row's bytes (nx cells; BasinPlan::check_chunk). @throws InputError.
  void check_chunk(std::size_t row, const std::string& bytes) const;
  /// @throws InputError if a row fails check_chunk (naming the row).
  MapResult assemble(const std::vector<std::string>& chunks) const;
  /// A key of everything the results depend on (as BasinPlan::key): the version, the model, the
  /// parameters, the options, the grid and the initial state.
  std::string key() const;

 private:
  Parameters base_;
  MapOptions o_;
  std::size_t ix_ = 0, iy_ = 0;
};

/// Run every row of the plan on its options' threads, no checkpoint.
MapResult run(const MapPlan& plan, const std::function<void(double)>& progress = {});
/// run(MapPlan(base, options)).
MapResult attractor_map(const Parameters& base, const MapOptions& options,
                        const std::function<void(double)>& progress = {});

}  // namespace stickslip
