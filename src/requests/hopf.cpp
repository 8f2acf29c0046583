#include "stickslip/requests/hopf.hpp"

#include <fmt/format.h>

namespace stickslip {

using R = HopfRequest;

const FieldTable<HopfRequest>& HopfRequest::fields() {
  static const FieldTable<R> t = {
      {&R::param, {.name = "param", .meaning = "Bifurcation parameter (any parameter of the model)",
                   .allowed = "a parameter of the model"}},
      {&R::from, {.name = "from", .meaning = "Start of the interval", .allowed = "finite, < to",
                  .python = "start"}},
      {&R::to, {.name = "to", .meaning = "End of the interval", .allowed = "finite, > from", .python = "stop"}},
      {&R::n, {.name = "n", .meaning = "Number of scan points", .min = 2, .max = 10'000'000}},
      {&R::log, {.name = "log", .meaning = "Logarithmic spacing (needs 0 < FROM)"}},
      {&R::rel_tol, {.name = "rel_tol", .meaning = "Relative tolerance of the refined value",
                     .allowed = "0 < rel_tol < 1e-2"}},
  };
  return t;
}

ParamRange HopfRequest::range() const {
  return {param, from, to, n, log ? Spacing::logarithmic : Spacing::linear};
}

void HopfRequest::validate() const {
  if (!(rel_tol > 0 && rel_tol < 1e-2))
    fail<R>({{"rel_tol", value_text(rel_tol)}}, "is out of range (allowed: 0 < `=rel_tol` < 1e-2)");
}

HopfScan HopfRequest::run(const Parameters& p) const { return hopf_points(p, range(), HopfOptions{rel_tol}); }

}  // namespace stickslip
