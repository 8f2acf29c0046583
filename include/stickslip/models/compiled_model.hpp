// compiled model files: a model file (models/file_model.hpp) turned into C++ and compiled at run
// time with the compiler that built stickslip, cached by a hash of the generated source, as
// AUTO-07p compiles its users' equation files (docs/model_files.md, "The compiled backend").
//
// The generated source is the file's programs written out as straight-line code: one local per
// instruction of the interpreter's list (common subexpressions merged already), in the same order
// and with the same operations, typed double (constants), S (parameter-only) or T (state-
// dependent), so that every scalar of the library (double, Dual<...> for the Jacobians and l1's
// derivatives, the region map's traced scalar) runs it. The model type derives from FileModel
// with a fixed state dimension (2 to 24 states; other files run in the interpreter) and parameter
// count (the algorithms' fixed-size paths: what the interpreter's run-time dimension costs) and,
// when the file says `exact_equilibrium = true`,
// takes its [model.equilibrium] expressions as the equilibrium in closed form (no Newton; the
// Hopf scan and the region map then run as for a built-in model).
//
// The shared object is loaded with dlopen; its undefined references bind to the library in the
// process (the CLI and the test programs export their symbols; the Python module is promoted to
// the global scope first), so one copy of the library's code and state is in use.
//
// Cache: $STICKSLIP_CACHE_DIR, else $XDG_CACHE_HOME/stickslip, else ~/.cache/stickslip, else
// (no HOME) $TMPDIR/stickslip-cache-UID; folder models/. Both folders must be the user's own and
// not writable by group or others (created with mode 0700); every file in them is opened without
// following links. The key is a SHA-1 of the generated source, the compiler and its flags, and the
// build of stickslip that loads it; a changed file, flag or rebuild compiles afresh. An object is
// loaded only after its size and checksum match the record written with it, and used only when the
// identity it exports is this model's key; else it is compiled again. The compiler:
// $STICKSLIP_CXX if set, else the one that built stickslip; it dies with the process that started
// it and leaves no temporary file behind (docs/model_files.md, "The compiled backend").
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models {

/// The state dimensions the compiled backend takes (written with a fixed size, the algorithms'
/// fixed-size paths); a model file outside this range is evaluated by the interpreter, with a
/// notice (docs/model_files.md, "Limits": l1's fixed-size code needs two states, and a fixed size
/// of 100 exceeds Eigen's limit for objects on the stack).
inline constexpr int compiled_min_fixed_states = 2;
inline constexpr int compiled_max_fixed_states = 24;  ///< the largest (see compiled_min_fixed_states)

/// The C++ source of a compiled model's programs (the file comment). It holds no text of the
/// model (no origin, name, state name or unit): numbers, operations and the build's identity only.
/// @throws InputError for a number of states outside the range above.
std::string generate_model_source(const FilePrograms& programs);

/// What compile_file_model did: the files in the cache, whether it compiled or found them, and
/// the compiler's command line.
struct CompileReport {
  /// @var CompileReport::source
  /// The generated C++ source in the cache.
  /// @var CompileReport::library
  /// The shared object in the cache.
  /// @var CompileReport::log
  /// The compiler's output (.log).
  /// @var CompileReport::record
  /// The record of the shared object's size and checksum (.rec).
  std::filesystem::path source, library, log, record;
  bool cached = false;  ///< found in the cache, not compiled
  double seconds = 0;  ///< the compiler's wall time (0 when cached)
  /// The compiler's command line (SOURCE and LIBRARY in place of the files), part of the cache key.
  std::vector<std::string> command;
  std::string rebuilt_because;  ///< why a cached entry was not used (empty: none was there, or it was)
  bool interpreted = false;     ///< outside the states' range: the interpreter, nothing compiled
};

/// The cache folder's models/ (the file comment), created with mode 0700 if missing.
/// @throws InputError when it or its parent is not a folder owned by the current user, is
///         writable by group or others, or is a symbolic link (models/), naming the folder, its
///         owner and mode and what is required.
std::filesystem::path model_cache_dir();

/// Whether compile_file_model says on stderr that it compiles (one line before, one after; on by
/// default, off for the CLI's --quiet), that it compiles a damaged entry again, or that it waits for
/// another process compiling the same model. Loads from the cache say nothing.
void set_compile_notices(bool on);

/// The compiled Model of a parsed file.
/// @throws InputError when the cache folder is refused (model_cache_dir), the compiler fails (with
///         the log's path and its first lines) or the shared object cannot be loaded;
///         std::runtime_error when a termination signal interrupts the compiler.
Model compile_file_model(std::shared_ptr<const ModelInfo> info,
                         std::shared_ptr<const FilePrograms> programs,
                         CompileReport* report = nullptr);

}  // namespace stickslip::models
