// The parameter tables of the library's friction laws and structures (docs/models.md).
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "stickslip/models/belt.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/coulomb.hpp"
#include "stickslip/models/dahl.hpp"
#include "stickslip/models/elastoplastic.hpp"
#include "stickslip/models/friction_law.hpp"
#include "stickslip/models/harmonic.hpp"

namespace stickslip::models {

namespace {
ParameterInfo nonnegative(std::string name, std::string unit, std::string description, double value,
                          std::vector<std::string> aliases = {}) {
  ParameterInfo p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.description = std::move(description);
  p.default_value = value;
  p.min = 0.0;
  p.aliases = std::move(aliases);
  return p;
}
ParameterInfo positive(std::string name, std::string unit, std::string description, double value,
                       std::vector<std::string> aliases = {}) {
  ParameterInfo p = nonnegative(std::move(name), std::move(unit), std::move(description), value,
                                std::move(aliases));
  p.min_open = true;
  return p;
}
}  // namespace

// Values: paper Table 1 with sigma1 = sqrt(1e5) (docs/model.md: the extracted table lost the
// root); vb = 1.75e-3 is the belt speed of the paper's Hopf study (Sec. 4.2, points S1-S3).
std::vector<ParameterInfo> block_parameters() {
  return {positive("m", "kg", "mass", 1.0, {"mass"}),
          positive("k", "N/m", "spring stiffness", 100.0, {"stiffness"})};
}

ParameterInfo belt_speed_parameter() {
  ParameterInfo p;
  p.name = "vb";
  p.unit = "m/s";
  p.description = "belt velocity";
  p.default_value = 1.75e-3;
  p.aliases = {"v_belt", "v_b"};
  return p;
}

ParameterInfo coupling_parameter() {
  return nonnegative("kc", "N/m", "coupling stiffness between neighbouring blocks", 20.0,
                     {"k_coupling"});
}

std::string belt_equilibrium_obstacle(double vb) {
  return fmt::format(
      "parameter vb = {} has no isolated sliding equilibrium (allowed: vb != 0 m/s; at vb = 0 "
      "every state at rest with k x = F(z) is an equilibrium, a continuum)",
      format_double(vb));
}

std::vector<ParameterInfo> lugre_main_parameters() {
  return {positive("sigma0", "N/m", "bristle stiffness", 1e5),
          nonnegative("sigma1", "N*s/m", "bristle damping", 316.22776601683796),
          nonnegative("sigma2", "N*s/m", "viscous damping", 0.4),
          positive("Fc", "N", "Coulomb friction force", 1.0, {"f_coulomb", "F_C"}),
          ParameterInfo{"Fs", "N", "static friction force", 1.5,
                        -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity(), false, false,
                        {"f_static", "F_S"}},
          positive("vs", "m/s", "Stribeck velocity", 1e-3, {"v_stribeck", "v_s"})};
}

ParameterInfo stribeck_exponent_parameter() {
  return positive("delta", "1", "Stribeck shape exponent", 1.0, {"stribeck_exponent"});
}

ParameterConstraint static_above_coulomb(std::size_t main) {
  const std::size_t fc = main + 3, fs = main + 4;
  return {fs, [fc, fs](std::span<const double> v) { return v[fs] >= v[fc]; },
          [fc](std::span<const double> v) { return fmt::format("Fs >= Fc = {} N", format_double(v[fc])); }};
}

StateInfo bristle_state(const std::string& suffix) { return {"z" + suffix, "m", -1}; }

std::vector<ParameterInfo> Dahl::main_parameters() {
  return {positive("sigma0", "N/m", "bristle (presliding) stiffness", 1e5),
          positive("Fc", "N", "Coulomb friction force", 1.0, {"f_coulomb", "F_C"}),
          nonnegative("sigma2", "N*s/m", "viscous damping", 0.4)};
}

std::vector<ParameterInfo> Dahl::shape_parameters() {
  return {positive("alpha", "1", "Dahl exponent (1: the classical model)", 1.0, {"dahl_exponent"})};
}

// The kinetic curve and the static level of the LuGre defaults (the paper's Table 1), so that
// friction=coulomb is the set-valued limit of the default lugre model (sigma0 -> inf).
std::vector<ParameterInfo> Coulomb::main_parameters() {
  return {nonnegative("sigma2", "N*s/m", "viscous damping", 0.4),
          positive("Fc", "N", "Coulomb (kinetic) friction force", 1.0, {"f_coulomb", "F_C"}),
          positive("Fs", "N", "static friction force (the bound of a stuck contact)", 1.5,
                   {"f_static", "F_S"}),
          nonnegative("vs", "m/s", "Stribeck velocity (0: constant kinetic level Fc)", 1e-3,
                      {"v_stribeck", "v_s"})};
}

std::vector<ParameterConstraint> Coulomb::constraints(std::size_t main, std::size_t) {
  const std::size_t fc = main + 1, fs = main + 2;
  return {{fs, [fc, fs](std::span<const double> v) { return v[fs] >= v[fc]; },
           [fc](std::span<const double> v) {
             return fmt::format("Fs >= Fc = {} N", format_double(v[fc]));
           }}};
}

std::vector<ParameterInfo> ElastoPlastic::shape_parameters() {
  return {stribeck_exponent_parameter(),
          positive("zba", "m", "breakaway displacement (edge of the stick region)", 7e-6,
                   {"z_ba"})};
}

std::vector<ParameterConstraint> ElastoPlastic::constraints(std::size_t main, std::size_t shape) {
  const std::size_t sigma0 = main, fc = main + 3, zba = shape + 1;
  return {static_above_coulomb(main),
          {zba, [=](std::span<const double> v) { return v[zba] < v[fc] / v[sigma0]; },
           [=](std::span<const double> v) {
             return fmt::format("zba < Fc / sigma0 = {} m", format_double(v[fc] / v[sigma0]));
           }}};
}

std::shared_ptr<const ModelInfo> harmonic_info(const ModelInfo& structure, std::size_t i_eta) {
  auto info = std::make_shared<ModelInfo>(structure);
  info->description += ", forced by F0 cos(eta t) on block 1";
  info->options.emplace_back("forcing", "harmonic");
  std::vector<ParameterInfo> params = structure.parameters->infos();
  params.push_back(ParameterInfo{"F0", "N", "amplitude of the harmonic force on block 1", 0.1,
                                 -std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::infinity(), false, false, {"force_amplitude"}});
  // The default frequency: the block's natural frequency sqrt(k / m) at the defaults (10 rad/s).
  params.push_back(positive("eta", "rad/s", "forcing frequency", 10.0, {"forcing_frequency"}));
  info->parameters = std::make_shared<const ParameterSet>(std::move(params), structure.parameters->constraints());
  const int n = structure.dim();
  info->states.push_back({"t", "s", -1});
  ForcingInfo forcing;
  forcing.time_state = n;
  forcing.period_text = "2*pi/eta";
  forcing.period = [i_eta](const double* p, std::size_t which, double* derivative) {
    return harmonic_period(p, i_eta, which, derivative);
  };
  info->forcing = std::move(forcing);
  return info;
}

}  // namespace stickslip::models
