// A model file as read: its states, parameters, definitions, equations, switching functions and
// set-valued contacts, each expression parsed and placed (FILE:LINE:COL), and the symbols the
// expressions may name. Read by model_file/read.cpp from the TOML text; checked by Checker
// (model_file/checker.hpp) and compiled by Compiler (model_file/compiler.hpp). Internal to the
// model-file reader.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "expression.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip::models::file_detail {

enum class SymbolKind { parameter, state, definition, constant, force, slip };
struct Symbol {
  SymbolKind kind;
  int index = 0;
  Origin where;
};

struct Definition {
  std::string name;
  Expression expr;
  Origin key;
  bool uses_state = false;  ///< set by the check
  bool uses_force = false;  ///< depends on a contact's friction force (set by the check)
};


struct Switch {
  std::string name;
  Expression expr;
  std::optional<Expression> scale;
  SwitchingKind kind = SwitchingKind::contact;
  std::string unit;
};

/// A set-valued contact, [model.contacts.NAME] (model/contacts.hpp): its relative velocity
/// (affine in the state), its static bound (parameters only), its kinetic force for the slip
/// direction s = +-1, and the name its friction force has in the equations.
struct Contact {
  std::string name;
  Origin key;
  Expression relative_velocity, static_bound, kinetic_force;
  std::string force;
  Origin force_at;
  std::optional<Expression> scale;
  std::string unit;
};

struct FileContents {
  std::string file;
  std::string name, description;
  std::vector<std::string> states, units;
  std::vector<ParameterInfo> params;
  std::vector<Origin> param_origin;
  std::vector<Definition> defs;
  std::vector<std::optional<Expression>> equations, guess, initial, scales, continuation_scales;
  std::vector<Switch> switches;
  std::vector<Contact> contacts;
  std::optional<Origin> contacts_at;  ///< where [model.contacts] is written
  std::optional<Expression> stick_speed;
  std::optional<Origin> exact_equilibrium;  ///< where `exact_equilibrium = true` is written
  /// [model.forcing]: the forcing period (parameters only) and where the table is written; the
  /// time t is then the last state (equation 1, initial value 0, scale the period).
  std::optional<Expression> forcing_period;
  Origin forcing_at;
  int time_state = -1;
  std::map<std::string, Symbol> symbols;
  Arena arena;
};

/// The functions an expression may call and their argument counts.
const std::map<std::string, int>& functions();

/// Read the TOML text of a model file (`file` names it in messages). @throws InputError
/// "FILE:LINE:COL: ..." at the first mistake of structure, name, unit or syntax.
FileContents read_file(std::string_view text, const std::string& file);

}  // namespace stickslip::models::file_detail
