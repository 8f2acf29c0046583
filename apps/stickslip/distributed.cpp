#include "distributed.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <optional>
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

}  // namespace

int process_count() { return std::max(1, env_int("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 1)); }
int default_threads(int given) {
  return given <= 0 && process_count() > 1 ? 1 : thread_count(given);
}
bool is_output_rank() { return env_int("OMPI_COMM_WORLD_RANK", "PMI_RANK", 0) == 0; }

#ifndef STICKSLIP_HAVE_MPI

std::vector<std::string> run_distributed(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                         const ChunkRunOptions& options,
                                         const std::function<void(double)>& progress) {
  if (process_count() > 1)
    throw InputError(fmt::format("this stickslip was built without MPI (CMake option STICKSLIP_MPI=OFF, or no "
                                 "Open MPI found) and cannot run as {} processes: rebuild with "
                                 "libopenmpi-dev installed, or run it without mpirun (it uses threads)",
                                 process_count()));
  return run_chunks(n, compute, options, progress);
}

#else

namespace {

constexpr int kRequest = 1, kAssign = 2, kResult = 3;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    std::cerr << "stickslip: error: MPI " << what << " failed (code " << rc << ")\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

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
  /// A message of a chunk that threw (the job then aborts).
  std::optional<std::string> failure() {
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
      try {
        bytes = compute_(c);
      } catch (const std::exception& e) {
        std::lock_guard l(m_);
        failure_ = e.what();
        --busy_;
        return;
      }
      std::lock_guard l(m_);
      --busy_;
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
  std::optional<std::string> failure_;
  std::vector<std::thread> threads_;
};

[[noreturn]] void abort_job(const std::string& what) {
  std::cerr << "stickslip: error: " << what << " (the MPI job is aborted)\n";
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

std::vector<std::string> master(int size, std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                const ChunkRunOptions& o, const std::function<void(double)>& progress) {
  std::vector<std::string> out(n);
  std::vector<bool> have(n, false);
  std::optional<Checkpoint> cp;
  if (!o.checkpoint.empty()) cp.emplace(o.checkpoint, o.key, o.resume, n);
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
  auto store = [&](std::size_t c, std::string bytes) {
    if (c >= n || have[c]) return;
    if (cp) cp->store(c, bytes);
    out[c] = std::move(bytes);
    have[c] = true;
    ++done;
    if (progress) progress(double(done) / double(n));
  };
  Pool pool(std::max(1, o.threads), compute, take);
  int open_workers = size - 1;
  std::vector<char> buf;
  while (done < n || open_workers > 0) {
    bool busy = false;
    if (auto f = pool.failure()) abort_job(*f);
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
      }
    }
    if (!busy) idle();
  }
  pool.stop();
  return out;
}

void worker(int threads, const std::function<std::string(std::size_t)>& compute) {
  Pool pool(std::max(1, threads), compute, {});
  bool asked = false, no_more = false;
  std::vector<char> buf;
  for (;;) {
    bool busy = false;
    if (auto f = pool.failure()) abort_job(*f);
    while (auto r = pool.finished()) {
      std::string msg(sizeof(std::uint64_t), '\0');
      const std::uint64_t c = r->first;
      std::memcpy(msg.data(), &c, sizeof c);
      msg += r->second;
      check(MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD), "Send");
      busy = true;
    }
    const std::size_t load = pool.load();
    if (no_more && load == 0) break;
    // One chunk in reserve beyond the threads: a thread that finishes finds the next chunk here
    // instead of waiting a round trip to the master (two polling sleeps; docs/basin.md, cost model).
    const std::size_t depth = std::size_t(threads) + 1;
    if (!no_more && !asked && load < depth) {
      const std::int32_t want = std::int32_t(depth - load);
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
        for (std::size_t i = 0; i < k; ++i) {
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

std::vector<std::string> run_distributed(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                         const ChunkRunOptions& options,
                                         const std::function<void(double)>& progress) {
  if (process_count() <= 1) return run_chunks(n, compute, options, progress);
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "Init_thread");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<std::string> out;
  try {
    if (rank == 0)
      out = master(size, n, compute, options, progress);
    else
      worker(options.threads, compute);
  } catch (const std::exception& e) {
    abort_job(e.what());
  }
  MPI_Finalize();
  return out;
}

#endif

}  // namespace stickslip::cli
