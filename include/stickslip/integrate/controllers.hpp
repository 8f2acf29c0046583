// The error norm, the starting step and the step-size controllers of the integrator (policies
// beside the steppers, as Boost.Odeint's controlled_runge_kutta and its step adjusters).
//
//   ErrorNorm          Hairer's norm sqrt(mean_i (e_i / (atol_i + rtol max(|w0_i|, |w1_i|)))^2).
//   initial_step       Hairer's starting step (Solving ODEs I, sec. II.4).
//   PiController       dopri5: Gustafsson's PI controller with beta = 0.04 (Hairer's DOPRI5).
//   Dop853Controller   Hairer's dop853 controller (beta = 0), safety 0.8 after an accepted step.
//   RodasController    Hairer & Wanner's RODAS controller with Gustafsson's predictive correction
//                      (Solving ODEs II, sec. IV.8, Eq. 8.21).
//   StepSizeControl    the controllers of all methods, chosen per step by the step's method (the
//                      automatic choice switches between an explicit and an implicit one, and
//                      each controller keeps its own history across the switches).
// Each controller proposes the next step after an accepted one and the shrink factor after a
// rejected one; the driver (integrate_impl.hpp) applies the landings, h_max and t_end.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "stickslip/integrate/integrator.hpp"

namespace stickslip::integration {

/// 1 / (order of the embedded solution + 1): how the error estimate scales with h (dop853, with
/// its own controller, is not asked).
inline double error_exponent(Method m) { return m == Method::rodas4 ? 0.25 : 0.2; }

/// Hairer's error norm sqrt(mean_i (e_i / (atol_i + rtol max(|w0_i|, |w1_i|)))^2): <= 1 accepts a
/// step.
template <int Dim>
class ErrorNorm {
 public:
  using State = Eigen::Matrix<double, Dim, 1>;  ///< the state vector
  /// Absolute tolerances per component and the relative tolerance.
  ErrorNorm(const State& atol, double rtol) : atol_(atol), rtol_(rtol) {}

  /// The norm of the error estimate e of a step from w0 to w1.
  double operator()(const State& e, const State& w0, const State& w1) const {
    const Eigen::Index n = atol_.size();
    double s = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sk = atol_[i] + rtol_ * std::max(std::abs(w0[i]), std::abs(w1[i]));
      const double q = e[i] / sk;
      s += q * q;
    }
    return std::sqrt(s / static_cast<double>(n));
  }
  double atol(Eigen::Index i) const { return atol_[i]; }  ///< component i's absolute tolerance
  double rtol() const { return rtol_; }  ///< the relative tolerance
  const State& atol() const { return atol_; }  ///< the absolute tolerances
  Eigen::Index size() const { return atol_.size(); }  ///< the number of components

 private:
  State atol_;
  double rtol_;
};

/// Hairer's starting step for a method of order q (Solving ODEs I, sec. II.4); rhs(w, f) evaluates
/// the field once (counted by the caller). f0 must be finite (the driver checks it first). Where
/// the estimate breaks down it returns a finite step for the driver's rejections to shrink: h0
/// when the field is not finite at the Euler trial point w0 + h0 f0, Hairer's default 1e-6 when
/// the norms overflow (never NaN, which would make the driver's bound h >= h_min meaningless).
template <int Dim, class Rhs>
double initial_step(const ErrorNorm<Dim>& nrm, const Eigen::Matrix<double, Dim, 1>& w0,
                    const Eigen::Matrix<double, Dim, 1>& f0, double q, double hmax, Rhs&& rhs) {
  using State = Eigen::Matrix<double, Dim, 1>;
  const Eigen::Index n = w0.size();
  double d0 = 0, d1 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sk = nrm.atol(i) + nrm.rtol() * std::abs(w0[i]);
    d0 += (w0[i] / sk) * (w0[i] / sk);
    d1 += (f0[i] / sk) * (f0[i] / sk);
  }
  d0 = std::sqrt(d0 / static_cast<double>(n));
  d1 = std::sqrt(d1 / static_cast<double>(n));
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, hmax);
  State w1(n), f1(n);
  for (Eigen::Index i = 0; i < n; ++i) w1[i] = w0[i] + h0 * f0[i];
  rhs(w1, f1);
  double d2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sk = nrm.atol(i) + nrm.rtol() * std::abs(w0[i]);
    d2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
  }
  d2 = std::sqrt(d2 / static_cast<double>(n)) / h0;
  const double fallback = std::min(1e-6, hmax);
  if (!(h0 > 0 && std::isfinite(h0))) return fallback;
  if (!std::isfinite(d2)) return h0;
  const double dm = std::max(d1, d2);
  const double h1 = dm <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 1.0 / (q + 1));
  const double h = std::min({100 * h0, h1, hmax});
  return h > 0 && std::isfinite(h) ? h : fallback;
}

/// x^(1/8) by three square roots: exact to rounding and cheaper than std::pow, which the
/// controller would otherwise call on every step.
inline double root8(double x) { return std::sqrt(std::sqrt(std::sqrt(x))); }

/// dopri5: Gustafsson's PI controller, beta = 0.04 (Hairer's DOPRI5): growth <= 10, shrink <= 5.
class PiController {
 public:
  /// The next step after an accepted step h with error norm err.
  double accepted(double h, double err) {
    const double beta = 0.04, expo1 = 0.2 - beta * 0.75;
    const double e = std::max(err, 1e-10);
    double fac = std::pow(e, expo1) / std::pow(err_old_, beta) / 0.9;
    fac = std::clamp(fac, 0.1, 5.0);
    err_old_ = std::max(err, 1e-4);
    return h / fac;
  }
  /// The factor after a rejected step (no growth right after it: the driver caps the next one).
  static double rejected(double err) { return std::max(0.2, 0.9 * std::pow(err, -0.2)); }
  /// Keep err as the previous error (a step of another method), so that a switch back to
  /// dopri5 starts from a history.
  void note(double err) { err_old_ = std::max(err, 1e-4); }

 private:
  double err_old_ = 1e-4;
};

/// dop853: Hairer's controller with beta = 0 (expo1 = 1/8), growth <= 6, shrink <= 3, but the
/// safety factor 0.8 instead of Hairer's 0.9 after an accepted step (a rejected step is cut with
/// 0.9, as in Hairer's code). Why: on the stick-slip cycle S3 the late-slip steps sit at the
/// stability boundary (|lambda| up to ~850), where the error grows much faster than h^6 and a
/// controller that aims closer to err = 1 keeps overshooting; on a grid of 31 tolerances from 1e-5
/// to 1e-8, 0.8 gave the smaller error in x(100) at 27 of them and no more f evaluations at 21
/// (docs/decisions.md). The exponent 1/6 that the 5th-order estimate (err ~ h^6) would suggest
/// rejects 2.5x as often as 1/8.
class Dop853Controller {
 public:
  /// The factor 0.8 err^(-1/8) = 0.8 (err^2)^(-1/16) in single precision, from err^2 without its
  /// square root: the next step's stages wait for it, so its chain of roots and divisions must
  /// not outlast the last f evaluation; the factor is a heuristic, and 7 digits change nothing but
  /// the last bits of h.
  static double accepted(double h, double err_sq) {
    const float e = static_cast<float>(std::max(err_sq, 1e-20));
    const float r = 0.8f / std::sqrt(std::sqrt(std::sqrt(std::sqrt(e))));
    return h * static_cast<double>(std::clamp(r, 1.0f / 3.0f, 6.0f));
  }
  /// Hairer's dop853: shrink by at most 1/3.
  static double rejected(double err) { return std::max(1.0 / 3.0, 0.9 / root8(err)); }
};

/// rodas4 / rodas5p: Hairer & Wanner's controller with Gustafsson's predictive correction (Solving
/// ODEs II, sec. IV.8, Eq. 8.21), which damps the step-size oscillation that makes a plain
/// controller reject every few steps. `expo` = 1 / (order of the embedded solution + 1): 1/4 for
/// rodas4, 1/5 for rodas5p.
class RodasController {
 public:
  /// The next step after an accepted step h with error norm err.
  double accepted(double h, double err, double expo) {
    const double e = std::max(err, 1e-10);
    double fac = std::clamp(std::pow(e, expo) / 0.9, 1.0 / 6.0, 5.0);
    if (h_acc_ > 0) {
      const double facgus =
          std::clamp((h_acc_ / h) * std::pow(e * e / err_acc_, expo) / 0.9, 1.0 / 6.0, 5.0);
      fac = std::max(fac, facgus);
    }
    h_acc_ = h;
    err_acc_ = std::max(1e-2, e);
    return h / fac;
  }
  /// The factor after a rejected step (shrink <= 5).
  static double rejected(double err, double expo) { return std::max(0.2, 0.9 * std::pow(err, -expo)); }
  /// Forget the history (after a switch to the implicit method).
  void reset() { h_acc_ = 0.0; }

 private:
  double h_acc_ = 0.0, err_acc_ = 1e-2;
};

/// The step-size controller of each method, as Boost.Odeint pairs a stepper with its controller;
/// here the pair is chosen per step, since the automatic method switches.
class StepSizeControl {
 public:
  /// The next step after an accepted step h of method m with error err; dop853's controller
  /// takes the squared error err_sq instead (Dop853Controller). dopri5's PI controller hears the
  /// errors of the other methods' steps too, so that a switch back to it starts from a history.
  double accepted(Method m, double h, double err, double err_sq) {
    double hnew;
    if (m == Method::dopri5)
      hnew = pi_.accepted(h, err);
    else if (m == Method::dop853)
      hnew = Dop853Controller::accepted(h, err_sq);
    else
      hnew = rodas_.accepted(h, err, error_exponent(m));
    if (m != Method::dopri5) pi_.note(err);
    return hnew;
  }
  /// The factor of the step after a rejected step of method m with error err.
  static double rejected(Method m, double err) {
    if (m == Method::dop853) return Dop853Controller::rejected(err);
    if (m == Method::dopri5) return PiController::rejected(err);
    return RodasController::rejected(err, error_exponent(m));
  }
  /// A switch to the implicit method: its controller starts without history.
  void switched_to_implicit() { rodas_.reset(); }

 private:
  PiController pi_;
  RodasController rodas_;
};

}  // namespace stickslip::integration
