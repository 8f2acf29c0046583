// Test oracle: the characteristic coefficients of the belt oscillator in closed form (MODEL.md
// Eq. 12, delta = 1), written independently of the library (which derives them from the one vector
// field by automatic differentiation), and a plain bisection (no code shared with Boost's TOMS 748
// that the library uses). Shared by test_linear.cpp, test_hopf.cpp and test_chart.cpp.
#pragma once

#include <cmath>
#include <functional>

#include "stickslip/model/parameters.hpp"

namespace stickslip::testing_oracle {

/// lambda^3 + l2 lambda^2 + l1 lambda + l0 (MODEL.md Eq. 12).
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

inline ClosedForm closed_form(const ParamArray<double>& p) {
  return closed_form(get(p, Param::m), get(p, Param::k), get(p, Param::sigma0), get(p, Param::sigma1),
                     get(p, Param::sigma2), get(p, Param::Fc), get(p, Param::Fs), get(p, Param::vs),
                     get(p, Param::vb));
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
