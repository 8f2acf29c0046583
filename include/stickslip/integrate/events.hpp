// Events of the integrator, as CVODE's root functions: the switching functions of the model (its
// kinks, contacts first: each contact's relative velocity) and the user's Poincare sections,
// each with the sign it had at the last point where it was not zero, located on a step's dense
// output by TOMS 748 (Boost.Math) to a few ulp of t.
//
// A function that is zero at the start does not fire there (its sign is not known until it
// leaves zero): the paper's initial condition has v_r = 0.
#pragma once

#include <Eigen/Core>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "stickslip/integrate/dense_output.hpp"
#include "stickslip/integrate/integrator.hpp"

namespace stickslip::integration {

/// +1, -1 or 0.
inline int sign_of(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

/// theta in [lo, hi] where the function q(theta) of a step changes sign (TOMS 748 until the
/// bracket is ~4 ulp of t, or theta_tol of the step where that is given), the end on the side the
/// function is heading to: the event has happened at that time. No bracket (the caller's sign
/// test saw rounding): hi.
template <int Dim, class Q>
double locate_theta(const DenseOutput<Dim>& dense, const Q& eval, double lo, double hi, double theta_tol = 0.0) {
  double glo = eval(lo);
  double ghi = eval(hi);
  if (glo == 0.0) return lo;
  if (ghi == 0.0) return hi;
  if ((glo < 0) == (ghi < 0)) return hi;
  std::uintmax_t iters = 60;
  const double scale = std::abs(dense.h) / std::max(std::abs(dense.t0) + std::abs(dense.h), 1e-300);
  auto tol = [scale, theta_tol](double a, double b) {
    return std::abs(b - a) * scale <= 4.0 * std::numeric_limits<double>::epsilon() ||
           std::abs(b - a) <= std::max(4.0 * std::numeric_limits<double>::epsilon(), theta_tol);
  };
  const auto r = boost::math::tools::toms748_solve(eval, lo, hi, glo, ghi, tol, iters);
  return r.second;
}

/// theta in [lo, hi] where g(dense(theta)) changes sign (locate_theta on the dense output).
template <int Dim, class G>
double locate(const DenseOutput<Dim>& dense, const G& g, double lo, double hi) {
  Eigen::Matrix<double, Dim, 1> w(dense.r[0].size());
  auto eval = [&](double th) {
    dense.at_theta(th, w);
    return g(w);
  };
  return locate_theta(dense, eval, lo, hi);
}

/// The switching functions of a system: values, last known signs.
template <class Sys>
class SwitchingSurfaces {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Eigen::Matrix<double, dim, 1>;  ///< the state vector

  /// The switching functions of sys (kept by reference), their signs taken at w0 (0 where a
  /// function is zero there: it does not fire until it leaves zero).
  SwitchingSurfaces(const Sys& sys, const State& w0) : sys_(sys), g_(sys.switching_count()) {
    sign_.resize(g_.size());
    values(w0, g_);
    for (std::size_t k = 0; k < g_.size(); ++k) sign_[k] = sign_of(g_[k]);
  }
  std::size_t size() const { return sign_.size(); }  ///< the number of switching functions
  /// Every switching function at w into g (of size()).
  void values(const State& w, std::vector<double>& g) const { sys_.switching(w, g.data()); }
  /// Switching function k at w.
  double value(const State& w, std::size_t k) const {
    values(w, scratch_);
    return scratch_[k];
  }
  int sign(std::size_t k) const { return sign_[k]; }  ///< function k's last known sign (0: none yet)
  void set_sign(std::size_t k, int s) { sign_[k] = s; }  ///< set function k's known sign
  std::vector<double>& buffer() { return g_; }  ///< storage for values() of size()

 private:
  const Sys& sys_;
  std::vector<double> g_;
  mutable std::vector<double> scratch_ = std::vector<double>(g_.size());
  std::vector<int> sign_;
};

}  // namespace stickslip::integration
