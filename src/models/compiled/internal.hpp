// The compiled backend's parts (src/models/compiled_model.cpp puts them together): the generator's
// build identity and key text (compiled/generator.cpp), the cache's files and records
// (compiled/cache.cpp), the compiler run under its monitor and the loader
// (compiled/compiler_run.cpp). Internal to the compiled backend.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stickslip/models/compiled_model.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models::compiled_detail {

namespace fs = std::filesystem;

// ---- the generator (compiled/generator.cpp) ----------------------------------------------------

/// The build identity: version, date and time of the build and the compiler (it changes with
/// every rebuild of the library, so an object compiled against other headers is never loaded).
const std::string& build_identity();
/// The state dimensions written with a fixed size (models/compiled_model.hpp).
inline bool fixed_size(int n) { return n >= compiled_min_fixed_states && n <= compiled_max_fixed_states; }
/// What the object of a key must say it is (its exported identity function): the key and the sizes
/// of the programs it was generated from. Hexadecimal digits, words and numbers only.
std::string identity_of(const std::string& key, const FilePrograms& pr);
/// The object's exported identity function returning `identity`.
std::string identity_function(const std::string& identity);

// ---- files in the cache ----------------------------------------------------------------------
//
// model-KEY.rec              the record: the key, the object's name, its size and checksum
// model-KEY.SUM.so           the object (named by its own checksum: a process never loads two
//                            contents under one name, which dlopen would take for the same)
// model-KEY.cpp, .log        the source and the compiler's output, for the reader
// model-KEY.lock             held (flock) while the object of KEY is being compiled
// model-KEY.tmp-XXXXXX/      a compile in progress (mkdtemp); never loaded
// Only the record commits an object; it is written last, by rename. Every file is opened without
// following links (O_NOFOLLOW), created exclusively (O_EXCL) in the private temporary folder.

/// A file descriptor, closed at the end of its scope.
class File {
 public:
  explicit File(int fd = -1) : fd_(fd) {}
  File(File&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  File& operator=(File&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() { reset(); }
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

/// SHA-1 (Boost.Uuid's) in hexadecimal: the cache key, which the object exports as its identity.
std::string sha1_hex(std::string_view text);

/// A cache entry opened for reading: a regular file of ours, not followed through a link.
struct Opened {
  File file;
  struct stat st {};
  bool missing = false;
  std::string problem;  ///< why it is not usable (empty: usable, or missing)
};

/// Open an entry of the cache for reading: a regular file of ours, without following a link.
Opened open_entry(const fs::path& p);

/// The checksum of an object: FNV-1a, 64 bits (with FNV's offset basis), of its bytes from the
/// start, and how many there were. An integrity check against damaged and truncated files (a
/// foreign object is caught by its identity, others are kept out by the folder's owner and
/// mode); a fifth of the time of Boost's SHA-1 (2.4 against 12.6 ms for a 420 KB object on this
/// machine under load).
std::string checksum_of(int fd, std::uint64_t& bytes);
/// Up to `limit` bytes of fd.
std::string read_all(int fd, std::size_t limit);
/// All of text into fd (p names it in messages). @throws InputError
void write_all(int fd, std::string_view text, const fs::path& p);
/// A new file, created exclusively (never through a link or over another file).
File create_new(const fs::path& p);
/// rename(2), which replaces a link at `to` without following it. @throws InputError
void rename_into_place(const fs::path& from, const fs::path& to);

/// The record of an object: what it is (the key), where (its name) and its size and checksum.
struct Record {
  std::string key, object, checksum;
  std::uint64_t size = 0;
};
/// The record's text (what model-KEY.rec holds).
std::string record_text(const Record& r);

/// The files of one key.
struct Entry {
  fs::path dir;
  std::string key;
  std::string base() const { return "model-" + key; }
  fs::path file(std::string_view suffix) const { return dir / (base() + std::string(suffix)); }
};

/// Whether the entry's record and object are there and agree (before anything is mapped: a
/// truncated object mapped by dlopen is a SIGBUS); the object's path, or why not.
struct Verified {
  bool ok = false, missing = false;
  std::string problem;
  fs::path object;
};
Verified verify(const Entry& e);
/// Hold the entry's lock (flock on model-KEY.lock) for the scope: one process compiles a key at a
/// time; the others wait and then load its object.
File lock_entry(const Entry& e, bool say_so);
/// Remove the entry's leftovers: temporary folders of compiles that were killed (none can be
/// running: the caller holds the lock) and objects that no record names (`keep`: the one to keep).
void remove_leftovers(const Entry& e, const std::string& keep);
/// The compiler's command line: the build's compiler, flags, include folders and definitions.
std::vector<std::string> compiler_command(const fs::path& src, const fs::path& so);

// ---- the compiler run and the loader (compiled/compiler_run.cpp) -------------------------------

/// Whether the backend writes its notices (compiling, waiting, fallbacks) to stderr.
extern std::atomic<bool> notices;

using Factory = void (*)(const void*, const void*, void*);

/// dlopen a verified object; its factory, or null with `problem` set when it is not the object of
/// `identity` (another model's, a stale one: its exported identity says so).
Factory load(const fs::path& so, const std::string& identity, std::string& problem);
/// Compile the entry's object and commit it (the record last). Holds: the entry's lock.
void compile_entry(const Entry& e, const std::string& source, const std::string& origin,
                   CompileReport& rep);

}  // namespace stickslip::models::compiled_detail
