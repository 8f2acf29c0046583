// Chunks of independent work, computed by threads from a shared counter (dynamic load balance:
// costs per chunk vary by 100x), with an optional checkpoint folder: each finished chunk is a file
// (written to a temporary name, then renamed), so a run that is killed and started again with
// `resume` recomputes only the chunks that were not finished, and returns the same bytes.
//
// A chunk's result is an opaque byte string (a plan's compute_chunk, integrate/basin.hpp); the
// same runner shape serves the MPI runner of the CLI (apps/stickslip/distributed.cpp), which
// hands chunks to processes instead of threads and writes the same checkpoint files.
//
// The checkpoint folder holds run.key (the plan's key: a run refuses another run's chunks) and
// chunk-NNNNNNNN.bin per finished chunk.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace stickslip {

struct ChunkRunOptions {
  int threads = 2;
  std::filesystem::path checkpoint;  ///< empty: none
  bool resume = false;               ///< take the finished chunks from the checkpoint folder
  std::string key;                   ///< the plan's key (checkpoint identity)
};

/// Threads for `given` (a --threads value): itself if > 0, else every core.
int thread_count(int given);

/// A checkpoint folder (the file comment).
class Checkpoint {
 public:
  /// Open `dir` for a run with `key`: created if missing; with resume, its chunks are read;
  /// without, a folder that holds chunks already is refused (pass resume, or remove it).
  /// @throws InputError naming the folder and what is wrong (another run's key, not a folder).
  Checkpoint(std::filesystem::path dir, const std::string& key, bool resume, std::size_t chunks);
  /// The chunk's bytes if it was finished before.
  const std::optional<std::string>& finished(std::size_t chunk) const { return done_[chunk]; }
  std::size_t finished_count() const;
  /// Store a finished chunk (temporary file, then rename: a kill leaves no partial chunk).
  void store(std::size_t chunk, const std::string& bytes);

 private:
  std::filesystem::path dir_;
  std::vector<std::optional<std::string>> done_;
};

/// Compute chunks 0..n-1 with options.threads threads; their bytes in chunk order. `progress` (may
/// be empty) gets the fraction done, from one thread at a time. An exception in a chunk stops the
/// run and is rethrown (finished chunks stay in the checkpoint).
std::vector<std::string> run_chunks(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                    const ChunkRunOptions& options,
                                    const std::function<void(double)>& progress = {});

}  // namespace stickslip
