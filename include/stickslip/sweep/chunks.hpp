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
// chunk-NNNNNNNN.bin per finished chunk. A chunk file is a header of five 64-bit words in the
// machine's byte order (checkpoints belong to one build on one kind of machine, as the chunk
// bytes do), then the chunk's bytes:
//
//     "SSCHUNK1" | chunk number | CRC-64 of run.key | byte count | CRC-64 of the bytes | bytes
//
// (CRC-64/XZ: polynomial 0x42F0E1EBA9EA3693, reflected, initial value and final xor all ones.)
// Reading one back checks all five and then the plan's own check of the bytes (ChunkCheck: every
// enum and count decoded); a file that fails any of them is refused with its name and what is
// wrong, never counted. The CRC of the key ties each chunk to its run, the CRC of the bytes
// catches a file truncated or damaged after a crash (chunk files are renamed into place without
// fsync: a power loss may leave one incomplete).
//
// Folder rules: a new or empty folder is taken (run.key is written first); a folder that holds
// this run's run.key is taken with `resume` (its chunks are read), or without it when it holds no
// chunk yet; anything else is refused: a folder with another run's run.key, with chunks but no
// `resume`, or not empty without a run.key (someone else's files, or chunks of a run whose key is
// gone: never adopted).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stickslip {

/// A plan's check of one chunk's bytes (e.g. BasinPlan::check_chunk): throws InputError saying
/// what is wrong (the checkpoint adds the file's name).
using ChunkCheck = std::function<void(std::size_t chunk, const std::string& bytes)>;

/// How run_chunks computes: threads and the checkpoint.
struct ChunkRunOptions {
  int threads = 2;                   ///< threads computing chunks
  std::filesystem::path checkpoint;  ///< empty: none
  bool resume = false;               ///< take the finished chunks from the checkpoint folder
  std::string key;                   ///< the plan's key (checkpoint identity)
  ChunkCheck check;                  ///< applied to every chunk read from the checkpoint
};

/// Threads for `given` (a --threads value): itself if > 0, else every core.
int thread_count(int given);

/// CRC-64/XZ of `bytes` (the file comment): the checksum of chunk files and of their run's key.
std::uint64_t crc64(std::string_view bytes);

/// A checkpoint folder (the file comment).
class Checkpoint {
 public:
  /// Open `dir` for a run with `key` and `chunks` chunks: created if missing; with resume, its
  /// chunks are read and checked (the header, then `check`).
  /// @throws InputError naming the folder (and the file) and what is wrong: not a folder, not
  /// empty and no run.key, another run's key, chunks without resume, a chunk file that fails a
  /// check or whose number is not one of this run's.
  Checkpoint(std::filesystem::path dir, const std::string& key, bool resume, std::size_t chunks,
             const ChunkCheck& check = {});
  /// The chunk's bytes if it was finished before.
  const std::optional<std::string>& finished(std::size_t chunk) const { return done_[chunk]; }
  std::size_t finished_count() const;  ///< the chunks finished: read with resume, or stored
  /// Store a finished chunk (temporary file, then rename: a kill leaves no partial chunk).
  /// @throws std::runtime_error if the file cannot be written (a full disk: not bad input).
  void store(std::size_t chunk, const std::string& bytes);

 private:
  std::filesystem::path dir_;
  std::uint64_t key_crc_ = 0;
  std::vector<std::optional<std::string>> done_;
};

/// Compute chunks 0..n-1 with options.threads threads; their bytes in chunk order. `progress` (may
/// be empty) gets the fraction done, from one thread at a time. An exception in a chunk stops the
/// run and is rethrown (finished chunks stay in the checkpoint).
std::vector<std::string> run_chunks(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                    const ChunkRunOptions& options,
                                    const std::function<void(double)>& progress = {});

}  // namespace stickslip
