// The records of basin and map chunks, the classification of a simulation and the run keys
// (basin_records.hpp).
#include "basin_records.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <string_view>

#include "stickslip/core/error.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip::basin_detail {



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
                                      const char* noun, int state_dim) {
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
    for (double x : v) {
      k += ' ';  // (appended apart: GCC 12 warns falsely, -Wrestrict, on " " + a temporary)
      k += key_number(x);
    }
  }
  return k;
}

}  // namespace stickslip::basin_detail
