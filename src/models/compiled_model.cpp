// The compiled backend of model files (models/compiled_model.hpp): compile_file_model puts its
// parts together (compiled/internal.hpp): the generator of C++ from a file's programs
// (compiled/generator.cpp), the cache folder and its entries (compiled/cache.cpp), the compiler run
// and the loader (compiled/compiler_run.cpp).
#include "stickslip/models/compiled_model.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#include "compiled/internal.hpp"
#include "stickslip/bifurcation/cyclic_solver.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/bifurcation/periodic.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/linear/spectrum.hpp"

namespace stickslip::models {

namespace {
// The library compiles its size-generic cores for n = 2, 3 and run-time n (lyapunov.hpp,
// periodic.hpp, spectrum.hpp, cyclic_solver.hpp); no built-in model has n = 2, so nothing else
// references those archive members and a program would not contain them. A compiled model of
// two states binds to them: this file (linked with the compiled backend) keeps them in.
[[gnu::used]] const void* const keep_size_two[] = {
    reinterpret_cast<const void*>(&first_lyapunov_from<2>),
    reinterpret_cast<const void*>(static_cast<CycleSolve (*)(const CollocationKernel<2>&, const PeriodicOrbit&,
                                                             double, const CycleOptions&)>(&solve_cycle_at_kernel<2>)),
    reinterpret_cast<const void*>(&detail::eigen_decomposition_compiled<2>),
};
[[gnu::used]] const auto keep_cyclic_two = &CyclicBorderedSolver<2, 2>::solve;
}  // namespace

const char* to_string(FileBackend b) { return b == FileBackend::compiled ? "compiled" : "interpreter"; }

FileBackend parse_file_backend(std::string_view text) {
  if (text == "interpreter") return FileBackend::interpreter;
  if (text == "compiled") return FileBackend::compiled;
  throw InputError(fmt::format("model file option backend = '{}' (allowed: interpreter, compiled)", text));
}


using namespace compiled_detail;

void set_compile_notices(bool on) { notices = on; }

Model compile_file_model(std::shared_ptr<const ModelInfo> info,
                         std::shared_ptr<const FilePrograms> programs, CompileReport* report) {
  // The origin names the model in messages only (never in the generated source), its control
  // characters shown as escapes: a message stays one line on the terminal.
  std::string origin;
  {
    std::string given = info->name;
    for (const auto& [k, v] : info->options)
      if (k == "file") given = v;
    for (const char c : given)
      origin += static_cast<unsigned char>(c) < 0x20 || c == 0x7f
                    ? fmt::format("\\x{:02x}", static_cast<unsigned char>(c))
                    : std::string(1, c);
  }
  // Outside the fixed-size range: the interpreter, which runs any dimension (the run-time-size
  // paths; docs/model_files.md, "Limits"), and says so in the model's metadata.
  const int n = programs->field.num_states;
  if (!fixed_size(n)) {
    if (notices)
      std::fprintf(stderr, "stickslip: the model file %s has %d state%s; the compiled backend takes %d "
                   "to %d: evaluated by the interpreter\n", origin.c_str(), n, n == 1 ? "" : "s",
                   compiled_min_fixed_states, compiled_max_fixed_states);
    auto interpreted = std::make_shared<ModelInfo>(*info);
    for (auto& [k, v] : interpreted->options)
      if (k == "backend") v = to_string(FileBackend::interpreter);
    if (report) {
      *report = CompileReport{};
      report->interpreted = true;
    }
    return make_file_model(std::move(interpreted), std::move(programs));
  }
  const std::string body = generate_model_source(*programs);
  Entry e;
  e.dir = model_cache_dir();
  // The key: the source (it names the build), the compiler and its flags.
  CompileReport rep;
  rep.command = compiler_command("SOURCE", "LIBRARY");  // the one that ran, when it compiles
  std::string keytext = body;
  for (const std::string& a : rep.command) keytext += "\n" + a;
  e.key = sha1_hex(keytext);
  const std::string identity = identity_of(e.key, *programs);
  rep.source = e.file(".cpp");
  rep.log = e.file(".log");
  rep.record = e.file(".rec");
  // A verified object, loaded and of this model: its factory, else null and why (empty: none).
  auto find_loaded = [&](std::string& problem) -> Factory {
    const Verified v = verify(e);
    problem = v.problem;
    if (!v.ok) return nullptr;
    const Factory f = load(v.object, identity, problem);
    if (f) rep.library = v.object;
    return f;
  };
  std::string problem;
  Factory make = find_loaded(problem);
  rep.cached = make != nullptr;
  if (!make) {
    const File lock = lock_entry(e, notices);
    make = find_loaded(problem);  // another process may have compiled it meanwhile
    rep.cached = make != nullptr;
    if (!make) {
      if (!problem.empty() && notices)
        std::fprintf(stderr, "stickslip: the compiled model cache entry %s: %s; compiling it again\n",
                     e.file("").string().c_str(), problem.c_str());
      rep.rebuilt_because = problem;
      remove_leftovers(e, "");
      compile_entry(e, body + identity_function(identity), origin, rep);
      std::string after;
      make = find_loaded(after);
      if (!make)
        throw InputError(fmt::format("model file {}: the compiled backend failed: the object it "
                                     "compiled fails its check: {} (the log is {})", origin, after,
                                     rep.log.string()));
    }
  }
  Model m;
  make(&info, &programs, &m);
  if (report) *report = rep;
  return m;
}

}  // namespace stickslip::models
