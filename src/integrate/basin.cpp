#include "stickslip/integrate/basin.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <map>
#include <string_view>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"  // max_plane_cells
#include "stickslip/core/error.hpp"
#include "stickslip/integrate/integrate_impl.hpp"  // validate_options
#include "stickslip/model/model_concept.hpp"
#include "stickslip/sweep/chunks.hpp"
#include "stickslip/version.hpp"

namespace stickslip {

namespace {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

// SplitMix64 (Steele, Lea, Flood, OOPSLA 2014; the seeding generator of xoshiro): a bijective
// mixer, so hash(seed, sample, state) is a counter-based generator: the draw of sample i does not
// depend on how many were drawn before, on which thread or process.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t state) {
  const std::uint64_t u = splitmix64(splitmix64(splitmix64(seed) ^ sample) ^ (state + 1));
  return double(u >> 11) * 0x1.0p-53;  // 53 random bits: [0, 1)
}

// ---- the bytes of a chunk: 11 doubles per sample, in sample order -------------------------
// kind, period, amplitude, stick fraction, min v_r, decided_at, t_used, steps, status, linear,
// 0 (reserved). The layout is here alone: put_sample writes it, get_sample reads and checks it.
constexpr std::size_t kFields = 11;
constexpr std::size_t kSampleBytes = kFields * sizeof(double);
// The last value of AttractorKind and of IntegrationStatus (attractor.hpp, integrator.hpp; a
// status added there is added here too).
constexpr int kLastKind = static_cast<int>(AttractorKind::undecided);
constexpr int kLastStatus = static_cast<int>(IntegrationStatus::non_finite);
constexpr std::string_view kStatusRange = "0 .. 4, an integration status";

void put(std::string& s, double v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}
double get(const std::string& s, std::size_t& at) {
  if (at + sizeof(double) > s.size()) throw InputError("the bytes are truncated");
  double v;
  std::memcpy(&v, s.data() + at, sizeof v);
  at += sizeof v;
  return v;
}
// A field that holds an integer from 0 to `last` (an enum, a flag): anything else is damage.
int get_integer(const std::string& s, std::size_t& at, const char* what, int last, std::string_view allowed) {
  const double v = get(s, at);
  if (!(v >= 0 && v <= last && v == std::floor(v)))
    throw InputError(fmt::format("{} {} (allowed: {})", what, v, allowed));
  return static_cast<int>(v);
}
void put_sample(std::string& s, const BasinSample& r) {
  for (double v : {double(static_cast<int>(r.kind)), r.period, r.amplitude, r.stick_fraction, r.min_vr,
                   r.decided_at, r.t_used, r.steps, double(static_cast<int>(r.status)),
                   r.linear ? 1.0 : 0.0, 0.0})
    put(s, v);
}
// One sample, every enum and count checked. @throws InputError saying what is wrong.
BasinSample get_sample(const std::string& s, std::size_t& at) {
  BasinSample r;
  r.kind = static_cast<AttractorKind>(
      get_integer(s, at, "kind", kLastKind, "0 equilibrium, 1 cycle, 2 undecided"));
  r.period = get(s, at);
  r.amplitude = get(s, at);
  r.stick_fraction = get(s, at);
  r.min_vr = get(s, at);
  r.decided_at = get(s, at);
  r.t_used = get(s, at);
  r.steps = get(s, at);
  r.status = static_cast<IntegrationStatus>(
      get_integer(s, at, "status", kLastStatus, kStatusRange));
  r.linear = get_integer(s, at, "linear-rule flag", 1, "0 or 1") == 1;
  get_integer(s, at, "reserved field", 0, "0");
  // A cycle's period divides in the grouping of cycles (assemble), and the step count is a count.
  if (r.kind == AttractorKind::cycle && !(std::isfinite(r.period) && r.period > 0 && std::isfinite(r.amplitude)))
    throw InputError(fmt::format("a cycle of period {} and amplitude {} (allowed: a finite period > 0 and a "
                                 "finite amplitude)", r.period, r.amplitude));
  if (!(r.steps >= 0 && r.steps == std::floor(r.steps) && std::isfinite(r.steps)))
    throw InputError(fmt::format("steps {} (allowed: a count, 0 or more)", r.steps));
  if (!(std::isfinite(r.t_used) && r.t_used >= 0 && std::isfinite(r.decided_at) && r.decided_at >= 0))
    throw InputError(fmt::format("t_used {} and decided_at {} (allowed: finite times >= 0)", r.t_used,
                                 r.decided_at));
  return r;
}
// A basin sample's record is its 11 doubles and then the equilibrium it reached, one double per
// state (NaN unless it reached one): the states tell equilibria apart in assemble().
constexpr int kRecordVersion = 2;
void put_state(std::string& s, const Eigen::VectorXd& w, int n) {
  for (int i = 0; i < n; ++i) put(s, w.size() == n ? w[i] : nan_v);
}
Eigen::VectorXd get_state(const std::string& s, std::size_t& at, int n) {
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w[i] = get(s, at);
  return w.allFinite() ? w : Eigen::VectorXd();
}

// The `expected` samples of a chunk, the first of them `first` of the run; `noun` names them in
// messages ("sample", "cell"). Each record is the sample's 11 doubles, then (state_dim > 0: basin's
// records) the equilibrium it reached. @throws InputError naming the sample and what is wrong.
std::vector<BasinSample> decode_chunk(const std::string& s, std::size_t expected, std::size_t first,
                                      const char* noun, int state_dim = 0) {
  const std::size_t record = kSampleBytes + std::size_t(state_dim) * sizeof(double);
  if (s.size() != expected * record)
    throw InputError(fmt::format("{} bytes (allowed: {}, {} {}s of {} bytes)", s.size(), expected * record,
                                 expected, noun, record));
  std::vector<BasinSample> out;
  out.reserve(expected);
  std::size_t at = 0;
  for (std::size_t i = 0; i < expected; ++i) {
    try {
      out.push_back(get_sample(s, at));
      if (state_dim > 0) out.back().equilibrium = get_state(s, at, state_dim);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} {}: {}", noun, first + i, e.what()));
    }
  }
  return out;
}

BasinSample classify(const SimulationResult& s) {
  BasinSample r;
  r.kind = s.attractor;
  r.status = s.integration.status;
  r.t_used = s.integration.t;
  r.steps = double(s.integration.stats.steps);
  r.decided_at = s.attractor == AttractorKind::undecided ? 0.0 : s.decided_at;
  r.linear = s.decided_by_linear_rate;
  if (s.attractor == AttractorKind::equilibrium) r.equilibrium = s.equilibrium_reached;
  if (s.attractor == AttractorKind::cycle) {
    r.period = s.cycle.period;
    r.amplitude = s.cycle.amplitude;
    r.stick_fraction = s.cycle.stick_fraction;
    r.min_vr = s.cycle.min_vr;
  }
  return r;
}

std::string key_number(double v) { return fmt::format("{:a}", v); }

std::string options_key(const IntegrateOptions& io, const AttractorOptions& a, double t_end) {
  std::string k = fmt::format("rtol={} method={} max_steps={} t_end={}", key_number(io.rtol),
                              static_cast<int>(io.method), io.max_steps, key_number(t_end));
  for (double v : io.atol) k += fmt::format(" atol={}", key_number(v));
  k += fmt::format(" h0={} hmax={} fixed={} locate={} fused={}", key_number(io.h_initial), key_number(io.h_max),
                   io.fixed_step, io.locate_switching, io.fused_stages);
  for (const Section& s : io.sections)
    k += fmt::format(" section={}:{}:{}", s.component, key_number(s.value), s.direction);
  k += fmt::format(" cycle_tol={} eq_tol={} mult={} transient={} thr={} linear={}", key_number(a.cycle_tol),
                   key_number(a.equilibrium_tol), a.max_multiplicity, key_number(a.transient),
                   key_number(a.stick_threshold), a.linear_rate_decides);
  return k;
}

// The model by its label, and by what it computes: two models of one name and one parameter set
// (two model files, say) whose fields differ get different keys. Their initial state, their
// scales, and the field and the switching functions at the initial state and at a point 0.37
// scales away from it in every state, each to the last bit.
std::string parameters_key(const Parameters& p) {
  std::string k = p.model().label();
  for (std::size_t i = 0; i < p.size(); ++i) k += fmt::format(" {}={}", p.name(i), key_number(p[i]));
  const ModelConcept& m = p.model().impl();
  const Eigen::VectorXd w0 = m.initial_state(p), s = m.scales(p);
  const Eigen::VectorXd w1 = w0 + 0.37 * s;
  k += "\nfield";
  for (const Eigen::VectorXd& v : {w0, s, m.rhs(p, w0), m.switching(p, w0), m.rhs(p, w1), m.switching(p, w1)}) {
    k += " |";
    for (double x : v) k += " " + key_number(x);
  }
  return k;
}

}  // namespace

// ---- basin stability ---------------------------------------------------------------------

BasinPlan::BasinPlan(const Parameters& base, const BasinOptions& options) : base_(base), o_(options) {
  o_.attractor.linear_rate_decides = true;
  o_.attractor.stop_when_converged = true;
  validate(o_.attractor);
  const ModelInfo& info = base.model().info();
  const int n = info.dim();
  if (!(std::isfinite(o_.t_end) && o_.t_end > 0))
    throw InputError(fmt::format("--t-end {} is out of range (allowed: finite, > 0)", o_.t_end));
  if (!(o_.match_tol > 0 && o_.match_tol < 0.1))
    throw InputError(fmt::format("match tolerance {} is out of range (allowed: 0 < tol < 0.1)", o_.match_tol));
  if (o_.chunk < 1 || o_.chunk > 1'000'000)
    throw InputError(fmt::format("--chunk {} is out of range (allowed: an integer from 1 to 1000000)", o_.chunk));
  if (o_.threads < 1 || o_.threads > 1024)
    throw InputError(fmt::format("--threads {} is out of range (allowed: an integer from 1 to 1024)", o_.threads));
  if (!o_.initial_states.empty()) {
    for (std::size_t i = 0; i < o_.initial_states.size(); ++i) {
      if (o_.initial_states[i].size() != n)
        throw InputError(fmt::format("initial state {} has {} components (allowed: {}, the states of {})", i + 1,
                                     o_.initial_states[i].size(), n, info.name));
      if (!o_.initial_states[i].allFinite())
        throw InputError(fmt::format("initial state {} is not finite", i + 1));
    }
    n_samples_ = o_.initial_states.size();
    if (!o_.boxes.empty()) throw InputError("--box and --initial-states exclude each other (give one)");
  } else {
    if (o_.samples < 1 || o_.samples > 100'000'000)
      throw InputError(fmt::format("--samples {} is out of range (allowed: an integer from 1 to 100000000)", o_.samples));
    n_samples_ = o_.samples;
    if (o_.boxes.empty())
      throw InputError(fmt::format("basin stability needs a box for at least one state (--box NAME:LO:HI; "
                                   "states: {})", [&] {
                                     std::string s;
                                     for (const auto& st : info.states) s += (s.empty() ? "" : ", ") + st.name;
                                     return s;
                                   }()));
  }
  for (const BasinBox& b : o_.boxes) {
    int i = -1;
    try {
      i = info.state_index(b.state);
    } catch (const InputError& e) {
      throw InputError(fmt::format("--box {}: {}", b.state, e.what()));
    }
    if (!(std::isfinite(b.lo) && std::isfinite(b.hi) && b.lo <= b.hi))
      throw InputError(fmt::format("--box {}:{}:{}: the interval is empty or not finite (allowed: finite LO <= HI)",
                                   b.state, b.lo, b.hi));
    for (int j : box_state_)
      if (j == i) throw InputError(fmt::format("--box {} is given twice", b.state));
    box_state_.push_back(i);
  }
  if (o_.param.empty()) {
    values_ = {nan_v};
  } else {
    if (o_.n < 1 || o_.n > 100'000)
      throw InputError(fmt::format("--n {} is out of range (allowed: an integer from 1 to 100000)", o_.n));
    const std::size_t ip = base.index(o_.param);  // throws for an unknown name
    // Every value with the other parameters (a constraint such as Fs >= Fc involves both): a
    // chunk would fail on the first bad one, after the others were computed.
    std::vector<double> v = base.values();
    for (std::size_t k = 0; k < o_.n; ++k) {
      v[ip] = o_.n == 1 ? o_.from : o_.from + (o_.to - o_.from) * double(k) / double(o_.n - 1);
      base.set().validate(v, fmt::format("--param {} = {}", base.name(ip), format_double(v[ip])));
      values_.push_back(v[ip]);
    }
    o_.param = base.name(ip);
  }
  if (n_samples_ > max_basin_samples / values_.size())
    throw InputError(fmt::format("{} samples at each of {} values are {} in all (allowed: samples * n <= {})",
                                 n_samples_, values_.size(), n_samples_ * values_.size(),
                                 max_basin_samples));
  chunks_per_point_ = (n_samples_ + o_.chunk - 1) / o_.chunk;
  // The integration options once, here (a bad --rtol is bad input before any chunk runs, on
  // every process, rather than an error inside a chunk that aborts an MPI job).
  integration::validate_options(initial_state(0), n, 0.0, o_.t_end, o_.integrate);
}

Parameters BasinPlan::parameters(std::size_t point) const {
  return o_.param.empty() ? base_ : base_.with(o_.param, values_[point]);
}

Eigen::VectorXd BasinPlan::initial_state(std::size_t sample) const {
  if (!o_.initial_states.empty()) return o_.initial_states[sample];
  Eigen::VectorXd w = paper_initial_state(base_);
  for (std::size_t b = 0; b < o_.boxes.size(); ++b) {
    const double u = uniform01(o_.seed, sample, static_cast<std::uint64_t>(box_state_[b]));
    w[box_state_[b]] = o_.boxes[b].lo + (o_.boxes[b].hi - o_.boxes[b].lo) * u;
  }
  return w;
}

std::string BasinPlan::compute_chunk(std::size_t chunk) const {
  const std::size_t point = chunk / chunks_per_point_, part = chunk % chunks_per_point_;
  const std::size_t i0 = part * o_.chunk, i1 = std::min(n_samples_, i0 + o_.chunk);
  const Parameters p = parameters(point);
  const int n = base_.model().dim();
  std::string bytes;
  bytes.reserve((i1 - i0) * (kSampleBytes + std::size_t(n) * sizeof(double)));
  for (std::size_t i = i0; i < i1; ++i) {
    const SimulationResult s = simulate(p, initial_state(i), 0.0, o_.t_end, o_.integrate, o_.attractor);
    const BasinSample b = classify(s);
    put_sample(bytes, b);
    put_state(bytes, b.equilibrium, n);
  }
  return bytes;
}

std::string BasinPlan::key() const {
  std::string k = fmt::format("basin stickslip {} record {}\n{}\n{}\nseed={} samples={} chunk={} match={}\n", version,
                              kRecordVersion,
                              parameters_key(base_), options_key(o_.integrate, o_.attractor, o_.t_end), o_.seed,
                              n_samples_, o_.chunk, key_number(o_.match_tol));
  for (const auto& b : o_.boxes) k += fmt::format("box {} {} {}\n", b.state, key_number(b.lo), key_number(b.hi));
  for (const auto& w : o_.initial_states) {
    for (double v : w) k += fmt::format("{} ", key_number(v));
    k += '\n';
  }
  k += fmt::format("param {}", o_.param);
  for (double v : values_) k += fmt::format(" {}", key_number(v));
  return k;
}

std::vector<BasinSample> BasinPlan::decode(std::size_t chunk, const std::string& bytes, const char* where) const {
  const std::string prefix = *where ? fmt::format("{}: chunk {}: ", where, chunk) : std::string();
  if (chunk >= chunks())
    throw InputError(fmt::format("{}not one of the plan's chunks (allowed: 0 .. {})", prefix, chunks() - 1));
  const std::size_t i0 = (chunk % chunks_per_point_) * o_.chunk, i1 = std::min(n_samples_, i0 + o_.chunk);
  try {
    return decode_chunk(bytes, i1 - i0, i0, "sample", base_.model().dim());
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  }
}

void BasinPlan::check_chunk(std::size_t chunk, const std::string& bytes) const { (void)decode(chunk, bytes, ""); }

BasinResult BasinPlan::assemble(const std::vector<std::string>& chunks) const {
  if (chunks.size() != this->chunks()) throw InputError("basin: the chunks do not match the plan");
  BasinResult r;
  r.chunks = chunks.size();
  for (std::size_t i = 0; i < n_samples_; ++i) r.initial_states.push_back(initial_state(i));
  // The cycles seen so far, one representative (period, amplitude) per label.
  struct Known {
    int label;
    double period, amplitude;
  };
  std::vector<Known> known;
  // The equilibria other than the model's seen so far, one state per label.
  struct KnownEq {
    int label;
    Eigen::VectorXd state;
  };
  std::vector<KnownEq> known_eq;
  int next_label = 1;
  for (std::size_t pt = 0; pt < values_.size(); ++pt) {
    BasinPoint bp;
    bp.param_value = values_[pt];
    bp.samples = n_samples_;
    for (std::size_t c = pt * chunks_per_point_; c < (pt + 1) * chunks_per_point_; ++c) {
      const std::vector<BasinSample> d = decode(c, chunks[c], "basin");
      bp.results.insert(bp.results.end(), d.begin(), d.end());
    }
    // Clusters of cycles at this value (representative: the first member, in sample order).
    struct Cluster {
      double period, amplitude;
      std::vector<std::size_t> members;
    };
    std::vector<Cluster> cl;
    // Clusters of equilibria by state (representative: the first member, in sample order).
    struct EqCluster {
      Eigen::VectorXd state;
      std::vector<std::size_t> members;
    };
    std::vector<EqCluster> ecl;
    const Parameters pp = parameters(pt);
    const Eigen::VectorXd sc = physical_scales(pp);
    auto eq_distance = [&sc](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return a.size() == b.size() ? ((a - b).array() / sc.array()).abs().maxCoeff() : nan_v;
    };
    for (std::size_t i = 0; i < bp.results.size(); ++i) {
      const BasinSample& s = bp.results[i];
      if (s.kind == AttractorKind::equilibrium) {
        bool found = false;
        for (EqCluster& c : ecl)
          if (eq_distance(s.equilibrium, c.state) < o_.match_tol) {
            c.members.push_back(i);
            found = true;
            break;
          }
        if (!found) ecl.push_back({s.equilibrium, {i}});
      } else if (s.kind == AttractorKind::cycle) {
        bool found = false;
        for (Cluster& c : cl)
          if (std::abs(s.period - c.period) <= o_.match_tol * c.period &&
              std::abs(s.amplitude - c.amplitude) <= o_.match_tol * std::max(c.amplitude, 1e-300)) {
            c.members.push_back(i);
            found = true;
            break;
          }
        if (!found) cl.push_back({s.period, s.amplitude, {i}});
      } else {
        ++bp.undecided_count;
      }
    }
    std::sort(cl.begin(), cl.end(), [](const Cluster& a, const Cluster& b) { return a.amplitude < b.amplitude; });
    const double N = double(n_samples_);
    auto finish = [&](BasinAttractor& a, std::size_t count) {
      a.count = count;
      a.fraction = double(count) / N;
      a.standard_error = std::sqrt(a.fraction * (1 - a.fraction) / N);
    };
    // The model's equilibrium is label 0; the others in the order of their states, each with the
    // label of the nearest one at the previous values within 0.1 (scaled), else a new one.
    Eigen::VectorXd model_eq;
    std::string why;
    if (!pp.model().impl().equilibrium(pp, model_eq, why)) model_eq.resize(0);
    std::sort(ecl.begin(), ecl.end(), [](const EqCluster& a, const EqCluster& b) {
      return std::lexicographical_compare(a.state.begin(), a.state.end(), b.state.begin(), b.state.end());
    });
    std::stable_partition(ecl.begin(), ecl.end(),
                          [&](const EqCluster& c) { return eq_distance(c.state, model_eq) < o_.match_tol; });
    std::vector<bool> taken_eq(known_eq.size(), false);
    for (const EqCluster& c : ecl) {
      BasinAttractor a;
      a.kind = AttractorKind::equilibrium;
      a.state = c.state;
      finish(a, c.members.size());
      if (eq_distance(c.state, model_eq) < o_.match_tol) {
        a.label = 0;
      } else {
        int best = -1;
        double best_d = 0.1;
        for (std::size_t k = 0; k < known_eq.size(); ++k) {
          const double d = eq_distance(c.state, known_eq[k].state);
          if (!taken_eq[k] && d < best_d) {
            best_d = d;
            best = int(k);
          }
        }
        if (best >= 0) {
          taken_eq[std::size_t(best)] = true;
          a.label = known_eq[std::size_t(best)].label;
          known_eq[std::size_t(best)].state = c.state;
        } else {
          a.label = next_label++;
          known_eq.push_back({a.label, c.state});
          taken_eq.push_back(true);
        }
      }
      for (std::size_t i : c.members) bp.results[i].label = a.label;
      bp.attractors.push_back(a);
    }
    std::vector<bool> taken(known.size(), false);
    for (const Cluster& c : cl) {
      double sp = 0, sa = 0, ss = 0;
      for (std::size_t i : c.members) {
        sp += bp.results[i].period;
        sa += bp.results[i].amplitude;
        ss += bp.results[i].stick_fraction;
      }
      const double m = double(c.members.size());
      BasinAttractor a;
      a.kind = AttractorKind::cycle;
      a.period = sp / m;
      a.amplitude = sa / m;
      a.stick_fraction = ss / m;
      finish(a, c.members.size());
      // The label of the nearest known cycle within 10 % in period and amplitude.
      int best = -1;
      double best_d = 0.1;
      for (std::size_t k = 0; k < known.size(); ++k) {
        if (taken[k]) continue;
        const double d = std::max(std::abs(a.period - known[k].period) / known[k].period,
                                  std::abs(a.amplitude - known[k].amplitude) / std::max(known[k].amplitude, 1e-300));
        if (d < best_d) {
          best_d = d;
          best = int(k);
        }
      }
      if (best >= 0) {
        taken[std::size_t(best)] = true;
        a.label = known[std::size_t(best)].label;
        known[std::size_t(best)].period = a.period;
        known[std::size_t(best)].amplitude = a.amplitude;
      } else {
        a.label = next_label++;
        known.push_back({a.label, a.period, a.amplitude});
        taken.push_back(true);
      }
      for (std::size_t i : c.members) bp.results[i].label = a.label;
      bp.attractors.push_back(a);
    }
    bp.undecided = double(bp.undecided_count) / N;
    r.points.push_back(std::move(bp));
  }
  return r;
}

namespace {
template <class Plan>
std::vector<std::string> all_chunks(const Plan& plan, const std::function<void(double)>& progress) {
  ChunkRunOptions co;
  co.threads = plan.options().threads;
  return run_chunks(plan.chunks(), [&plan](std::size_t c) { return plan.compute_chunk(c); }, co, progress);
}
}  // namespace

BasinResult run(const BasinPlan& plan, const std::function<void(double)>& progress) {
  return plan.assemble(all_chunks(plan, progress));
}

BasinResult basin_stability(const Parameters& base, const BasinOptions& options,
                            const std::function<void(double)>& progress) {
  return run(BasinPlan(base, options), progress);
}

nlohmann::json basin_json(const BasinResult& r, const BasinPlan& plan) {
  nlohmann::json pts = nlohmann::json::array();
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const Parameters base = plan.parameters(0);
  const ModelInfo& info = base.model().info();
  for (const BasinPoint& p : r.points) {
    nlohmann::json as = nlohmann::json::array();
    for (const BasinAttractor& a : p.attractors) {
      nlohmann::json j = {{"label", a.label},
                          {"kind", std::string(attractor_name(a.kind))},
                          {"fraction", a.fraction},
                          {"standard_error", a.standard_error},
                          {"count", a.count},
                          {"period", num(a.period)},
                          {"amplitude", num(a.amplitude)},
                          {"stick_fraction", num(a.stick_fraction)}};
      if (a.kind == AttractorKind::equilibrium && a.state.size() == info.dim()) {
        nlohmann::json st = nlohmann::json::object();
        for (int i = 0; i < info.dim(); ++i) st[info.states[std::size_t(i)].name] = a.state[i];
        j["state"] = st;
      }
      as.push_back(std::move(j));
    }
    std::size_t linear = 0;
    for (const BasinSample& s : p.results) linear += s.linear ? 1 : 0;
    pts.push_back({{"param_value", num(p.param_value)},
                   {"samples", p.samples},
                   {"undecided", p.undecided},
                   {"undecided_count", p.undecided_count},
                   {"decided_by_linear_rate", linear},
                   {"attractors", as}});
  }
  const BasinOptions& o = plan.options();
  nlohmann::json boxes = nlohmann::json::array();
  for (const auto& b : o.boxes) boxes.push_back({{"state", b.state}, {"lo", b.lo}, {"hi", b.hi}});
  return {{"points", pts},
          {"param", o.param.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.param)},
          {"seed", o.seed},
          {"samples", plan.samples()},
          {"boxes", boxes},
          {"initial_states_given", !o.initial_states.empty()},
          {"t_end", o.t_end},
          {"rtol", o.integrate.rtol},
          {"match_tol", o.match_tol},
          {"chunk", o.chunk},
          {"chunks", r.chunks}};
}

// ---- attractor maps ----------------------------------------------------------------------

MapPlan::MapPlan(const Parameters& base, const MapOptions& options) : base_(base), o_(options) {
  o_.attractor.linear_rate_decides = true;
  o_.attractor.stop_when_converged = true;
  validate(o_.attractor);
  // The grid is the chart's (the region map of assemble() labels every cell): its rules, checked
  // here so that a bad grid is refused before any row is computed rather than after the last.
  for (const ParamRange* r : {&o_.x, &o_.y})
    if (r->n < 2 || r->n > max_map_axis)
      throw InputError(fmt::format("{} {} is out of range (allowed: an integer from 2 to {})",
                                   r == &o_.x ? "--nx" : "--ny", r->n, max_map_axis));
  if (o_.x.n > max_plane_cells / o_.y.n)
    throw InputError(fmt::format("--nx {} --ny {}: grid out of range (allowed: nx, ny >= 2 and nx * ny <= {})",
                                 o_.x.n, o_.y.n, max_plane_cells));
  // Each range (finite, A < B, positive ends when logarithmic, valid parameters and an
  // equilibrium at its ends: validate_range, as the region map checks it), then the corners.
  ix_ = validate_range(o_.x, base, "--x-range", true);
  iy_ = validate_range(o_.y, base, "--y-range", true);
  if (ix_ == iy_) throw InputError(fmt::format("--x and --y name the same parameter ({})", base.name(ix_)));
  o_.x.param = base.name(ix_);
  o_.y.param = base.name(iy_);
  // Every constraint on the parameters of the library's models is linear (e.g. Fs >= Fc), so the
  // corners decide for every cell (validate_plane's rule).
  for (double xv : {o_.x.from, o_.x.to})
    for (double yv : {o_.y.from, o_.y.to}) {
      std::vector<double> v = base.values();
      v[ix_] = xv;
      v[iy_] = yv;
      base.set().validate(v, fmt::format("map corner ({}={}, {}={})", o_.x.param, format_double(xv), o_.y.param,
                                         format_double(yv)));
    }
  if (!(std::isfinite(o_.t_end) && o_.t_end > 0))
    throw InputError(fmt::format("--t-end {} is out of range (allowed: finite, > 0)", o_.t_end));
  if (o_.threads < 1 || o_.threads > 1024)
    throw InputError(fmt::format("--threads {} is out of range (allowed: an integer from 1 to 1024)", o_.threads));
  if (o_.w0 && (o_.w0->size() != base.model().dim() || !o_.w0->allFinite()))
    throw InputError(fmt::format("the initial state has {} components (allowed: {} finite values)", o_.w0->size(),
                                 base.model().dim()));
  integration::validate_options(o_.w0 ? *o_.w0 : paper_initial_state(base), base.model().dim(), 0.0, o_.t_end,
                                o_.integrate);
}

std::string MapPlan::compute_chunk(std::size_t row) const {
  std::string bytes;
  const double yv = o_.y.at(row);
  std::optional<Eigen::VectorXd> prev;
  for (std::size_t i = 0; i < o_.x.n; ++i) {
    std::vector<double> v = base_.values();
    v[ix_] = o_.x.at(i);
    v[iy_] = yv;
    const Parameters p = base_.model().parameters(v);
    Eigen::VectorXd w0 = o_.w0 ? *o_.w0 : paper_initial_state(p);
    if (o_.continue_from_neighbour && prev) w0 = *prev;
    const SimulationResult s = simulate(p, w0, 0.0, o_.t_end, o_.integrate, o_.attractor);
    put_sample(bytes, classify(s));
    if (s.attractor == AttractorKind::cycle && s.cycle.section_state.size() == w0.size())
      prev = s.cycle.section_state;
    else if (s.integration.w.allFinite())
      prev = s.integration.w;
  }
  return bytes;
}

std::string MapPlan::key() const {
  return fmt::format("map stickslip {}\n{}\n{}\nx={} {} {} {} {}\ny={} {} {} {} {}\ncontinue={}\nw0={}", version,
                     parameters_key(base_), options_key(o_.integrate, o_.attractor, o_.t_end), o_.x.param,
                     key_number(o_.x.from), key_number(o_.x.to), o_.x.n, static_cast<int>(o_.x.spacing), o_.y.param,
                     key_number(o_.y.from), key_number(o_.y.to), o_.y.n, static_cast<int>(o_.y.spacing),
                     o_.continue_from_neighbour, [&] {
                       std::string s;
                       if (o_.w0)
                         for (double v : *o_.w0) s += fmt::format("{} ", key_number(v));
                       return s;
                     }());
}

void MapPlan::check_chunk(std::size_t row, const std::string& bytes) const {
  if (row >= o_.y.n)
    throw InputError(fmt::format("row {} is not one of the plan's (allowed: 0 .. {})", row, o_.y.n - 1));
  (void)decode_chunk(bytes, o_.x.n, 0, "cell");
}

MapResult MapPlan::assemble(const std::vector<std::string>& chunks) const {
  if (chunks.size() != o_.y.n) throw InputError("map: the chunks do not match the plan");
  MapResult r;
  r.nx = o_.x.n;
  r.ny = o_.y.n;
  // The linear stability of each cell: the chart's region map on the same grid.
  const std::vector<std::int8_t> labels = region_map(base_, o_.x, o_.y, 1);
  for (std::size_t j = 0; j < r.ny; ++j) {
    std::vector<BasinSample> row;
    try {
      row = decode_chunk(chunks[j], r.nx, 0, "cell");
    } catch (const InputError& e) {
      throw InputError(fmt::format("map: row {}: {}", j, e.what()));
    }
    for (std::size_t i = 0; i < r.nx; ++i) {
      MapCell c;
      c.result = row[i];
      c.result.label = c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : -1;
      c.linear_label = labels[j * r.nx + i];
      r.cells.push_back(c);
    }
  }
  return r;
}

MapResult run(const MapPlan& plan, const std::function<void(double)>& progress) {
  return plan.assemble(all_chunks(plan, progress));
}

MapResult attractor_map(const Parameters& base, const MapOptions& options, const std::function<void(double)>& progress) {
  return run(MapPlan(base, options), progress);
}

}  // namespace stickslip
