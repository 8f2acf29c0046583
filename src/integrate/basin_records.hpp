// The records of basin and map chunks (11 doubles per sample, then for basin the equilibrium
// reached), the classification of a simulation into a sample, and the keys of a run (options,
// parameters, model): shared by basin stability (basin.cpp) and attractor maps
// (attractor_map.cpp). Internal to the library.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "stickslip/integrate/basin.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/model/parameters.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace stickslip::basin_detail {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();
/// The doubles and bytes of one sample's record (basin_records.cpp has the layout).
constexpr std::size_t kFields = 11;
constexpr std::size_t kSampleBytes = kFields * sizeof(double);

/// Version of basin's records (11 doubles, then the equilibrium reached): part of its run key.
constexpr int kRecordVersion = 2;

/// A number in a key: hexadecimal floating point, every bit.
std::string key_number(double v);
/// A uniform draw in [0, 1) for (seed, sample, state): counter-based (basin_records.cpp).
double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t state);
/// Append the sample's 11 doubles to s.
void put_sample(std::string& s, const BasinSample& r);
/// Append the n components of w to s.
void put_state(std::string& s, const Eigen::VectorXd& w, int n);
// The `expected` samples of a chunk, the first of them `first` of the run; `noun` names them in
// messages ("sample", "cell"). Each record is the sample's 11 doubles, then (state_dim > 0: basin's
// records) the equilibrium it reached. @throws InputError naming the sample and what is wrong.
std::vector<BasinSample> decode_chunk(const std::string& s, std::size_t expected, std::size_t first,
                                      const char* noun, int state_dim = 0);
/// The sample a simulation's result gives (its attractor's kind and measures).
BasinSample classify(const SimulationResult& s);
/// The key text of the integration and attractor options and t_end.
std::string options_key(const IntegrateOptions& io, const AttractorOptions& a, double t_end);

// The model by its label, and by what it computes: two models of one name and one parameter set
// (two model files, say) whose fields differ get different keys. Their initial state, their
// scales, and the field and the switching functions at the initial state and at a point 0.37
// scales away from it in every state, each to the last bit.
std::string parameters_key(const Parameters& p);

/// Every chunk of a plan (basin's or map's), on its threads.
template <class Plan>
std::vector<std::string> all_chunks(const Plan& plan, const std::function<void(double)>& progress) {
  ChunkRunOptions co;
  co.threads = plan.options().threads;
  return run_chunks(plan.chunks(), [&plan](std::size_t c) { return plan.compute_chunk(c); }, co, progress);
}

}  // namespace stickslip::basin_detail
