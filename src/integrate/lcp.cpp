// Siconos numerics is loaded when the first LCP is solved (dlopen by its soname), not linked:
// linked, its BLAS (OpenBLAS) starts a thread pool before main, with the termination signals
// unblocked, and a SIGTERM to the CLI could then land on one of those threads and end the process
// without removing its staging folder (apps/stickslip/staging.cpp blocks the signals in every
// thread it creates; tests/kill_test.py caught it). Loaded here, from a thread that has them
// blocked, the pool inherits that mask. docs/decisions.md.
#include "stickslip/integrate/lcp.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include <siconos/numerics/LCP_Solvers.h>
#include <siconos/numerics/LinearComplementarityProblem.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/lcp_cst.h>

namespace stickslip {

namespace {

/// The functions of Siconos numerics this file calls, resolved once.
struct Siconos {
  decltype(&::NM_create) nm_create = nullptr;
  decltype(&::NM_free) nm_free = nullptr;
  decltype(&::solver_options_create) options_create = nullptr;
  decltype(&::lcp_driver_DenseMatrix) lcp_dense = nullptr;
  std::string error;  ///< why it could not be loaded ("" when loaded)
};

const Siconos& siconos() {
  static const Siconos api = [] {
    Siconos a;
    void* h = ::dlopen(STICKSLIP_SICONOS_NUMERICS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = ::dlerror();
      a.error = std::string("Siconos numerics (" STICKSLIP_SICONOS_NUMERICS_SONAME ") could not be loaded: ") +
                (e ? e : "unknown error");
      return a;
    }
    auto get = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(::dlsym(h, name));
      if (!fn && a.error.empty()) a.error = std::string("Siconos numerics has no ") + name;
    };
    get(a.nm_create, "NM_create");
    get(a.nm_free, "NM_free");
    get(a.options_create, "solver_options_create");
    get(a.lcp_dense, "lcp_driver_DenseMatrix");
    return a;
  }();
  return api;
}

/// Lemke's solver options, made once per concurrent solve and kept for the life of the process.
/// Siconos 4.4.0 (Debian's, soname .so.7) frees in `solver_options_delete` what the options hold
/// but not the options themselves (LeakSanitizer: 120 bytes per solve); later versions free both.
/// So neither "delete" nor "delete, then free" is right for every version, and the options are
/// not deleted: a pool hands them out, and a solve leaves them as Lemke's driver found them
/// (it reads the iteration limit and tolerance and writes only its output slots).
class LemkeOptions {
 public:
  SolverOptions* take(const Siconos& api) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        SolverOptions* o = free_.back();
        free_.pop_back();
        return o;
      }
    }
    return api.options_create(SICONOS_LCP_LEMKE);
  }
  void give_back(SolverOptions* o) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(o);
  }

 private:
  std::mutex mutex_;
  std::vector<SolverOptions*> free_;
};

LemkeOptions& lemke_options() {
  static LemkeOptions* pool = new LemkeOptions;  // never destroyed: solves may run during exit
  return *pool;
}

}  // namespace

std::string lcp_solver_error() { return siconos().error; }

LcpSolution solve_lcp(const Eigen::MatrixXd& m, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  LcpSolution out;
  out.z = Eigen::VectorXd::Zero(n);
  out.w = Eigen::VectorXd::Zero(n);
  if (n == 0) {
    out.solved = true;
    return out;
  }
  const Siconos& api = siconos();
  if (!api.error.empty()) {
    out.info = -1;
    return out;
  }
  // Siconos keeps a dense matrix column-major in matrix0, as Eigen does.
  NumericsMatrix* nm = api.nm_create(NM_DENSE, n, n);
  std::copy(m.data(), m.data() + std::size_t(n) * std::size_t(n), nm->matrix0);
  std::vector<double> qv(q.data(), q.data() + n);
  LinearComplementarityProblem problem{n, nm, qv.data()};
  SolverOptions* options = lemke_options().take(api);
  if (!options) {
    api.nm_free(nm);
    out.info = -1;
    return out;
  }
  out.info = api.lcp_dense(&problem, out.z.data(), out.w.data(), options);
  lemke_options().give_back(options);
  api.nm_free(nm);
  if (out.info != 0) return out;
  // The answer is checked here, not trusted: w = M z + q, z >= 0, w >= 0, z_i w_i = 0, to 1e-10
  // of the size of the data.
  const double size = std::max({1e-300, m.cwiseAbs().maxCoeff() * out.z.cwiseAbs().maxCoeff(),
                                q.cwiseAbs().maxCoeff()});
  const Eigen::VectorXd w = m * out.z + q;
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    ok = ok && out.z[i] >= -1e-10 * size && w[i] >= -1e-10 * size &&
         std::min(std::abs(out.z[i]), std::abs(w[i])) <= 1e-10 * size;
  }
  out.w = w;
  out.solved = ok;
  return out;
}

BoxFriction solve_box_friction(const Eigen::MatrixXd& a, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& bound) {
  const Eigen::Index n = q.size();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = a;
  m.topRightCorner(n, n).setIdentity();
  m.bottomLeftCorner(n, n) = -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd qq(2 * n);
  qq.head(n) = q - a * bound;
  qq.tail(n) = 2 * bound;
  const LcpSolution s = solve_lcp(m, qq);
  BoxFriction out;
  out.solved = s.solved;
  if (!s.solved) return out;
  // z = (lambda+, a-), w = (a+, lambda-): F = b - lambda+, a = a+ - a-.
  out.force = bound - s.z.head(n);
  out.accel = s.w.head(n) - s.z.tail(n);
  return out;
}

}  // namespace stickslip
