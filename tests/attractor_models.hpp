// Model files with closed-form answers for the attractor and basin tests (tests/test_integrate.cpp,
// test_integrate_attractor.cpp, test_basin.cpp):
//   lorenz()            the Lorenz system at sigma = 10, b = 8/3, r = 20: the origin (the file's
//                       equilibrium guess) is a saddle, C+- = (+-sqrt(b (r - 1)), +-sqrt(b (r - 1)),
//                       r - 1) are stable foci (r < 24.74, the Hopf point of C+-), and the system
//                       is symmetric under (x, y, z) -> (-x, -y, z);
//   forced_oscillator() x'' + c x' + x = F u with (u, v) = (cos w t, sin w t) as two states
//                       (u' = -w v, v' = w u): the circle state's extremes are exactly +-1, the
//                       forced response's amplitude F / sqrt((1 - w^2)^2 + (c w)^2);
//   sqrt_spring()       x'' + c x' + x = sqrt(x + 1): its field is NaN for x < -1, its equilibrium
//                       x = sqrt(x + 1), i.e. the golden ratio (1 + sqrt 5) / 2, y = 0.
#pragma once

#include "stickslip/models/file_model.hpp"

namespace stickslip::testing_models {

inline Model lorenz() {
  return models::model_from_string(R"toml([model]
name = "lorenz"
states = ["x", "y", "z"]
[model.parameters]
sigma = 10.0
r = 20.0
b = 2.6666666666666665
[model.equations]
x = "sigma*(y - x)"
y = "x*(r - z) - y"
z = "x*y - b*z"
[model.equilibrium]
x = "0"
y = "0"
z = "0"
[model.initial]
x = "1"
y = "1"
z = "1"
)toml", "lorenz.toml");
}

inline Model forced_oscillator() {
  return models::model_from_string(R"toml([model]
name = "forced_oscillator"
states = ["x", "y", "u", "v"]
[model.parameters]
c = 0.5
F = 1.0
w = 1.1
[model.equations]
x = "y"
y = "-c*y - x + F*u"
u = "-w*v"
v = "w*u"
[model.equilibrium]
x = "0"
y = "0"
u = "0"
v = "0"
[model.initial]
x = "0"
y = "0"
u = "1"
v = "0"
[model.scales]
x = "1"
y = "1"
u = "1"
v = "1"
)toml", "forced_oscillator.toml");
}

inline Model sqrt_spring() {
  return models::model_from_string(R"toml([model]
name = "sqrt_spring"
states = ["x", "y"]
[model.parameters]
c = 0.5
[model.equations]
x = "y"
y = "-c*y - x + sqrt(x + 1)"
[model.equilibrium]
x = "1.6"
y = "0"
[model.initial]
x = "0"
y = "0"
)toml", "sqrt_spring.toml");
}

}  // namespace stickslip::testing_models
