// A model's vector field behind a virtual interface, one per state size: what the analyses
// (equilibrium and spectrum, Hopf scan, l1, Hopf curves, chart boundaries, eigenvalue tracks,
// cycle branches) are compiled against, once for n = 2, 3 and a run-time n, instead of once per
// model (docs/architecture.md, "the instantiation rule").
//
// Field<N> is itself a model in the sense of model/concept.hpp, so the generic:: templates of
// the algorithm headers run on it unchanged. Its rhs is a template only at the surface: each of
// the finite set of scalar types the algorithms evaluate the field in (FieldScalars: double, the
// Dual numbers of the Jacobians, the nested Duals of l1 and of the Hopf curve's gradient) is one
// slot of a virtual evaluation, filled by the model's own templated rhs (FieldImpl<M>,
// model/model_impl.hpp). The arithmetic is the model's, only behind a call, so every result is
// the one the algorithm gave on the model type directly. A scalar type outside the set is a
// compile error naming FieldScalars.
//
// The equilibrium is the model's own (its closed form, or Newton from its guess, run in the
// model's code), so for the algorithms a Field always has a "closed form" equilibrium.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <variant>

#include "stickslip/core/autodiff.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// The scalar type of the parameters (S) and of the state (T) of one evaluation of a field.
template <class S, class T>
struct FieldSignature {
  using Param = S;  ///< scalar type of the parameters
  using State = T;  ///< scalar type of the state
};

namespace detail {
template <class... Ts>
struct TypeList {};

/// Ts... without repeats, in order of first appearance.
template <class List, class... Ts>
struct Unique {
  using type = List;
};
template <class... Seen, class T, class... Rest>
struct Unique<TypeList<Seen...>, T, Rest...>
    : Unique<std::conditional_t<(std::is_same_v<T, Seen> || ...), TypeList<Seen...>,
                                TypeList<Seen..., T>>,
             Rest...> {};

/// The position of T in the list; the list's length if T is not in it.
template <class T, class List>
struct IndexOf;
template <class T, class... Ts>
struct IndexOf<T, TypeList<Ts...>> {
  static constexpr std::size_t value = [] {
    constexpr bool same[] = {std::is_same_v<T, Ts>..., false};
    std::size_t i = 0;
    while (i < sizeof...(Ts) && !same[i]) ++i;
    return i;
  }();
};
template <class List>
struct Length;
template <class... Ts>
struct Length<TypeList<Ts...>> {
  static constexpr std::size_t value = sizeof...(Ts);
};
}  // namespace detail

/// The state sizes the analyses are compiled for; a model of another fixed size is analysed as
/// a run-time-sized field (its integrator keeps the fixed size: model/model_impl.hpp).
template <int Dim>
inline constexpr int field_size = (Dim == 2 || Dim == 3) ? Dim : Eigen::Dynamic;

/// The scalar types in which the algorithms evaluate a field of size N (the file comment).
template <int N>
struct FieldScalars {
  /// Seeds of one forward-mode pass over the state (model/concept.hpp, state_jacobian), and
  /// over the state and one parameter (the collocation's f, J_x, J_mu: periodic.hpp).
  static constexpr int jet = N == Eigen::Dynamic ? ad_chunk : N;
  /// Seeds of one forward-mode pass over the state and one parameter.
  static constexpr int jet_mu = N == Eigen::Dynamic ? ad_chunk : N + 1;
  using D1 = Dual<double, 1>;  ///< d/dmu of one parameter (Liu's transversality, d lambda/dmu)
  using D2 = Dual<D1, 1>;      ///< second directional derivative (l1's B)
  using D3 = Dual<D2, 1>;      ///< third directional derivative (l1's C)
  using P2 = Dual<double, 2>;  ///< d/dp of two parameters (a chart's or a Hopf curve's gradient)
  /// The (parameter, state) scalar types of the rhs, without repeats: values, J_x, Newton
  /// equilibria carrying d/dmu or d/dp, J_x and its derivatives in them, l1's B and C, the cycles'
  /// start and the collocation.
  using Rhs = typename detail::Unique<
      detail::TypeList<>,
      FieldSignature<double, double>,                    // values
      FieldSignature<double, Dual<double, jet>>,         // J_x
      FieldSignature<D1, D1>,                            // Newton equilibria carrying d/dmu
      FieldSignature<D1, Dual<D1, jet>>,                 // J_x and d J_x / dmu
      FieldSignature<P2, P2>,                            // Newton equilibria carrying d/dp
      FieldSignature<P2, Dual<P2, jet>>,                 // J_x and its gradient in the plane
      FieldSignature<double, D2>,                        // B(u, v) of l1
      FieldSignature<double, D3>,                        // C(u, v, w) of l1
      FieldSignature<Dual<double, jet>, Dual<double, jet>>,        // J_x of the cycles' start
      FieldSignature<Dual<double, jet_mu>, Dual<double, jet_mu>>   // f, J_x, J_mu of collocation
      >::type;
  /// The parameter scalars of the equilibrium and of the characteristic polynomial at it (values,
  /// d/dmu, d/dp).
  using Equilibrium = detail::TypeList<double, D1, P2>;
  /// The scalars of one parameter set to mu (a Hopf scan's samples, Liu's transversality).
  using OneParameter = detail::TypeList<double, D1>;
};

/// A model's vector field of state size N (the file comment): the model concept of
/// model/concept.hpp, each member a virtual call into the model's code.
template <int N>
class Field {
 public:
  static constexpr int dim = N;                          ///< the state dimension (Eigen::Dynamic: run time)
  static constexpr int num_params = Eigen::Dynamic;      ///< the parameter count, known at run time
  static constexpr bool closed_form_equilibrium = true;  ///< the model's own solve (file comment)
  /// The coefficients a_0 .. a_n of a characteristic polynomial.
  template <class S>
  using Coefficients = Eigen::Matrix<S, N == Eigen::Dynamic ? Eigen::Dynamic : N + 1, 1>;

  virtual ~Field() = default;
  virtual const ModelInfo& info() const = 0;  ///< names, units, parameters (parameters.hpp)
  virtual int size() const = 0;               ///< the state dimension n
  virtual int switching_count() const = 0;    ///< the number of switching functions g_i

  /// The vector field f = dw/dt at (p, w), in one of the scalar types of FieldScalars<N>::Rhs.
  template <class S, class T>
  void rhs(const S* p, const T* w, T* f) const {
    using Slots = typename FieldScalars<N>::Rhs;
    constexpr std::size_t slot = detail::IndexOf<FieldSignature<S, T>, Slots>::value;
    static_assert(slot < detail::Length<Slots>::value,
                  "a field is evaluated in these scalar types: add them to FieldScalars");
    rhs_slot(slot, p, w, f);
  }
  /// The model's equilibrium at p into w, in a scalar type of FieldScalars<N>::Equilibrium;
  /// false: none.
  template <class S>
  bool equilibrium(const S* p, S* w) const {
    using Slots = typename FieldScalars<N>::Equilibrium;
    constexpr std::size_t slot = detail::IndexOf<S, Slots>::value;
    static_assert(slot < detail::Length<Slots>::value,
                  "a field's equilibrium is taken in this scalar type: add it to FieldScalars");
    return equilibrium_slot(slot, p, w);
  }
  /// det(lambda I - J_x) at the equilibrium (generic::model_coefficients, linear/analysis.hpp):
  /// the inner loop of Hopf scans and chart boundaries, so it runs as one piece of the model's
  /// code rather than as a virtual call per evaluation of the field.
  template <class S>
  Coefficients<S> coefficients(const S* p) const {
    using Slots = typename FieldScalars<N>::Equilibrium;
    constexpr std::size_t slot = detail::IndexOf<S, Slots>::value;
    static_assert(slot < detail::Length<Slots>::value,
                  "a field's coefficients are taken in this scalar type: add it to FieldScalars");
    Coefficients<S> c;
    coefficients_slot(slot, p, &c);
    return c;
  }
  /// The same with parameter `which` = mu, the others from p (generic::model_coefficients_at):
  /// one sample of a Hopf scan.
  template <class S>
  Coefficients<S> coefficients_at(const double* p, std::size_t which, const S& mu) const {
    using Slots = typename FieldScalars<N>::OneParameter;
    constexpr std::size_t slot = detail::IndexOf<S, Slots>::value;
    static_assert(slot < detail::Length<Slots>::value,
                  "a field's coefficients are taken in this scalar type: add it to FieldScalars");
    Coefficients<S> c;
    coefficients_at_slot(slot, p, which, &mu, &c);
    return c;
  }
  /// The switching functions at plain values (the analyses need no derivatives of them).
  virtual void switching(const double* p, const double* w, double* g) const = 0;
  /// Typical size of each switching function g_i.
  virtual void switching_scales(const double* p, double* s) const = 0;
  /// Why there is no isolated equilibrium at p ("" if there is one): the model's reason, or the
  /// failure of its Newton solve.
  virtual std::string equilibrium_obstacle(const double* p) const = 0;
  /// The physical scale of each state (tolerances, distances).
  virtual void scales(const double* p, double* s) const = 0;
  /// The scales of the collocation unknowns (the model's continuation_scales, else its scales).
  virtual void continuation_scales(const double* p, double* s) const = 0;
  /// The model's initial state.
  virtual void initial_state(const double* p, double* w) const = 0;
  /// A typical relative speed (the belt speed |v_b| of the library models); the default stick
  /// threshold is 1e-2 of it.
  virtual double stick_speed(const double* p) const = 0;

 protected:
  /// The model's rhs in the scalar types of slot `slot` of FieldScalars<N>::Rhs.
  virtual void rhs_slot(std::size_t slot, const void* p, const void* w, void* f) const = 0;
  /// The model's equilibrium in the scalar type of slot `slot` of FieldScalars<N>::Equilibrium.
  virtual bool equilibrium_slot(std::size_t slot, const void* p, void* w) const = 0;
  /// The model's coefficients in the scalar type of slot `slot` of FieldScalars<N>::Equilibrium
  /// (c: a `Coefficients<S>`).
  virtual void coefficients_slot(std::size_t slot, const void* p, void* c) const = 0;
  /// The same with parameter `which` = *mu, in the scalar type of slot `slot` of
  /// FieldScalars<N>::OneParameter.
  virtual void coefficients_at_slot(std::size_t slot, const double* p, std::size_t which,
                                    const void* mu, void* c) const = 0;
};

/// The field of a model, of whichever size it has.
using AnyField = std::variant<const Field<2>*, const Field<3>*, const Field<Eigen::Dynamic>*>;

}  // namespace stickslip
