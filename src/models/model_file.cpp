// Model files (models/file_model.hpp, docs/model_files.md): TOML read by toml++, expressions
// parsed by Boost.Spirit X3 into a small tree with source offsets, checked like a compiler (each
// mistake one InputError "FILE:LINE:COLUMN: ..."), compiled into FilePrograms with common
// subexpressions merged.
//
// Why Spirit X3 and not GiNaC or muparser: the checks need the column of every mistake (GiNaC's
// parser reports line 0, column 0 for every syntax error; muparser gives a position but no tree,
// and evaluates in double only), and the file's own association order is kept (GiNaC rewrites
// (F - k x) / m into a canonical sum), so a file computes what its author wrote. Derivatives come
// from the AD scalar types running the compiled program (file_model.hpp), not from symbolic
// differentiation.
//
// The reader's parts, one job each (src/models/model_file/): text.hpp (positions, messages, names
// and units), expression.hpp and grammar.cpp (the expression tree and its X3 grammar),
// contents.hpp and read.cpp (the TOML read into FileContents), checker.hpp (the checks),
// compiler.hpp (FilePrograms). This file puts them together: build() and the public functions.
#include "stickslip/models/file_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <toml++/toml.h>
#include <unordered_map>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/core/error.hpp"
#include "stickslip/core/input_text.hpp"
#include "stickslip/models/compiled_model.hpp"

#include "model_file/checker.hpp"
#include "model_file/compiler.hpp"

namespace stickslip::models {

namespace {

using namespace file_detail;

/// The contacts at the default parameters and the equilibrium guess w: a positive finite static
/// bound, finite kinetic forces in both directions, equations affine in each friction force and a
/// relative velocity affine in the state (the modes form W_SS and grad v_r from them:
/// model/contacts.hpp), each blamed at its own key.
void check_contacts(const FileContents& fc, const FilePrograms& progs, const std::vector<double>& p,
                    const std::vector<double>& w) {
  const std::size_t n = w.size(), nc = fc.contacts.size();
  const std::vector<double> bounds = run(progs.static_bounds, p.data(), nullptr);
  for (std::size_t c = 0; c < nc; ++c) {
    const Contact& k = fc.contacts[c];
    if (!(std::isfinite(bounds[c]) && bounds[c] > 0))
      fail(k.static_bound.origin, fmt::format("the static_bound of contact {} = \"{}\" is {} at the "
                                              "default parameters (allowed: a finite number > 0)",
                                              k.name, excerpt(k.static_bound.text), bounds[c]));
    for (double sgn : {1.0, -1.0}) {
      std::vector<double> in(w);
      in.push_back(sgn);
      const double f = run(progs.kinetic, p.data(), in.data())[c];
      if (!std::isfinite(f))
        fail(k.kinetic_force.origin, fmt::format("the kinetic_force of contact {} is {} at the default "
                                                 "parameters and the equilibrium guess for s = {} (the "
                                                 "value must be finite there)", k.name, f, sgn));
    }
  }
  using D = Dual<double, 1>;
  std::vector<D> slots, out(n);
  // d f / d F_c at F = 0 and at F = the bounds: equal for a field affine in the forces.
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> der[2];
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<D> in(n + nc);
      for (std::size_t i = 0; i < n; ++i) in[i] = D(w[i]);
      for (std::size_t j = 0; j < nc; ++j) in[n + j] = D(pass == 0 ? 0.0 : 1.3 * bounds[j]);
      in[n + c].der[0] = 1.0;
      eval_file_program(progs.field_forces, p.data(), in.data(), out.data(), slots);
      for (const D& o : out) der[pass].push_back(o.der[0]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!(std::abs(der[0][i] - der[1][i]) <= 1e-12 * (std::abs(der[0][i]) + std::abs(der[1][i])) + 1e-300) &&
          !(der[0][i] == der[1][i]))
        fail(fc.contacts[c].force_at,
             fmt::format("the equation of {} is not affine in the friction force '{}' of contact {} "
                         "(its derivative by {} is {} at {} = 0 and {} at {} = {}; allowed: f = f0 + b "
                         "{}, b independent of {})", fc.states[i], fc.contacts[c].force, fc.contacts[c].name,
                         fc.contacts[c].force, der[0][i], fc.contacts[c].force, der[1][i],
                         fc.contacts[c].force, 1.3 * bounds[c], fc.contacts[c].force, fc.contacts[c].force));
  }
  // grad v_r at the guess and at a point away from it: equal for a relative velocity affine in
  // the state.
  const std::vector<double> sc = run(progs.scales, p.data(), nullptr);
  std::vector<D> sw(static_cast<std::size_t>(progs.switching.outputs.size()));
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> der[2];
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<D> in(n);
      for (std::size_t j = 0; j < n; ++j) {
        const double step = std::isfinite(sc[j]) && sc[j] != 0 ? sc[j] : std::max(std::abs(w[j]), 1.0);
        in[j] = D(w[j] + (pass == 0 ? 0.0 : 0.37 * step));
      }
      in[i].der[0] = 1.0;
      eval_file_program(progs.switching, p.data(), in.data(), sw.data(), slots);
      for (std::size_t c = 0; c < nc; ++c) der[pass].push_back(sw[c].der[0]);
    }
    for (std::size_t c = 0; c < nc; ++c)
      if (!(std::abs(der[0][c] - der[1][c]) <= 1e-12 * (std::abs(der[0][c]) + std::abs(der[1][c])) + 1e-300) &&
          !(der[0][c] == der[1][c]))
        fail(fc.contacts[c].relative_velocity.origin,
             fmt::format("the relative_velocity of contact {} is not affine in the state (its "
                         "derivative by {} changes from {} to {}; allowed: a + sum_i b_i {}_i with "
                         "constant a, b)", fc.contacts[c].name, fc.states[i], der[0][c], der[1][c],
                         "state"));
  }
}

Model build(std::string_view text, const std::string& file, FileBackend backend,
            CompileReport* report) {
  FileContents fc = read_file(text, file);
  // Set-valued contacts: their relative velocities are the first switching functions (the
  // contacts); [model.switching] then holds kinks only.
  if (!fc.contacts.empty()) {
    for (const Switch& sw : fc.switches)
      if (sw.kind == SwitchingKind::contact)
        fail(sw.expr.origin, fmt::format("switching {} is a contact, but this file declares its "
                                         "contacts in [model.contacts] (a switching function "
                                         "here needs kind = \"kink\")", sw.name));
    std::vector<Switch> with_contacts;
    for (const Contact& c : fc.contacts)
      with_contacts.push_back({c.name, c.relative_velocity, c.scale, SwitchingKind::contact, c.unit});
    with_contacts.insert(with_contacts.end(), fc.switches.begin(), fc.switches.end());
    fc.switches = std::move(with_contacts);
    if (backend == FileBackend::compiled)
      fail(*fc.contacts_at, "[model.contacts] runs on the interpreter backend only (allowed: "
                            "backend = \"interpreter\"; the compiled backend has no contact modes)");
  }
  // Parse every expression (syntax errors first, in file order).
  auto parse = [&](Expression& e) { parse_expression(e, fc.arena); };
  for (auto& c : fc.contacts) {
    parse(c.relative_velocity);
    parse(c.static_bound);
    parse(c.kinetic_force);
  }
  for (auto& d : fc.defs) parse(d.expr);
  for (auto& e : fc.equations) parse(*e);
  for (auto& s : fc.switches) {
    parse(s.expr);
    if (s.scale) parse(*s.scale);
  }
  for (auto* v : {&fc.guess, &fc.initial, &fc.scales, &fc.continuation_scales})
    for (auto& e : *v)
      if (e) parse(*e);
  if (fc.stick_speed) parse(*fc.stick_speed);
  if (fc.forcing_period) parse(*fc.forcing_period);
  // Names, definitions, what depends on the state.
  Checker ck{fc};
  // The friction forces may enter the definitions and the equations only; s, the kinetic forces.
  ck.allow_force = true;
  for (std::size_t i = 0; i < fc.defs.size(); ++i) {
    ck.saw_force = false;
    fc.defs[i].uses_state = ck.check(fc.defs[i].expr, fc.defs[i].expr.root, static_cast<int>(i), false,
                                     "definition " + fc.defs[i].name);
    fc.defs[i].uses_force = ck.saw_force;
  }
  for (std::size_t i = 0; i < fc.states.size(); ++i)
    ck.check(*fc.equations[i], fc.equations[i]->root, -1, false, "the equation of " + fc.states[i]);
  ck.allow_force = false;
  for (const Contact& c : fc.contacts) {
    ck.check(c.static_bound, c.static_bound.root, -1, true, "the static_bound of contact " + c.name);
    ck.allow_slip = true;
    ck.check(c.kinetic_force, c.kinetic_force.root, -1, false, "the kinetic_force of contact " + c.name);
    ck.allow_slip = false;
  }
  for (const auto& s : fc.switches) {
    ck.check(s.expr, s.expr.root, -1, false, "switching " + s.name);
    if (s.scale) ck.check(*s.scale, s.scale->root, -1, true, "the scale of switching " + s.name);
  }
  const char* tables[] = {"[model.equilibrium]", "[model.initial]", "[model.scales]",
                          "[model.continuation_scales]"};
  int ti = 0;
  for (auto* v : {&fc.guess, &fc.initial, &fc.scales, &fc.continuation_scales}) {
    for (std::size_t i = 0; i < v->size(); ++i)
      if ((*v)[i]) ck.check(*(*v)[i], (*v)[i]->root, -1, true, std::string(tables[ti]) + " " + fc.states[i]);
    ++ti;
  }
  if (fc.stick_speed) ck.check(*fc.stick_speed, fc.stick_speed->root, -1, true, "[model] stick_speed");
  if (fc.forcing_period)
    ck.check(*fc.forcing_period, fc.forcing_period->root, -1, true, "[model.forcing] period");
  if (fc.forcing_period && fc.exact_equilibrium)
    fail(*fc.exact_equilibrium, "exact_equilibrium = true, but the model is forced ([model.forcing]): a "
                                "field that depends on time has no equilibrium");

  auto progs = std::make_shared<FilePrograms>();
  // The field, and the kinks it has.
  std::vector<std::pair<const Expression*, int>> kinks;
  std::vector<std::pair<const Expression*, std::pair<int, int>>> kink_pairs;
  {
    Compiler c(fc);
    c.kinks = &kinks;
    c.kink_pairs = &kink_pairs;
    for (auto& e : fc.equations) c.output(c.compile(*e, e->root));
    progs->field = c.finish();
  }
  // Switching functions: the declared ones, then each distinct kink (merged by the slot it gets
  // in the same program, so abs(vr) with vr declared adds nothing).
  std::vector<SwitchingInfo> sw_info;
  {
    Compiler c(fc);
    std::set<std::int32_t> seen;
    for (const auto& s : fc.switches) {
      const std::int32_t slot = c.compile(s.expr, s.expr.root);
      seen.insert(slot);
      c.output(slot);
      sw_info.push_back({s.name, s.unit, s.kind, -1});
      if (s.kind == SwitchingKind::contact) ++progs->contacts;
    }
    int k = 0;
    auto add_kink = [&](std::int32_t slot) {
      if (!seen.insert(slot).second) return;
      c.output(slot);
      sw_info.push_back({"kink_" + std::to_string(++k), "", SwitchingKind::kink, -1});
    };
    for (const auto& [e, node] : kinks) add_kink(c.compile(*e, node));
    for (const auto& [e, ab] : kink_pairs)
      add_kink(c.emit(FileOp::sub, c.compile(*e, ab.first), c.compile(*e, ab.second)));
    progs->switching = c.finish();
  }
  // Parameter-only expressions; a missing one is NaN here, filled in by the model (file_model.cpp).
  auto tail = [&](const std::vector<std::optional<Expression>>& v) {
    Compiler c(fc);
    for (const auto& e : v) c.output(e ? c.compile(*e, e->root) : c.constant(std::numeric_limits<double>::quiet_NaN()));
    return c.finish();
  };
  progs->guess = tail(fc.guess);
  progs->initial = tail(fc.initial);
  progs->scales = tail(fc.scales);
  progs->continuation_scales = tail(fc.continuation_scales);
  {
    Compiler c(fc);
    for (const auto& s : fc.switches)
      c.output(s.scale ? c.compile(*s.scale, s.scale->root) : c.constant(std::numeric_limits<double>::quiet_NaN()));
    for (std::size_t i = fc.switches.size(); i < sw_info.size(); ++i)
      c.output(c.constant(std::numeric_limits<double>::quiet_NaN()));
    progs->switching_scales = c.finish();
  }
  if (fc.stick_speed) {
    Compiler c(fc);
    c.output(c.compile(*fc.stick_speed, fc.stick_speed->root));
    progs->stick_speed = c.finish();
    progs->has_stick_speed = true;
  }
  if (fc.forcing_period) {
    Compiler c(fc);
    c.output(c.compile(*fc.forcing_period, fc.forcing_period->root));
    progs->period = c.finish();
    progs->time_state = fc.time_state;
  }
  // Set-valued contacts: the field with the friction forces as inputs, the kinetic forces with s
  // as input, the static bounds.
  const int nc = static_cast<int>(fc.contacts.size());
  if (nc > 0) {
    progs->set_valued = true;
    {
      Compiler c(fc);
      c.prog.num_states = static_cast<int>(fc.states.size()) + nc;
      c.forces = Compiler::Forces::inputs;
      for (auto& e : fc.equations) c.output(c.compile(*e, e->root));
      progs->field_forces = c.finish();
    }
    {
      Compiler c(fc);
      c.prog.num_states = static_cast<int>(fc.states.size()) + 1;
      c.forces = Compiler::Forces::none;
      c.slip_slot = c.inputs() - 1;
      for (const Contact& k : fc.contacts) c.output(c.compile(k.kinetic_force, k.kinetic_force.root));
      progs->kinetic = c.finish();
    }
    {
      Compiler c(fc);
      for (const Contact& k : fc.contacts) c.output(c.compile(k.static_bound, k.static_bound.root));
      progs->static_bounds = c.finish();
    }
  }

  // Finite at the defaults and the equilibrium guess: every definition, equation, switching
  // function, each blamed at its own expression.
  std::vector<double> p(fc.params.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = fc.params[i].default_value;
  std::vector<double> w = run(progs->guess, p.data(), nullptr);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!fc.guess[i]) {
      w[i] = 0.0;
      continue;
    }
    if (!std::isfinite(w[i]))
      fail(fc.guess[i]->origin, fmt::format("[model.equilibrium] {} = \"{}\" is {} at the default "
                                            "parameters", fc.states[i], excerpt(fc.guess[i]->text), w[i]));
  }
  {
    // One program for all of them: a program each would compile again every definition the
    // expression uses (quadratic in a chain of definitions); the values are the same.
    std::vector<std::pair<const Expression*, std::string>> checked;
    for (const auto& d : fc.defs) checked.emplace_back(&d.expr, "definition " + d.name);
    for (std::size_t i = 0; i < fc.states.size(); ++i)
      checked.emplace_back(&*fc.equations[i], "the equation of " + fc.states[i]);
    for (const auto& s : fc.switches) checked.emplace_back(&s.expr, "switching " + s.name);
    Compiler c(fc);
    for (const auto& [e, what] : checked) c.output(c.compile(*e, e->root));
    const std::vector<double> v = run(c.finish(), p.data(), w.data());
    for (std::size_t i = 0; i < checked.size(); ++i)
      if (!std::isfinite(v[i]))
        fail(checked[i].first->origin,
             fmt::format("{} = \"{}\" is {} at the default parameters and the equilibrium guess (the "
                         "value must be finite there)", checked[i].second,
                         excerpt(checked[i].first->text), v[i]));
  }

  if (nc > 0) check_contacts(fc, *progs, p, w);
  if (progs->forced()) {
    const double period = run(progs->period, p.data(), nullptr)[0];
    if (!(std::isfinite(period) && period > 0))
      fail(fc.forcing_period->origin,
           fmt::format("[model.forcing] period = \"{}\" is {} at the default parameters (allowed: a "
                       "finite number > 0)", excerpt(fc.forcing_period->text), period));
  }

  // exact_equilibrium: the guess must be an equilibrium at the defaults, by Newton's acceptance
  // test (model/concept.hpp: max |f_i| / scale_i below 1e-8).
  if (fc.exact_equilibrium) {
    progs->exact_equilibrium = true;
    const std::vector<double> f = run(progs->field, p.data(), w.data());
    const std::vector<double> sc = run(progs->scales, p.data(), nullptr);
    for (std::size_t i = 0; i < f.size(); ++i) {
      double s = std::isfinite(sc[i]) && sc[i] != 0 ? std::abs(sc[i]) : std::max(std::abs(w[i]), 1.0);
      if (!(std::abs(f[i]) / s < 1e-8))
        fail(*fc.exact_equilibrium,
             fmt::format("exact_equilibrium = true, but [model.equilibrium] is not an equilibrium "
                         "at the default parameters: d{}/dt = {} there (allowed: |d{}/dt| / scale "
                         "below 1e-8, the scale {})", fc.states[i], f[i], fc.states[i], s));
    }
  }

  auto info = std::make_shared<ModelInfo>();
  info->name = fc.name;
  info->description = fc.description.empty() ? "a model from the file " + file : fc.description;
  // The file and a hash of its text go into every output's metadata (the model's options), so a
  // result names the exact equations it came from. FNV-1a, 64 bits: an identity, not a signature.
  const std::uint64_t h = fnv1a64(text);
  info->options = {{"file", file}, {"text_fnv1a64", fmt::format("{:016x}", h)},
                   {"backend", to_string(backend)}};
  info->option_info = {{"file", "the model file", file, {}},
                       {"text_fnv1a64", "FNV-1a hash of the file's text (64 bits, hex)", "", {}},
                       {"backend", "how the file is evaluated", "interpreter", {"interpreter", "compiled"}}};
  for (std::size_t i = 0; i < fc.states.size(); ++i) {
    StateInfo s{fc.states[i], fc.units.empty() ? "" : fc.units[i], -1};
    // d(state)/dt = another state: that one is its rate (extremes are located at its zeros).
    const Node& root = fc.arena.nodes[static_cast<std::size_t>(fc.equations[i]->root)];
    if (root.kind == Kind::name) {
      const auto it = fc.symbols.find(root.name);
      if (it != fc.symbols.end() && it->second.kind == SymbolKind::state) s.rate = it->second.index;
    }
    info->states.push_back(s);
  }
  info->parameters = std::make_shared<const ParameterSet>(fc.params);
  info->switching = sw_info;
  if (progs->forced()) {
    ForcingInfo f;
    f.time_state = progs->time_state;
    f.period_text = fc.forcing_period->text;
    // T(p) by the program, dT/dp_which by running it in dual numbers (its derivative, exact).
    f.period = [programs = std::shared_ptr<const FilePrograms>(progs)](const double* pv, std::size_t which,
                                                                       double* derivative) {
      const FileProgram& prog = programs->period;
      if (!derivative || which >= static_cast<std::size_t>(prog.num_params))
        return eval_file_program_at(prog, pv)[0];
      using D = Dual<double, 1>;
      thread_local std::vector<D> slots;
      std::vector<D> pd(static_cast<std::size_t>(prog.num_params));
      for (std::size_t i = 0; i < pd.size(); ++i) pd[i] = D(pv[i]);
      pd[which].der[0] = 1.0;
      D out;
      eval_file_program(prog, pd.data(), static_cast<const D*>(nullptr), &out, slots);
      *derivative = out.der[0];
      return out.val;
    };
    info->forcing = std::move(f);
  }
  if (backend == FileBackend::compiled)
    return compile_file_model(std::move(info), std::move(progs), report);
  return make_file_model(std::move(info), std::move(progs));
}

}  // namespace

// Largest model file read: the shipped ones are a few kilobytes, a generated model with thousands
// of definitions a few hundred; this bounds what a wrong path can make the loader swallow.
constexpr std::size_t max_model_file_bytes = 16u << 20;

bool names_model_file(std::string_view name) {
  return name.size() > 5 && name.substr(name.size() - 5) == ".toml";
}

Model model_from_string(std::string_view text, std::string_view origin, FileBackend backend,
                        CompileReport* report) {
  return build(text, std::string(origin), backend, report);
}

Model load_model_file(const std::filesystem::path& file, FileBackend backend, CompileReport* report) {
  return build(read_text_file(file, "model file", max_model_file_bytes), file.string(), backend, report);
}

}  // namespace stickslip::models
