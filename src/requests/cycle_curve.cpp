#include "stickslip/requests/cycle_curve.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stickslip/io/config.hpp"

namespace stickslip {

using R = CycleCurveRequest;

const FieldTable<CycleCurveRequest>& CycleCurveRequest::fields() {
  static const FieldTable<R> t = {
      {&R::type, {.name = "type", .meaning = "The special points the curve follows",
                  .allowed = "fold, grazing, period-doubling, torus"}},
      {&R::x, {.name = "x", .meaning = "Parameter on the x axis (the one-parameter branches')",
               .allowed = "a parameter of the model"}},
      {&R::x_range, {.name = "x_range", .meaning = "x window A:B (the branches are bounded by it)", .allowed = "finite A < B"}},
      {&R::y, {.name = "y", .meaning = "Parameter on the y axis (the curve is followed in it)",
               .allowed = "a parameter of the model, not x"}},
      {&R::y_range, {.name = "y_range", .meaning = "y window A:B", .allowed = "finite A < B"}},
      {&R::seed, {.name = "seed", .meaning = "x near the special point on the branch at the seed's y",
                  .allowed = "inside the window", .cli = "--seed-x", .cli_second = "--seed-y",
                  .meaning_second = "y of the one-parameter branch the curve starts on"}},
      {&R::y_marks, {.name = "y_marks", .meaning = "A value of y where the curve gets a point (its intersection "
                                                   "with that line; repeatable)",
                     .allowed = "inside the y window", .cli = "--y-mark"}},
      {&R::ntst, {.name = "ntst", .meaning = "Mesh intervals of every cycle (AUTO's NTST)", .min = 10, .max = 20'000}},
      {&R::max_step, {.name = "max_step", .meaning = "Largest step in y in units of the window's height",
                      .allowed = "0 < max_step <= 0.2"}},
      {&R::no_figures, {.name = "no_figures", .meaning = "Write data only (no matplotlib)", .fronts = FrontEnds::cli}},
  };
  return t;
}

CycleCurveType cycle_curve_type(const std::string& name) {
  if (name == "fold") return CycleCurveType::fold;
  if (name == "grazing") return CycleCurveType::grazing;
  if (name == "period-doubling" || name == "period_doubling") return CycleCurveType::period_doubling;
  if (name == "torus") return CycleCurveType::torus;
  fail<R>({{"type", name}}, "is not a curve type (allowed: fold, grazing, period-doubling, torus)");
}

CycleCurveOptions CycleCurveRequest::validate() const {
  CycleCurveOptions o;
  o.type = cycle_curve_type(type);
  auto range = [](const char* field, const std::pair<double, double>& r) {
    if (!(std::isfinite(r.first) && std::isfinite(r.second) && r.first < r.second))
      fail<R>({{field, value_text(r.first) + ":" + value_text(r.second)}}, "must be finite with A < B");
  };
  range("x_range", x_range);
  range("y_range", y_range);
  if (!(max_step > 0 && max_step <= 0.2))
    fail<R>({{"max_step", value_text(max_step)}}, "is out of range (allowed: 0 < `=max_step` <= 0.2)");
  if (!(seed.first >= x_range.first && seed.first <= x_range.second && seed.second >= y_range.first &&
        seed.second <= y_range.second))
    fail<R>({{"seed", value_text(seed.first) + "\t" + value_text(seed.second)}},
            fmt::format(": the seed must lie in the window [{}, {}] x [{}, {}]", x_range.first, x_range.second,
                        y_range.first, y_range.second));
  for (const std::string& m : y_marks) {
    const ParsedNumber v = parse_number(m);
    if (v.status != ParsedNumber::Status::ok || !(v.value >= y_range.first && v.value <= y_range.second))
      fail<R>({{"y_marks", m}}, fmt::format("must be a number inside the y window [{}, {}]", y_range.first, y_range.second));
    o.y_marks.push_back(v.value);
  }
  o.x_min = x_range.first;
  o.x_max = x_range.second;
  o.y_min = y_range.first;
  o.y_max = y_range.second;
  o.max_step = max_step;
  o.first_step = std::min(o.first_step, max_step);
  o.cycle.ntst = ntst;
  return o;
}

CycleCurve CycleCurveRequest::run(const Parameters& p, const CycleCurveOptions& o) const {
  return as_fields<R>([&] { return cycle_curve(p, x, y, seed.first, seed.second, o); });
}

}  // namespace stickslip
