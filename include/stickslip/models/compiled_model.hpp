// compiled model files: a model file (models/file_model.hpp) turned into C++ and compiled at run
// time with the compiler that built stickslip, cached by a hash of the generated source, as
// AUTO-07p compiles its users' equation files (docs/model_files.md, "The compiled backend").
//
// The generated source is the file's programs written out as straight-line code: one local per
// instruction of the interpreter's list (common subexpressions merged already), in the same order
// and with the same operations, typed double (constants), S (parameter-only) or T (state-
// dependent), so that every scalar of the library (double, Dual<...> for the Jacobians and l1's
// derivatives, the region map's traced scalar) runs it. The model type derives from FileModel
// with a fixed state dimension and parameter count (the algorithms' fixed-size paths: what the
// interpreter's run-time dimension costs) and, when the file says `exact_equilibrium = true`,
// takes its [model.equilibrium] expressions as the equilibrium in closed form (no Newton; the
// Hopf scan and the region map then run as for a built-in model).
//
// The shared object is loaded with dlopen; its undefined references bind to the library in the
// process (the CLI and the test programs export their symbols; the Python module is promoted to
// the global scope first), so one copy of the library's code and state is in use.
//
// Cache: $STICKSLIP_CACHE_DIR, else $XDG_CACHE_HOME/stickslip, else ~/.cache/stickslip, folder
// models/. The key covers the generated source, the compiler and its flags, and the build of
// stickslip that loads it; a changed file, flag or rebuild compiles afresh. The compiler:
// $STICKSLIP_CXX if set, else the one that built stickslip.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models {

/// The C++ source of a compiled model (the file comment); `origin` names the file in a comment.
std::string generate_model_source(const FilePrograms& programs, std::string_view origin);

/// What compile_file_model did: the files in the cache, whether it compiled or found them, and
/// the compiler's command line.
struct CompileReport {
  std::filesystem::path source, library, log;
  bool cached = false;
  double seconds = 0;  ///< the compiler's wall time (0 when cached)
  std::vector<std::string> command;
};

/// The cache folder (the file comment), created if missing.
std::filesystem::path model_cache_dir();

/// Whether compile_file_model says on stderr that it compiles (one line before, one after; on by
/// default, off for the CLI's --quiet). Loads from the cache say nothing.
void set_compile_notices(bool on);

/// The compiled Model of a parsed file.
/// @throws InputError when the compiler fails (with the log's path and its first lines) or the
///         shared object cannot be loaded.
Model compile_file_model(std::shared_ptr<const ModelInfo> info,
                         std::shared_ptr<const FilePrograms> programs,
                         CompileReport* report = nullptr);

}  // namespace stickslip::models
