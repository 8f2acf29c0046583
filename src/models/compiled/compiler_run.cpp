// The compiler run of the compiled backend, under a monitor process, and the loader of the
// objects it makes (compiled/internal.hpp).
#include <dirent.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <boost/uuid/detail/sha1.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

extern char** environ;

#include "internal.hpp"
#include "stickslip/core/error.hpp"

namespace stickslip::models::compiled_detail {

namespace {

// ---- the compiler run ------------------------------------------------------------------------
//
// The compiler runs under a monitor process: the monitor (a child of ours) starts the compiler in
// a process group of its own and waits for it; when we die (PR_SET_PDEATHSIG, whatever killed us:
// the CLI's signal thread re-raises SIGTERM, SIGKILL, a crash) or a termination signal comes, it
// stops the whole group (the driver and its cc1plus, as, ld) and removes the temporary folder.
// posix_spawn cannot do that: PR_SET_PDEATHSIG on the driver alone would leave its children
// running, and a signal handler of ours would never run in the CLI, which blocks the termination
// signals for its signal thread (apps/stickslip/staging.hpp). The monitor is the child of a
// possibly multithreaded process: it makes async-signal-safe calls only.

/// What the monitor reports through its pipe, in order.
enum class Note : int { started = 1, exited, killed, exec_failed, interrupted, cannot_fork };
struct NoteRecord {
  Note note;
  int value;
};

/// Everything the monitor needs, prepared before fork (it may not allocate).
struct MonitorPlan {
  pid_t parent = 0;
  const char* program = nullptr;
  char* const* argv = nullptr;
  char* const* envp = nullptr;
  const char* tmp = nullptr;  ///< the temporary folder to remove when interrupted
  int null_fd = -1, log_fd = -1, note_fd = -1;
};

void note(const MonitorPlan& m, Note n, int value) {
  const NoteRecord r{n, value};
  [[maybe_unused]] const ssize_t w = ::write(m.note_fd, &r, sizeof r);
}

/// Remove a folder of plain files with system calls only (no opendir, no malloc).
void remove_folder_raw(const char* dir) {
  const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[8192];
    // Listing while removing may skip names: again until a pass removes nothing.
    for (bool removed = true; removed;) {
      removed = false;
      ::lseek(fd, 0, SEEK_SET);
      for (ssize_t n; (n = ::getdents64(fd, buf, sizeof buf)) > 0;) {
        for (ssize_t at = 0; at < n;) {
          const auto* d = reinterpret_cast<const struct dirent64*>(buf + at);
          at += d->d_reclen;
          if (std::strcmp(d->d_name, ".") == 0 || std::strcmp(d->d_name, "..") == 0) continue;
          if (::unlinkat(fd, d->d_name, d->d_type == DT_DIR ? AT_REMOVEDIR : 0) == 0) removed = true;
        }
      }
    }
    ::close(fd);
  }
  ::rmdir(dir);
}

/// Stop the compiler's process group: SIGTERM (the driver removes its temporary files), SIGKILL
/// for what is left after 2 s, then reap the leader (whose zombie keeps the group's id from reuse
/// until then).
void stop_group(pid_t leader) {
  ::kill(-leader, SIGTERM);
  for (int i = 0; i < 200; ++i) {
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(leader), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == leader)
      break;
    const struct timespec ten_ms{0, 10'000'000};
    ::nanosleep(&ten_ms, nullptr);
  }
  ::kill(-leader, SIGKILL);
  int status = 0;
  while (::waitpid(leader, &status, 0) < 0 && errno == EINTR) {
  }
}

[[noreturn]] void run_monitor(const MonitorPlan& m) {
  sigset_t waited;
  sigemptyset(&waited);
  for (const int s : {SIGCHLD, SIGTERM, SIGINT, SIGHUP}) sigaddset(&waited, s);
  ::sigprocmask(SIG_BLOCK, &waited, nullptr);
  // Signals the parent ignores (nohup, a background job's SIGINT) stay without effect while it lives.
  bool ignored[NSIG] = {};
  for (const int s : {SIGTERM, SIGINT, SIGHUP}) {
    struct sigaction sa {};
    ignored[s] = ::sigaction(s, nullptr, &sa) == 0 && sa.sa_handler == SIG_IGN;
  }
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != m.parent) {  // the parent died before prctl
    remove_folder_raw(m.tmp);
    note(m, Note::interrupted, SIGTERM);
    ::_exit(0);
  }
  const pid_t child = ::fork();
  if (child == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the monitor killed outright: the driver goes with it
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(m.null_fd, 0);
    ::dup2(m.log_fd, 1);
    ::dup2(m.log_fd, 2);
    ::execve(m.program, m.argv, m.envp);
    note(m, Note::exec_failed, errno);
    ::_exit(127);
  }
  if (child < 0) {
    note(m, Note::cannot_fork, errno);
    remove_folder_raw(m.tmp);
    ::_exit(0);
  }
  ::setpgid(child, child);  // also here: whichever runs first, kill(-child) then works
  note(m, Note::started, child);
  for (;;) {
    siginfo_t info{};
    const int sig = ::sigwaitinfo(&waited, &info);
    if (sig < 0) continue;
    if (sig == SIGCHLD) {
      int status = 0;
      if (::waitpid(child, &status, WNOHANG) == child) {
        if (WIFEXITED(status))
          note(m, Note::exited, WEXITSTATUS(status));
        else
          note(m, Note::killed, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        ::_exit(0);
      }
      continue;
    }
    if (::getppid() == m.parent && ignored[sig]) continue;
    stop_group(child);
    remove_folder_raw(m.tmp);
    note(m, Note::interrupted, sig);
    ::_exit(0);
  }
}

/// The program a command names: a path as given, else the first executable file on PATH.
std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path && *path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path p = fs::path(d.empty() ? "." : d) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p.string();
  }
  return {};
}

/// Run the compiler with its output to `log_fd` and TMPDIR = `tmp` (its own temporary files land
/// in the folder that goes when it fails or is interrupted); its exit status (-1: it could not
/// start, 128 + N: killed by signal N). @throws std::runtime_error when a termination signal
/// interrupted it (the group is stopped and `tmp` removed by then).
int run_compiler(const std::vector<std::string>& cmd, const fs::path& tmp, int log_fd,
                 const std::string& origin) {
  auto cannot_start = [&](const std::string& why) {
    write_all(log_fd, fmt::format("cannot start {}: {}\n", cmd[0], why), tmp);
    return -1;
  };
  const std::string program = find_program(cmd[0]);
  if (program.empty()) return cannot_start(std::strerror(ENOENT));
  std::vector<char*> argv;
  for (const std::string& a : cmd) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "TMPDIR=", 7) != 0) env.emplace_back(*e);
  env.push_back("TMPDIR=" + tmp.string());
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const File null(::open("/dev/null", O_RDWR | O_CLOEXEC));
  int notes[2];
  if (!null || ::pipe2(notes, O_CLOEXEC) != 0) return cannot_start(std::strerror(errno));
  File note_in(notes[0]), note_out(notes[1]);
  const std::string tmp_text = tmp.string();
  MonitorPlan plan;
  plan.parent = ::getpid();
  plan.program = program.c_str();
  plan.argv = argv.data();
  plan.envp = envp.data();
  plan.tmp = tmp_text.c_str();
  plan.null_fd = null.get();
  plan.log_fd = log_fd;
  plan.note_fd = note_out.get();
  const pid_t monitor = ::fork();
  if (monitor == 0) run_monitor(plan);
  if (monitor < 0) return cannot_start(std::strerror(errno));
  note_out.reset();
  int status = 0;
  while (::waitpid(monitor, &status, 0) < 0 && errno == EINTR) {
  }
  // The notes are in the pipe by now (the monitor writes before it exits).
  ::fcntl(note_in.get(), F_SETFL, O_NONBLOCK);
  std::vector<NoteRecord> got;
  for (NoteRecord r{}; ::read(note_in.get(), &r, sizeof r) == static_cast<ssize_t>(sizeof r);) got.push_back(r);
  pid_t compiler = 0;
  for (const NoteRecord& r : got) {
    switch (r.note) {
      case Note::started: compiler = r.value; break;
      case Note::exec_failed: return cannot_start(std::strerror(r.value));
      case Note::cannot_fork: return cannot_start(std::string("fork: ") + std::strerror(r.value));
      case Note::exited: return r.value;
      case Note::killed: return 128 + r.value;
      case Note::interrupted:
        throw std::runtime_error(fmt::format("model file {}: the compile was interrupted by signal "
                                             "{} ({})", origin, r.value, ::strsignal(r.value)));
    }
  }
  // The monitor died without a last word (killed outright): its compiler must not outlive it.
  if (compiler > 0) ::kill(-compiler, SIGKILL);
  return cannot_start(fmt::format("its monitor process ended with status {}", status));
}

std::string head_of(int fd, int lines) {
  std::istringstream in(read_all(fd, 1 << 16));
  std::string out, line;
  for (int i = 0; i < lines && std::getline(in, line); ++i) out += "\n  " + line;
  return out;
}


}  // namespace

std::atomic<bool> notices{true};

using Factory = void (*)(const void*, const void*, void*);
using Identity = const char* (*)();

/// dlopen a verified object; its factory, or null with `problem` set when it is not the object of
/// `identity` (another model's, a stale one: its exported identity says so).
Factory load(const fs::path& so, const std::string& identity, std::string& problem) {
  // The library's code in a Python module is loaded with RTLD_LOCAL: promote it to the global
  // scope, so that the shared object binds to this copy (an executable exports its symbols at
  // link time: the stickslip target adds -rdynamic to every executable that links it).
  Dl_info self{};
  if (::dladdr(reinterpret_cast<void*>(&compile_file_model), &self) && self.dli_fname)
    ::dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
  void* h = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    if (!fs::exists(so)) {  // replaced by another process's compile since it was checked
      problem = "its object " + so.filename().string() + " is missing";
      return nullptr;
    }
    throw InputError(fmt::format("the compiled model {} cannot be loaded: {} (a program of one's "
                                 "own that loads compiled models must export its symbols: link "
                                 "it with -rdynamic, or with CMake's stickslip::stickslip target)",
                                 so.string(), why ? why : "unknown error"));
  }
  auto* id = reinterpret_cast<Identity>(::dlsym(h, "stickslip_compiled_model_identity_v1"));
  auto* f = reinterpret_cast<Factory>(::dlsym(h, "stickslip_compiled_model_v1"));
  if (!id || !f || identity != id()) {
    problem = "its object " + so.filename().string() + " is not this model's (its embedded key differs)";
    ::dlclose(h);
    return nullptr;
  }
  return f;
}

/// Compile the entry's object and commit it (the record last). Holds: the entry's lock.
void compile_entry(const Entry& e, const std::string& source, const std::string& origin,
                   CompileReport& rep) {
  std::string tmpl = e.file(".tmp-XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    throw InputError(fmt::format("cannot create a temporary folder in {} (the compiled model "
                                 "cache): {}", e.dir.string(), std::strerror(errno)));
  const fs::path tmp = tmpl;
  struct Remove {
    fs::path p;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } remove_tmp{tmp};
  {
    const File src = create_new(tmp / "model.cpp");
    write_all(src.get(), source, tmp / "model.cpp");
  }
  const File log = create_new(tmp / "model.log");
  rep.command = compiler_command(tmp / "model.cpp", tmp / "model.so");
  if (notices)
    std::fprintf(stderr, "stickslip: compiling the model file %s to C++ (once; cached in %s) ...\n",
                 origin.c_str(), e.dir.string().c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = run_compiler(rep.command, tmp, log.get(), origin);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rename_into_place(tmp / "model.cpp", rep.source);
  rename_into_place(tmp / "model.log", rep.log);
  if (status != 0)
    throw InputError(fmt::format("model file {}: the compiled backend failed: {} exited with "
                                 "status {}; the log is {}:{}", origin, rep.command[0], status,
                                 rep.log.string(), head_of(log.get(), 12)));
  if (notices) std::fprintf(stderr, "stickslip: compiled in %.1f s\n", rep.seconds);
  const Opened obj = open_entry(tmp / "model.so");
  if (obj.missing || !obj.problem.empty())
    throw InputError(fmt::format("model file {}: the compiled backend failed: {} wrote no object "
                                 "(the log is {})", origin, rep.command[0], rep.log.string()));
  Record r;
  r.key = e.key;
  r.checksum = checksum_of(obj.file.get(), r.size);
  r.object = fmt::format("{}.{}.so", e.base(), r.checksum);
  {
    const File rec = create_new(tmp / "model.rec");
    write_all(rec.get(), record_text(r), tmp / "model.rec");
  }
  rename_into_place(tmp / "model.so", e.dir / r.object);
  rename_into_place(tmp / "model.rec", e.file(".rec"));  // commits the object
  remove_leftovers(e, r.object);
}

}  // namespace stickslip::models::compiled_detail
