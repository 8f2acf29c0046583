#include "stickslip/integrate/sweep.hpp"

#include <cmath>
#include <fmt/format.h>
#include <mutex>
#include <thread>

namespace stickslip {

SweepDirection direction_from_name(std::string_view name) {
  if (name == "up") return SweepDirection::up;
  if (name == "down") return SweepDirection::down;
  if (name == "both") return SweepDirection::both;
  throw InputError(fmt::format("direction '{}' is unknown (allowed: up, down, both)", name));
}

namespace {

std::vector<SweepPoint> run_branch(const std::vector<Parameters>& grid, const std::vector<double>& values,
                                   bool up, const SweepOptions& options, const Eigen::VectorXd& w_first,
                                   const std::function<void()>& tick) {
  std::vector<SweepPoint> out;
  out.reserve(grid.size());
  Eigen::VectorXd start = w_first;
  for (std::size_t jj = 0; jj < grid.size(); ++jj) {
    const std::size_t j = up ? jj : grid.size() - 1 - jj;
    SweepPoint pt;
    pt.value = values[j];
    pt.up = up;
    pt.start = start;
    const SimulationResult r = simulate(grid[j], start, 0.0, options.duration, options.integrate, options.attractor);
    pt.attractor = r.attractor;
    pt.status = r.integration.status;
    pt.failed = !r.integration.ok();
    pt.message = r.message;
    pt.final_state = r.integration.w;
    pt.t_end = r.integration.t;
    pt.equilibrium_distance = r.equilibrium_distance;
    pt.stats = r.integration.stats;
    if (r.attractor == AttractorKind::cycle) pt.cycle = r.cycle;
    // Continuation: the next point starts on this attractor (a section return of the cycle, or
    // the final state); a failed point leaves the start unchanged.
    if (!pt.failed)
      start = r.attractor == AttractorKind::cycle ? r.cycle.section_state : r.integration.w;
    out.push_back(std::move(pt));
    if (tick) tick();
  }
  return out;
}

}  // namespace

SweepResult sweep(const Parameters& base, const SweepOptions& options,
                  const std::function<void(double)>& progress) {
  if (options.n < 2) throw InputError(fmt::format("n = {} is out of range (allowed: n >= 2)", options.n));
  if (!std::isfinite(options.from) || !std::isfinite(options.to) || options.from == options.to)
    throw InputError(fmt::format("from = {}, to = {}: need finite from != to", options.from, options.to));
  if (!(options.duration > 0) || !std::isfinite(options.duration))
    throw InputError(fmt::format("t_end = {} is out of range (allowed: t_end > 0)", options.duration));
  if (options.threads < 1) throw InputError(fmt::format("threads = {} is out of range (allowed: >= 1)", options.threads));
  const std::size_t which = base.index(options.param);
  const double lo = std::min(options.from, options.to), hi = std::max(options.from, options.to);
  std::vector<double> values(options.n);
  std::vector<Parameters> grid;
  grid.reserve(options.n);
  for (std::size_t j = 0; j < options.n; ++j) {
    values[j] = j + 1 == options.n ? hi : lo + (hi - lo) * static_cast<double>(j) / static_cast<double>(options.n - 1);
    grid.push_back(base.with(which, values[j]));  // throws InputError for a value out of range
  }
  const Eigen::VectorXd w_first = options.w0 ? *options.w0 : paper_initial_state(grid.front());
  // Check integration and attractor options once, up front (InputError before any work).
  {
    IntegrateOptions check = options.integrate;
    check.max_steps = 1;
    (void)simulate(grid.front(), w_first, 0.0, options.duration, check, options.attractor);
  }
  const bool do_up = options.direction != SweepDirection::down;
  const bool do_down = options.direction != SweepDirection::up;
  const double total = static_cast<double>(options.n) * ((do_up ? 1 : 0) + (do_down ? 1 : 0));
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  auto tick = [&] {
    const std::size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(mutex);
      progress(static_cast<double>(d) / total);
    }
  };
  SweepResult res;
  // The down sweep starts from the paper's state at the top value unless w0 was given.
  const Eigen::VectorXd w_first_down = options.w0 ? *options.w0 : paper_initial_state(grid.back());
  if (do_up && do_down && options.threads >= 2) {
    std::thread down([&] { res.down = run_branch(grid, values, false, options, w_first_down, tick); });
    res.up = run_branch(grid, values, true, options, w_first, tick);
    down.join();
  } else {
    if (do_up) res.up = run_branch(grid, values, true, options, w_first, tick);
    if (do_down) res.down = run_branch(grid, values, false, options, w_first_down, tick);
  }
  return res;
}

}  // namespace stickslip
