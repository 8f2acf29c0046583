#include "stickslip/model/parameters.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip {

std::string format_double(double value) { return fmt::format("{}", value); }

ParameterSet::ParameterSet(std::vector<ParameterInfo> params,
                           std::vector<ParameterConstraint> constraints)
    : params_(std::move(params)), constraints_(std::move(constraints)) {}

std::optional<std::size_t> ParameterSet::find(std::string_view name) const {
  for (std::size_t i = 0; i < params_.size(); ++i)
    if (params_[i].name == name) return i;
  for (std::size_t i = 0; i < params_.size(); ++i)
    for (const std::string& a : params_[i].aliases)
      if (a == name) return i;
  return std::nullopt;
}

std::string ParameterSet::names() const {
  std::string out;
  for (const auto& p : params_) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

std::size_t ParameterSet::index(std::string_view name) const {
  if (const auto i = find(name)) return *i;
  throw InputError(fmt::format("unknown parameter '{}' (valid names: {})", name, names()));
}

std::string ParameterSet::range_text(std::size_t i) const {
  const ParameterInfo& p = params_.at(i);
  const std::string unit = (p.unit.empty() || p.unit == "1") ? "" : " " + p.unit;
  const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
  if (lo && hi)
    return fmt::format("{} {} {} {} {}{}", format_double(p.min), p.min_open ? "<" : "<=", p.name,
                       p.max_open ? "<" : "<=", format_double(p.max), unit);
  if (lo) return fmt::format("{} {} {}{}", p.name, p.min_open ? ">" : ">=", format_double(p.min), unit);
  if (hi) return fmt::format("{} {} {}{}", p.name, p.max_open ? "<" : "<=", format_double(p.max), unit);
  return "a finite number";
}

std::vector<double> ParameterSet::defaults() const {
  std::vector<double> v;
  for (const auto& p : params_) v.push_back(p.default_value);
  return v;
}

void ParameterSet::validate_one(std::size_t i, double value, std::string_view context) const {
  const std::string prefix = context.empty() ? std::string() : std::string(context) + ": ";
  const ParameterInfo& p = params_.at(i);
  if (!std::isfinite(value))
    throw ParameterError(i, fmt::format("{}parameter {} = {} is not finite (allowed: a finite number)",
                                        prefix, p.name, format_double(value)));
  const bool below = p.min_open ? !(value > p.min) : !(value >= p.min);
  const bool above = p.max_open ? !(value < p.max) : !(value <= p.max);
  if (below || above)
    throw ParameterError(i, fmt::format("{}parameter {} = {} is out of range (allowed: {})", prefix,
                                        p.name, format_double(value), range_text(i)));
}

void ParameterSet::validate(std::span<const double> v, std::string_view context) const {
  const std::string prefix = context.empty() ? std::string() : std::string(context) + ": ";
  if (v.size() != params_.size())
    throw InputError(fmt::format("{}{} parameter values given (allowed: {}, the model's {})", prefix,
                                 v.size(), params_.size(), names()));
  for (std::size_t i = 0; i < params_.size(); ++i)
    if (!std::isfinite(v[i])) validate_one(i, v[i], context);
  for (std::size_t i = 0; i < params_.size(); ++i) validate_one(i, v[i], context);
  for (const ParameterConstraint& c : constraints_)
    if (!c.holds(v))
      throw ParameterError(c.param, fmt::format("{}parameter {} = {} is out of range (allowed: {})",
                                                prefix, params_[c.param].name,
                                                format_double(v[c.param]), c.allowed(v)));
}

int ModelInfo::state_index(std::string_view wanted) const {
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i].name == wanted) return static_cast<int>(i);
  std::string names;
  for (const auto& s : states) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError(fmt::format("model {} has no state '{}' (its states: {})", name, wanted, names));
}

std::string forced_equilibrium_obstacle(const ModelInfo& info) {
  return fmt::format("model {} is forced (its field depends on the time t, with period {}): it has no "
                     "equilibrium; its periodic responses are cycles of that period (stickslip cycles "
                     "--from-simulation)", info.name, info.forcing ? info.forcing->period_text : "?");
}

Model::Model() : impl_(default_model().handle()) {}

Model::Model(std::shared_ptr<const ModelConcept> impl) : impl_(std::move(impl)) {}

const ModelInfo& Model::info() const { return impl_->info(); }

Parameters Model::defaults() const { return Parameters(*this, parameter_set().defaults()); }

Parameters Model::parameters(std::vector<double> values) const {
  return Parameters(*this, std::move(values));
}

bool Model::same_as(const Model& other) const {
  return impl_ == other.impl_ || (name() == other.name() && info().options == other.info().options);
}

std::string Model::label() const {
  std::string opts;
  for (const auto& [k, v] : info().options) opts += (opts.empty() ? "" : ", ") + k + "=" + v;
  return opts.empty() ? name() : name() + "(" + opts + ")";
}

Parameters::Parameters() : Parameters(Model(), Model().parameter_set().defaults()) {}

Parameters::Parameters(Model model, std::vector<double> values)
    : model_(std::move(model)), values_(std::move(values)) {
  model_.parameter_set().validate(values_);
}

Parameters Parameters::with(std::size_t i, double value) const {
  std::vector<double> v = values_;
  v.at(i) = value;
  return Parameters(model_, std::move(v));
}

}  // namespace stickslip
