// What a friction law is to the structural models (belt.hpp, belt_chain.hpp): one contact with
// relative velocity v_r [m/s] and `states` internal states (a bristle deflection z [m] for every
// law in the library), described by
//
//   dz/dt = rates(v_r, z)             the internal dynamics of the contact
//   F     = force(v_r, z, dz/dt)      the friction force on the body [N] (positive along v_r)
//
// A law is a struct with
//   static constexpr const char* name, description, source;   (registry name, one line, citation)
//   static constexpr int states, main_count, shape_count;
//   static std::vector<ParameterInfo> main_parameters(), shape_parameters();
//   static std::vector<ParameterConstraint> constraints(std::size_t main, std::size_t shape);
//   static std::vector<StateInfo> internal_states(const std::string& suffix);
//   static std::vector<SwitchingInfo> kinks(const std::string& suffix);   (besides v_r = 0)
//   template <int Main, int Shape> struct At { ... }   the law with its parameters at the indices
//       Main.. (main_count of them) and Shape.. (shape_count) of the model's parameter array:
//     template <class S, class T> static void rates(const S* p, const T& vr, const T* z, T* dz, T& F);
//     template <class S, class T> static void kink_values(const S* p, const T& vr, const T* z, T* g);
//     template <class S> static void steady(const S* p, const S& v, S* z, S& F);  (v != 0)
//     static void internal_scales(const double* p, double* s);   (typical size of each z)
//   A set-valued law (coulomb.hpp: a contact that sticks) has no internal state and sets
//   `static constexpr bool set_valued = true`; its At gives kinetic(p, v_r, s), the force of slip
//   direction s, and static_bound(p), and its structure describes the contact to the integrator
//   (model/contacts.hpp).
//
// A structure lays out its parameter array as [its own] + main + [its drive, e.g. v_b] + shape,
// so that the paper's model keeps the order of its Table 1 (m, k, sigma0, sigma1, sigma2, F_C,
// F_S, v_s, v_b, delta). Templates on the scalar types S (parameters) and T (state) let automatic
// differentiation and the traced scalar of the region map (sweep/staged.hpp) run through the law.
// The steady state `steady` is the sliding solution at constant v_r = v (dz/dt = 0): with it a
// structure has its equilibrium in closed form.
#pragma once

#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip::models {

/// A law whose contact is set-valued (it sticks: coulomb.hpp): the structure then describes the
/// contact to the integrator's modes (model/contacts.hpp) instead of a force from internal states.
template <class L>
concept set_valued_law = requires { requires L::set_valued; };

/// The parameters every LuGre-type law of the library shares, in the order of the paper's
/// Table 1 (docs/model.md): sigma0, sigma1, sigma2, Fc, Fs, vs.
std::vector<ParameterInfo> lugre_main_parameters();
/// delta, the Stribeck exponent (after the drive parameter).
ParameterInfo stribeck_exponent_parameter();
/// Fs >= Fc for a law whose main parameters start at `main` (Fc at main + 3, Fs at main + 4).
ParameterConstraint static_above_coulomb(std::size_t main);
/// The bristle deflection z (suffix: "" or "_3" for block 3 of a chain).
StateInfo bristle_state(const std::string& suffix);

}  // namespace stickslip::models
