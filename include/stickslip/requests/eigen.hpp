// Eigenvalues against one parameter, as `stickslip eigen` and Python's stickslip.eigenvalues take
// it (linear/eigen_track.hpp), with its field table (requests/field.hpp).
#pragma once

#include <cstddef>
#include <string>

#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

struct EigenRequest {
  std::string param = "sigma2";
  double from = 0, to = 200;
  std::size_t n = 401;  ///< samples
  bool log = false;

  static const FieldTable<EigenRequest>& fields();
  ParamRange range() const;
  /// The range is checked by track_eigenvalues. @throws InputError.
  EigenTrack run(const Parameters& p) const;
};

}  // namespace stickslip
