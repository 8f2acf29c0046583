// file model: an oscillator read at run time from a model file (docs/model_files.md), evaluated
// by a small interpreter over any scalar type, so that every algorithm (and its automatic
// differentiation: Jacobians, l1's second and third derivatives, the collocation Jacobian) runs on
// it as on a built-in model.
//
//   [model]            name, description, states = [...], units = [...]
//   [model.parameters] name = default | {value, unit, min, max, min_open, max_open, description}
//   [model.definitions] name = "expression"      in order; states, parameters, earlier definitions
//   [model.equations]  state = "expression"      d(state)/dt, one per state
//   [model.switching]  name = "expression"       contacts: the integrator lands on their zeros
//   [model.contacts.NAME] relative_velocity, static_bound, kinetic_force, force
//                                                set-valued contacts that stick (integrated in
//                                                contact modes, integrate/contact_modes.hpp)
//   [model.equilibrium] state = "expression"     Newton's starting guess (parameters only)
//   [model.initial]    state = "expression"      the default initial state (parameters only)
//   [model.scales]     state = "expression"      physical scale of each state (tolerances)
//   [model.continuation_scales] state = "..."    scale of each collocation unknown
//   [model.forcing]    period = "expression"     a forced model: the expressions may use the time
//                                                t, the field's period in t (parameters only);
//                                                t is the model's last state (dt/dt = 1)
//
// Expressions (parsed with Boost.Spirit X3, src/models/model_file.cpp): numbers, + - * / ^, unary
// minus, parentheses, pi, and abs, sign, exp, log, sqrt, pow, sin, cos, tan, tanh, atan, min,
// max. The arguments of abs and sign and the differences of the arguments of min and max are
// kinks: switching functions of kind `kink`, found without being declared (one per distinct
// argument after common subexpressions are merged; an argument that is a declared switching
// function is that one).
//
// The program: every expression becomes one instruction list over numbered slots (parameters,
// states, constants, then one slot per operation), with common subexpressions merged (each
// operation with the same operands is computed once). rhs<S, T> runs it in T arithmetic: double
// for the integrator, Dual<...> for every derivative, the traced scalar of the region map.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip::models {

/// One instruction: slot `out` = op(a, b). Slots below the first instruction's are inputs.
enum class FileOp : std::uint8_t {
  add, sub, mul, div, neg, pow, exp, log, sqrt, sin, cos, tan, tanh, atan, abs, sign, min, max
};
/// One instruction of a FileProgram: its result goes to the next slot (the first after the
/// inputs and constants, then one per instruction).
struct FileInstr {
  FileOp op;  ///< the operation
  /// @var FileInstr::a
  /// The slot of the first operand.
  /// @var FileInstr::b
  /// The slot of the second operand (-1: none, a unary operation).
  std::int32_t a = -1, b = -1;
};

/// One compiled list of expressions: slots [0, np) parameters, [np, np + n) states, then the
/// constants, then one slot per instruction in order; `outputs` are the slots of the expressions.
struct FileProgram {
  /// @var FileProgram::num_params
  /// np, the parameter slots.
  /// @var FileProgram::num_states
  /// n, the state slots (with the inputs after the states, e.g. a contact's slip direction).
  int num_params = 0, num_states = 0;
  std::vector<double> constants;      ///< the values of the constant slots, in order
  std::vector<FileInstr> code;        ///< the instructions, in order of evaluation
  std::vector<std::int32_t> outputs;  ///< the slot of each expression's value
  /// The slot of the first instruction's result: np + n + the number of constants.
  int first_temp() const { return num_params + num_states + static_cast<int>(constants.size()); }
};

/// Everything compiled from a file: the field (outputs: d(state_i)/dt), the switching functions
/// (declared contacts, then the kinks found), and the parameter-only expressions.
struct FilePrograms {
  /// @var FilePrograms::field
  /// [model.equations]: d(state_i)/dt, one output per state.
  /// @var FilePrograms::switching
  /// The switching functions: the declared ones (contacts first), then the kinks found.
  /// @var FilePrograms::switching_scales
  /// The scale of each switching function (parameters only; NaN where none was given).
  /// @var FilePrograms::guess
  /// [model.equilibrium]: Newton's starting guess (parameters only; NaN where not given).
  /// @var FilePrograms::initial
  /// [model.initial]: the default initial state (parameters only; NaN where not given: 0).
  /// @var FilePrograms::scales
  /// [model.scales]: the physical scale of each state (parameters only; NaN where not given).
  /// @var FilePrograms::continuation_scales
  /// [model.continuation_scales]: the scale of each collocation unknown (parameters only).
  FileProgram field, switching, switching_scales, guess, initial, scales, continuation_scales;
  std::vector<bool> switching_declared_scale;  ///< per switching function: a scale was given
  bool has_stick_speed = false;  ///< [model] stick_speed was given
  FileProgram stick_speed;       ///< [model] stick_speed (parameters only; one output)
  int contacts = 0;              ///< the declared contacts: the first switching functions
  /// [model] exact_equilibrium = true: `guess` is the equilibrium in closed form (checked at load).
  bool exact_equilibrium = false;
  /// [model.contacts]: the set-valued contacts (model/contacts.hpp), the first `contacts`
  /// switching functions. field_forces: the equations with the friction forces as inputs after
  /// the states; kinetic: each contact's kinetic force with the slip direction s as the input
  /// after the states; static_bounds: each contact's F_S (parameters only). `field` is the
  /// pointwise field, each force its kinetic one at s = sgn(v_r).
  bool set_valued = false;
  /// @var FilePrograms::field_forces
  /// The equations with the friction forces as inputs after the states.
  /// @var FilePrograms::kinetic
  /// Each contact's kinetic force, the slip direction s the input after the states.
  /// @var FilePrograms::static_bounds
  /// Each contact's F_S (parameters only).
  FileProgram field_forces, kinetic, static_bounds;
  /// [model.forcing]: the forcing period (parameters only; one output) and the time's state (-1:
  /// not forced).
  int time_state = -1;
  FileProgram period;  ///< [model.forcing] period: T(p) (parameters only; one output)
  bool forced() const { return time_state >= 0; }  ///< whether the file declares [model.forcing]
};

/// FNV-1a, 64 bits (Fowler, Noll, Vo: offset basis 14695981039346656037, prime 1099511628211):
/// an identity of a text (the file's, a generated source's), not a signature. `h`: the value so
/// far, to hash a text in pieces.
inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = 14695981039346656037ull) {
  for (const char ch : text) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  return h;
}

namespace file_detail {
template <class T>
T select_sign(const T& x) {
  if (x > 0.0) return T(1.0);
  if (x < 0.0) return T(-1.0);
  return T(0.0);
}
/// a^b with an exponent b that is not a constant of the file, as R: 0^b = 0 (no log(0)); an
/// exponent that carries no derivative (plain double) through pow(a, b), a^1 = a exactly (as the
/// built-in Stribeck curve takes |u|^1); one that does through exp(b log a), so that d/db enters.
/// (The compiled backend, models/compiled_model.hpp, where the exponent's type says whether it
/// carries a derivative; the interpreter holds every slot as T and asks the value: pow_slot.)
template <class R, class A, class B>
R pow_by(const A& a, const B& b) {
  if (a == 0.0) return R(a * 0.0);
  if constexpr (std::is_same_v<B, double>) {
    if (b == 1.0) return R(a);
    using std::pow;
    return R(pow(a, b));
  } else {
    using std::exp;
    using std::log;
    return R(exp(b * log(a)));
  }
}
/// a^b for an exponent slot b that is not a constant of the file: pow_by with a plain exponent
/// when b carries no derivative (a parameter, in double or in a Dual that differentiates
/// something else), so that the paper's delta = 1 costs no exp and log per evaluation; else
/// exp(b log a), so that d/db enters.
template <class T>
T pow_slot(const T& a, const T& b) {
  if (is_constant(b)) return pow_by<T>(a, value_of(b));
  return pow_by<T>(a, b);
}
}  // namespace file_detail

/// Run the program in T arithmetic: params as S, states as T; `slots` receives every slot.
/// (One switch per operation: threaded code, a computed goto per operation, measured no faster,
/// docs/decisions.md, "The interpreter's cost".)
template <class S, class T>
void run_file_program(const FileProgram& prog, const S* p, const T* w, std::vector<T>& slots) {
  using std::abs;
  using std::atan;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tan;
  using std::tanh;
  const int np = prog.num_params, n = prog.num_states;
  const std::size_t total = static_cast<std::size_t>(prog.first_temp()) + prog.code.size();
  if (slots.size() < total) slots.resize(total, T(0.0));
  T* const sl = slots.data();
  for (int i = 0; i < np; ++i) sl[i] = T(p[i]);
  for (int i = 0; i < n; ++i) sl[np + i] = w ? w[i] : T(0.0);  // null: parameter-only lists
  const int c0 = np + n;
  for (std::size_t i = 0; i < prog.constants.size(); ++i) sl[c0 + i] = T(prog.constants[i]);
  const int first_temp = prog.first_temp();
  const FileInstr* ip = prog.code.data();
  const FileInstr* const end = ip + prog.code.size();
  T* o = sl + first_temp;
  // a^b: an exponent that is a constant of the file goes to pow(a, double) (exact for integers).
  const auto pow_of = [&](const FileInstr& in) -> T {
    if (in.b >= c0 && in.b < first_temp) return pow(sl[in.a], prog.constants[static_cast<std::size_t>(in.b - c0)]);
    return file_detail::pow_slot(sl[in.a], sl[in.b]);
  };
  // min/max: the branch by value; at a tie the first argument (its derivative).
  for (; ip != end; ++ip, ++o) {
    const T& a = sl[ip->a];
    switch (ip->op) {
      case FileOp::add: *o = a + sl[ip->b]; break;
      case FileOp::sub: *o = a - sl[ip->b]; break;
      case FileOp::mul: *o = a * sl[ip->b]; break;
      case FileOp::div: *o = a / sl[ip->b]; break;
      case FileOp::neg: *o = -a; break;
      case FileOp::pow: *o = pow_of(*ip); break;
      case FileOp::exp: *o = exp(a); break;
      case FileOp::log: *o = log(a); break;
      case FileOp::sqrt: *o = sqrt(a); break;
      case FileOp::sin: *o = sin(a); break;
      case FileOp::cos: *o = cos(a); break;
      case FileOp::tan: *o = tan(a); break;
      case FileOp::tanh: *o = tanh(a); break;
      case FileOp::atan: *o = atan(a); break;
      case FileOp::abs: *o = abs(a); break;
      case FileOp::sign: *o = file_detail::select_sign(a); break;
      case FileOp::min: *o = sl[ip->b] < a ? sl[ip->b] : a; break;
      case FileOp::max: *o = sl[ip->b] > a ? sl[ip->b] : a; break;
    }
  }
}

/// Evaluate a program's outputs in T arithmetic (parameters S, states T); `slots` is scratch.
template <class S, class T>
void eval_file_program(const FileProgram& prog, const S* p, const T* w, T* out,
                       std::vector<T>& slots) {
  run_file_program(prog, p, w, slots);
  for (std::size_t i = 0; i < prog.outputs.size(); ++i) out[i] = slots[prog.outputs[i]];
}

/// A program's outputs in double at parameters p and state w (null: a parameter-only list), with
/// per-thread scratch (no allocation per call once warm). The reference is valid until the next call.
const std::vector<double>& eval_file_program_at(const FileProgram& prog, const double* p,
                                                const double* w = nullptr);

/// The model (concept.hpp) of a parsed file.
class FileModel {
 public:
  static constexpr int dim = Eigen::Dynamic;         ///< the state dimension, set at run time
  static constexpr int num_params = Eigen::Dynamic;  ///< the parameter count, set at run time
  static constexpr bool closed_form_equilibrium = false;  ///< Newton from equilibrium_guess

  /// The model described by `info` and evaluated by `programs` (both from the parsed file).
  FileModel(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs)
      : info_(std::move(info)), prog_(std::move(programs)) {}

  int size() const { return prog_->field.num_states; }  ///< the state dimension n
  const ModelInfo& info() const { return *info_; }  ///< names, units, parameters (parameters.hpp)
  const std::shared_ptr<const ModelInfo>& info_ptr() const { return info_; }  ///< info(), shared
  const FilePrograms& programs() const { return *prog_; }  ///< the compiled expressions

  /// f(w) = dw/dt: the [model.equations].
  template <class S, class T>
  void rhs(const S* p, const T* w, T* f) const {
    thread_local std::vector<T> slots;  // per scalar type and thread: no allocation per call
    eval_file_program(prog_->field, p, w, f, slots);
  }
  /// The declared switching functions and the kinks found.
  int switching_count() const { return static_cast<int>(prog_->switching.outputs.size()); }
  int contact_count() const { return prog_->contacts; }  ///< the declared contacts
  /// The switching functions g_i(w): the declared ones, then the kinks found.
  template <class S, class T>
  void switching(const S* p, const T* w, T* g) const {
    thread_local std::vector<T> slots;
    eval_file_program(prog_->switching, p, w, g, slots);
  }
  /// The scale of each g_i: the file's, else max(|g_i|) at the guess and the initial state (1
  /// where that is 0 or not finite).
  void switching_scales(const double* p, double* s) const;
  /// Newton's start: the file's [model.equilibrium], the initial state where a state has none.
  void equilibrium_guess(const double* p, double* w) const;
  /// Not used: the equilibrium is Newton's from the guess (closed_form_equilibrium = false).
  template <class S>
  bool equilibrium(const S*, S*) const {
    return false;  // never called: closed_form_equilibrium = false (Newton from the guess)
  }
  /// [model] exact_equilibrium = true: the [model.equilibrium] expressions are the equilibrium
  /// (checked at load), taken by equilibrium_of (model/concept.hpp) without Newton.
  bool has_exact_equilibrium() const { return prog_->exact_equilibrium; }
  /// Those expressions in S arithmetic (parameter derivatives exact); false where a value is
  /// not finite.
  template <class S>
  bool exact_equilibrium(const S* p, S* w) const {
    thread_local std::vector<S> slots;
    eval_file_program(prog_->guess, p, static_cast<const S*>(nullptr), w, slots);
    for (int i = 0; i < size(); ++i)
      if (!std::isfinite(value_of(w[i]))) return false;
    return true;
  }
  /// Why there is no equilibrium: the exact one is not finite, or Newton found none.
  std::string equilibrium_obstacle(const double*) const {
    if (prog_->exact_equilibrium)
      return "the model file's [model.equilibrium] (exact_equilibrium = true) is not finite at "
             "these parameters";
    return "Newton found no equilibrium from the model file's [model.equilibrium] guess";
  }
  /// The file's [model.scales], else max(|w_i|) at the guess and the initial state (1 where that
  /// is 0 or not finite).
  void scales(const double* p, double* s) const;
  /// The scales of the collocation unknowns: the file's [model.continuation_scales], else scales.
  void continuation_scales(const double* p, double* s) const;
  /// The file's [model.initial] (0 for a state it does not give).
  void initial_state(const double* p, double* w) const;
  /// |stick_speed| if the file gives it; else the first contact's switching scale (1 without
  /// contacts). The default stick threshold is 1e-2 of it.
  double stick_speed(const double* p) const;

 private:
  std::shared_ptr<const ModelInfo> info_;
  std::shared_ptr<const FilePrograms> prog_;
};

/// The file model with its state size fixed at compile time, for files of 2 or 3 states (the
/// interpreted field is the same): the integrator's vectors and the derivative lanes of every
/// Jacobian are then of the model's size (Dual<., 3> for 3 states, not chunks of ad_chunk), as
/// for a built-in model. src/models/file_model_2.cpp, _3.cpp instantiate the algorithms.
template <int N>
class FixedSizeFileModel : public FileModel {
 public:
  using FileModel::FileModel;  ///< FileModel's constructor
  static constexpr int dim = N;  ///< the state dimension, fixed
  int size() const { return N; }  ///< the state dimension n = N
};

/// A model file with [model.contacts]: the file model and the description of its set-valued
/// contacts (model/contacts.hpp), so that the integrator runs it in contact modes.
class FileContactModel : public FileModel {
 public:
  using FileModel::FileModel;  ///< FileModel's constructor
  /// v_r,c(w): contact c's switching function.
  template <class S, class T>
  T relative_velocity(const S* p, const T* w, int c) const {
    thread_local std::vector<T> slots, g;
    g.resize(static_cast<std::size_t>(switching_count()));
    eval_file_program(programs().switching, p, w, g.data(), slots);
    return g[static_cast<std::size_t>(c)];
  }
  /// F_S,c: contact c's static_bound expression.
  template <class S>
  S static_bound(const S* p, int c) const {
    thread_local std::vector<S> slots, out;
    out.resize(programs().static_bounds.outputs.size());
    eval_file_program(programs().static_bounds, p, static_cast<const S*>(nullptr), out.data(), slots);
    return out[static_cast<std::size_t>(c)];
  }
  /// The kinetic force of contact c for slip direction s: the program's input after the states.
  template <class S, class T>
  T kinetic_force(const S* p, const T* w, int c, int s) const {
    thread_local std::vector<T> slots, in, out;
    const std::size_t n = static_cast<std::size_t>(size());
    in.assign(w, w + n);
    in.push_back(T(double(s)));
    out.resize(programs().kinetic.outputs.size());
    eval_file_program(programs().kinetic, p, in.data(), out.data(), slots);
    return out[static_cast<std::size_t>(c)];
  }
  /// The equations with the friction forces given (the inputs after the states).
  template <class S, class T>
  void rhs_forces(const S* p, const T* w, const T* force, T* f) const {
    thread_local std::vector<T> slots, in;
    const std::size_t n = static_cast<std::size_t>(size());
    in.assign(w, w + n);
    in.insert(in.end(), force, force + contact_count());
    eval_file_program(programs().field_forces, p, in.data(), f, slots);
  }
};

struct CompileReport;  // models/compiled_model.hpp

/// How a model file is evaluated (models/compiled_model.hpp): the interpreter, or generated C++
/// compiled at run time and cached.
enum class FileBackend { interpreter, compiled };
/// "interpreter", "compiled".
const char* to_string(FileBackend b);
/// @throws InputError naming the valid values.
FileBackend parse_file_backend(std::string_view text);

/// Read, check and compile a model file. Every mistake is one InputError "FILE:LINE:COLUMN: ..."
/// (docs/model_files.md lists them).
/// `report` (compiled backend, may be null): what the cache and the compiler did.
Model load_model_file(const std::filesystem::path& file, FileBackend backend = FileBackend::interpreter,
                      CompileReport* report = nullptr);
/// The same from text; `origin` names it in messages (e.g. "<string>").
Model model_from_string(std::string_view text, std::string_view origin = "<string>",
                        FileBackend backend = FileBackend::interpreter,
                        CompileReport* report = nullptr);
/// The Model of compiled programs (src/models/file_model.cpp instantiates every algorithm; a file
/// with [model.contacts], src/models/file_contact_model.cpp).
Model make_file_model(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs);
/// The Model of a file with [model.contacts] (FileContactModel).
Model make_file_contact_model(std::shared_ptr<const ModelInfo> info,
                              std::shared_ptr<const FilePrograms> programs);
/// The Model of a file of 2 or 3 states (FixedSizeFileModel<2>, <3>).
Model make_file_model_2(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs);
/// The Model of a file of 3 states (FixedSizeFileModel<3>).
Model make_file_model_3(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs);
/// True when a --model argument names a file rather than a registered model (ends in .toml).
bool names_model_file(std::string_view name);

}  // namespace stickslip::models
