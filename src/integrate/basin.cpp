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

#include "basin_records.hpp"
#include "stickslip/version.hpp"

namespace stickslip {

using namespace basin_detail;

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

}  // namespace stickslip
