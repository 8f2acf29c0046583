// The generator of the compiled backend: C++ source from a model file's programs
// (models/compiled_model.hpp), and the build identity that goes into the cache key.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "internal.hpp"
#include "stickslip/core/error.hpp"
// Included for the build identity only: this file recompiles whenever a header the generated
// source includes changes, so __DATE__ __TIME__ below changes with it, and a rebuilt stickslip
// never loads a shared object compiled against other headers.
#include "stickslip/bifurcation/cyclic_solver.hpp"
#include "stickslip/bifurcation/periodic_types.hpp"
#include "stickslip/linear/spectrum.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/version.hpp"

namespace stickslip::models::compiled_detail {

namespace {

// ---- the generator ---------------------------------------------------------------------------

/// What a slot holds: a constant (double), a parameter-only value (S) or a state-dependent one (T).
enum class Kind : int { constant = 0, param = 1, state = 2 };

std::string literal(double v) {
  if (std::isnan(v)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(v)) return v > 0 ? "std::numeric_limits<double>::infinity()" : "-std::numeric_limits<double>::infinity()";
  // Shortest round-trip form: the compiler reads back the same double.
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return "(" + s + ")";
}

/// The statements of one program: `const TYPE vK = ...;` per instruction, in the interpreter's
/// order and with its operations (file_model.hpp, run_file_program), and `out[i] = ...;` per
/// output. `T` is the state scalar's name in the generated function.
std::string program_body(const FileProgram& prog, const char* out, const char* out_type) {
  const int np = prog.num_params, n = prog.num_states, c0 = np + n, t0 = prog.first_temp();
  std::vector<Kind> kind(static_cast<std::size_t>(t0) + prog.code.size());
  for (int i = 0; i < t0; ++i)
    kind[static_cast<std::size_t>(i)] = i < np ? Kind::param : i < c0 ? Kind::state : Kind::constant;
  auto ref = [&](std::int32_t k) -> std::string {
    if (k < np) return fmt::format("p[{}]", k);
    if (k < c0) return fmt::format("w[{}]", k - np);
    if (k < t0) return literal(prog.constants[static_cast<std::size_t>(k - c0)]);
    return fmt::format("v{}", k);
  };
  auto type = [](Kind k) { return k == Kind::state ? "T" : k == Kind::param ? "S" : "double"; };
  std::string body;
  int slot = t0;
  for (const FileInstr& in : prog.code) {
    const bool binary = in.op == FileOp::add || in.op == FileOp::sub || in.op == FileOp::mul ||
                        in.op == FileOp::div || in.op == FileOp::pow || in.op == FileOp::min ||
                        in.op == FileOp::max;
    const Kind ka = kind[static_cast<std::size_t>(in.a)];
    const Kind k = binary ? std::max(ka, kind[static_cast<std::size_t>(in.b)]) : ka;
    kind[static_cast<std::size_t>(slot)] = k;
    const std::string a = ref(in.a), b = binary ? ref(in.b) : std::string(), r = type(k);
    std::string e;
    switch (in.op) {
      case FileOp::add: e = a + " + " + b; break;
      case FileOp::sub: e = a + " - " + b; break;
      case FileOp::mul: e = a + " * " + b; break;
      case FileOp::div:
        // A state-dependent value over a parameter-only one: times the reciprocal, which depends
        // on the parameters alone and so leaves the state's chain of dependent operations (the
        // latency of an explicit Runge-Kutta step); one rounding more than the interpreter.
        if (ka == Kind::state && kind[static_cast<std::size_t>(in.b)] != Kind::state) {
          const Kind kb = kind[static_cast<std::size_t>(in.b)];
          body += fmt::format("    const {} r{} = 1.0 / {};\n", type(kb), slot, b);
          e = fmt::format("{} * r{}", a, slot);
        } else {
          e = a + " / " + b;
        }
        break;
      case FileOp::neg: e = "-" + a; break;
      case FileOp::pow:
        // A constant exponent to pow(a, double) (as the interpreter), else pow_by (file_model.hpp).
        if (in.b >= c0 && in.b < t0)
          e = fmt::format("pow({}, {})", a, b);
        else
          e = fmt::format("file_detail::pow_by<{}>({}, {})", r, a, b);
        break;
      case FileOp::exp: e = "exp(" + a + ")"; break;
      case FileOp::log: e = "log(" + a + ")"; break;
      case FileOp::sqrt: e = "sqrt(" + a + ")"; break;
      case FileOp::sin: e = "sin(" + a + ")"; break;
      case FileOp::cos: e = "cos(" + a + ")"; break;
      case FileOp::tan: e = "tan(" + a + ")"; break;
      case FileOp::tanh: e = "tanh(" + a + ")"; break;
      case FileOp::atan: e = "atan(" + a + ")"; break;
      case FileOp::abs: e = "abs(" + a + ")"; break;
      case FileOp::sign: e = "file_detail::select_sign(" + std::string(r) + "(" + a + "))"; break;
      // min/max: the branch by value; at a tie the first argument (as the interpreter).
      case FileOp::min: e = fmt::format("({} < {}) ? {}({}) : {}({})", b, a, r, b, r, a); break;
      case FileOp::max: e = fmt::format("({} > {}) ? {}({}) : {}({})", b, a, r, b, r, a); break;
    }
    body += fmt::format("    const {} v{} = {};\n", r, slot, e);
    ++slot;
  }
  for (std::size_t i = 0; i < prog.outputs.size(); ++i)
    body += fmt::format("    {}[{}] = {}({});\n", out, i, out_type, ref(prog.outputs[i]));
  return body;
}

constexpr const char* kUsing =
    "    using std::abs; using std::atan; using std::cos; using std::exp; using std::log;\n"
    "    using std::pow; using std::sin; using std::sqrt; using std::tan; using std::tanh;\n";

}  // namespace

// The build identity (the include above says why) and what else the key covers.
const std::string& build_identity() {
  static const std::string id = fmt::format("stickslip {} built {} {} by {}", stickslip::version,
                                            __DATE__, __TIME__, __VERSION__);
  return id;
}


/// What the object of a key must say it is (its exported identity function): the key and the sizes
/// of the programs it was generated from. Hexadecimal digits, words and numbers only.
std::string identity_of(const std::string& key, const FilePrograms& pr) {
  return fmt::format("key {} states {} params {} field {} switching {} guess {}", key,
                     pr.field.num_states, pr.field.num_params, pr.field.code.size(),
                     pr.switching.outputs.size(), pr.guess.code.size());
}

std::string identity_function(const std::string& identity) {
  return "\nextern \"C\" __attribute__((visibility(\"default\"))) const char* "
         "stickslip_compiled_model_identity_v1() {\n  return \"" + identity + "\";\n}\n";
}

}  // namespace stickslip::models::compiled_detail

namespace stickslip::models {

using namespace compiled_detail;

std::string generate_model_source(const FilePrograms& pr) {
  const int n = pr.field.num_states, np = pr.field.num_params;
  if (!fixed_size(n))
    throw InputError(fmt::format("the compiled backend writes models of {} to {} states (this one "
                                 "has {})", compiled_min_fixed_states, compiled_max_fixed_states, n));
  std::string s;
  // Nothing of the model's text enters this source (no file name, model name, state name or
  // unit): only the programs' numbers and operations, so no text of the user reaches the compiler.
  s += fmt::format("// Generated by {} from the programs of a model file.\n", build_identity());
  s += "// Do not edit: the cache key is this text (models/compiled_model.hpp).\n";
  s += "#include <cmath>\n#include <limits>\n#include <memory>\n\n";
  s += "#include \"stickslip/model/model_impl.hpp\"\n#include \"stickslip/models/file_model.hpp\"\n\n";
  s += "namespace stickslip::models {\nnamespace {\n\n";
  s += "class Compiled final : public FileModel {\n public:\n  using FileModel::FileModel;\n";
  s += fmt::format("  static constexpr int dim = {};\n  static constexpr int num_params = {};\n", n, np);
  s += fmt::format("  static constexpr bool closed_form_equilibrium = {};\n", pr.exact_equilibrium);
  s += fmt::format("  int size() const {{ return {}; }}\n\n", n);
  s += "  template <class S, class T>\n  void rhs(const S* p, const T* w, T* f) const {\n";
  s += kUsing + program_body(pr.field, "f", "T") + "  }\n\n";
  s += "  template <class S, class T>\n  void switching(const S* p, const T* w, T* g) const {\n";
  s += kUsing + program_body(pr.switching, "g", "T") + "  }\n";
  if (pr.exact_equilibrium) {
    // The [model.equilibrium] expressions in S arithmetic (parameter derivatives exact); false
    // where a value is not finite (the model's equilibrium_obstacle names it).
    s += "\n  template <class S>\n  bool equilibrium(const S* p, S* w) const {\n    using T = S;\n";
    s += kUsing + program_body(pr.guess, "w", "S");
    s += fmt::format("    for (int i = 0; i < {}; ++i)\n      if (!std::isfinite(value_of(w[i]))) return false;\n"
                     "    return true;\n  }}\n", n);
  }
  s += "};\n\n}  // namespace\n}  // namespace stickslip::models\n\n";
  s += "extern \"C\" __attribute__((visibility(\"default\"))) void stickslip_compiled_model_v1(\n"
       "    const void* info, const void* programs, void* out) {\n"
       "  using namespace stickslip;\n"
       "  *static_cast<Model*>(out) = make_model<models::Compiled>(\n"
       "      *static_cast<const std::shared_ptr<const ModelInfo>*>(info),\n"
       "      *static_cast<const std::shared_ptr<const models::FilePrograms>*>(programs));\n}\n";
  return s;
}

}  // namespace stickslip::models
