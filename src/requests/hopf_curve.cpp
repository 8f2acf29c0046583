#include "stickslip/requests/hopf_curve.hpp"

#include <fmt/format.h>

namespace stickslip {

using R = HopfCurveRequest;

const FieldTable<HopfCurveRequest>& HopfCurveRequest::fields() {
  static const FieldTable<R> t = {
      {&R::x, {.name = "x", .meaning = "Parameter on the x axis", .allowed = "a parameter of the model"}},
      {&R::x_range, {.name = "x_range", .meaning = "x window A:B", .allowed = "finite A < B"}},
      {&R::y, {.name = "y", .meaning = "Parameter on the y axis", .allowed = "a parameter of the model, not x"}},
      {&R::y_range, {.name = "y_range", .meaning = "y window A:B", .allowed = "finite A < B"}},
      {&R::seed, {.name = "seed", .meaning = "x of a point on or near the curve (e.g. a Hopf point)",
                  .allowed = "inside the window", .cli = "--seed-x", .cli_second = "--seed-y",
                  .meaning_second = "y of that point"}},
      {&R::log_x, {.name = "log_x", .meaning = "Logarithmic x axis"}},
      {&R::log_y, {.name = "log_y", .meaning = "Logarithmic y axis"}},
      {&R::max_step, {.name = "max_step", .meaning = "Largest continuation step in window units",
                      .allowed = "0 < max_step <= 0.1"}},
  };
  return t;
}

void HopfCurveRequest::validate() const {
  if (!(max_step > 0 && max_step <= 0.1))
    fail<R>({{"max_step", value_text(max_step)}}, "is out of range (allowed: 0 < `=max_step` <= 0.1)");
  auto inside = [](double v, const std::pair<double, double>& r) { return v >= r.first && v <= r.second; };
  if (!inside(seed.first, x_range) || !inside(seed.second, y_range))
    fail<R>({{"seed", value_text(seed.first) + "\t" + value_text(seed.second)}},
            fmt::format(": the seed must lie in the window [{}, {}] x [{}, {}]", x_range.first, x_range.second,
                        y_range.first, y_range.second));
}

HopfCurve HopfCurveRequest::run(const Parameters& p) const {
  validate();
  const ParamRange xr{x, x_range.first, x_range.second, 2, log_x ? Spacing::logarithmic : Spacing::linear};
  const ParamRange yr{y, y_range.first, y_range.second, 2, log_y ? Spacing::logarithmic : Spacing::linear};
  HopfCurveOptions co;
  co.max_step = max_step;
  return as_fields<R>([&] { return hopf_curve(p, xr, yr, {seed.first, seed.second}, co); });
}

}  // namespace stickslip
