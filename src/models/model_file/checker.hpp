// The checks of a model file after reading (names resolved, definitions in order and without
// cycles, calls with the right argument counts, forces and the slip direction only where they
// belong, which expressions depend on the state), each mistake one InputError at its position.
// Internal to the model-file reader; included by src/models/model_file.cpp only.
#pragma once

#include <fmt/format.h>

#include <string>
#include <vector>

#include "contents.hpp"
#include "stickslip/core/error.hpp"

namespace stickslip::models::file_detail {

struct Checker {
  FileContents& fc;
  /// The expression being checked may use the contacts' friction forces (the equations and the
  /// definitions) / the slip direction s (a kinetic force); saw_force: it did use a force.
  bool allow_force = false, allow_slip = false;
  mutable bool saw_force = false;
  std::vector<std::string> valid_names() const {
    std::vector<std::string> v;
    for (const auto& [n, s] : fc.symbols) v.push_back(n);
    v.push_back("pi");
    return v;
  }
  const Node& node(int i) const { return fc.arena.nodes[static_cast<std::size_t>(i)]; }
  /// Resolve and check the tree of e below `root`. `def` >= 0: inside definition def (may use
  /// earlier ones). Returns whether it depends on the state. The nodes are visited in the order
  /// of the text (an explicit stack: a tree may be as deep as a flat sum is long), so the first
  /// mistake written is the one reported.
  bool check(const Expression& e, int root, int def, bool params_only, const std::string& where) {
    bool dep = false;
    std::vector<int> todo = {root};
    while (!todo.empty()) {
      const Node& n = node(todo.back());
      todo.pop_back();
      todo.insert(todo.end(), n.args.rbegin(), n.args.rend());
      if (n.kind == Kind::call) check_call(e, n, where);
      if (n.kind == Kind::name) dep = check_name(e, n, def, params_only, where) || dep;
    }
    return dep;
  }
  void check_call(const Expression& e, const Node& n, const std::string& where) const {
    const auto f = functions().find(n.name);
    if (f == functions().end()) {
      std::vector<std::string> names;
      for (const auto& [k, a] : functions()) names.push_back(k);
      const std::string near = nearest(n.name, names);
      fail(e.at_offset(n.offset), fmt::format("unknown function '{}' in {}{} (functions: {})", n.name,
                                              where, near.empty() ? "" : "; did you mean '" + near + "'?",
                                              join(names)));
    }
    if (static_cast<int>(n.args.size()) != f->second)
      fail(e.at_offset(n.offset), fmt::format("{} takes {} argument{}, not {}", n.name, f->second,
                                              f->second == 1 ? "" : "s", n.args.size()));
  }
  /// Whether the name depends on the state.
  bool check_name(const Expression& e, const Node& n, int def, bool params_only,
                  const std::string& where) const {
    if (n.name == "pi") return false;
    const auto s = fc.symbols.find(n.name);
    if (s == fc.symbols.end()) {
      if (n.name == "t")
        fail(e.at_offset(n.offset),
             fmt::format("{} uses the time 't', but the model is not forced: a field that depends on "
                         "time needs [model.forcing] period = \"...\" (the forcing period, e.g. "
                         "\"2*pi/eta\"; docs/model_files.md)", where));
      const std::vector<std::string> valid = valid_names();
      const std::string near = nearest(n.name, valid);
      fail(e.at_offset(n.offset),
           fmt::format("unknown name '{}' in {}{}", n.name, where,
                       near.empty() ? " (names: " + join(valid) + ")" : "; did you mean '" + near + "'?"));
    }
    const Symbol& sym = s->second;
    if (sym.kind == SymbolKind::state) {
      if (params_only)
        fail(e.at_offset(n.offset),
             sym.index == fc.time_state
                 ? fmt::format("{} may use parameters only, not the time 't' (it is evaluated "
                               "without a time)", where)
                 : fmt::format("{} may use parameters only, not the state '{}'", where, n.name));
      return true;
    }
    if (sym.kind == SymbolKind::force) {
      if (!allow_force)
        fail(e.at_offset(n.offset),
             fmt::format("{} may not use the friction force '{}' (only [model.equations] and "
                         "[model.definitions] may: the force is the contact's mode's)", where, n.name));
      saw_force = true;
      return true;
    }
    if (sym.kind == SymbolKind::slip) {
      if (!allow_slip)
        fail(e.at_offset(n.offset), fmt::format("{} may not use 's', the slip direction (only a "
                                                "contact's kinetic_force may)", where));
      return false;
    }
    if (sym.kind != SymbolKind::definition) return false;  // a parameter
    const Definition& d = fc.defs[static_cast<std::size_t>(sym.index)];
    if (d.uses_force && !allow_force)
      fail(e.at_offset(n.offset), fmt::format("{} may not use '{}', which depends on a friction "
                                              "force", where, n.name));
    if (d.uses_force) saw_force = true;
    if (def >= 0 && sym.index == def)
      fail(e.at_offset(n.offset), fmt::format("definition '{}' uses itself", n.name));
    if (def >= 0 && sym.index > def) {
      // A cycle if the later one uses this one (directly or through others), else an order error.
      const std::vector<int> path = chain(sym.index, def);
      if (!path.empty()) {
        std::vector<std::string> names = {fc.defs[static_cast<std::size_t>(def)].name};
        for (const int p : path) names.push_back(fc.defs[static_cast<std::size_t>(p)].name);
        fail(e.at_offset(n.offset), "cycle of definitions: " + chain_text(names));
      }
      fail(e.at_offset(n.offset),
           fmt::format("definition '{}' is used before it is defined (line {}); a definition may "
                       "use only the ones above it", n.name, d.key.line));
    }
    if (params_only && d.uses_state)
      fail(e.at_offset(n.offset), fmt::format("{} may use parameters only, and '{}' depends on the "
                                              "state{}", where, n.name,
                                              fc.time_state >= 0 ? " or the time" : ""));
    return d.uses_state;
  }
  /// A shortest chain of definitions from `from` to `target`, each using the next (breadth first
  /// over the definitions, with explicit queues: a chain may be as long as the file); empty if
  /// `from` does not reach `target`.
  std::vector<int> chain(int from, int target) const {
    std::vector<int> parent(fc.defs.size(), -2);  // -2: not reached; -1: the start
    std::deque<int> queue = {from};
    parent[static_cast<std::size_t>(from)] = -1;
    while (!queue.empty()) {
      const int d = queue.front();
      queue.pop_front();
      if (d == target) {
        std::vector<int> path;
        for (int p = d; p != -1; p = parent[static_cast<std::size_t>(p)]) path.push_back(p);
        std::reverse(path.begin(), path.end());
        return path;
      }
      std::vector<int> todo = {fc.defs[static_cast<std::size_t>(d)].expr.root};
      while (!todo.empty()) {
        const Node& n = node(todo.back());
        todo.pop_back();
        todo.insert(todo.end(), n.args.begin(), n.args.end());
        if (n.kind != Kind::name) continue;
        const auto s = fc.symbols.find(n.name);
        if (s == fc.symbols.end() || s->second.kind != SymbolKind::definition) continue;
        int& seen = parent[static_cast<std::size_t>(s->second.index)];
        if (seen != -2) continue;
        seen = d;
        queue.push_back(s->second.index);
      }
    }
    return {};
  }
  /// "u -> v -> u"; a long cycle with its middle left out.
  static std::string chain_text(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names.size() > 12 && i == 6) {
        s += fmt::format(" -> ... ({} more) ...", names.size() - 12);
        i = names.size() - 6;
      }
      s += (i == 0 ? "" : " -> ") + names[i];
    }
    return s;
  }
};
}  // namespace stickslip::models::file_detail
