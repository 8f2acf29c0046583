// The mode of a set-valued contact (models/coulomb.hpp: friction that sticks) and the record of a
// change of mode, as the integrator reports them (integrate/contact_modes.hpp computes them;
// docs/integration.md, "Contact modes").
#pragma once

#include <cstdint>
#include <string_view>

namespace stickslip {

/// slip_negative / slip_positive: slipping with v_r < 0 / v_r > 0 (the friction force has that
/// sign); stick: v_r = 0, the force is the one that keeps it there (|F| <= F_S).
enum class ContactMode : std::int8_t { slip_negative = -1, stick = 0, slip_positive = 1 };

/// "slip-", "stick", "slip+".
std::string_view mode_name(ContactMode m);

/// A change of mode of contact `contact` (0-based, the model's order) at time t.
struct ModeTransition {
  int contact = 0;                        ///< the contact (0-based)
  double t = 0.0;                         ///< time of the change [s]
  ContactMode from = ContactMode::stick;  ///< the mode before
  ContactMode to = ContactMode::stick;    ///< the mode after
};

}  // namespace stickslip
