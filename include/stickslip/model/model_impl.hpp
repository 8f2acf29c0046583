// ModelImpl<M>: the type-erased interface of model_concept.hpp implemented for a model type M by
// the templated algorithms, and make_model<M>(...) to turn a model of one's own into a Model that
// every function of the library (and the CLI's registry, registry.hpp) takes.
//
// Include this header in the one translation unit that instantiates a model (each model of the
// library has one in src/models/; a user's model, one in their project: examples/cpp/
// user_model.cpp): it pulls in every algorithm's templates.
#pragma once

#include <fmt/format.h>
#include <memory>
#include <string>
#include <utility>

#include "stickslip/bifurcation/chart_impl.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/integrate/attractor_impl.hpp"
#include "stickslip/integrate/integrate_impl.hpp"
#include "stickslip/linear/analysis.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

template <class M>
class ModelImpl final : public ModelConcept {
 public:
  explicit ModelImpl(M model) : model_(std::move(model)) {}
  const ModelInfo& info() const override { return model_.info(); }
  const M& model() const { return model_; }

  Eigen::VectorXd rhs(const Parameters& p, const Eigen::VectorXd& w) const override {
    check(p, w);
    Eigen::VectorXd f(model_.size());
    model_.rhs(p.data(), w.data(), f.data());
    return f;
  }
  Eigen::MatrixXd jacobian(const Parameters& p, const Eigen::VectorXd& w) const override {
    check(p, w);
    return state_jacobian(model_, p.data(), w.data());
  }
  Eigen::VectorXd switching(const Parameters& p, const Eigen::VectorXd& w) const override {
    check(p, w);
    Eigen::VectorXd g(model_.switching_count());
    model_.switching(p.data(), w.data(), g.data());
    return g;
  }
  void contacts(const Parameters& p, const Eigen::VectorXd& w, Eigen::VectorXd& vr,
                Eigen::VectorXd& force) const override {
    check(p, w);
    int nc = 0;
    for (const SwitchingInfo& s : model_.info().switching)
      if (s.kind == SwitchingKind::contact) ++nc;
    vr.resize(nc);
    force.resize(nc);
    if constexpr (detail::HasContact<M>) {
      for (int c = 0; c < nc; ++c) model_.contact(p.data(), w.data(), c, vr[c], force[c]);
    } else {
      Eigen::VectorXd g(model_.switching_count());
      model_.switching(p.data(), w.data(), g.data());
      for (int c = 0; c < nc; ++c) {
        vr[c] = g[c];
        force[c] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  void sample_contacts(const Parameters& p, const SampleTable& s, Eigen::MatrixXd& vr,
                       Eigen::MatrixXd& force) const override {
    if (p.size() != model_.info().parameters->size()) check(p, Eigen::VectorXd(model_.size()));
    int nc = 0;
    for (const SwitchingInfo& sw : model_.info().switching)
      if (sw.kind == SwitchingKind::contact) ++nc;
    const Eigen::Index rows = Eigen::Index(s.size());
    vr.resize(rows, nc);
    force.resize(rows, nc);
    if constexpr (detail::HasSetValuedContacts<M>) {
      if (!s.modes.empty()) {
        integration::ContactModes<M> cm(model_, p.data(), state_scales(model_, p.data()));
        std::vector<ContactMode> m(static_cast<std::size_t>(nc)), last;
        std::vector<double> f(static_cast<std::size_t>(nc));
        for (Eigen::Index k = 0; k < rows; ++k) {
          const ContactMode* mk = s.modes_at(std::size_t(k));
          m.assign(mk, mk + nc);
          if (m != last) cm.set_modes(m);
          last = m;
          const StateVec<double, M::dim> w = s.state(std::size_t(k));
          cm.forces(w, f.data());
          for (int c = 0; c < nc; ++c) {
            vr(k, c) = cm.relative_velocity(w, c);
            force(k, c) = f[std::size_t(c)];
          }
        }
        return;
      }
    }
    Eigen::VectorXd v, fc;
    for (Eigen::Index k = 0; k < rows; ++k) {
      contacts(p, s.state(std::size_t(k)), v, fc);
      vr.row(k) = v.transpose();
      force.row(k) = fc.transpose();
    }
  }
  Eigen::VectorXd scales(const Parameters& p) const override {
    return state_scales(model_, p.data());
  }
  Eigen::VectorXd continuation_scales(const Parameters& p) const override {
    return stickslip::continuation_scales(model_, p.data());
  }
  Eigen::VectorXd initial_state(const Parameters& p) const override {
    return stickslip::initial_state(model_, p.data());
  }
  double stick_speed(const Parameters& p) const override { return model_.stick_speed(p.data()); }
  bool equilibrium(const Parameters& p, Eigen::VectorXd& w, std::string& why) const override {
    StateVec<double, M::dim> we(model_.size());
    EquilibriumSolve r;
    const bool ok = equilibrium_of(model_, p.data(), we.data(), nullptr, &r);
    w = we;
    why = r.message;
    return ok;
  }
  Eigen::VectorXd coefficients(const Parameters& p) const override {
    return generic::model_coefficients(model_, p.data());
  }

  LinearAnalysis analyze(const Parameters& p) const override {
    return generic::analyze(model_, p.data());
  }
  double hopf_function(const Parameters& p, std::size_t which, double value) const override {
    return generic::hopf_function(model_, p.data(), which, value);
  }
  HopfPoint hopf_candidate(const Parameters& p, std::size_t which, double value) const override {
    return generic::evaluate_hopf_candidate(model_, p.data(), which, value);
  }
  HopfScan hopf_points(const Parameters& p, const ParamRange& r,
                       const HopfOptions& o) const override {
    return generic::hopf_points(model_, p, r, o);
  }
  LyapunovResult first_lyapunov(const Parameters& p, const LyapunovOptions& o) const override {
    const Eigen::VectorXd w0 = generic::require_equilibrium(model_, p.data(),
                                                            "first Lyapunov coefficient");
    const StateVec<double, M::dim> w = w0;
    return to_dynamic(generic::first_lyapunov(model_, p.data(), w, o));
  }
  HopfCurve hopf_curve(const Parameters& p, const ParamRange& x, const ParamRange& y,
                       const std::array<double, 2>& seed, const HopfCurveOptions& o) const override {
    return generic::hopf_curve(model_, p, x, y, seed, o);
  }
  HopfCurve annotate_hopf_curve(const Parameters& p, const ParamRange& x, const ParamRange& y,
                                const std::vector<std::array<double, 2>>& points,
                                const HopfCurveOptions& o) const override {
    return generic::annotate_hopf_curve(model_, p, x, y, points, o);
  }
  std::vector<std::int8_t> region_map(const Parameters& p, const ParamRange& x, const ParamRange& y,
                                      std::size_t threads) const override {
    return generic::region_map(model_, p, x, y, threads);
  }
  StabilityChart stability_chart(const Parameters& p, const ParamRange& x, const ParamRange& y,
                                 const ChartOptions& o) const override {
    return generic::stability_chart(model_, p, x, y, o);
  }
  EigenTrack track_eigenvalues(const Parameters& p, const ParamRange& r) const override {
    return generic::track_eigenvalues(model_, p, r);
  }

  IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                              double t_end, const IntegrateOptions& o,
                              const std::function<bool(const StepView&)>& observer) const override {
    auto call = [&](const integration::StepViewT<M::dim>& v) {
      return integration::call_public_observer<M::dim>(observer, v);
    };
    return generic::integrate(model_, p.data(), w0, t0, t_end, o,
                              observer ? integration::ObserverRef<M::dim>::of(call)
                                       : integration::ObserverRef<M::dim>{});
  }
  SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                            double t_end, const IntegrateOptions& o,
                            const AttractorOptions& a) const override {
    return generic::simulate(model_, p.data(), w0, t0, t_end, o, a);
  }
  double spectral_radius(const Parameters& p, const Eigen::VectorXd& w) const override {
    check(p, w);
    return spectral_radius_of<M::dim>(state_jacobian(model_, p.data(), w.data()));
  }

  CycleRun cycles(const Parameters& p, const std::string& param, double near,
                  const CycleOptions& o) const override {
    return generic::cycles(model_, p, p.index(param), near, o);
  }

 private:
  void check(const Parameters& p, const Eigen::VectorXd& w) const {
    if (p.size() != model_.info().parameters->size())
      throw InputError(fmt::format("parameters of another model ({} values, {} has {})", p.size(),
                                   model_.info().name, model_.info().parameters->size()));
    if (w.size() != model_.size())
      throw InputError(fmt::format("state has {} components (allowed: {}, the states of {})",
                                   w.size(), model_.size(), model_.info().name));
  }
  M model_;
};

/// A Model (parameters.hpp) for a model type of one's own: every function of the library takes
/// it through Parameters (make_model<MyModel>(args...).defaults()).
template <class M, class... Args>
Model make_model(Args&&... args) {
  return Model(std::make_shared<const ModelImpl<M>>(M(std::forward<Args>(args)...)));
}

}  // namespace stickslip
