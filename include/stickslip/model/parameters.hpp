// Models and their parameter points: what a model is called, its states, its parameters (names,
// units, defaults, valid ranges), and an immutable, validated point of its parameter space.
//
// A model (model/concept.hpp says what one must provide; models/ holds the library) is seen from
// outside through two value types:
//   Model       the model by name with its options (e.g. belt_chain, blocks=5, friction=lugre_vd):
//               its description (ModelInfo) and its analyses (model/model_concept.hpp). A handle:
//               copies share one immutable model.
//   Parameters  one point of the model's parameter space, validated on construction; with()
//               returns a validated copy. Sweeps build one per point, so parallel work needs no
//               locks.
// Parameters() is the default model's defaults: the paper's belt oscillator with LuGre friction
// at Table 1 (docs/model.md), so code written for the paper reads as before.
//
// Ranges: each parameter has an interval [min, max] whose ends may be open or infinite, and
// a model may add relations between parameters (e.g. F_S >= F_C). Every value must be finite.
// A failed check throws ParameterError naming the parameter, its value and what is allowed.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stickslip/core/error.hpp"

namespace stickslip {

/// One parameter of a model.
struct ParameterInfo {
  std::string name;         ///< identifier in CLI, config files, CSV and JSON
  std::string unit;         ///< SI unit ("1" for dimensionless)
  std::string description;  ///< what it is
  double default_value = 0;  ///< the value of the model's defaults, in `unit`
  double min = -std::numeric_limits<double>::infinity();  ///< lower end of the range (-inf: none)
  double max = std::numeric_limits<double>::infinity();   ///< upper end of the range (inf: none)
  bool min_open = false;    ///< min itself excluded (m > 0 rather than m >= 0)
  bool max_open = false;    ///< max itself excluded
  std::vector<std::string> aliases;  ///< other accepted spellings (v_belt for vb)
};

/// A relation between parameters, checked after the ranges (e.g. Fs >= Fc). `holds` sees every
/// value of the point; `allowed` says what is allowed in the words of a message ("Fs >= Fc =
/// 1 N"); the failure is blamed on parameter `param`.
struct ParameterConstraint {
  std::size_t param = 0;                                        ///< the parameter blamed
  std::function<bool(std::span<const double>)> holds;           ///< whether the point satisfies it
  std::function<std::string(std::span<const double>)> allowed;  ///< what is allowed, as text
};

/// The parameters of a model, in their order.
class ParameterSet {
 public:
  ParameterSet() = default;
  /// The parameters in their order, and the relations checked after their ranges.
  ParameterSet(std::vector<ParameterInfo> params, std::vector<ParameterConstraint> constraints = {});

  std::size_t size() const { return params_.size(); }  ///< the number of parameters
  /// Parameter i. @throws std::out_of_range for i >= size().
  const ParameterInfo& info(std::size_t i) const { return params_.at(i); }
  const std::vector<ParameterInfo>& infos() const { return params_; }  ///< every parameter, in order
  /// The relations between parameters.
  const std::vector<ParameterConstraint>& constraints() const { return constraints_; }

  /// The index of a name or alias, if any.
  std::optional<std::size_t> find(std::string_view name) const;
  /// @throws InputError naming the unknown name and listing the valid ones.
  std::size_t index(std::string_view name) const;
  /// "m > 0 kg", "sigma1 >= 0 N*s/m", "a finite number" (the range of parameter i as text).
  std::string range_text(std::size_t i) const;
  /// Comma-separated names, in order (for messages).
  std::string names() const;
  /// The default values, in order.
  std::vector<double> defaults() const;

  /// Every value finite and in its range, then every constraint. `context` (may be empty) is
  /// prefixed to the message. @throws ParameterError.
  void validate(std::span<const double> values, std::string_view context = {}) const;
  /// The range of parameter i alone (no constraints). @throws ParameterError.
  void validate_one(std::size_t i, double value, std::string_view context = {}) const;

 private:
  std::vector<ParameterInfo> params_;
  std::vector<ParameterConstraint> constraints_;
};

/// One component of the state vector.
struct StateInfo {
  std::string name;  ///< e.g. "x", "y_2"
  std::string unit;  ///< e.g. "m/s"
  /// The index of the state that is this one's time derivative (x -> y = dx/dt), or -1. Where it
  /// is known, the extremes of this state are located at that state's zeros.
  int rate = -1;
};

/// Switching functions: where the vector field has a kink. A contact's switching function is its
/// relative velocity v_r (sticking is v_r = 0); a kink is any other surface of non-smoothness
/// (e.g. the edges of the elasto-plastic model's stick region). The integrator lands on both.
enum class SwitchingKind { contact, kink };

/// One switching function g_i of a model.
struct SwitchingInfo {
  std::string name;  ///< e.g. "v_r", "v_r_3"
  std::string unit;  ///< e.g. "m/s"
  SwitchingKind kind = SwitchingKind::contact;  ///< a contact's relative velocity, or a kink
  /// For a contact whose relative velocity is v_b - w[c] (the belt models): c, so that its
  /// extremes follow from the state's; -1 if not of that form.
  int velocity_state = -1;
};

/// A model's option as chosen (e.g. {"blocks", "5"}), and the options a model accepts.
struct ModelOption {
  std::string name;                  ///< the key, e.g. "blocks"
  std::string description;           ///< what it chooses
  std::string default_value;         ///< the value when the option is not given
  std::vector<std::string> choices;  ///< empty: any value the model accepts (e.g. an integer)
};

/// The forcing of a non-autonomous model (a forced oscillator, docs/model_files.md "Time"): its
/// field depends on the time t with a period T(p), and it is integrated as the autonomous field of
/// (w, t) with dt/dt = 1, the time the state `time_state` (the last one). The analyses of periodic
/// responses (the cycles of a forced model, periodic.md "Forced responses") fix the period to T
/// and drop that state from the Floquet spectrum.
struct ForcingInfo {
  int time_state = -1;      ///< the state that is the time t
  std::string period_text;  ///< how T is written (e.g. "2*pi/eta"), for messages and metadata
  /// T(p); with `which` < the parameter count, also dT/dp_which into *derivative.
  std::function<double(const double* p, std::size_t which, double* derivative)> period;
};

/// Everything a model says about itself.
struct ModelInfo {
  std::string name;                 ///< registry name, e.g. "belt_chain"
  std::string description;          ///< one line
  std::vector<std::pair<std::string, std::string>> options;  ///< as chosen, in the model's order
  std::vector<ModelOption> option_info;  ///< every option the model accepts
  std::vector<StateInfo> states;    ///< the state components, in order
  std::shared_ptr<const ParameterSet> parameters;  ///< the parameters (shared by the model's points)
  std::vector<SwitchingInfo> switching;  ///< the switching functions, contacts first
  /// Set for a forced model (ForcingInfo); empty for an autonomous one.
  std::optional<ForcingInfo> forcing;
  int dim() const { return static_cast<int>(states.size()); }  ///< the state dimension n
  bool forced() const { return forcing.has_value(); }  ///< whether the model is forced
  /// The state index of a name. @throws InputError listing the state names.
  int state_index(std::string_view name) const;
};

/// Why a forced model has no equilibrium (one line naming its period): the message of every
/// command that needs one.
std::string forced_equilibrium_obstacle(const ModelInfo& info);

class ModelConcept;  // the analyses of a model, type-erased (model/model_concept.hpp)
class Parameters;

/// A model by name with its options (see the file comment). Model() is the default model.
class Model {
 public:
  Model();
  /// The model that `impl` implements (make_model<M>, model_impl.hpp, builds one).
  explicit Model(std::shared_ptr<const ModelConcept> impl);

  const ModelInfo& info() const;  ///< what the model says about itself
  const std::string& name() const { return info().name; }  ///< the registry name
  const ParameterSet& parameter_set() const { return *info().parameters; }  ///< its parameters
  int dim() const { return info().dim(); }  ///< the state dimension n
  Parameters defaults() const;  ///< the point of every parameter's default value
  /// A validated point. @throws ParameterError.
  Parameters parameters(std::vector<double> values) const;

  const ModelConcept& impl() const { return *impl_; }  ///< the model's analyses (model_concept.hpp)
  const std::shared_ptr<const ModelConcept>& handle() const { return impl_; }  ///< the shared impl()
  /// The same model: the same name and options.
  bool same_as(const Model& other) const;
  /// "belt_chain(blocks=5, friction=lugre)", or the bare name without options.
  std::string label() const;

 private:
  std::shared_ptr<const ModelConcept> impl_;
};

/// An immutable, validated point of a model's parameter space (see the file comment).
class Parameters {
 public:
  /// The default model's defaults (the paper's Table 1).
  Parameters();
  /// @throws ParameterError if a value is out of its range.
  Parameters(Model model, std::vector<double> values);

  const Model& model() const { return model_; }  ///< the model the point belongs to
  const ParameterSet& set() const { return model_.parameter_set(); }  ///< the model's parameters
  std::size_t size() const { return values_.size(); }  ///< the number of values
  const std::vector<double>& values() const { return values_; }  ///< the values, in the set's order
  const double* data() const { return values_.data(); }  ///< values() as the array models read

  double operator[](std::size_t i) const { return values_[i]; }  ///< the value of parameter i
  /// The value of a name or alias. @throws InputError for an unknown name.
  double operator[](std::string_view name) const { return values_[index(name)]; }
  /// The value of a name or alias. @throws InputError for an unknown name.
  double operator[](const char* name) const { return (*this)[std::string_view(name)]; }
  /// The index of a name or alias. @throws InputError for an unknown name.
  std::size_t index(std::string_view name) const { return set().index(name); }
  const std::string& name(std::size_t i) const { return set().info(i).name; }  ///< parameter i's name

  /// A validated copy with one value changed. @throws InputError.
  Parameters with(std::size_t i, double value) const;
  /// The same, the value named by a name or alias. @throws InputError.
  Parameters with(std::string_view name, double value) const { return with(index(name), value); }
  /// The same, the value named by a name or alias. @throws InputError.
  Parameters with(const char* name, double value) const { return with(std::string_view(name), value); }

 private:
  Model model_;
  std::vector<double> values_;
};

}  // namespace stickslip
