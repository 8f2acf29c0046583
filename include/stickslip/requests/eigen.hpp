// Eigenvalues against one parameter, as `stickslip eigen` and Python's stickslip.eigenvalues take
// it (linear/eigen_track.hpp), with its field table (requests/field.hpp).
#pragma once

#include <cstddef>
#include <string>

#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip {

/// An eigenvalue track as `stickslip eigen` and Python's stickslip.eigenvalues take it (fields();
/// linear/eigen_track.hpp).
struct EigenRequest {
  std::string param = "sigma2";  ///< the parameter
  /// @var EigenRequest::from
  /// The start of the range.
  /// @var EigenRequest::to
  /// The end of the range.
  double from = 0, to = 200;
  std::size_t n = 401;  ///< samples
  bool log = false;     ///< logarithmic spacing

  static const FieldTable<EigenRequest>& fields();  ///< the request's fields (field.hpp)
  ParamRange range() const;  ///< the sampled range: param on [from, to], n samples
  /// The range is checked by track_eigenvalues. @throws InputError.
  EigenTrack run(const Parameters& p) const;
};

}  // namespace stickslip
