// The registry of models by name: what the CLI's --model NAME --model-option KEY=VALUE, a config
// file's [model] table and Python's stickslip.Model(name, **options) resolve to.
//
// Structural models, each with any friction law of the library (option friction=NAME):
//   belt        the paper's single block on the belt (models/belt.hpp); friction=lugre is the
//               default model, the paper's
//   belt_chain  N identical blocks coupled by springs kc, each with its own contact (option
//               blocks=N, models/belt_chain.hpp)
// Friction laws: lugre, lugre_vd, dahl, elastoplastic (models/*.hpp, docs/models.md).
// A model of one's own joins with register_model (make_model<M>, model_impl.hpp, builds it).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// A model's options as KEY=VALUE pairs, in order.
using ModelOptions = std::vector<std::pair<std::string, std::string>>;

/// A registered structural model.
struct ModelEntry {
  std::string name;                  ///< the registry name, e.g. "belt_chain"
  std::string description;           ///< one line
  std::vector<ModelOption> options;  ///< the options it accepts, with their defaults
  /// Builds the model from options already checked against `options` (unknown keys rejected,
  /// defaults filled in, in the order of `options`). @throws InputError for a bad value.
  std::function<Model(const ModelOptions&)> make;
};

/// A friction law of the library.
struct FrictionLawInfo {
  /// @var FrictionLawInfo::name
  /// The registry name, e.g. "lugre".
  /// @var FrictionLawInfo::description
  /// One line.
  /// @var FrictionLawInfo::source
  /// The citation of the law's source.
  std::string name, description, source;
  std::vector<ParameterInfo> parameters;  ///< its own parameters (main then shape)
};

/// Every registered model, in registration order (belt, belt_chain, then users').
const std::vector<ModelEntry>& registered_models();
/// Every friction law (lugre first: the default).
const std::vector<FrictionLawInfo>& friction_laws();

/// Add a model of one's own. @throws InputError if the name is taken.
void register_model(ModelEntry entry);

/// The model `name` with `options` (KEY=VALUE pairs; missing ones take their defaults).
/// @throws InputError for an unknown model (listing the valid ones), an unknown option (listing
/// the model's), a bad value (naming the allowed ones) or an option given twice.
Model make_model(std::string_view name, const ModelOptions& options = {});

/// The default model: belt with friction=lugre, the paper's (one shared instance).
const Model& default_model();

/// "KEY=VALUE" -> {KEY, VALUE}. @throws InputError naming the text (what: e.g. "--model-option").
std::pair<std::string, std::string> parse_model_option(const std::string& text,
                                                       std::string_view what = "--model-option");

}  // namespace stickslip
