#include "stickslip/requests/eigen.hpp"

namespace stickslip {

using R = EigenRequest;

const FieldTable<EigenRequest>& EigenRequest::fields() {
  static const FieldTable<R> t = {
      {&R::param, {.name = "param", .meaning = "Parameter", .allowed = "a parameter of the model"}},
      {&R::from, {.name = "from", .meaning = "Start", .allowed = "finite, < to", .python = "start"}},
      {&R::to, {.name = "to", .meaning = "End", .allowed = "finite, > from", .python = "stop"}},
      {&R::n, {.name = "n", .meaning = "Number of samples", .min = 2, .max = 100'000}},
      {&R::log, {.name = "log", .meaning = "Logarithmic spacing"}},
  };
  return t;
}

ParamRange EigenRequest::range() const {
  return {param, from, to, n, log ? Spacing::logarithmic : Spacing::linear};
}

EigenTrack EigenRequest::run(const Parameters& p) const { return track_eigenvalues(p, range()); }

}  // namespace stickslip
