// Test oracle: the characteristic coefficients of the belt oscillator in closed form (docs/model.md
// Eq. 12, delta = 1), written independently of the library (which derives them from the one vector
// field by automatic differentiation), and a plain bisection (no code shared with Boost's TOMS 748
// that the library uses). Shared by test_linear.cpp, test_hopf.cpp and test_chart.cpp.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "stickslip/model/parameters.hpp"
#include "stickslip/model/registry.hpp"

namespace stickslip::testing_oracle {

/// lambda^3 + l2 lambda^2 + l1 lambda + l0 (docs/model.md Eq. 12).
struct ClosedForm {
  double l2, l1, l0;
  double delta2() const { return l1 * l2 - l0; }  ///< Hurwitz determinant Delta_2
};

inline ClosedForm closed_form(double m, double k, double s0, double s1, double s2, double fc,
                              double fs, double vs, double vb) {
  const double alpha = (fs - fc) / fc, e = std::exp(-vb / vs), g = fc * (1 + alpha * e);
  return {s2 / m + (vb / g) * (s0 - s1 * fc * alpha * e / (m * vs)),
          k / m + (s0 * vb / (m * g)) * (s2 - fc * alpha * e / vs), s0 * k * vb / (m * g)};
}

/// Parameter values in the default model's order (m, k, sigma0, sigma1, sigma2, Fc, Fs, vs, vb,
/// delta), looked up by name.
inline ClosedForm closed_form(const std::vector<double>& p) {
  const ParameterSet& set = default_model().parameter_set();
  auto get = [&](const char* name) { return p.at(set.index(name)); };
  return closed_form(get("m"), get("k"), get("sigma0"), get("sigma1"), get("sigma2"), get("Fc"),
                     get("Fs"), get("vs"), get("vb"));
}

/// Table 1 values except sigma2 and vb.
inline ClosedForm closed_form(double sigma2, double vb) {
  return closed_form(1, 100, 1e5, std::sqrt(1e5), sigma2, 1, 1.5, 1e-3, vb);
}

/// Plain bisection of a sign change of f on [a, b], to the last bit.
inline double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 1e-15 * std::abs(a); ++i) {
    const double c = 0.5 * (a + b), fc = f(c);
    if ((fc < 0) == (fa < 0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace stickslip::testing_oracle
