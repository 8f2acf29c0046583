#include "stickslip/sweep/chunks.hpp"

#include <unistd.h>

#include <atomic>
#include <exception>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "stickslip/core/error.hpp"

namespace stickslip {

namespace fs = std::filesystem;

namespace {
std::string read_all(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
fs::path chunk_file(const fs::path& dir, std::size_t c) { return dir / fmt::format("chunk-{:08d}.bin", c); }
}  // namespace

int thread_count(int given) {
  return given > 0 ? given : int(std::max(1u, std::thread::hardware_concurrency()));
}

Checkpoint::Checkpoint(fs::path dir, const std::string& key, bool resume, std::size_t chunks)
    : dir_(std::move(dir)), done_(chunks) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(fmt::format("--checkpoint {} is not a folder", dir_.string()));
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_))
    throw InputError(fmt::format("--checkpoint {} cannot be created ({})", dir_.string(), ec.message()));
  const fs::path keyfile = dir_ / "run.key";
  const bool has_key = fs::exists(keyfile);
  std::size_t existing = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().rfind("chunk-", 0) == 0) ++existing;
  if (has_key && read_all(keyfile) != key)
    throw InputError(fmt::format("--checkpoint {} holds the chunks of another run (other options, "
                                 "parameters or model; its run.key differs): use another folder or "
                                 "remove it", dir_.string()));
  if (!resume && existing > 0)
    throw InputError(fmt::format("--checkpoint {} holds {} finished chunks already: pass --resume to "
                                 "finish that run, or remove the folder", dir_.string(), existing));
  if (!has_key) {
    const fs::path tmp = dir_ / fmt::format("run.key.tmp{}", ::getpid());
    std::ofstream(tmp, std::ios::binary) << key;
    fs::rename(tmp, keyfile);
  }
  if (resume)
    for (std::size_t c = 0; c < chunks; ++c) {
      const fs::path f = chunk_file(dir_, c);
      if (fs::is_regular_file(f, ec)) done_[c] = read_all(f);
    }
}

std::size_t Checkpoint::finished_count() const {
  std::size_t n = 0;
  for (const auto& d : done_) n += d.has_value() ? 1 : 0;
  return n;
}

void Checkpoint::store(std::size_t chunk, const std::string& bytes) {
  const fs::path f = chunk_file(dir_, chunk);
  const fs::path tmp = f.string() + fmt::format(".tmp{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) throw InputError(fmt::format("cannot write the checkpoint file {}", tmp.string()));
  }
  fs::rename(tmp, f);
  done_[chunk] = bytes;
}

std::vector<std::string> run_chunks(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                    const ChunkRunOptions& o, const std::function<void(double)>& progress) {
  std::vector<std::string> out(n);
  std::optional<Checkpoint> cp;
  std::vector<std::size_t> todo;
  if (!o.checkpoint.empty()) cp.emplace(o.checkpoint, o.key, o.resume, n);
  for (std::size_t c = 0; c < n; ++c) {
    if (cp && cp->finished(c))
      out[c] = *cp->finished(c);
    else
      todo.push_back(c);
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex m;
  std::exception_ptr error;
  std::size_t finished = n - todo.size();
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size() || stop) return;
      try {
        std::string bytes = compute(todo[k]);
        std::lock_guard lock(m);
        if (cp) cp->store(todo[k], bytes);
        out[todo[k]] = std::move(bytes);
        ++finished;
        if (progress) progress(double(finished) / double(n));
      } catch (...) {
        std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const int t = std::max(1, o.threads);
  std::vector<std::thread> pool;
  for (int i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace stickslip
