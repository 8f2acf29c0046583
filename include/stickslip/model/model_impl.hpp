// ModelImpl<M>: the type-erased interface of model_concept.hpp implemented for a model type M, and
// make_model<M>(...) to turn a model of one's own into a Model that every function of the library
// (and the CLI's registry, registry.hpp) takes.
//
// What is compiled here, once per model type: FieldImpl<M>, the model's rhs in each scalar type
// of FieldScalars (field.hpp) behind the Field<N> that the analyses take (those are compiled once
// per state size, in the library); the integrator and the simulation, with the field inlined
// into every stage (integrate/integrate_impl.hpp); the staged region map of a chart, which
// records the model's arithmetic (bifurcation/region_map_impl.hpp).
//
// Include this header in the one translation unit that instantiates a model (each model of the
// library has one in src/models/; a user's model, one in their project: examples/cpp/
// user_model.cpp).
#pragma once

#include <array>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "stickslip/bifurcation/region_map_impl.hpp"
#include "stickslip/integrate/attractor_impl.hpp"
#include "stickslip/integrate/integrate_impl.hpp"
#include "stickslip/linear/analysis.hpp"
// The analyses' headers, so that the translation unit of a model of one's own can call every
// analysis on it (examples/cpp/user_model/user_model.cpp); their instantiations on the field are
// extern, so nothing of them is compiled here.
#include "stickslip/bifurcation/chart_impl.hpp"
#include "stickslip/bifurcation/cycles.hpp"
#include "stickslip/bifurcation/hopf.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"
#include "stickslip/bifurcation/lyapunov.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/model/field.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

namespace detail {
template <class M, class Sig>
void rhs_in(const M& m, const void* p, const void* w, void* f) {
  using S = typename Sig::Param;
  using T = typename Sig::State;
  m.rhs(static_cast<const S*>(p), static_cast<const T*>(w), static_cast<T*>(f));
}
template <class M, class... Sigs>
constexpr auto rhs_table(TypeList<Sigs...>) {
  return std::array<void (*)(const M&, const void*, const void*, void*), sizeof...(Sigs)>{
      &rhs_in<M, Sigs>...};
}
template <class M, class S>
bool equilibrium_in(const M& m, const void* p, void* w) {
  return equilibrium_of(m, static_cast<const S*>(p), static_cast<S*>(w));
}
template <class M, class... Ss>
constexpr auto equilibrium_table(TypeList<Ss...>) {
  return std::array<bool (*)(const M&, const void*, void*), sizeof...(Ss)>{
      &equilibrium_in<M, Ss>...};
}
template <class M, class S>
void coefficients_in(const M& m, const void* p, void* c) {
  using C = typename Field<field_size<M::dim>>::template Coefficients<S>;
  *static_cast<C*>(c) = generic::model_coefficients(m, static_cast<const S*>(p));
}
// In plain values the coefficients are one flattened piece of the model's code, as the Hopf
// scan's sample was when the scan was compiled per model: a scan and a chart's boundary spend
// their time here (10^4 samples in about 0.6 ms). The Dual versions run once per point found
// and are left to the inliner (flattened too, a chain model's unit took 36 s instead of 27 s).
template <class M>
[[gnu::flatten]] void coefficients_in_values(const M& m, const void* p, void* c) {
  coefficients_in<M, double>(m, p, c);
}
template <class M, class S>
constexpr auto coefficients_of() {
  if constexpr (std::is_same_v<S, double>)
    return &coefficients_in_values<M>;
  else
    return &coefficients_in<M, S>;
}
template <class M, class... Ss>
constexpr auto coefficients_table(TypeList<Ss...>) {
  return std::array<void (*)(const M&, const void*, void*), sizeof...(Ss)>{
      coefficients_of<M, Ss>()...};
}
template <class M, class S>
void coefficients_at_in(const M& m, const double* p, std::size_t which, const void* mu, void* c) {
  using C = typename Field<field_size<M::dim>>::template Coefficients<S>;
  *static_cast<C*>(c) = generic::model_coefficients_at(m, p, which, *static_cast<const S*>(mu));
}
template <class M>
[[gnu::flatten]] void coefficients_at_in_values(const M& m, const double* p, std::size_t which,
                                                const void* mu, void* c) {
  coefficients_at_in<M, double>(m, p, which, mu, c);
}
template <class M, class S>
constexpr auto coefficients_at_of() {
  if constexpr (std::is_same_v<S, double>)
    return &coefficients_at_in_values<M>;
  else
    return &coefficients_at_in<M, S>;
}
template <class M, class... Ss>
constexpr auto coefficients_at_table(TypeList<Ss...>) {
  return std::array<void (*)(const M&, const double*, std::size_t, const void*, void*),
                    sizeof...(Ss)>{coefficients_at_of<M, Ss>()...};
}
}  // namespace detail

/// The field of a model M as a Field<field_size<M::dim>> (field.hpp): each slot of FieldScalars
/// is M's templated rhs in those types, so the analyses compute what they would on M itself.
template <class M>
class FieldImpl final : public Field<field_size<M::dim>> {
  static constexpr int N = field_size<M::dim>;

 public:
  /// The field of `model`, which must outlive it (it keeps a reference).
  explicit FieldImpl(const M& model) : model_(model) {}
  FieldImpl(const FieldImpl&) = delete;
  FieldImpl& operator=(const FieldImpl&) = delete;

  const ModelInfo& info() const override { return model_.info(); }
  int size() const override { return model_.size(); }
  int switching_count() const override { return model_.switching_count(); }
  void switching(const double* p, const double* w, double* g) const override {
    model_.switching(p, w, g);
  }
  void switching_scales(const double* p, double* s) const override {
    model_.switching_scales(p, s);
  }
  std::string equilibrium_obstacle(const double* p) const override {
    if (model_.info().forced()) return forced_equilibrium_obstacle(model_.info());
    if constexpr (detail::ForcedType<M>) {
      (void)p;
      return forced_equilibrium_obstacle(model_.info());
    } else if constexpr (closed_form_equilibrium<M>) {
      return model_.equilibrium_obstacle(p);
    } else {
      StateVec<double, M::dim> w(model_.size());
      EquilibriumSolve r;
      return equilibrium_of(model_, p, w.data(), nullptr, &r) ? std::string() : r.message;
    }
  }
  void scales(const double* p, double* s) const override { model_.scales(p, s); }
  void continuation_scales(const double* p, double* s) const override {
    if constexpr (detail::HasContinuationScales<M>)
      model_.continuation_scales(p, s);
    else
      model_.scales(p, s);
  }
  void initial_state(const double* p, double* w) const override { model_.initial_state(p, w); }
  double stick_speed(const double* p) const override { return model_.stick_speed(p); }

 private:
  void rhs_slot(std::size_t slot, const void* p, const void* w, void* f) const override {
    static constexpr auto table = detail::rhs_table<M>(typename FieldScalars<N>::Rhs{});
    table[slot](model_, p, w, f);
  }
  bool equilibrium_slot(std::size_t slot, const void* p, void* w) const override {
    if (model_.info().forced()) return false;  // equilibrium_obstacle says why
    if constexpr (!detail::ForcedType<M>) {
      static constexpr auto table =
          detail::equilibrium_table<M>(typename FieldScalars<N>::Equilibrium{});
      return table[slot](model_, p, w);
    }
    return false;
  }
  // A forced model's coefficients (of the Jacobian at an equilibrium it does not have) are asked
  // for by no analysis: each refuses a forced model first (forced_equilibrium_obstacle).
  void coefficients_slot(std::size_t slot, const void* p, void* c) const override {
    if constexpr (detail::ForcedType<M>) {
      (void)slot, (void)p, (void)c;
      throw InputError(forced_equilibrium_obstacle(model_.info()));
    } else {
      static constexpr auto table =
          detail::coefficients_table<M>(typename FieldScalars<N>::Equilibrium{});
      table[slot](model_, p, c);
    }
  }
  void coefficients_at_slot(std::size_t slot, const double* p, std::size_t which, const void* mu,
                            void* c) const override {
    if constexpr (detail::ForcedType<M>) {
      (void)slot, (void)p, (void)which, (void)mu, (void)c;
      throw InputError(forced_equilibrium_obstacle(model_.info()));
    } else {
      static constexpr auto table =
          detail::coefficients_at_table<M>(typename FieldScalars<N>::OneParameter{});
      table[slot](model_, p, which, mu, c);
    }
  }
  const M& model_;
};

/// ContactField (model/contact_field.hpp) on the integrator's modes of M.
template <class M>
class ContactFieldImpl final : public ContactField {
 public:
  using Modes = integration::ContactModes<M>;  ///< the integrator's contact modes of M
  /// The contact fields of `model` (kept by reference) at the parameter values p.
  ContactFieldImpl(const M& model, std::vector<double> p) : model_(model) { set_parameters(p); }
  int size() const override { return model_.size(); }
  int contacts() const override { return modes_->count(); }
  void set_parameters(const std::vector<double>& p) override {
    p_ = p;
    std::vector<ContactMode> keep;
    if (modes_) keep = modes_->modes();
    modes_ = std::make_unique<Modes>(model_, p_.data(), state_scales(model_, p_.data()));
    if (!keep.empty()) modes_->set_modes(keep);
  }
  void set_modes(const std::vector<ContactMode>& m) override { modes_->set_modes(m); }
  void field(const double* w, double* f) const override { modes_->field_t(w, f); }
  void jacobian(const double* w, double* f, double* jac) const override {
    // Forward-mode passes of ad_chunk seeds through the mode's field (its stuck set's solve too).
    using D = Dual<double, ad_chunk>;
    const int n = model_.size();
    std::vector<D> wd(static_cast<std::size_t>(n)), fd(static_cast<std::size_t>(n));
    for (int c0 = 0; c0 < n; c0 += ad_chunk) {
      for (int i = 0; i < n; ++i) {
        wd[std::size_t(i)] = D(w[i]);
        if (i >= c0 && i < c0 + ad_chunk) wd[std::size_t(i)].der[std::size_t(i - c0)] = 1.0;
      }
      modes_->field_t(wd.data(), fd.data());
      for (int i = 0; i < n; ++i) {
        if (c0 == 0) f[i] = fd[std::size_t(i)].val;
        for (int j = 0; j < ad_chunk && c0 + j < n; ++j)
          jac[std::size_t(c0 + j) * std::size_t(n) + std::size_t(i)] = fd[std::size_t(i)].der[std::size_t(j)];
      }
    }
  }
  double relative_velocity(const double* w, int c) const override {
    return model_.relative_velocity(p_.data(), w, c);
  }
  void forces(const double* w, double* out) const override {
    StateVec<double, M::dim> x(model_.size());
    for (int i = 0; i < model_.size(); ++i) x[i] = w[i];
    modes_->forces(x, out);
  }
  double bound(int c) const override { return modes_->bound(c); }

 private:
  const M& model_;
  std::vector<double> p_;
  std::unique_ptr<Modes> modes_;
};

/// The type-erased interface of model_concept.hpp for a model type M (see the file comment);
/// make_model<M> wraps one in a Model.
template <class M>
class ModelImpl final : public ModelConcept {
 public:
  /// Owns `model`.
  explicit ModelImpl(M model) : model_(std::move(model)), field_(model_) {}
  ModelImpl(const ModelImpl&) = delete;
  ModelImpl& operator=(const ModelImpl&) = delete;
  const ModelInfo& info() const override { return model_.info(); }
  const M& model() const { return model_; }  ///< the model itself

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
    we.setConstant(std::numeric_limits<double>::quiet_NaN());  // NaN where no equilibrium is found
    if constexpr (!detail::ForcedType<M>) {
      if (!model_.info().forced()) {
        EquilibriumSolve r;
        const bool ok = equilibrium_of(model_, p.data(), we.data(), nullptr, &r);
        w = we;
        why = r.message;
        return ok;
      }
    }
    (void)p;
    w = we;
    why = forced_equilibrium_obstacle(model_.info());
    return false;
  }
  AnyField field() const override { return &field_; }
  std::vector<std::int8_t> region_map(const Parameters& p, const ParamRange& x, const ParamRange& y,
                                      std::size_t threads) const override {
    if constexpr (detail::ForcedType<M>) {
      (void)p, (void)x, (void)y, (void)threads;
      throw InputError(forced_equilibrium_obstacle(model_.info()));
    } else {
      return generic::region_map(model_, p, x, y, threads);
    }
  }
  IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                              double t_end, const IntegrateOptions& o,
                              const std::function<bool(const StepView&)>& observer) const override {
    auto call = [&](const integration::StepViewT<M::dim>& v) {
      return integration::call_public_observer<M::dim>(observer, v);
    };
    return generic::integrate(model_, p.data(), timed(w0, t0), t0, t_end, o,
                              observer ? integration::ObserverRef<M::dim>::of(call)
                                       : integration::ObserverRef<M::dim>{});
  }
  SimulationResult simulate(const Parameters& p, const Eigen::VectorXd& w0, double t0,
                            double t_end, const IntegrateOptions& o,
                            const AttractorOptions& a) const override {
    return generic::simulate(model_, p.data(), timed(w0, t0), t0, t_end, o, a);
  }
  double spectral_radius(const Parameters& p, const Eigen::VectorXd& w) const override {
    check(p, w);
    return spectral_radius_of<M::dim>(state_jacobian(model_, p.data(), w.data()));
  }
  std::unique_ptr<ContactField> contact_field(const Parameters& p) const override {
    if constexpr (detail::HasSetValuedContacts<M>) {
      check(p, Eigen::VectorXd(model_.size()));
      return std::make_unique<ContactFieldImpl<M>>(model_, p.values());
    } else {
      (void)p;
      return nullptr;
    }
  }

 private:
  /// w0 with a forced model's time state set to the start time t0 (the state is the time).
  Eigen::VectorXd timed(const Eigen::VectorXd& w0, double t0) const {
    Eigen::VectorXd w = w0;
    const auto& f = model_.info().forcing;
    if (f && f->time_state >= 0 && f->time_state < w.size()) w[f->time_state] = t0;
    return w;
  }
  void check(const Parameters& p, const Eigen::VectorXd& w) const {
    if (p.size() != model_.info().parameters->size())
      throw InputError(fmt::format("parameters of another model ({} values, {} has {})", p.size(),
                                   model_.info().name, model_.info().parameters->size()));
    if (w.size() != model_.size())
      throw InputError(fmt::format("state has {} components (allowed: {}, the states of {})",
                                   w.size(), model_.size(), model_.info().name));
  }
  M model_;
  FieldImpl<M> field_;  // refers to model_
};

/// A Model (parameters.hpp) for a model type of one's own: every function of the library takes
/// it through Parameters (make_model<MyModel>(args...).defaults()).
template <class M, class... Args>
Model make_model(Args&&... args) {
  return Model(std::make_shared<const ModelImpl<M>>(M(std::forward<Args>(args)...)));
}

}  // namespace stickslip
