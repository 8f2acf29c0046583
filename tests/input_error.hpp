// The message of the InputError a callable throws (empty if it throws none): for tests that check
// what bad input is told. Shared by test_model.cpp, test_config.cpp, test_simulate_request.cpp.
#pragma once

#include <string>

#include "stickslip/model/parameters.hpp"

namespace stickslip::testing_input {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

}  // namespace stickslip::testing_input
