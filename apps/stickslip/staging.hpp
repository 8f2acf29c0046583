// A run's output folder as one transaction, and the child processes of a run (spawned without a
// shell).
//
// --out DIR is written whole into a hidden staging folder beside it (same parent, so the same file
// system: ".DIR.staging-PID"), every file and the folder fsync'd, then swapped into place in one
// step: renameat2(RENAME_EXCHANGE) when DIR exists, rename when it does not. A reader sees the old
// folder or the new one, never a mix; then the old one (now under the staging name) is removed.
//
// What is guaranteed:
//  - a run that fails (bad input, ENOSPC, a plotting failure) leaves DIR as it was and removes its
//    staging folder;
//  - SIGINT, SIGTERM, SIGHUP: the staging folder is removed, child processes are killed, and the
//    process then dies of that signal (exit status 128 + signal in a shell); DIR is the old folder
//    or, if the swap had happened, the new one;
//  - SIGKILL (nothing can run): DIR is still whole (old or new); the hidden staging folder may be
//    left behind. The next run into DIR removes staging folders of processes that no longer exist.
//    Child processes die with the parent (PR_SET_PDEATHSIG).
// If the file system cannot exchange (EINVAL: no RENAME_EXCHANGE support), DIR is moved aside and
// the new folder renamed into place: a reader may then briefly see no DIR, still never a mix.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stickslip::cli {

/// Handle SIGINT, SIGTERM and SIGHUP on a thread of their own (call first thing in main, before
/// any other thread exists: the signals are blocked in every thread, and the library's threads
/// inherit that). On a signal it takes the lock that every staging step holds, kills the running
/// child process group, removes the staging folders, and re-raises the signal.
///
/// Why a thread with sigwait and not a signal handler: removing a folder tree and waiting for a
/// child are not async-signal-safe (opendir, malloc), and a handler could interrupt the main
/// thread in the middle of a rename. A thread runs ordinary code and serialises with the staging
/// steps through a mutex, so it sees either "staging exists, DIR untouched" or "swapped".
void install_termination_cleanup();

/// Bad --out before anything is computed (the option's callback): empty, an existing file, an
/// existing folder that is neither empty nor a previous stickslip output (replacing it would delete
/// what it holds), or a path whose nearest existing ancestor is not a writable folder.
/// @throws InputError (exit 2) or std::runtime_error (exit 1, the folder cannot be created).
void check_out_folder(const std::string& out);

/// The staging folder of one --out target.
class StagedFolder {
 public:
  /// Checks the target (check_out_folder), creates its parent folders and the staging folder.
  /// @throws InputError, std::runtime_error (naming --out and the reason).
  explicit StagedFolder(const std::string& out);
  /// Not committed: the staging folder is removed, the target is untouched.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// The staging folder (for a child process that writes into it).
  const std::filesystem::path& path() const { return staging_; }
  /// Write one file into the staging folder and fsync it. @throws std::runtime_error.
  void write(const std::string& name, const std::string& text);
  /// fsync the staging folder, swap it into place, remove the old folder. @throws std::runtime_error.
  void commit();

 private:
  std::string option_;             ///< --out as given (for messages)
  std::filesystem::path target_;   ///< absolute, symlink of the last component resolved
  std::filesystem::path staging_;
  bool done_ = false;
};

/// Run a program without a shell: argv[0] is its path (no PATH search), argv the arguments. It
/// runs in a process group of its own, with stdin from /dev/null and stdout on our stderr
/// (/dev/null for both when `quiet`); it dies with us (PR_SET_PDEATHSIG, and the signal thread
/// kills its group). @throws std::runtime_error if it cannot start, exits non-zero or is killed.
void run_child(const std::vector<std::string>& argv, bool quiet);

}  // namespace stickslip::cli
