#include "stickslip/integrate/integrator.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>

#include "stickslip/integrate/integrate_impl.hpp"
#include "stickslip/model/model_concept.hpp"

namespace stickslip {

std::string_view method_name(Method m) {
  switch (m) {
    case Method::automatic: return "auto";
    case Method::dopri5: return "dopri5";
    case Method::rodas4: return "rodas4";
    case Method::rodas5p: return "rodas5p";
    case Method::dop853: return "dop853";
  }
  return "?";
}

Method method_from_name(std::string_view name) {
  if (name == "auto" || name == "automatic") return Method::automatic;
  if (name == "explicit" || name == "dopri5") return Method::dopri5;
  if (name == "implicit" || name == "rodas4") return Method::rodas4;
  if (name == "rodas5p") return Method::rodas5p;
  if (name == "dop853") return Method::dop853;
  throw InputError(fmt::format(
      "method '{}' is unknown (allowed: auto, explicit (= dopri5), dop853, implicit (= rodas4), rodas5p)",
      name));
}

std::string_view status_name(IntegrationStatus s) {
  switch (s) {
    case IntegrationStatus::success: return "success";
    case IntegrationStatus::stopped: return "stopped";
    case IntegrationStatus::step_size_underflow: return "step_size_underflow";
    case IntegrationStatus::max_steps: return "max_steps";
    case IntegrationStatus::non_finite: return "non_finite";
    case IntegrationStatus::zeno: return "zeno";
    case IntegrationStatus::mode_conflict: return "mode_conflict";
  }
  return "?";
}

std::string_view mode_name(ContactMode m) {
  switch (m) {
    case ContactMode::slip_negative: return "slip-";
    case ContactMode::stick: return "stick";
    case ContactMode::slip_positive: return "slip+";
  }
  return "?";
}

namespace integration {

void validate_options(const Eigen::VectorXd& w0, Eigen::Index n, double t0, double t_end,
                      const IntegrateOptions& options) {
  if (w0.size() != n)
    throw InputError(fmt::format("initial state has {} components (allowed: {})", w0.size(), n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(w0[i]))
      throw InputError(fmt::format("initial state component {} = {} is not finite", i, w0[i]));
  if (!std::isfinite(t0)) throw InputError(fmt::format("t0 = {} is not finite", t0));
  if (!std::isfinite(t_end) || !(t_end > t0))
    throw InputError(fmt::format("t_end = {} is out of range (allowed: finite, t_end > t0 = {})",
                                 t_end, t0));
  if (!(options.rtol >= 1e-14 && options.rtol <= 1e-2))
    throw InputError(fmt::format("rtol = {} is out of range (allowed: 1e-14 <= rtol <= 1e-2)", options.rtol));
  if (!options.atol.empty() && static_cast<Eigen::Index>(options.atol.size()) != n)
    throw InputError(fmt::format("atol has {} entries (allowed: none, or one per state: {})",
                                 options.atol.size(), n));
  for (std::size_t i = 0; i < options.atol.size(); ++i)
    if (!std::isfinite(options.atol[i]))
      throw InputError(fmt::format("atol[{}] = {} is not finite (negative: default)", i, options.atol[i]));
  if (!(options.h_max > 0))
    throw InputError(fmt::format("h_max = {} is out of range (allowed: h_max > 0)", options.h_max));
  if (!(options.h_initial >= 0) || !std::isfinite(options.h_initial))
    throw InputError(fmt::format("h_initial = {} is out of range (allowed: >= 0, 0 = automatic)", options.h_initial));
  if (options.fixed_step && !(options.h_initial > 0))
    throw InputError("fixed_step needs h_initial > 0 (the step size)");
  if (options.max_steps < 1)
    throw InputError(fmt::format("max_steps = {} is out of range (allowed: >= 1)", options.max_steps));
  if (options.max_rejections < 1)
    throw InputError(
        fmt::format("max_rejections = {} is out of range (allowed: >= 1)", options.max_rejections));
  if (options.zeno_events < 2)
    throw InputError(fmt::format("zeno_events = {} is out of range (allowed: >= 2)", options.zeno_events));
  if (!(options.zeno_window >= 0) || !std::isfinite(options.zeno_window))
    throw InputError(fmt::format("zeno_window = {} is out of range (allowed: finite, >= 0, 0 = "
                                 "1e-9 (t_end - t0))", options.zeno_window));
  for (std::size_t s = 0; s < options.sections.size(); ++s) {
    const Section& sec = options.sections[s];
    if (sec.component < 0 || sec.component >= n)
      throw InputError(fmt::format("section {} component = {} is out of range (allowed: 0 .. {}, "
                                   "the state's components)", s, sec.component, n - 1));
    if (!std::isfinite(sec.value))
      throw InputError(fmt::format("section {} value = {} is not finite", s, sec.value));
    if (sec.direction < -1 || sec.direction > 1)
      throw InputError(fmt::format("section {} direction = {} is out of range (allowed: -1, 0, +1)",
                                   s, sec.direction));
  }
  if (options.output == OutputMode::uniform) {
    if (!(options.output_step > 0) || !std::isfinite(options.output_step))
      throw InputError(fmt::format("output step = {} is out of range (allowed: > 0)", options.output_step));
    const double rows = std::floor((t_end - t0) / options.output_step) + 1;
    if (rows > static_cast<double>(options.max_samples))
      throw InputError(fmt::format(
          "output step = {} gives {} rows on [{}, {}], more than the limit max_samples = {}",
          options.output_step, rows, t0, t_end, options.max_samples));
  }
}

namespace {

// The linear test system as a System of the steppers: f = A w, its "switching surface" w[1] =
// switching_value.
struct LinearWrap {
  static constexpr int dim = 3;
  static constexpr bool has_stage_form = false;
  using W = Vec<3>;
  Eigen::Matrix3d a;
  double switching_value;
  double switching_scale;  // the scale of w[1] (landing tolerance rtol times it)
  Eigen::Index n() const { return 3; }
  void rhs(const W& w, W& f) const { f = a * w; }
  Eigen::Matrix3d jacobian(const W&) const { return a; }
  int switching_count() const { return 1; }
  void switching(const W& w, double* g) const { g[0] = switching_value - w[1]; }
  void switching_scales(double* s) const { s[0] = switching_scale; }
};

}  // namespace

}  // namespace integration

Eigen::VectorXd physical_scales(const Parameters& p) { return p.model().impl().scales(p); }

IntegrationResult integrate(const Parameters& p, const Eigen::VectorXd& w0, double t0, double t_end,
                            const IntegrateOptions& options, const StepObserver& observer) {
  return p.model().impl().integrate(p, w0, t0, t_end, options, observer);
}

IntegrationResult integrate(const LinearSystem& sys, const Eigen::VectorXd& w0, double t0,
                            double t_end, const IntegrateOptions& options, const StepObserver& observer) {
  const integration::LinearWrap wrap{sys.a, sys.switching_value, sys.scales[1]};
  const integration::Vec<3> start = w0.size() == 3 ? integration::Vec<3>(w0) : integration::Vec<3>::Zero();
  if (w0.size() != 3) integration::validate_options(w0, 3, t0, t_end, options);
  const integration::Vec<3> scales = sys.scales;
  auto call = [&](const integration::StepViewT<3>& v) {
    return integration::call_public_observer(observer, v);
  };
  return integration::integrate_system(
      wrap, scales, start, t0, t_end, options,
      observer ? integration::ObserverRef<3>::of(call) : integration::ObserverRef<3>{});
}

double spectral_radius(const Parameters& p, const Eigen::VectorXd& w) {
  return p.model().impl().spectral_radius(p, w);
}

double locate_on_step(const DenseStep& dense, const std::function<double(const Eigen::VectorXd&)>& g,
                      double lo, double hi) {
  return integration::locate(dense, g, lo, hi);
}

}  // namespace stickslip
