// The analyses of a model behind one interface (type erasure): what the CLI, the Python package
// and the convenience functions of every algorithm header call, so that they work for every model.
//
// ModelImpl<M> (model_impl.hpp) implements this interface for a model type M by instantiating the
// templated algorithms (the generic:: functions of each algorithm header) on M: inside, everything
// is templates, so the vector field is inlined into the integrator's stages and nothing is slower
// than code written for one model. The registry (registry.hpp) builds Models by name; a user's
// own C++ model becomes a Model with make_model<M>(...) (model_impl.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

// The results and options of the algorithms (defined in their headers).
struct LinearAnalysis;
struct HopfScan;
struct HopfPoint;
struct HopfOptions;
struct ParamRange;
struct LyapunovOptions;
template <int N>
struct FirstLyapunov;
struct HopfCurve;
struct HopfCurveOptions;
struct StabilityChart;
struct ChartOptions;
struct EigenTrack;
struct IntegrateOptions;
struct IntegrationResult;
struct SampleTable;
struct StepView;
struct AttractorOptions;
struct SimulationResult;
struct CycleOptions;
struct CycleRun;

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
  /// Characteristic-polynomial coefficients at the equilibrium (assumed to exist).
  virtual Eigen::VectorXd coefficients(const Parameters& p) const = 0;

  // Linear analysis and Hopf points.
  virtual LinearAnalysis analyze(const Parameters& p) const = 0;
  virtual double hopf_function(const Parameters& p, std::size_t which, double value) const = 0;
  virtual HopfPoint hopf_candidate(const Parameters& p, std::size_t which, double value) const = 0;
  virtual HopfScan hopf_points(const Parameters& p, const ParamRange& r,
                               const HopfOptions& o) const = 0;
  virtual FirstLyapunov<-1> first_lyapunov(const Parameters& p, const LyapunovOptions& o) const = 0;
  virtual HopfCurve hopf_curve(const Parameters& p, const ParamRange& x, const ParamRange& y,
                               const std::array<double, 2>& seed,
                               const HopfCurveOptions& o) const = 0;
  virtual HopfCurve annotate_hopf_curve(const Parameters& p, const ParamRange& x,
                                        const ParamRange& y,
                                        const std::vector<std::array<double, 2>>& points,
                                        const HopfCurveOptions& o) const = 0;
  virtual std::vector<std::int8_t> region_map(const Parameters& p, const ParamRange& x,
                                              const ParamRange& y, std::size_t threads) const = 0;
  virtual StabilityChart stability_chart(const Parameters& p, const ParamRange& x,
                                         const ParamRange& y, const ChartOptions& o) const = 0;
  virtual EigenTrack track_eigenvalues(const Parameters& p, const ParamRange& r) const = 0;

  // Simulation.
  virtual IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                      double t_end, const IntegrateOptions& o,
                                      const std::function<bool(const StepView&)>& observer) const = 0;
  virtual SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                                    double t_end, const IntegrateOptions& o,
                                    const AttractorOptions& a) const = 0;
  virtual double spectral_radius(const Parameters& p, const Eigen::VectorXd& w) const = 0;

  // Periodic orbits.
  virtual CycleRun cycles(const Parameters& p, const std::string& param, double near,
                          const CycleOptions& o) const = 0;
};

}  // namespace stickslip
