// Compilation of a checked model file's expressions into FilePrograms (models/file_model.hpp):
// straight-line code over slots, constants merged by bit pattern, common subexpressions merged,
// the kinks of abs/sign/min/max recorded as switching functions. Internal to the model-file
// reader; included by src/models/model_file.cpp only.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "contents.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::models::file_detail {

struct Compiler {
  const FileContents& fc;
  FileProgram prog;
  std::map<std::uint64_t, std::int32_t> constant_slot;  // by bit pattern
  std::map<std::tuple<int, int, int>, std::int32_t> cse;
  std::vector<std::pair<FileOp, std::pair<int, int>>> pending;  // instructions before renumbering
  std::map<int, std::int32_t> def_slot;
  std::vector<bool> temp_depends;  // per temporary: depends on the state
  /// Kinks met while compiling (argument expressions as (expression, node) pairs).
  std::vector<std::pair<const Expression*, int>>* kinks = nullptr;
  /// The contacts' friction forces: inputs (the slots after the states: field_forces), or
  /// pointwise, each the contact's kinetic force at s = sgn(v_r), compiled where first used (the
  /// field and everything checked with it). The slip direction's slot while a kinetic force is
  /// compiled.
  enum class Forces { none, inputs, pointwise };
  Forces forces = Forces::pointwise;
  std::map<int, std::int32_t> force_slot;
  std::int32_t slip_slot = std::numeric_limits<std::int32_t>::min();
  std::vector<std::pair<const Expression*, std::pair<int, int>>>* kink_pairs = nullptr;

  // Slots are numbered later (constants before temporaries): here constants are -(k+1) - 1e6
  // and temporaries t >= 0 indexes into pending; states and parameters are final.
  static constexpr std::int32_t const_base = -1000000;
  static constexpr std::int32_t none = std::numeric_limits<std::int32_t>::min();  // no operand b
  explicit Compiler(const FileContents& f) : fc(f) {
    prog.num_params = static_cast<int>(f.params.size());
    prog.num_states = static_cast<int>(f.states.size());
  }
  int np() const { return prog.num_params; }
  int inputs() const { return prog.num_params + prog.num_states; }

  std::int32_t constant(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const auto [it, fresh] = constant_slot.emplace(bits, static_cast<std::int32_t>(prog.constants.size()));
    if (fresh) prog.constants.push_back(v);
    return const_base - it->second;
  }
  bool depends(std::int32_t s) const {
    if (s <= const_base) return false;
    if (s >= 0 && s < inputs()) return s >= np();
    return temp_depends[static_cast<std::size_t>(-(s + 1))];
  }
  std::int32_t emit(FileOp op, std::int32_t a, std::int32_t b = none) {
    const auto key = std::make_tuple(static_cast<int>(op), a, b);
    const auto it = cse.find(key);
    if (it != cse.end()) return it->second;
    pending.push_back({op, {a, b}});
    temp_depends.push_back(depends(a) || (b != none && depends(b)));
    const std::int32_t s = -static_cast<std::int32_t>(pending.size());  // temporaries: -1, -2, ...
    cse.emplace(key, s);
    return s;
  }
  /// The slot of the tree of e below `root`. Operands are compiled before their operation and
  /// left before right, and a definition where it is first used (then its slot is reused), as a
  /// recursive descent would; the walk keeps its own stack (a tree may be as deep as a flat sum is
  /// long, a definition may use one that uses another, ..., down a chain as long as the file).
  std::int32_t compile(const Expression& e, int root) {
    struct Step {
      const Expression* e;
      int node;
      int def = -1;          ///< >= 0: the value on top of `values` is this definition's
      bool operands = false; ///< the operands' slots are on `values`: emit the operation
    };
    std::vector<Step> todo = {{&e, root}};
    std::vector<std::int32_t> values;
    auto pop = [&values] {
      const std::int32_t v = values.back();
      values.pop_back();
      return v;
    };
    while (!todo.empty()) {
      const Step step = todo.back();
      todo.pop_back();
      if (step.def >= 0) {
        def_slot.emplace(step.def, values.back());
        continue;
      }
      const Node& n = fc.arena.nodes[static_cast<std::size_t>(step.node)];
      if (!n.args.empty() && !step.operands) {
        todo.push_back({step.e, step.node, -1, true});
        for (auto a = n.args.rbegin(); a != n.args.rend(); ++a) todo.push_back({step.e, *a});
        continue;
      }
      switch (n.kind) {
        case Kind::number: values.push_back(constant(n.value)); break;
        case Kind::neg: values.push_back(emit(FileOp::neg, pop())); break;
        case Kind::binary: {
          const std::int32_t b = pop(), a = pop();
          const FileOp op = n.op == '+' ? FileOp::add : n.op == '-' ? FileOp::sub : n.op == '*' ? FileOp::mul
                          : n.op == '/' ? FileOp::div : FileOp::pow;
          values.push_back(emit(op, a, b));
          break;
        }
        case Kind::call: {
          static const std::map<std::string, FileOp> ops = {
              {"abs", FileOp::abs},   {"sign", FileOp::sign}, {"exp", FileOp::exp},
              {"log", FileOp::log},   {"sqrt", FileOp::sqrt}, {"pow", FileOp::pow},
              {"sin", FileOp::sin},   {"cos", FileOp::cos},   {"tan", FileOp::tan},
              {"tanh", FileOp::tanh}, {"atan", FileOp::atan}, {"min", FileOp::min},
              {"max", FileOp::max}};
          const FileOp op = ops.at(n.name);
          const std::int32_t b = n.args.size() > 1 ? pop() : none;
          const std::int32_t a = pop();
          if ((op == FileOp::abs || op == FileOp::sign) && kinks && depends(a))
            kinks->push_back({step.e, n.args[0]});
          if ((op == FileOp::min || op == FileOp::max) && kink_pairs && (depends(a) || depends(b)))
            kink_pairs->push_back({step.e, {n.args[0], n.args[1]}});
          values.push_back(emit(op, a, b));
          break;
        }
        case Kind::name: {
          if (n.name == "pi") {
            values.push_back(constant(3.14159265358979323846));
            break;
          }
          const Symbol& s = fc.symbols.at(n.name);
          if (s.kind == SymbolKind::parameter) {
            values.push_back(s.index);
          } else if (s.kind == SymbolKind::state) {
            values.push_back(np() + s.index);
          } else if (s.kind == SymbolKind::force) {
            values.push_back(force(s.index));
          } else if (s.kind == SymbolKind::slip) {
            if (slip_slot == none) throw std::logic_error("the slip direction outside a kinetic force");
            values.push_back(slip_slot);
          } else if (const auto it = def_slot.find(s.index); it != def_slot.end()) {
            values.push_back(it->second);
          } else {
            const Definition& d = fc.defs[static_cast<std::size_t>(s.index)];
            todo.push_back({nullptr, -1, s.index});
            todo.push_back({&d.expr, d.expr.root});
          }
          break;
        }
      }
    }
    return values.back();
  }
  std::int32_t output(std::int32_t s) {
    prog.outputs.push_back(s);
    return s;
  }
  /// Contact c's friction force (see `forces`).
  std::int32_t force(int c) {
    if (forces == Forces::inputs) return inputs() - static_cast<int>(fc.contacts.size()) + c;
    if (forces == Forces::none) throw std::logic_error("a friction force in a program without forces");
    const auto it = force_slot.find(c);
    if (it != force_slot.end()) return it->second;
    const Contact& k = fc.contacts[static_cast<std::size_t>(c)];
    // The kinks of a kinetic force are not switching functions: a mode uses it at fixed s, smooth
    // (its kink at v_r = 0 is the contact's own event).
    auto* saved = kinks;
    auto* saved_pairs = kink_pairs;
    kinks = nullptr;
    kink_pairs = nullptr;
    slip_slot = emit(FileOp::sign, compile(k.relative_velocity, k.relative_velocity.root));
    const std::int32_t slot = compile(k.kinetic_force, k.kinetic_force.root);
    slip_slot = none;
    kinks = saved;
    kink_pairs = saved_pairs;
    force_slot.emplace(c, slot);
    return slot;
  }
  /// Renumber: constants after the inputs, temporaries after the constants.
  FileProgram finish() {
    const int c0 = inputs();
    const int t0 = c0 + static_cast<int>(prog.constants.size());
    auto final_slot = [&](std::int32_t s) -> std::int32_t {
      if (s == none) return -1;
      if (s <= const_base) return c0 + (const_base - s);
      if (s < 0) return t0 + (-s - 1);
      return s;
    };
    for (const auto& [op, ab] : pending) prog.code.push_back({op, final_slot(ab.first), final_slot(ab.second)});
    for (auto& o : prog.outputs) o = final_slot(o);
    return prog;
  }
};

inline std::vector<double> run(const FileProgram& prog, const double* p, const double* w) {
  return eval_file_program_at(prog, p, w);  // a copy: the checks hold two results at once
}
}  // namespace stickslip::models::file_detail
