// Running a program from a test or a benchmark without a shell (no user text reaches a shell, not
// even in tests): posix_spawn with an argument vector, stdout and stderr captured. Header-only; used by
// tests/cli_run.hpp, tests/test_cli.cpp and bench/.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace stickslip::testing_process {

struct ProcessResult {
  int status = -1;  ///< exit status; -1 if killed by a signal
  int signal = 0;   ///< the signal that killed it, else 0
  std::string out, err;
};

/// Words of a command line, split as a POSIX shell splits them for quoting only: blanks separate
/// words, '...' quotes literally, "..." quotes with \" and \\ escapes, \ escapes one character.
/// Nothing is expanded or redirected (there is no shell).
inline std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string w;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(w);
      w.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\'') {
      const std::size_t end = line.find('\'', i + 1);
      if (end == std::string::npos) throw std::invalid_argument("unterminated ' in: " + line);
      w += line.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      for (++i; i < line.size() && line[i] != '"'; ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == '"' || line[i + 1] == '\\')) ++i;
        w += line[i];
      }
      if (i >= line.size()) throw std::invalid_argument("unterminated \" in: " + line);
    } else if (c == '\\' && i + 1 < line.size()) {
      w += line[++i];
    } else {
      w += c;
    }
  }
  if (in_word) words.push_back(w);
  return words;
}

namespace detail {
// An anonymous temporary file (unlinked at once) for a child's output.
inline int temp_fd() {
  char name[] = "/tmp/stickslip_process_XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) throw std::runtime_error(std::string("mkstemp: ") + std::strerror(errno));
  ::unlink(name);
  return fd;
}
inline std::string read_all(int fd) {
  std::string s;
  char buf[65536];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return s;
}
}  // namespace detail

/// Run argv[0] (a path; no PATH search) with the arguments argv, our environment plus `env`
/// ("NAME=VALUE" entries, later ones winning), stdin from /dev/null, in folder `cwd` (empty: ours);
/// wait for it.
inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 const std::vector<std::string>& env = {},
                                 const std::string& cwd = {}) {
  if (argv.empty()) throw std::invalid_argument("run_process: no program");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool overridden = false;
    for (const std::string& x : env)
      if (x.substr(0, x.find('=') + 1) == entry.substr(0, entry.find('=') + 1)) overridden = true;
    if (!overridden) env_store.push_back(entry);
  }
  env_store.insert(env_store.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (const std::string& e : env_store) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  const int out = detail::temp_fd(), err = detail::temp_fd();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out, 1);
  posix_spawn_file_actions_adddup2(&actions, err, 2);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ProcessResult r;
  if (rc != 0) {
    ::close(out);
    ::close(err);
    r.err = std::string("cannot start ") + argv[0] + ": " + std::strerror(rc);
    return r;
  }
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) r.signal = WTERMSIG(raw);
  r.out = detail::read_all(out);
  r.err = detail::read_all(err);
  return r;
}

}  // namespace stickslip::testing_process
