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

/// The analyses of a model behind one interface (see the file comment); a Model is a handle to
/// one. Every Parameters argument must be a point of this model, every state of its size.
class ModelConcept {
 public:
  virtual ~ModelConcept() = default;
  virtual const ModelInfo& info() const = 0;  ///< what the model says about itself

  // Evaluation (outputs, Python, tests).
  /// The vector field f(w) = dw/dt at p. @throws InputError for another model's p or a w of the
  /// wrong size.
  virtual Eigen::VectorXd rhs(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  /// df/dw at w (row i, column j: d(dw_i/dt)/dw_j), by automatic differentiation.
  virtual Eigen::MatrixXd jacobian(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  /// The switching functions g_i(w) (ModelInfo::switching names them).
  virtual Eigen::VectorXd switching(const Parameters& p, const Eigen::VectorXd& w) const = 0;
  /// Relative velocity and friction force of each contact at w.
  virtual void contacts(const Parameters& p, const Eigen::VectorXd& w, Eigen::VectorXd& vr,
                        Eigen::VectorXd& force) const = 0;
  /// The same for every sample of a run (rows: samples, columns: contacts). Where the samples
  /// carry contact modes (set-valued contacts), a stuck contact's force is its required force.
  virtual void sample_contacts(const Parameters& p, const SampleTable& samples, Eigen::MatrixXd& vr,
                               Eigen::MatrixXd& force) const = 0;
  /// The physical scale of each state (tolerances, distances).
  virtual Eigen::VectorXd scales(const Parameters& p) const = 0;
  /// The scales of the collocation unknowns (the model's continuation_scales, else its scales).
  virtual Eigen::VectorXd continuation_scales(const Parameters& p) const = 0;
  /// The model's initial state.
  virtual Eigen::VectorXd initial_state(const Parameters& p) const = 0;
  /// A typical relative speed (the belt speed |v_b| of the library models); the default stick
  /// threshold is 1e-2 of it.
  virtual double stick_speed(const Parameters& p) const = 0;
  /// The equilibrium; false (and `why`) where there is no isolated one.
  virtual bool equilibrium(const Parameters& p, Eigen::VectorXd& w, std::string& why) const = 0;

  /// The vector field, of the model's state size, for the analyses compiled once per size.
  virtual AnyField field() const = 0;
  /// The labels of a chart's grid (chart.hpp, region_map): staged on the model's own field.
  virtual std::vector<std::int8_t> region_map(const Parameters& p, const ParamRange& x,
                                              const ParamRange& y, std::size_t threads) const = 0;

  // Simulation.
  /// Integrate from (t0, w0) to t_end; `observer` sees every step and returns false to stop (an
  /// empty one: never). What integrate() (integrate/integrator.hpp) calls.
  virtual IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                      double t_end, const IntegrateOptions& o,
                                      const std::function<bool(const StepView&)>& observer) const = 0;
  /// Integrate from (t0, w0) to t_end and classify the attractor: what simulate()
  /// (integrate/attractor.hpp) calls for an autonomous model.
  virtual SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                    double t_end, const IntegrateOptions& o,
                                    const AttractorOptions& a) const = 0;
  /// Spectral radius of the AD Jacobian at w [1/s] (stiffness estimate).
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
/// The same for the field of a Model.
template <class F>
decltype(auto) with_field(const Model& m, F&& f) {
  return with_field(m.impl(), std::forward<F>(f));
}

}  // namespace stickslip
