#include "stickslip/sweep/chunks.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <boost/crc.hpp>
#include <cstring>
#include <exception>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "stickslip/core/error.hpp"

namespace stickslip {

namespace fs = std::filesystem;

namespace {

// The chunk file's header (chunks.hpp): five words before the bytes.
constexpr char kMagic[8] = {'S', 'S', 'C', 'H', 'U', 'N', 'K', '1'};
constexpr std::size_t kHeaderWords = 5, kHeaderBytes = kHeaderWords * sizeof(std::uint64_t);

std::string read_all(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string chunk_name(std::size_t c) { return fmt::format("chunk-{:08d}.bin", c); }

// The number of "chunk-<digits>.bin", or nothing for any other name.
std::optional<std::size_t> chunk_number(const std::string& name) {
  constexpr std::string_view prefix = "chunk-", suffix = ".bin";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::size_t(std::stoull(digits));
}

// A temporary file of a store or of run.key that a kill left behind (NAME.tmpPID).
bool is_temporary(const std::string& name) {
  return name.rfind("run.key.tmp", 0) == 0 || (name.rfind("chunk-", 0) == 0 && name.find(".bin.tmp") != std::string::npos);
}

std::uint64_t word(const std::string& s, std::size_t i) {
  std::uint64_t v;
  std::memcpy(&v, s.data() + i * sizeof v, sizeof v);
  return v;
}

}  // namespace

std::uint64_t crc64(std::string_view bytes) {
  boost::crc_optimal<64, 0x42F0E1EBA9EA3693ull, ~0ull, ~0ull, true, true> crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

int thread_count(int given) {
  return given > 0 ? given : int(std::max(1u, std::thread::hardware_concurrency()));
}

Checkpoint::Checkpoint(fs::path dir, const std::string& key, bool resume, std::size_t chunks,
                       const ChunkCheck& check)
    : dir_(std::move(dir)), key_crc_(crc64(key)), done_(chunks) {
  const std::string where = "--checkpoint " + dir_.string();
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) throw InputError(where + " is not a folder");
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_))
    throw InputError(fmt::format("{} cannot be created ({})", where, ec.message()));
  const fs::path keyfile = dir_ / "run.key";
  const bool has_key = fs::is_regular_file(keyfile, ec);
  std::vector<std::pair<std::size_t, std::string>> files;  // the chunk files: number, name
  std::size_t others = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name == "run.key" || is_temporary(name)) continue;
    if (const auto c = chunk_number(name))
      files.emplace_back(*c, name);
    else
      ++others;
  }
  if (!has_key) {
    // The rule of --out (staging.cpp): never take over a folder that holds something else, and
    // chunks without their run's key cannot be told from another run's.
    if (!files.empty())
      throw InputError(fmt::format("{} holds chunk files but no run.key: their run cannot be told, so they are not "
                                   "taken (allowed: a new folder, an empty one, or the checkpoint folder of this run, "
                                   "with its run.key)",
                                   where));
    if (others > 0)
      throw InputError(fmt::format("{} is a folder that is not empty and holds no run.key (allowed: a new folder, an "
                                   "empty one, or the checkpoint folder of this run, with --resume)",
                                   where));
    const fs::path tmp = dir_ / fmt::format("run.key.tmp{}", ::getpid());
    {
      std::ofstream out(tmp, std::ios::binary);
      out << key;
      if (!out.flush()) throw std::runtime_error(fmt::format("{}: cannot write {}", where, tmp.string()));
    }
    fs::rename(tmp, keyfile);
    return;
  }
  if (read_all(keyfile) != key)
    throw InputError(fmt::format("{} holds the chunks of another run (other options, parameters or model; its "
                                 "run.key differs): use another folder or remove it",
                                 where));
  if (!resume && !files.empty())
    throw InputError(fmt::format("{} holds {} finished chunks already: pass --resume to finish that run, or "
                                 "remove the folder",
                                 where, files.size()));
  if (!resume) return;
  for (const auto& [c, name] : files) {
    auto refuse = [&, name = name](const std::string& what) {
      return InputError(fmt::format("{}: {} {}; remove that file to compute its chunk again", where, name, what));
    };
    if (c >= chunks)
      throw refuse(fmt::format("is not a chunk of this run (allowed: chunk 0 .. {})", chunks - 1));
    const std::string f = read_all(dir_ / name);
    if (f.size() < kHeaderBytes)
      throw refuse(fmt::format("is truncated ({} bytes, less than its {}-byte header)", f.size(), kHeaderBytes));
    if (std::memcmp(f.data(), kMagic, sizeof kMagic) != 0)
      throw refuse("is not a stickslip chunk file (it does not start with SSCHUNK1)");
    if (word(f, 1) != c) throw refuse(fmt::format("holds chunk {} (allowed: {}, the number in its name)", word(f, 1), c));
    if (word(f, 2) != key_crc_)
      throw refuse(fmt::format("belongs to another run (its key checksum {:016x} is not {:016x}, that of run.key)",
                               word(f, 2), key_crc_));
    const std::uint64_t size = word(f, 3);
    if (size != f.size() - kHeaderBytes)
      throw refuse(fmt::format("is truncated or too long (its header says {} bytes of results, it holds {})", size,
                               f.size() - kHeaderBytes));
    std::string bytes = f.substr(kHeaderBytes);
    if (const std::uint64_t crc = crc64(bytes); crc != word(f, 4))
      throw refuse(fmt::format("is damaged (the checksum of its results is {:016x}, its header says {:016x})", crc,
                               word(f, 4)));
    if (check) {
      try {
        check(c, bytes);
      } catch (const InputError& e) {
        throw refuse(fmt::format("holds a bad result: {}", e.what()));
      }
    }
    done_[c] = std::move(bytes);
  }
}

std::size_t Checkpoint::finished_count() const {
  std::size_t n = 0;
  for (const auto& d : done_) n += d.has_value() ? 1 : 0;
  return n;
}

void Checkpoint::store(std::size_t chunk, const std::string& bytes) {
  const fs::path f = dir_ / chunk_name(chunk);
  const fs::path tmp = f.string() + fmt::format(".tmp{}", ::getpid());
  const std::array<std::uint64_t, kHeaderWords - 1> words = {std::uint64_t(chunk), key_crc_,
                                                             std::uint64_t(bytes.size()), crc64(bytes)};
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(sizeof words));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) throw std::runtime_error(fmt::format("cannot write the checkpoint file {}", tmp.string()));
  }
  fs::rename(tmp, f);
  done_[chunk] = bytes;
}

std::vector<std::string> run_chunks(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                    const ChunkRunOptions& o, const std::function<void(double)>& progress) {
  std::vector<std::string> out(n);
  std::optional<Checkpoint> cp;
  std::vector<std::size_t> todo;
  if (!o.checkpoint.empty()) cp.emplace(o.checkpoint, o.key, o.resume, n, o.check);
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
