// The problems and reference integrators of the integrator benchmarks (bench_integrate.cpp,
// bench_integrate_sweep.cpp, one program). Work-precision of the integrators against SUNDIALS CVODE (BDF, AD Jacobian, dense
// linear solver) and Boost.Odeint's controlled runge_kutta_dopri5, in one binary, and the timing of
// the brute-force sweep against plain loops.
//
// Problems (t in [0, 100], from the paper's initial state x0 = 0.01, y0 = v_b, z0 = 1.1e-5):
//   S3      sigma2 = 50  (stick-slip cycle)
//   S1      sigma2 = 100 (decays to the equilibrium)
//   S3stiff sigma0 = 1e8, sigma1 = 1e4, sigma2 = 50, z0 = 1.1e-8 (same initial bristle force)
//   S1stiff the same with sigma2 = 100
// Error: |x(100) - x_ref(100)| / |x_ref(100)|, counter "err_x"; "err" is the max over components
// of |w - w_ref| / physical scale. The reference is our dopri5 at rtol 1e-13, checked against
// Boost.Odeint's runge_kutta_fehlberg78 at 1e-13 (an independent method and implementation);
// their disagreement is the counter "ref_disagreement" of BM_Reference.
#pragma once


#include <array>
#include <chrono>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <map>
#include <string>

#include "stickslip/integrate/sweep.hpp"
#include "stickslip/model/concept.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

#ifdef STICKSLIP_HAVE_SUNDIALS
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

namespace stickslip::bench_integrate {

using W = std::array<double, 3>;
namespace odeint = boost::numeric::odeint;

// The paper's model as the reference integrators see it: the same vector field (the belt with
// lugre: models/belt.hpp, its stage form) that ours integrates.
inline const models::Belt<models::LuGre> belt_model;
inline W belt_rhs(const std::vector<double>& p, const W& w) {
  W f;
  belt_model.rhs(p.data(), w.data(), f.data());
  return f;
}
inline W to_w(const Eigen::VectorXd& v) { return {v[0], v[1], v[2]}; }
inline Eigen::VectorXd to_vec(const W& w) { return Eigen::Vector3d(w[0], w[1], w[2]); }


struct Problem {
  Parameters p;
  W w0;
  double t_end = 100.0;
};

inline Problem problem(int id) {
  Parameters p;
  switch (id) {
    case 0: p = p.with("sigma2", 50.0); break;
    case 1: p = p.with("sigma2", 100.0); break;
    case 2: p = p.with("sigma0", 1e8).with("sigma1", 1e4).with("sigma2", 50.0); break;
    default: p = p.with("sigma0", 1e8).with("sigma1", 1e4).with("sigma2", 100.0); break;
  }
  return {p, {0.01, p["vb"], 1.1e-5 * 1e5 / p["sigma0"]}, 100.0};
}
inline const char* problem_name(int id) {
  static const char* names[] = {"S3", "S1", "S3stiff", "S1stiff"};
  return names[id];
}

inline W run_ours(const Problem& pr, Method m, double rtol, IntegrationStats* stats = nullptr,
           bool land = true, bool fused = true) {
  IntegrateOptions o;
  o.method = m;
  o.rtol = rtol;
  o.locate_switching = land;
  o.fused_stages = fused;
  o.record_switching = false;
  const IntegrationResult r = integrate(pr.p, to_vec(pr.w0), 0.0, pr.t_end, o);
  if (stats) *stats = r.stats;
  return to_w(r.w);
}

// The parameters in a fixed-size array: odeint copies the system object as it goes, and a
// std::vector member would make each copy an allocation (the reference runs 1.7x slower with one;
// docs/decisions.md).
using BeltParams = std::array<double, models::Belt<models::LuGre>::num_params>;
inline BeltParams fixed_params(const Parameters& p) {
  BeltParams a;
  std::copy_n(p.values().begin(), a.size(), a.begin());
  return a;
}
struct OdeintSys {
  BeltParams pv;
  void operator()(const W& x, W& dxdt, double) const { belt_model.rhs(pv.data(), x.data(), dxdt.data()); }
};

inline W run_odeint_dopri5(const Problem& pr, double rtol, std::size_t* steps = nullptr) {
  W x = pr.w0;
  // Scalar absolute tolerance: rtol times the smallest physical scale (z: F_S / sigma0), so that
  // no component is less strictly controlled than in ours.
  const double atol = rtol * physical_scales(pr.p)[2];
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<W>>(atol, rtol);
  const std::size_t n = odeint::integrate_adaptive(stepper, OdeintSys{fixed_params(pr.p)}, x, 0.0,
                                                   pr.t_end, 1e-6);
  if (steps) *steps = n;
  return x;
}

inline W run_odeint_rkf78(const Problem& pr, double rtol) {
  W x = pr.w0;
  const double atol = rtol * physical_scales(pr.p)[2];
  auto stepper = odeint::make_controlled<odeint::runge_kutta_fehlberg78<W>>(atol, rtol);
  odeint::integrate_adaptive(stepper, OdeintSys{fixed_params(pr.p)}, x, 0.0, pr.t_end, 1e-6);
  return x;
}

#ifdef STICKSLIP_HAVE_SUNDIALS
struct Cvode {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  std::vector<double> pv;

  static int rhs(realtype, N_Vector y, N_Vector yd, void* user) {
    const auto& pv = *static_cast<std::vector<double>*>(user);
    const double* v = N_VGetArrayPointer(y);
    const W f = belt_rhs(pv, W{v[0], v[1], v[2]});
    double* d = N_VGetArrayPointer(yd);
    d[0] = f[0];
    d[1] = f[1];
    d[2] = f[2];
    return 0;
  }
  // The Jacobian is the AD Jacobian of the one vector field (linear/jacobian.hpp).
  static int jac(realtype, N_Vector y, N_Vector, SUNMatrix j, void* user, N_Vector, N_Vector, N_Vector) {
    const auto& pv = *static_cast<std::vector<double>*>(user);
    const double* v = N_VGetArrayPointer(y);
    const Eigen::Matrix3d m = state_jacobian(belt_model, pv.data(), v);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) SM_ELEMENT_D(j, r, c) = m(r, c);
    return 0;
  }

  Cvode(const Problem& pr, double rtol) : pv(pr.p.values()) {
    SUNContext_Create(nullptr, &ctx);
    y = N_VNew_Serial(3, ctx);
    atol = N_VNew_Serial(3, ctx);
    const W sc = to_w(physical_scales(pr.p));
    for (int i = 0; i < 3; ++i) {
      NV_Ith_S(y, i) = pr.w0[i];
      NV_Ith_S(atol, i) = rtol * sc[i];  // the same absolute tolerances as ours
    }
    mem = CVodeCreate(CV_BDF, ctx);
    CVodeInit(mem, rhs, 0.0, y);
    CVodeSVtolerances(mem, rtol, atol);
    CVodeSetUserData(mem, &pv);
    a = SUNDenseMatrix(3, 3, ctx);
    ls = SUNLinSol_Dense(y, a, ctx);
    CVodeSetLinearSolver(mem, ls, a);
    CVodeSetJacFn(mem, jac);
    CVodeSetMaxNumSteps(mem, 50'000'000);
  }
  ~Cvode() {
    CVodeFree(&mem);
    SUNLinSolFree(ls);
    SUNMatDestroy(a);
    N_VDestroy(atol);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  W run(const W& w0, double t_end, long* steps = nullptr) {
    for (int i = 0; i < 3; ++i) NV_Ith_S(y, i) = w0[i];
    CVodeReInit(mem, 0.0, y);
    realtype t = 0;
    CVode(mem, t_end, y, &t, CV_NORMAL);
    if (steps) CVodeGetNumSteps(mem, steps);
    return {NV_Ith_S(y, 0), NV_Ith_S(y, 1), NV_Ith_S(y, 2)};
  }
};
#endif

}  // namespace stickslip::bench_integrate
