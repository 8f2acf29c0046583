// A model behind one interface (type erasure): what the CLI, the Python package and the
// convenience functions of every algorithm header call, so that they work for every model.
//
// Two parts. The model's vector field as a Field<N> (field.hpp, N = 2, 3 or run-time), which the
// analyses of the equilibrium, Hopf points, l1, Hopf curves, charts, eigenvalue tracks and cycle
// branches take: they are compiled once per state size, in the library (with_field below picks
// the size). And what is compiled for each model type M, because its speed comes from the field
// inlined into the loop: the integrator and the simulation, and the staged region map of a chart.
// ModelImpl<M> (model_impl.hpp) implements both for M. The registry (registry.hpp) builds Models
// by name; a user's own C++ model becomes a Model with make_model<M>(...) (model_impl.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <variant>
#include <string>
#include <vector>

#include "stickslip/model/contact_field.hpp"
#include "stickslip/model/field.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

// The options and results of what is compiled per model (defined in their headers).
struct ParamRange;
struct IntegrateOptions;
struct IntegrationResult;
struct SampleTable;
struct StepView;
struct AttractorOptions;
struct SimulationResult;

class ModelConcept {
 public:
  virtual ~ModelConcept() = default;
  virtual const ModelInfo& info() const = 0;

  // Evaluation (outputs, Python, tests).
  virtual Eigen::VectorXd rhs(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  virtual Eigen::MatrixXd jacobian(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  virtual Eigen::VectorXd switching(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  /// Relative velocity and friction force of each contact at w.
  virtual void contacts(const Parameters& p, const Eigen::VectorXd& w, Eigen::VectorXd& vr,
                        Eigen::VectorXd& force) const = 0;
  /// The same for every sample of a run (rows: samples, columns: contacts). Where the samples
  /// carry contact modes (set-valued contacts), a stuck contact's force is its required force.
  virtual void sample_contacts(const Parameters& p, const SampleTable& samples, Eigen::MatrixXd& vr,
                               Eigen::MatrixXd& force) const = 0;
  virtual Eigen::VectorXd scales(const Parameters& p) const = 0;
  virtual Eigen::VectorXd continuation_scales(const Parameters& p) const = 0;
  virtual Eigen::VectorXd initial_state(const Parameters& p) const = 0;
  virtual double stick_speed(const Parameters& p) const = 0;
  /// The equilibrium; false (and `why`) where there is no isolated one.
  virtual bool equilibrium(const Parameters& p, Eigen::VectorXd& w, std::string& why) const = 0;

  /// The vector field, of the model's state size, for the analyses compiled once per size.
  virtual AnyField field() const = 0;
  /// The labels of a chart's grid (chart.hpp, region_map): staged on the model's own field.
  virtual std::vector<std::int8_t> region_map(const Parameters& p, const ParamRange& x,
                                              const ParamRange& y, std::size_t threads) const = 0;

  // Simulation.
  virtual IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                      double t_end, const IntegrateOptions& o,
                                      const std::function<bool(const StepView&)>& observer) const = 0;
  virtual SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                    double t_end, const IntegrateOptions& o,
                                    const AttractorOptions& a) const = 0;
  virtual double spectral_radius(const Parameters& p, const Eigen::VectorXd& w) const = 0;

  /// The fields of the contact modes at p (contact_field.hpp), for the hybrid cycles; null for a
  /// model without set-valued contacts.
  virtual std::unique_ptr<ContactField> contact_field(const Parameters& p) const = 0;
};

/// f(field) for the field of model m (a Field<2>, Field<3> or Field<Eigen::Dynamic>): the call of
/// an analysis compiled once per state size.
template <class F>
decltype(auto) with_field(const ModelConcept& m, F&& f) {
  return std::visit([&](const auto* field) -> decltype(auto) { return f(*field); }, m.field());
}
template <class F>
decltype(auto) with_field(const Model& m, F&& f) {
  return with_field(m.impl(), std::forward<F>(f));
}

}  // namespace stickslip
