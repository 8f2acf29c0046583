// The compiled backend's cache folder, its files and the generated source, without compiling
// anything (models/compiled_model.hpp, docs/model_files.md "The compiled backend"). The compilers
// here are /bin/false and small shell scripts that stand for one (STICKSLIP_CXX), so these tests
// run in every build, the sanitized one too; test_model_compiled.cpp compiles for real.
//
// Oracles: the modes and owners set up here (lstat), the exact one-line messages, the bytes of a
// file that a planted link points to (unchanged), how often the stand-in compiler ran (it counts),
// whether a process is alive (kill(pid, 0)) and what a folder holds afterwards.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "input_error.hpp"
#include "subprocess.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/models/compiled_model.hpp"
#include "stickslip/models/file_model.hpp"

using namespace stickslip;
using testing_input::error_of;
namespace fs = std::filesystem;

namespace {

/// A folder of the test's own under the temporary folder, removed at the end.
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "stickslip_model_cache_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    path_ = fs::canonical(t);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

/// Environment variables set (or, with nullopt, unset) for a scope.
class Env {
 public:
  Env(std::initializer_list<std::pair<const char*, std::optional<std::string>>> vars) {
    for (const auto& [name, value] : vars) {
      const char* old = std::getenv(name);
      saved_.emplace_back(name, old ? std::optional<std::string>(old) : std::nullopt);
      if (value)
        ::setenv(name, value->c_str(), 1);
      else
        ::unsetenv(name);
    }
  }
  ~Env() {
    for (const auto& [name, value] : saved_) {
      if (value)
        ::setenv(name.c_str(), value->c_str(), 1);
      else
        ::unsetenv(name.c_str());
    }
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0) return 0xffff;
  return st.st_mode & 07777;
}

std::string user_text(uid_t uid) {
  const passwd* pw = ::getpwuid(uid);
  return pw ? fmt::format("uid {} ({})", uid, pw->pw_name) : fmt::format("uid {}", uid);
}

std::string required_text() {
  return "required: a folder owned by " + user_text(::geteuid()) +
         ", the user running stickslip, and not writable by group or others, e.g. mode 0700; or "
         "set STICKSLIP_CACHE_DIR to such a folder";
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void write_file(const fs::path& p, const std::string& text, fs::perms perms = fs::perms::owner_read |
                                                                            fs::perms::owner_write) {
  std::ofstream(p, std::ios::binary) << text;
  fs::permissions(p, perms);
}

/// The names in a folder, sorted.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> v;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string option(const Model& m, const std::string& key) {
  for (const auto& [k, v] : m.info().options)
    if (k == key) return v;
  return {};
}

std::vector<fs::path> files_ending(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> v;
  for (const std::string& n : names_in(dir))
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      v.push_back(dir / n);
  return v;
}

/// A model file of `n` states (a chain of damped oscillators with one contact).
std::string chain_model(int n, const std::string& name = "chain") {
  std::string states, eqs;
  for (int i = 0; i < n; ++i) {
    states += fmt::format("{}\"x{}\"", i ? ", " : "", i);
    eqs += fmt::format("x{} = \"{} - k*x{}\"\n", i, i + 1 < n ? fmt::format("x{}", i + 1) : "0", i);
  }
  return fmt::format("[model]\nname = \"{}\"\nstates = [{}]\n\n[model.parameters]\nk = 0.5\n\n"
                     "[model.equations]\n{}\n[model.switching]\ncontact = \"x0\"\n",
                     name, states, eqs);
}

/// Compile `text` with the compiled backend and return its InputError (empty if none).
std::string compile_error(const std::string& text, const std::string& origin) {
  return error_of([&] { models::model_from_string(text, origin, models::FileBackend::compiled); });
}

/// The log's path in a failed compile's message ("...; the log is PATH:...").
fs::path log_of(const std::string& err) {
  const std::size_t at = err.find("the log is ");
  if (at == std::string::npos) return {};
  const std::size_t from = at + 11;
  return err.substr(from, err.find(':', from) - from);
}

/// An executable shell script standing for a compiler.
fs::path script(const fs::path& p, const std::string& body) {
  write_file(p, "#!/bin/sh\n" + body, fs::perms::owner_all);
  return p;
}

std::string user_text_in_model() {
  // Hostile text in every place a model file holds text: a newline ends a // comment, */ a block
  // comment, quotes and backslashes a string literal.
  return "inj\\n#include <cstdlib>\\nstatic int p = std::system(\\\"touch PWNED\\\"); */ \\\\ \\\"q\\\"";
}
/// The same for units, which may not hold quotes or control characters (the model file's own
/// check): what remains can still end a comment (*/) or start a directive.
std::string user_unit_in_model() { return "inj */ \\\\ #warning std::system(PWNED);"; }

}  // namespace

TEST(ModelCache, NewCacheFoldersAreCreatedPrivateWhateverTheUmask) {
  const TempDir t;
  const Env env{{"STICKSLIP_CACHE_DIR", (t / "a/b").string()}};
  const mode_t old = ::umask(0);  // a umask of 0 must not open them to others
  const fs::path dir = models::model_cache_dir();
  ::umask(old);
  EXPECT_EQ(dir, t / "a/b/models");
  for (const fs::path& p : {t / "a", t / "a/b", dir}) EXPECT_EQ(mode_of(p), 0700u) << p;
}

TEST(ModelCache, AFolderWritableByOthersOwnedByAnotherUserOrALinkIsRefused) {
  const TempDir t;
  const fs::path root = t / "cache", models_dir = root / "models";
  const Env env{{"STICKSLIP_CACHE_DIR", root.string()}};
  fs::create_directory(root);
  ::chmod(root.c_str(), 0777);
  EXPECT_EQ(error_of([] { models::model_cache_dir(); }),
            "the compiled model cache " + root.string() + " is owned by " + user_text(::geteuid()) +
                " with mode 0777 (" + required_text() + ")");
  ::chmod(root.c_str(), 0700);
  fs::create_directory(models_dir);
  ::chmod(models_dir.c_str(), 0720);  // group-writable only
  EXPECT_EQ(error_of([] { models::model_cache_dir(); }),
            "the compiled model cache " + models_dir.string() + " is owned by " +
                user_text(::geteuid()) + " with mode 0720 (" + required_text() + ")");
  ::chmod(models_dir.c_str(), 0755);
  EXPECT_EQ(models::model_cache_dir(), models_dir);  // writable by its owner alone: accepted
  if (::geteuid() == 0) {  // root can give a folder away: another user's folder is refused
    ASSERT_EQ(::chown(models_dir.c_str(), 65534, 65534), 0);
    EXPECT_EQ(error_of([] { models::model_cache_dir(); }),
              "the compiled model cache " + models_dir.string() + " is owned by " + user_text(65534) +
                  " with mode 0755 (" + required_text() + ")");
  }
  fs::remove(models_dir);
  fs::create_directory(t / "elsewhere");
  ::chmod((t / "elsewhere").c_str(), 0700);
  fs::create_directory_symlink(t / "elsewhere", models_dir);
  EXPECT_EQ(error_of([] { models::model_cache_dir(); }),
            "the compiled model cache " + models_dir.string() + " is a symbolic link (" +
                required_text() + ")");
}

TEST(ModelCache, WithoutHomeTheDefaultIsAFolderOfTheUsersOwnInTheTemporaryFolder) {
  const TempDir t;
  const std::string own = fmt::format("stickslip-cache-{}", ::geteuid());
  {
    const Env env{{"STICKSLIP_CACHE_DIR", std::nullopt}, {"XDG_CACHE_HOME", std::nullopt},
                  {"HOME", std::nullopt}, {"TMPDIR", t.path().string()}};
    const fs::path dir = models::model_cache_dir();
    EXPECT_EQ(dir, t / own / "models");
    EXPECT_EQ(mode_of(t / own), 0700u);
  }
  // The same name made by someone else first (here: opened to all) is refused, not used.
  const TempDir u;
  fs::create_directory(u / own);
  ::chmod((u / own).c_str(), 0777);
  const Env env{{"STICKSLIP_CACHE_DIR", std::nullopt}, {"XDG_CACHE_HOME", std::nullopt},
                {"HOME", std::nullopt}, {"TMPDIR", u.path().string()}};
  EXPECT_EQ(error_of([] { models::model_cache_dir(); }),
            "the compiled model cache " + (u / own).string() + " is owned by " +
                user_text(::geteuid()) + " with mode 0777 (" + required_text() + ")");
}

TEST(ModelCache, TheGeneratedSourceHoldsNoTextOfTheModelFile) {
  const TempDir t;
  const Env env{{"STICKSLIP_CACHE_DIR", t.path().string()}, {"STICKSLIP_CXX", "/bin/false"}};
  const std::string hostile = user_text_in_model();
  const std::string text = "[model]\nname = \"" + hostile + "\"\ndescription = \"" + hostile +
                           "\"\nstates = [\"x\", \"v\"]\nunits = [\"" + user_unit_in_model() +
                           "\", \"m/s\"]\n\n"
                           "[model.parameters]\nk = {value = 2.0, unit = \"" + user_unit_in_model() +
                           "\", description = \"" + hostile + "\"}\n\n"
                           "[model.equations]\nx = \"v\"\nv = \"-k*x\"\n";
  const std::string origin = "inj\n#include <cstdlib>\nstatic int p = std::system(\"touch PWNED\");\n"
                             "*/ \\ \"q\"\n#warning x.toml";
  const std::string err = compile_error(text, origin);
  ASSERT_NE(err.find("the compiled backend failed: /bin/false exited with status 1"), std::string::npos) << err;
  const std::vector<fs::path> sources = files_ending(t / "models", ".cpp");
  ASSERT_EQ(sources.size(), 1u);
  const std::string src = read_file(sources[0]);
  EXPECT_NE(src.find("static constexpr int dim = 2;"), std::string::npos);
  for (const std::string& bad : {std::string("PWNED"), std::string("system("), std::string("*/"),
                                 std::string("\\ \"q\""), std::string("\\\"q\\\""),
                                 std::string("#warning"), std::string("inj")})
    EXPECT_EQ(src.find(bad), std::string::npos) << bad;
  // Printable ASCII and newlines only: nothing of the origin's control characters either.
  for (const char c : src) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << int(c);
}

TEST(ModelCache, LinksPlantedInTheCacheAreNeverWrittenThrough) {
  const TempDir t;
  const Env env{{"STICKSLIP_CACHE_DIR", (t / "cache").string()}, {"STICKSLIP_CXX", "/bin/false"}};
  const std::string text = chain_model(2);
  const fs::path log = log_of(compile_error(text, "chain.toml"));
  ASSERT_FALSE(log.empty());
  ASSERT_TRUE(fs::is_regular_file(log)) << log;
  const fs::path dir = log.parent_path();
  const std::string base = log.stem().string();  // model-KEY
  // Links to a file of value (root's, in the reported case) under every name the cache writes.
  const fs::path victim = t / "victim";
  write_file(victim, "precious\n");
  for (const char* suffix : {".log", ".cpp", ".lock", ".rec"}) {
    fs::remove(dir / (base + suffix));
    fs::create_symlink(victim, dir / (base + suffix));
  }
  const std::string err = compile_error(text, "chain.toml");
  EXPECT_EQ(log_of(err), log) << err;
  EXPECT_EQ(read_file(victim), "precious\n");
  // The log and the source are files of their own again (renamed over the links).
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(log)));
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(dir / (base + ".cpp"))));
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(dir / (base + ".lock"))));
}

TEST(ModelCache, AnObjectThatDoesNotMatchItsRecordIsCompiledAgainBeforeItIsLoaded) {
  const TempDir t;
  const fs::path count = t / "count";
  // It writes a placeholder where the object goes (dlopen refuses it: no ELF header) and counts.
  const fs::path cxx = script(t / "cxx.sh", "echo run >> '" + count.string() + "'\n"
                              "while [ $# -gt 1 ]; do\n"
                              "  if [ \"$1\" = -o ]; then printf 'a placeholder for an object\\n' > \"$2\"; fi\n"
                              "  shift\ndone\n");
  const Env env{{"STICKSLIP_CACHE_DIR", (t / "cache").string()}, {"STICKSLIP_CXX", cxx.string()}};
  const std::string text = chain_model(2);
  auto runs = [&] {
    std::istringstream in(read_file(count));
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  // A load, its stderr, its error.
  auto load = [&](std::string& err) {
    testing::internal::CaptureStderr();
    err = compile_error(text, "chain.toml");
    return testing::internal::GetCapturedStderr();
  };
  std::string err;
  load(err);
  EXPECT_NE(err.find("cannot be loaded"), std::string::npos) << err;
  EXPECT_EQ(runs(), 1);
  const fs::path dir = t / "cache/models";
  const std::vector<fs::path> objects = files_ending(dir, ".so"), records = files_ending(dir, ".rec");
  ASSERT_EQ(objects.size(), 1u);
  ASSERT_EQ(records.size(), 1u);
  const fs::path obj = objects[0], rec = records[0];
  const std::string entry = (dir / rec.stem()).string();
  const std::uintmax_t size = fs::file_size(obj);
  // The record: the key, the object's name, its size and its checksum, FNV-1a 64 of the bytes
  // (the placeholder's, by an independent implementation: Python, FNV's offset basis and prime).
  EXPECT_EQ(size, 28u);
  const std::string sum = "a877fb170c3512c2", key = rec.stem().string().substr(6);
  EXPECT_EQ(obj.filename().string(), "model-" + key + "." + sum + ".so");
  EXPECT_EQ(read_file(rec), fmt::format("stickslip compiled model record 1\nkey {}\nobject {}\nsize {}\n"
                                        "fnv1a64 {}\n", key, obj.filename().string(), size, sum));
  load(err);  // intact: loaded from the cache, not compiled
  EXPECT_EQ(runs(), 1);

  auto expect_compiled_again = [&](const std::string& why, int run) {
    std::string e;
    const std::string out = load(e);
    EXPECT_NE(out.find("stickslip: the compiled model cache entry " + entry + ": " + why +
                       "; compiling it again\n"), std::string::npos) << out;
    EXPECT_EQ(runs(), run) << why;
    EXPECT_NE(e.find("cannot be loaded"), std::string::npos) << e;
  };
  fs::resize_file(obj, 5);  // truncated: never mapped (a truncated ELF object is a SIGBUS)
  expect_compiled_again(fmt::format("its object {} has 5 bytes (its record: {})",
                                    obj.filename().string(), size), 2);
  std::string bytes = read_file(obj);
  bytes[0] = 'A';  // the same size, other bytes
  write_file(obj, bytes);
  expect_compiled_again(fmt::format("its object {} does not match the checksum in its record",
                                    obj.filename().string()), 3);
  fs::copy_file(rec, t / "rec");
  fs::remove(rec);
  fs::create_symlink(t / "rec", rec);
  expect_compiled_again("its record " + rec.filename().string() + " is a symbolic link", 4);
  fs::copy_file(obj, t / "obj");
  fs::remove(obj);
  fs::create_symlink(t / "obj", obj);
  expect_compiled_again("its object " + obj.filename().string() + " is a symbolic link", 5);
  write_file(rec, "stickslip compiled model record 1\nkey ../../elsewhere\n");
  expect_compiled_again("its record " + rec.filename().string() + " is damaged or another model's", 6);
}

// Outside the compiled backend's range of states (l1's fixed-size code needs two; a fixed size of
// 100 exceeds Eigen's limit for objects on the stack): the interpreter, with a notice and the
// backend in the metadata, and nothing compiled (the stand-in compiler would fail).
TEST(ModelCache, OneStateOrMoreThanTheFixedRangeIsEvaluatedByTheInterpreterWithANotice) {
  const TempDir t;
  const Env env{{"STICKSLIP_CACHE_DIR", t.path().string()}, {"STICKSLIP_CXX", "/bin/false"}};
  const int lo = models::compiled_min_fixed_states, hi = models::compiled_max_fixed_states;
  EXPECT_EQ(lo, 2);
  for (const int n : {1, hi + 1, 100}) {
    models::CompileReport rep;
    testing::internal::CaptureStderr();
    const Model m = models::model_from_string(chain_model(n), "chain.toml", models::FileBackend::compiled, &rep);
    const std::string notices = testing::internal::GetCapturedStderr();
    EXPECT_EQ(notices, fmt::format("stickslip: the model file chain.toml has {} state{}; the compiled "
                                   "backend takes {} to {}: evaluated by the interpreter\n",
                                   n, n == 1 ? "" : "s", lo, hi));
    EXPECT_TRUE(rep.interpreted);
    EXPECT_EQ(option(m, "backend"), "interpreter");
    const Model mi = models::model_from_string(chain_model(n), "chain.toml");
    const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(n, -0.5, 0.7);
    EXPECT_EQ(m.impl().rhs(m.defaults(), w), mi.impl().rhs(mi.defaults(), w)) << n;
  }
  EXPECT_FALSE(fs::exists(t / "models"));  // nothing compiled
  // The ends of the range are compiled, with their fixed size (the stand-in compiler fails).
  for (const int n : {lo, hi}) {
    const fs::path log = log_of(compile_error(chain_model(n), "chain.toml"));
    ASSERT_FALSE(log.empty()) << n;
    const std::string src = read_file(fs::path(log).replace_extension(".cpp"));
    EXPECT_NE(src.find(fmt::format("static constexpr int dim = {};", n)), std::string::npos) << n;
  }
}

namespace {

/// A child process started without waiting for it (stdin, stdout and stderr: /dev/null).
pid_t start_process(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> envp;  // ours first: getenv returns the first match
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  // A zombie is dead (its parent has not reaped it yet).
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const std::size_t paren = text.rfind(')');
  return paren == std::string::npos || paren + 2 >= text.size() || text[paren + 2] != 'Z';
}

template <class F>
bool eventually(F&& f, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!f()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace

TEST(ModelCache, AnInterruptedCompileStopsTheCompilerAndLeavesNoTemporaryFile) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const TempDir t;
    const fs::path pid_file = t / "compiler.pid";
    // It writes a partial object and a temporary file, says its pid, and takes its time.
    const fs::path cxx = script(t / "cxx.sh",
                                "while [ $# -gt 1 ]; do\n"
                                "  if [ \"$1\" = -o ]; then printf partial > \"$2\"; fi\n"
                                "  shift\ndone\n"
                                "printf temp > \"$TMPDIR/cc-temp.s\"\n"
                                "echo $$ > '" + pid_file.string() + ".new'\n"
                                "mv '" + pid_file.string() + ".new' '" + pid_file.string() + "'\n"
                                "exec sleep 60\n");
    write_file(t / "chain.toml", chain_model(2));
    const pid_t cli = start_process({STICKSLIP_CLI, "analyze", "--model", (t / "chain.toml").string(),
                                     "--model-option", "backend=compiled"},
                                    {"STICKSLIP_CACHE_DIR=" + (t / "cache").string(), "STICKSLIP_CXX=" + cxx.string()});
    ASSERT_GT(cli, 0);
    ASSERT_TRUE(eventually([&] { return fs::exists(pid_file); }, 60)) << "the compiler never started";
    const pid_t compiler = std::stoi(read_file(pid_file));
    ASSERT_EQ(::kill(cli, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(cli, &status, 0), cli);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(eventually([&] { return !alive(compiler); }, 10)) << "the compiler outlived stickslip";
    // Nothing but the entry's lock stays: no temporary folder, partial object or record.
    const fs::path dir = t / "cache/models";
    std::vector<std::string> left;
    EXPECT_TRUE(eventually([&] {
      left = names_in(dir);
      return left.size() == 1 && left[0].size() > 5 && left[0].compare(left[0].size() - 5, 5, ".lock") == 0;
    }, 10)) << fmt::format("{}", fmt::join(left, " "));
    if (alive(compiler)) ::kill(compiler, SIGKILL);
  }
}

TEST(ModelCache, CliRefusesACacheFolderWritableByOthersWithExitStatusTwoAndOneLine) {
  const TempDir t;
  const fs::path open = t / "open";
  fs::create_directory(open);
  ::chmod(open.c_str(), 0777);
  const auto r = testing_process::run_process(
      {STICKSLIP_CLI, "analyze", "--model", std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/belt_lugre.toml",
       "--model-option", "backend=compiled"},
      {"STICKSLIP_CACHE_DIR=" + open.string(), "STICKSLIP_CXX=/bin/false"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "stickslip: error: the compiled model cache " + open.string() + " is owned by " +
                       user_text(::geteuid()) + " with mode 0777 (" + required_text() + ")\n");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(names_in(open), std::vector<std::string>{});  // nothing written into it
}
