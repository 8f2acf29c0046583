// Errors every layer uses, and the shortest round-trip text of a double for messages.
//
// InputError is bad input: a parameter out of its range, an unknown name, a malformed file. Its
// message is one line that names the offending parameter or key, its value and what is allowed;
// the CLI maps it to exit status 2 and Python to stickslip.InputError. Numerical trouble (no
// convergence, a step size collapse) is never an exception: it is a status in the result.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace stickslip {

/// Bad input (see the file comment).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A parameter value out of its range; `param` is its index in the model's parameter set, so
/// that a config loader can point at the line that set it.
class ParameterError : public InputError {
 public:
  /// `which` is the parameter's index, `message` the one-line text.
  ParameterError(std::size_t which, const std::string& message)
      : InputError(message), param(which) {}
  std::size_t param;  ///< index of the parameter in the model's parameter set
};

/// Shortest decimal text that reads back to the same double (messages and outputs).
std::string format_double(double value);

}  // namespace stickslip
