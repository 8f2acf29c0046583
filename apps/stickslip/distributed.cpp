#include "distributed.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "stickslip/core/error.hpp"

#ifdef STICKSLIP_HAVE_MPI
#include <mpi.h>
#endif

namespace stickslip::cli {

namespace {

// The launcher's environment (Open MPI's mpirun, or a PMI launcher such as srun): known before
// MPI_Init, so that --help and bad input need no MPI at all.
int env_int(const char* a, const char* b, int fallback) {
  for (const char* k : {a, b})
    if (const char* v = std::getenv(k); v && *v) return std::atoi(v);
  return fallback;
}

// A folder as an absolute path without ".", ".." or a trailing separator, symbolic links of its
// existing part resolved.
std::filesystem::path folder_path(const std::string& p) {
  std::filesystem::path f = std::filesystem::weakly_canonical(std::filesystem::absolute(p)).lexically_normal();
  if (!f.has_filename() && f.has_parent_path() && f != f.root_path()) f = f.parent_path();
  return f;
}

}  // namespace

int process_count() { return std::max(1, env_int("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 1)); }
int default_threads(int given) {
  return given <= 0 && process_count() > 1 ? 1 : thread_count(given);
}
bool is_output_rank() { return env_int("OMPI_COMM_WORLD_RANK", "PMI_RANK", 0) == 0; }

void check_checkpoint_option(const std::string& checkpoint, bool resume, const std::string& out) {
  if (resume && checkpoint.empty()) throw InputError("--resume needs --checkpoint DIR");
  if (checkpoint.empty() || out.empty()) return;
  const std::filesystem::path c = folder_path(checkpoint), o = folder_path(out);
  const auto [oi, ci] = std::mismatch(o.begin(), o.end(), c.begin(), c.end());
  if (oi == o.end())
    throw InputError(fmt::format("--checkpoint {} is --out {} or inside it (the output replaces that folder as a "
                                 "whole, and the checkpoint with it; allowed: a folder outside --out)",
                                 checkpoint, out));
}

#ifndef STICKSLIP_HAVE_MPI

namespace {
void refuse_processes() {
  if (process_count() > 1)
    throw InputError(fmt::format("this stickslip was built without MPI (CMake option STICKSLIP_MPI=OFF, or no "
                                 "Open MPI found) and cannot run as {} processes: rebuild with "
                                 "libopenmpi-dev installed, or run it without mpirun (it uses threads)",
                                 process_count()));
}
}  // namespace

void check_on_every_process(const std::function<void()>& checks) {
  checks();
  refuse_processes();
}

std::vector<std::string> run_distributed(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                         const ChunkRunOptions& options,
                                         const std::function<void(double)>& progress) {
  refuse_processes();
  return run_chunks(n, compute, options, progress);
}

#else

namespace {

constexpr int kRequest = 1, kAssign = 2, kResult = 3, kFailure = 4;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    std::cerr << "stickslip: error: MPI " << what << " failed (code " << rc << ")\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

bool mpi_started = false;
int my_rank = 0, world = 1;

void start_mpi() {
  if (mpi_started) return;
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "Init_thread");
  MPI_Comm_rank(MPI_COMM_WORLD, &my_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  mpi_started = true;
}

/// What failed on one process: the exit status (2: bad input, 1: anything else; 0: nothing), the
/// message, and the exception itself where it was thrown (rank 0 rethrows its own as it is).
struct Failure {
  int status = 0;
  std::string message;
  std::exception_ptr error;
};

Failure failure_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {2, e.what(), std::current_exception()};
  } catch (const std::exception& e) {
    return {1, e.what(), std::current_exception()};
  }
  return {};
}

// A collective without spinning a core in MPI_Wait (the file comment).
void wait(MPI_Request& request) {
  for (;;) {
    int flag = 0;
    check(MPI_Test(&request, &flag, MPI_STATUS_IGNORE), "Test");
    if (flag) return;
    idle();
  }
}

// On every process: the failure of the lowest rank that failed (status 0: none did).
Failure first_failure(const Failure& mine) {
  int candidate = mine.status != 0 ? my_rank : world, first = world;
  MPI_Request request;
  check(MPI_Iallreduce(&candidate, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request), "Iallreduce");
  wait(request);
  if (first == world) return {};
  std::array<std::int64_t, 2> head = {mine.status, std::int64_t(mine.message.size())};
  check(MPI_Ibcast(head.data(), 2, MPI_INT64_T, first, MPI_COMM_WORLD, &request), "Ibcast");
  wait(request);
  std::string text = my_rank == first ? mine.message : std::string(std::size_t(head[1]), '\0');
  if (head[1] > 0) {
    check(MPI_Ibcast(text.data(), int(head[1]), MPI_CHAR, first, MPI_COMM_WORLD, &request), "Ibcast");
    wait(request);
  }
  return {int(head[0]), text, my_rank == first ? mine.error : nullptr};
}

// The end of a job that failed: every process finalises MPI; rank 0 throws the failure (main prints
// its one line and exits with 2 or 1: the job's status), the others end quietly with status 0, so
// that no process ends before rank 0 has printed, and mpirun's notice names rank 0.
[[noreturn]] void end_job(const Failure& f) {
  MPI_Finalize();
  if (my_rank == 0) {
    if (f.error) std::rethrow_exception(f.error);
    if (f.status == 2) throw InputError(f.message);
    throw std::runtime_error(f.message);
  }
  std::cout.flush();
  std::exit(0);
}

/// Threads that compute chunks handed to them, and hand back (chunk, bytes).
class Pool {
 public:
  Pool(int threads, const std::function<std::string(std::size_t)>& compute,
       std::function<std::optional<std::size_t>()> take)
      : compute_(compute), take_(std::move(take)) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
  }
  ~Pool() { stop(); }
  void give(std::size_t c) {
    {
      std::lock_guard l(m_);
      queue_.push_back(c);
    }
    cv_.notify_one();
  }
  /// Chunks queued or being computed.
  std::size_t load() {
    std::lock_guard l(m_);
    return queue_.size() + busy_;
  }
  /// Forget the chunks queued and not yet started (after a failure).
  void drop_queued() {
    std::lock_guard l(m_);
    queue_.clear();
  }
  std::optional<std::pair<std::size_t, std::string>> finished() {
    std::lock_guard l(m_);
    if (done_.empty()) return std::nullopt;
    auto r = std::move(done_.front());
    done_.pop_front();
    return r;
  }
  void stop() {
    {
      std::lock_guard l(m_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }
  /// The first chunk that threw (its thread has stopped; the job then ends).
  std::optional<Failure> failure() {
    std::lock_guard l(m_);
    return failure_;
  }

 private:
  void work() {
    for (;;) {
      std::size_t c = 0;
      {
        std::unique_lock l(m_);
        for (;;) {
          if (!queue_.empty()) {
            c = queue_.front();
            queue_.pop_front();
            break;
          }
          if (take_) {  // the master's threads take from the pending list themselves
            l.unlock();
            const std::optional<std::size_t> t = take_();
            l.lock();
            if (t) {
              c = *t;
              break;
            }
          }
          if (stopping_) return;
          cv_.wait_for(l, std::chrono::milliseconds(take_ ? 1 : 50));
        }
        ++busy_;
      }
      std::string bytes;
      Failure f = failure_of([&] { bytes = compute_(c); });
      std::lock_guard l(m_);
      --busy_;
      if (f.status != 0) {
        if (!failure_) failure_ = std::move(f);
        return;
      }
      done_.emplace_back(c, std::move(bytes));
    }
  }
  const std::function<std::string(std::size_t)>& compute_;
  std::function<std::optional<std::size_t>()> take_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::size_t> queue_;
  std::deque<std::pair<std::size_t, std::string>> done_;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  std::optional<Failure> failure_;
  std::vector<std::thread> threads_;
};

[[noreturn]] void abort_job(const std::string& what) {
  std::cerr << "stickslip: error: " << what << " (the MPI job is aborted)\n";
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

// Rank 0. After a failure (of its own threads, a worker's, or a checkpoint write) it hands out no
// more chunks and answers every request with none, until each worker has had its last answer;
// the failure is returned in `failed`.
std::vector<std::string> master(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                const ChunkRunOptions& o, const std::function<void(double)>& progress,
                                std::optional<Checkpoint>& cp, Failure& failed) {
  std::vector<std::string> out(n);
  std::vector<bool> have(n, false);
  std::mutex pm;
  std::deque<std::size_t> pending;
  std::size_t done = 0;
  for (std::size_t c = 0; c < n; ++c) {
    if (cp && cp->finished(c)) {
      out[c] = *cp->finished(c);
      have[c] = true;
      ++done;
    } else {
      pending.push_back(c);
    }
  }
  auto take = [&]() -> std::optional<std::size_t> {
    std::lock_guard l(pm);
    if (pending.empty()) return std::nullopt;
    const std::size_t c = pending.front();
    pending.pop_front();
    return c;
  };
  auto fail = [&](Failure f) {
    if (failed.status == 0) failed = std::move(f);
    std::lock_guard l(pm);
    pending.clear();
  };
  auto store = [&](std::size_t c, std::string bytes) {
    if (c >= n || have[c]) return;
    if (cp) {
      if (Failure f = failure_of([&] { cp->store(c, bytes); }); f.status != 0) return fail(std::move(f));
    }
    out[c] = std::move(bytes);
    have[c] = true;
    ++done;
    if (progress) progress(double(done) / double(n));
  };
  Pool pool(std::max(1, o.threads), compute, take);
  int open_workers = world - 1;
  std::vector<char> buf;
  while ((failed.status == 0 && done < n) || open_workers > 0) {
    bool busy = false;
    if (failed.status == 0)
      if (auto f = pool.failure()) fail(std::move(*f));
    while (auto r = pool.finished()) {
      store(r->first, std::move(r->second));
      busy = true;
    }
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "Iprobe");
    if (flag) {
      busy = true;
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      buf.resize(std::size_t(std::max(count, 1)));
      check(MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "Recv");
      if (st.MPI_TAG == kRequest) {
        std::int32_t want = 1;
        std::memcpy(&want, buf.data(), sizeof want);
        std::vector<std::uint64_t> ids;
        for (std::int32_t i = 0; i < want; ++i)
          if (auto c = take()) ids.push_back(*c);
        check(MPI_Send(ids.data(), int(ids.size() * sizeof(std::uint64_t)), MPI_BYTE, st.MPI_SOURCE, kAssign,
                       MPI_COMM_WORLD),
              "Send");
        if (ids.empty()) --open_workers;
      } else if (st.MPI_TAG == kResult) {
        std::uint64_t c = 0;
        std::memcpy(&c, buf.data(), sizeof c);
        store(std::size_t(c), std::string(buf.data() + sizeof c, std::size_t(count) - sizeof c));
      } else if (st.MPI_TAG == kFailure) {
        fail({int(buf[0]), std::string(buf.data() + 1, std::size_t(count) - 1), nullptr});
      }
    }
    if (!busy) idle();
  }
  pool.drop_queued();
  pool.stop();
  return out;
}

// Any other rank. After a failure of one of its chunks it tells the master (one kFailure message:
// the status byte, then the message), drops the chunks queued and sent to it, and asks for none
// until the master's answer says there are no more.
void worker(int threads, const std::function<std::string(std::size_t)>& compute) {
  Pool pool(std::max(1, threads), compute, {});
  bool asked = false, no_more = false, failed = false;
  std::vector<char> buf;
  for (;;) {
    bool busy = false;
    if (!failed)
      if (auto f = pool.failure()) {
        std::string msg(1, char(f->status));
        msg += f->message;
        check(MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kFailure, MPI_COMM_WORLD), "Send");
        pool.drop_queued();
        failed = true;
      }
    while (auto r = pool.finished()) {
      busy = true;
      if (failed) continue;
      std::string msg(sizeof(std::uint64_t), '\0');
      const std::uint64_t c = r->first;
      std::memcpy(msg.data(), &c, sizeof c);
      msg += r->second;
      check(MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD), "Send");
    }
    const std::size_t load = pool.load();
    if (no_more && (load == 0 || failed)) break;
    // One chunk in reserve beyond the threads: a thread that finishes finds the next chunk here
    // instead of waiting a round trip to the master (two polling sleeps; docs/basin.md, cost model).
    const std::size_t depth = std::size_t(threads) + 1;
    if (!no_more && !asked && (failed || load < depth)) {
      const std::int32_t want = failed ? 0 : std::int32_t(depth - load);
      check(MPI_Send(&want, sizeof want, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD), "Send");
      asked = true;
    }
    if (asked) {
      int flag = 0;
      MPI_Status st;
      check(MPI_Iprobe(0, kAssign, MPI_COMM_WORLD, &flag, &st), "Iprobe");
      if (flag) {
        int count = 0;
        MPI_Get_count(&st, MPI_BYTE, &count);
        buf.resize(std::size_t(std::max(count, 1)));
        check(MPI_Recv(buf.data(), count, MPI_BYTE, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "Recv");
        asked = false;
        busy = true;
        const std::size_t k = std::size_t(count) / sizeof(std::uint64_t);
        if (k == 0) no_more = true;
        for (std::size_t i = 0; i < k && !failed; ++i) {
          std::uint64_t c = 0;
          std::memcpy(&c, buf.data() + i * sizeof c, sizeof c);
          pool.give(std::size_t(c));
        }
      }
    }
    if (!busy) idle();
  }
  pool.stop();
}

}  // namespace

void check_on_every_process(const std::function<void()>& checks) {
  if (process_count() <= 1) return checks();
  const Failure mine = failure_of(checks);
  start_mpi();
  if (const Failure f = first_failure(mine); f.status != 0) end_job(f);
}

std::vector<std::string> run_distributed(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                         const ChunkRunOptions& options,
                                         const std::function<void(double)>& progress) {
  if (process_count() <= 1) return run_chunks(n, compute, options, progress);
  start_mpi();
  // The checkpoint folder before any chunk: refused, it ends the job as bad input.
  std::optional<Checkpoint> cp;
  Failure opened;
  if (my_rank == 0 && !options.checkpoint.empty())
    opened = failure_of([&] { cp.emplace(options.checkpoint, options.key, options.resume, n, options.check); });
  if (const Failure f = first_failure(opened); f.status != 0) end_job(f);
  std::vector<std::string> out;
  Failure failed;
  try {
    if (my_rank == 0)
      out = master(n, compute, options, progress, cp, failed);
    else
      worker(options.threads, compute);
  } catch (const std::exception& e) {
    abort_job(e.what());  // the protocol itself failed: no agreement is possible
  }
  if (const Failure f = first_failure(failed); f.status != 0) end_job(f);
  MPI_Finalize();
  return out;
}

#endif

}  // namespace stickslip::cli
