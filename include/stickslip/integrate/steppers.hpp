// One step of each integration method, with its error estimate, stiffness indicator and dense
// output (integrator.hpp lists the methods and their sources; tableaus.hpp has the coefficients).
//
// A stepper works on a System (integrate_impl.hpp: a model bound to its parameters): n(), the
// field rhs(w, f), the AD Jacobian, and optionally the fused stage form. Each step writes what
// every method produces into a StepResult: the end state w1, f(w1) (FSAL) and the error norm err.
// What only some methods have stays in their stepper: Hairer's stiffness indicator h |lambda| of
// the explicit methods (stiffness()), dop853's err^2 (its controller works from it) and the stage
// form of f(w1) for its next step. Each stepper keeps its own stages; the dense output of the last
// step is dense() (dop853 computes it only when asked: 3 more f evaluations). The step-size
// controllers are in controllers.hpp, one per method, beside the steppers.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "stickslip/integrate/controllers.hpp"
#include "stickslip/integrate/dense_output.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/integrate/tableaus.hpp"

namespace stickslip::integration {

/// A state of Dim components (Eigen::Dynamic: set at run time).
template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

/// Every component finite.
template <int Dim>
inline bool finite(const Vec<Dim>& w) {
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (!std::isfinite(w[i])) return false;
  return true;
}

/// What a step of any method produced (accepted or not: the controller decides).
template <int Dim>
struct StepResult {
  /// @var StepResult::w1
  /// The end state.
  /// @var StepResult::f1
  /// f(w1), the next step's first stage (FSAL).
  Vec<Dim> w1, f1;
  double err = 0.0;     ///< error norm (ErrorNorm: <= 1 accepts)
  explicit StepResult(Eigen::Index n) : w1(n), f1(n) {}  ///< for n states
};

/// The system with the evaluation counters: every f and Jacobian evaluation of a run goes
/// through here. The Jacobian at the step's start is kept while the start does not change
/// (retries after rejections and landings reuse it).
template <class Sys>
class Evaluator {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Vec<dim>;               ///< the state vector
  using J = Eigen::Matrix<double, dim, dim>;  ///< the Jacobian
  /// A copy of sys, counting into `stats` (kept by reference).
  Evaluator(const Sys& sys, IntegrationStats& stats) : sys_(sys), stats_(stats) {}

  /// f(w), counted.
  void rhs(const State& w, State& f) {
    ++stats_.f_evals;
    sys_.rhs(w, f);
  }
  /// df/dw at w0: the kept one when w0 is where it was taken, else a new one (counted).
  const J& jacobian(const State& w0) {
    if (!jac_valid_ || w0 != jac_at_) {
      jac_ = sys_.jacobian(w0);
      ++stats_.jacobian_evals;
      jac_at_ = w0;
      jac_valid_ = true;
    }
    return jac_;
  }
  const J& last_jacobian() const { return jac_; }  ///< the Jacobian taken last
  /// The field changed (a contact's mode): the kept Jacobian no longer belongs to it.
  void invalidate_jacobian() { jac_valid_ = false; }
  const Sys& system() const { return sys_; }  ///< the System
  IntegrationStats& stats() { return stats_; }  ///< the run's counters

 private:
  Sys sys_;
  IntegrationStats& stats_;
  J jac_;
  State jac_at_;
  bool jac_valid_ = false;
};

// ---- dopri5 ------------------------------------------------------------------------------------

/// The explicit Dormand-Prince 5(4) method (integrator.hpp) with its 4th-order dense output and
/// Hairer's stiffness indicator.
template <class Sys>
class Dopri5Stepper {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Vec<dim>;               ///< the state vector
  /// The stages' storage for n states.
  explicit Dopri5Stepper(Eigen::Index n)
      : y_(n), y6_(n), k2_(n), k3_(n), k4_(n), k5_(n), k6_(n), k7_(n), e_(n) {
    dense_.resize(n);
  }

  /// One step of length h from (t0, w0) (6 new f evaluations), k1 = f(w0) (FSAL): w1, f(w1) and
  /// the error norm into `result`; the dense output and the stiffness indicator are kept.
  [[gnu::flatten]] void step(Evaluator<Sys>& ev, const ErrorNorm<dim>& norm, const State& w0,
                             const State& k1, double t0, double h, StepResult<dim>& result) {
    using namespace tableaus::dopri5_tableau;
    const Eigen::Index n = w0.size();
    State &y = y_, &y6 = y6_, &k2 = k2_, &k3 = k3_, &k4 = k4_, &k5 = k5_, &k6 = k6_, &k7 = k7_;
    for (Eigen::Index i = 0; i < n; ++i) y[i] = w0[i] + h * a21 * k1[i];
    ev.rhs(y, k2);
    for (Eigen::Index i = 0; i < n; ++i) y[i] = w0[i] + h * (a31 * k1[i] + a32 * k2[i]);
    ev.rhs(y, k3);
    for (Eigen::Index i = 0; i < n; ++i) y[i] = w0[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    ev.rhs(y, k4);
    for (Eigen::Index i = 0; i < n; ++i)
      y[i] = w0[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    ev.rhs(y, k5);
    for (Eigen::Index i = 0; i < n; ++i)
      y6[i] = w0[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    ev.rhs(y6, k6);
    State& w1 = result.w1;
    for (Eigen::Index i = 0; i < n; ++i)
      w1[i] = w0[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    ev.rhs(w1, k7);
    result.f1 = k7;
    State& e = e_;
    for (Eigen::Index i = 0; i < n; ++i)
      e[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    result.err = norm(e, w0, w1);
    // Hairer's stiffness test: h * |k7 - k6| / |w1 - y6| estimates h * |lambda|.
    double num = 0, den = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      num += (k7[i] - k6[i]) * (k7[i] - k6[i]);
      den += (w1[i] - y6[i]) * (w1[i] - y6[i]);
    }
    stiffness_ = den > 0 ? h * std::sqrt(num / den) : 0.0;
    DenseOutput<dim>& d = dense_;
    d.t0 = t0;
    d.h = h;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ydiff = w1[i] - w0[i];
      const double bspl = h * k1[i] - ydiff;
      d.r[0][i] = w0[i];
      d.r[1][i] = ydiff;
      d.r[2][i] = bspl;
      d.r[3][i] = ydiff - h * k7[i] - bspl;
      d.r[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
      d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
    }
  }
  /// The 4th-order dense output of the last step (no further f evaluations).
  const DenseOutput<dim>& dense(Evaluator<Sys>&) { return dense_; }
  /// Hairer's stiffness indicator h |lambda| of the last step (|k7 - k6| / |w1 - y6|).
  double stiffness() const { return stiffness_; }

 private:
  State y_, y6_, k2_, k3_, k4_, k5_, k6_, k7_, e_;
  DenseOutput<dim> dense_;
  double stiffness_ = 0.0;
};

// ---- dop853 ------------------------------------------------------------------------------------

namespace dop853_detail {
using namespace tableaus::dop853_tableau;
// The stage argument w0 + h sum_{j < S} a[S][j] k[j], unrolled at compile time. Why: the zero
// coefficients (24 of the 90 in the stages, the weights and the error estimator) are skipped, and
// the newest stage k[S-1] is added last, so that only one multiply and one add wait for the
// evaluation that produced it; the stages are a latency chain, and f is cheap.
template <int S, int J, class State>
inline void add(State& acc, const std::array<State, 16>& k, Eigen::Index n) {
  constexpr double c = a[S][J];
  if constexpr (c != 0.0)
    for (Eigen::Index i = 0; i < n; ++i) acc[i] += c * k[J][i];
}
// The sum without the newest stage: w0 + h sum_{j < S-1} a[S][j] k[j] (the fused stage chain
// adds k[S-1] itself; stage() adds it here).
template <int S, class State, int... J>
inline void base(const State& w0, double h, const std::array<State, 16>& k, State& acc, State& y,
                 std::integer_sequence<int, J...>) {
  const Eigen::Index n = w0.size();
  for (Eigen::Index i = 0; i < n; ++i) acc[i] = 0.0;
  (add<S, J>(acc, k, n), ...);
  for (Eigen::Index i = 0; i < n; ++i) y[i] = w0[i] + h * acc[i];
}
template <int S, class State>
inline void stage(const State& w0, double h, const std::array<State, 16>& k, State& acc, State& y) {
  base<S>(w0, h, k, acc, y, std::make_integer_sequence<int, S - 1>{});
  const double h_last = h * a[S][S - 1];
  for (Eigen::Index i = 0; i < w0.size(); ++i) y[i] += h_last * k[S - 1][i];
}
// sum_j c[j] k[j][i] over the non-zero c[j] (the error estimator).
template <const double (&C)[12], class State, int... J>
inline double dot(const std::array<State, 16>& k, Eigen::Index i, std::integer_sequence<int, J...>) {
  double acc = 0.0;
  ((C[J] != 0.0 ? acc += C[J] * k[J][i] : acc), ...);
  return acc;
}
}  // namespace dop853_detail

/// The explicit Dormand-Prince 8(5,3) method (integrator.hpp) with its 7th-order dense output,
/// computed when asked, and the fused stage chain for Systems in stage form.
template <class Sys>
class Dop853Stepper {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Vec<dim>;               ///< the state vector
  /// Systems that offer the stage form of f (the belt with lugre) get the fused stage chain.
  static constexpr bool has_stage_form = Sys::has_stage_form;

  /// The stages' storage for n states.
  explicit Dop853Stepper(Eigen::Index n) : y_(n), acc_(n), w0_(n) {
    for (State& s : k_) s.setZero(n);
    dense_.resize(n);
  }

  /// One step (12 new f evaluations). flatten: f is inlined into the stage chain (no spills of
  /// the stage values around a call). k1 = f(w0), given as k1_smooth_y - k1_late in its y
  /// component when the previous step computed it in stage form (otherwise k1_smooth_y = k1[1],
  /// k1_late = 0). fuse: the fused chain, if Sys offers it.
  [[gnu::flatten]] void step(Evaluator<Sys>& ev, const ErrorNorm<dim>& norm, const State& w0,
                             const State& k1, double k1_smooth_y, double k1_late, double t0, double h,
                             StepResult<dim>& result, bool fuse) {
    using namespace dop853_detail;
    auto& k = k_;
    k[0] = k1;
    State& y = y_;
    State& w1 = result.w1;
    if constexpr (has_stage_form) {
      if (fuse) {
        // Fused stage chain. Stage s has the argument y = base + c k[s-1] with c = h a[s][s-1],
        // and k[s-1][1] = smooth_y - late (the model's stage form). Here y[1] = (base[1] + c
        // smooth_y) - c late and the Stribeck argument u = (v_b - y[1]) / v_s is formed as
        // scaled_vr(base[1] + c smooth_y) + (c / v_s) late: the same numbers to rounding, but only
        // a multiply and an add stand between the division that ends `late` and the next exp
        // (in the field's own order: a subtraction, a multiply, an add, a subtraction and a
        // multiply). The stages are one latency chain, so every operation on it counts; the generic
        // path below is the same method (test
        // IntegrateFused.AgreesWithTheGenericStageChainAtFixedSteps).
        const Sys& sys = ev.system();
        // Per stage, f's y component as smooth_y - late (the model's stage form).
        std::array<double, 13> smooth_y{}, late{};
        smooth_y[0] = k1_smooth_y;
        late[0] = k1_late;
        auto argument = [&]<int S>(std::integral_constant<int, S>, State& arg) {
          State& basev = acc_;  // reuses the accumulator's storage: base() writes acc first
          State tmp(w0.size());
          base<S>(w0, h, k, tmp, basev, std::make_integer_sequence<int, S - 1>{});
          const double c = h * a[S][S - 1];
          arg[0] = basev[0] + c * k[S - 1][0];
          arg[2] = basev[2] + c * k[S - 1][2];
          const double b1 = basev[1] + c * smooth_y[S - 1];
          arg[1] = b1 - c * late[S - 1];
          return sys.scaled_vr(b1) + (c * sys.du_dlate()) * late[S - 1];
        };
        auto eval = [&](int s, const State& arg, double u) {
          ++ev.stats().f_evals;
          sys.stage_form(arg, u, k[s], smooth_y[s], late[s]);
        };
        [&]<int... S>(std::integer_sequence<int, S...>) {
          ((eval(S + 1, y, argument(std::integral_constant<int, S + 1>{}, y))), ...);
        }(std::make_integer_sequence<int, 11>{});
        const double u1 = argument(std::integral_constant<int, 12>{}, w1);
        finish(ev, norm, w0, y, t0, h, result, [&] {
          eval(12, w1, u1);
          next_smooth_y_ = smooth_y[12];
          next_late_ = late[12];
        });
        return;
      }
    }
    [&]<int... S>(std::integer_sequence<int, S...>) {
      ((stage<S + 1>(w0, h, k, acc_, y), ev.rhs(y, k[S + 1])), ...);
    }(std::make_integer_sequence<int, 11>{});
    stage<12>(w0, h, k, acc_, w1);
    finish(ev, norm, w0, y, t0, h, result, [&] {
      ev.rhs(w1, k[12]);
      next_smooth_y_ = k[12][1];
      next_late_ = 0.0;
    });
  }

  /// The 7th-order dense output of the last step (Hairer's dop853.f, CONTD8 form), computed on
  /// the first call after a step (3 more f evaluations).
  const DenseOutput<dim>& dense(Evaluator<Sys>& ev) {
    if (pending_) compute_dense(ev);
    return dense_;
  }
  /// Hairer's stiffness indicator h |lambda| of the last step (|k13 - k12| / |w1 - y|).
  double stiffness() const { return stiffness_; }
  /// err^2 of the last step (Dop853Controller works from it).
  double err_sq() const { return err_sq_; }
  /// f(w1)'s y component in stage form, smooth_y - late (the next step's k1_smooth_y, k1_late;
  /// late = 0 when the step did not use the fused chain).
  double next_smooth_y() const { return next_smooth_y_; }
  double next_late() const { return next_late_; }  ///< the late part of f(w1)'s y (see next_smooth_y)

 private:
  // The rest of a step once w1 is known: y is the argument of stage 11, eval_f1 sets k[12] =
  // f(w1).
  template <class EvalF1>
  [[gnu::always_inline]] void finish(Evaluator<Sys>&, const ErrorNorm<dim>& norm, const State& w0,
                                     const State& y, double t0, double h, StepResult<dim>& result,
                                     EvalF1&& eval_f1) {
    using namespace dop853_detail;
    auto& k = k_;
    const State& w1 = result.w1;
    const Eigen::Index n = w0.size();
    // Error: the embedded 5th-order estimate alone, not Hairer's blend err5^2 / sqrt(err5^2 +
    // 0.01 err3^2) (Solving ODEs I, Eq. II.10.9). Why: on the stick-slip cycle the blend, which is
    // never larger than err5, under-estimates the error: the error in x(100) on S3 stalls at
    // ~2e-9 for rtol <= 1e-9, while err5 alone keeps falling with rtol and needs fewer f
    // evaluations for the same error (docs/decisions.md). It does not need f(w1), so it is
    // computed before that evaluation and overlaps it. The weights 1 / (atol + rtol max(|w0|,
    // |y|)) take the size of the state at t + h from y, the argument of stage 11 (c = 1), instead
    // of Hairer's w1: the two agree to the local error, and y is known one f evaluation earlier,
    // so the division leaves the chain from the last stage to the next step.
    double err5 = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double s5 = dot<e5>(k, i, std::make_integer_sequence<int, 12>{});
      const double inv_sk =
          1.0 / (norm.atol(i) + norm.rtol() * std::max(std::abs(w0[i]), std::abs(y[i])));
      err5 += (s5 * inv_sk) * (s5 * inv_sk);
    }
    err_sq_ = h * h * (err5 * (1.0 / static_cast<double>(n)));
    result.err = std::sqrt(err_sq_);
    eval_f1();
    result.f1 = k[12];
    double num = 0, den = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      num += (k[12][i] - k[11][i]) * (k[12][i] - k[11][i]);
      den += (w1[i] - y[i]) * (w1[i] - y[i]);
    }
    stiffness_ = den > 0 ? h * std::sqrt(num / den) : 0.0;
    w0_ = w0;
    w1_ = &result.w1;
    dense_.t0 = t0;
    dense_.h = h;
    pending_ = true;
  }

  void compute_dense(Evaluator<Sys>& ev) {
    using namespace dop853_detail;
    auto& k = k_;
    const State& w0 = w0_;
    const double h = dense_.h;
    const Eigen::Index n = w0.size();
    State& y = y_;
    for (int s = 13; s < 16; ++s) {
      for (Eigen::Index i = 0; i < n; ++i) {
        double acc = 0.0;
        for (int j = 0; j < s; ++j) acc += a[s][j] * k[j][i];
        y[i] = w0[i] + h * acc;
      }
      ev.rhs(y, k[s]);
    }
    DenseOutput<dim>& dn = dense_;
    const State& w1 = *w1_;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ydiff = w1[i] - w0[i];
      const double bspl = h * k[0][i] - ydiff;
      dn.r[0][i] = w0[i];
      dn.r[1][i] = ydiff;
      dn.r[2][i] = bspl;
      dn.r[3][i] = ydiff - h * k[12][i] - bspl;
      for (int m = 0; m < 4; ++m) {
        double acc = 0.0;
        for (int j = 0; j < 16; ++j) acc += d[m][j] * k[j][i];
        dn.r[4 + m][i] = h * acc;
      }
    }
    pending_ = false;
  }

  std::array<State, 16> k_;  // stages (kept for the lazy dense output)
  State y_, acc_, w0_;
  const State* w1_ = nullptr;  // the step's end state (the StepResult outlives the dense call)
  bool pending_ = false;   // dense coefficients not yet computed
  DenseOutput<dim> dense_;
  double stiffness_ = 0.0, err_sq_ = 0.0, next_smooth_y_ = 0.0, next_late_ = 0.0;
};

// ---- rodas4, rodas5p ---------------------------------------------------------------------------

/// One step of a Rosenbrock method in Hairer's RODAS form (tableaus.hpp): one Jacobian (kept while
/// the step's start does not change) and one LU of I/(gamma h) - J, then per stage u_s = LU^-1
/// (f(y_s) + sum_{j<s} c_sj u_j / h), with y_s = w0 + sum_{j<s} a_sj u_j for the first stages and
/// y_s = y_(s-1) + u_(s-1) after them; w1 = y + u_last, the error estimate is u_last.
template <class Sys, class Tableau>
class RosenbrockStepper {
 public:
  static constexpr int dim = Sys::dim;  ///< the System's state dimension
  using State = Vec<dim>;               ///< the state vector
  using Mat = Eigen::Matrix<double, dim, dim>;  ///< the Jacobian and the iteration matrix
  /// The stages' storage for n states.
  explicit RosenbrockStepper(Eigen::Index n) : y_(n), fs_(n) {
    for (State& s : u_) s.setZero(n);
    dense_.resize(n);
  }

  /// Returns false when the result is not finite (a singular system included).
  bool step(Evaluator<Sys>& ev, const ErrorNorm<dim>& norm, const State& w0, const State& f0, double t0,
            double h, StepResult<dim>& result) {
    const Eigen::Index n = w0.size();
    const Mat& jac = ev.jacobian(w0);
    Mat m = -jac;
    m.diagonal().array() += 1.0 / (Tableau::gamma * h);
    const Eigen::PartialPivLU<Mat> lu(m);
    ++ev.stats().lu_decompositions;
    const double ih = 1.0 / h;
    auto& u = u_;
    State r(n);
    auto solve_into = [&](int s, const State& fs) {
      for (Eigen::Index i = 0; i < n; ++i) {
        double acc = 0.0;
        for (int j = 0; j < s; ++j) acc += Tableau::c[s][j] * u[j][i];
        r[i] = s == 0 ? fs[i] : fs[i] + acc * ih;
      }
      u[s] = lu.solve(r);
    };
    solve_into(0, f0);
    State& y = y_;
    for (int s = 1; s < Tableau::stages; ++s) {
      for (Eigen::Index i = 0; i < n; ++i) {
        if (s < Tableau::explicit_stages) {
          double acc = w0[i];
          for (int j = 0; j < s; ++j) acc += Tableau::a[s][j] * u[j][i];
          y[i] = acc;
        } else {
          y[i] += u[s - 1][i];
        }
      }
      ev.rhs(y, fs_);
      solve_into(s, fs_);
    }
    const State& e = u[Tableau::stages - 1];
    for (Eigen::Index i = 0; i < n; ++i) result.w1[i] = y[i] + e[i];
    if (!finite<dim>(result.w1) || !finite<dim>(e)) return false;
    result.err = norm(e, w0, result.w1);
    ev.rhs(result.w1, result.f1);
    DenseOutput<dim>& d = dense_;
    d.t0 = t0;
    d.h = h;
    // The dense-output sums sum_j D[m][j] u_j[i] for each row m of the tableau's dense rows.
    constexpr std::size_t rows = std::extent_v<std::remove_reference_t<decltype(Tableau::dense)>, 0>;
    constexpr std::size_t cols = std::extent_v<std::remove_reference_t<decltype(Tableau::dense)>, 1>;
    for (Eigen::Index i = 0; i < n; ++i) {
      std::array<double, rows> dd{};
      for (std::size_t mrow = 0; mrow < rows; ++mrow)
        for (std::size_t j = 0; j < cols; ++j) dd[mrow] += Tableau::dense[mrow][j] * u[j][i];
      d.r[0][i] = w0[i];
      d.r[1][i] = result.w1[i] - w0[i];
      if constexpr (rows == 2) {
        // RODAS 4(3): 3rd-order dense output, r2, r3 from Hairer's d2j, d3j.
        d.r[2][i] = dd[0];
        d.r[3][i] = dd[1];
        d.r[4][i] = d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
      } else {
        // Rodas5P: its 4th-order dense output (1 - th) y0 + th (y1 + (1 - th) (d1 + th d2 + th^2
        // d3)) in DenseOutput's form: th^2 = th - th (1 - th), so r2 = d1, r3 = d2 + d3, r4 = -d3.
        d.r[2][i] = dd[0];
        d.r[3][i] = dd[1] + dd[2];
        d.r[4][i] = -dd[2];
        d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
      }
    }
    return true;
  }
  /// The dense output of the last step (3rd order for RODAS 4(3), 4th for Rodas5P).
  const DenseOutput<dim>& dense(Evaluator<Sys>&) { return dense_; }

 private:
  std::array<State, Tableau::stages> u_;
  State y_, fs_;
  DenseOutput<dim> dense_;
};

}  // namespace stickslip::integration
