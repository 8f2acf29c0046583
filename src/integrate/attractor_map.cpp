// Attractor maps (integrate/basin.hpp, MapPlan): the attractor of one simulation per cell of a
// grid of two parameters, in chunks of rows, with the same records and keys as basin stability.
#include "stickslip/integrate/basin.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <map>
#include <string_view>

#include "stickslip/bifurcation/chart.hpp"
#include "stickslip/bifurcation/hopf_curve.hpp"  // max_plane_cells
#include "stickslip/core/error.hpp"
#include "stickslip/integrate/integrate_impl.hpp"  // validate_options
#include "stickslip/model/model_concept.hpp"
#include "stickslip/sweep/chunks.hpp"

#include "basin_records.hpp"
#include "stickslip/version.hpp"

namespace stickslip {

using namespace basin_detail;

// ---- attractor maps ----------------------------------------------------------------------

MapPlan::MapPlan(const Parameters& base, const MapOptions& options) : base_(base), o_(options) {
  o_.attractor.linear_rate_decides = true;
  o_.attractor.stop_when_converged = true;
  validate(o_.attractor);
  // The grid is the chart's (the region map of assemble() labels every cell): its rules, checked
  // here so that a bad grid is refused before any row is computed rather than after the last.
  for (const ParamRange* r : {&o_.x, &o_.y})
    if (r->n < 2 || r->n > max_map_axis)
      throw InputError(fmt::format("{} {} is out of range (allowed: an integer from 2 to {})",
                                   r == &o_.x ? "--nx" : "--ny", r->n, max_map_axis));
  if (o_.x.n > max_plane_cells / o_.y.n)
    throw InputError(fmt::format("--nx {} --ny {}: grid out of range (allowed: nx, ny >= 2 and nx * ny <= {})",
                                 o_.x.n, o_.y.n, max_plane_cells));
  // Each range (finite, A < B, positive ends when logarithmic, valid parameters and an
  // equilibrium at its ends: validate_range, as the region map checks it), then the corners.
  // A forced model has no equilibrium: its cells are classified on the stroboscopic map
  // (integrate/forced.hpp) and have no linear label.
  const bool needs_equilibrium = !base.model().info().forced();
  ix_ = validate_range(o_.x, base, "--x-range", needs_equilibrium);
  iy_ = validate_range(o_.y, base, "--y-range", needs_equilibrium);
  if (ix_ == iy_) throw InputError(fmt::format("--x and --y name the same parameter ({})", base.name(ix_)));
  o_.x.param = base.name(ix_);
  o_.y.param = base.name(iy_);
  // Every constraint on the parameters of the library's models is linear (e.g. Fs >= Fc), so the
  // corners decide for every cell (validate_plane's rule).
  for (double xv : {o_.x.from, o_.x.to})
    for (double yv : {o_.y.from, o_.y.to}) {
      std::vector<double> v = base.values();
      v[ix_] = xv;
      v[iy_] = yv;
      base.set().validate(v, fmt::format("map corner ({}={}, {}={})", o_.x.param, format_double(xv), o_.y.param,
                                         format_double(yv)));
    }
  if (!(std::isfinite(o_.t_end) && o_.t_end > 0))
    throw InputError(fmt::format("--t-end {} is out of range (allowed: finite, > 0)", o_.t_end));
  if (o_.threads < 1 || o_.threads > 1024)
    throw InputError(fmt::format("--threads {} is out of range (allowed: an integer from 1 to 1024)", o_.threads));
  if (o_.w0 && (o_.w0->size() != base.model().dim() || !o_.w0->allFinite()))
    throw InputError(fmt::format("the initial state has {} components (allowed: {} finite values)", o_.w0->size(),
                                 base.model().dim()));
  integration::validate_options(o_.w0 ? *o_.w0 : paper_initial_state(base), base.model().dim(), 0.0, o_.t_end,
                                o_.integrate);
}

std::string MapPlan::compute_chunk(std::size_t row) const {
  std::string bytes;
  const double yv = o_.y.at(row);
  std::optional<Eigen::VectorXd> prev;
  for (std::size_t i = 0; i < o_.x.n; ++i) {
    std::vector<double> v = base_.values();
    v[ix_] = o_.x.at(i);
    v[iy_] = yv;
    const Parameters p = base_.model().parameters(v);
    Eigen::VectorXd w0 = o_.w0 ? *o_.w0 : paper_initial_state(p);
    if (o_.continue_from_neighbour && prev) w0 = *prev;
    const SimulationResult s = simulate(p, w0, 0.0, o_.t_end, o_.integrate, o_.attractor);
    put_sample(bytes, classify(s));
    if (s.attractor == AttractorKind::cycle && s.cycle.section_state.size() == w0.size())
      prev = s.cycle.section_state;
    else if (s.integration.w.allFinite())
      prev = s.integration.w;
  }
  return bytes;
}

std::string MapPlan::key() const {
  return fmt::format("map stickslip {}\n{}\n{}\nx={} {} {} {} {}\ny={} {} {} {} {}\ncontinue={}\nw0={}", version,
                     parameters_key(base_), options_key(o_.integrate, o_.attractor, o_.t_end), o_.x.param,
                     key_number(o_.x.from), key_number(o_.x.to), o_.x.n, static_cast<int>(o_.x.spacing), o_.y.param,
                     key_number(o_.y.from), key_number(o_.y.to), o_.y.n, static_cast<int>(o_.y.spacing),
                     o_.continue_from_neighbour, [&] {
                       std::string s;
                       if (o_.w0)
                         for (double v : *o_.w0) s += fmt::format("{} ", key_number(v));
                       return s;
                     }());
}

void MapPlan::check_chunk(std::size_t row, const std::string& bytes) const {
  if (row >= o_.y.n)
    throw InputError(fmt::format("row {} is not one of the plan's (allowed: 0 .. {})", row, o_.y.n - 1));
  (void)decode_chunk(bytes, o_.x.n, 0, "cell");
}

MapResult MapPlan::assemble(const std::vector<std::string>& chunks) const {
  if (chunks.size() != o_.y.n) throw InputError("map: the chunks do not match the plan");
  MapResult r;
  r.nx = o_.x.n;
  r.ny = o_.y.n;
  // The linear stability of each cell: the chart's region map on the same grid (a forced model:
  // -1 everywhere, the label of "no equilibrium").
  const std::vector<std::int8_t> labels = base_.model().info().forced()
                                              ? std::vector<std::int8_t>(r.nx * r.ny, std::int8_t(-1))
                                              : region_map(base_, o_.x, o_.y, 1);
  for (std::size_t j = 0; j < r.ny; ++j) {
    std::vector<BasinSample> row;
    try {
      row = decode_chunk(chunks[j], r.nx, 0, "cell");
    } catch (const InputError& e) {
      throw InputError(fmt::format("map: row {}: {}", j, e.what()));
    }
    for (std::size_t i = 0; i < r.nx; ++i) {
      MapCell c;
      c.result = row[i];
      c.result.label = c.result.kind == AttractorKind::equilibrium ? 0 : c.result.kind == AttractorKind::cycle ? 1 : -1;
      c.linear_label = labels[j * r.nx + i];
      r.cells.push_back(c);
    }
  }
  return r;
}

MapResult run(const MapPlan& plan, const std::function<void(double)>& progress) {
  return plan.assemble(all_chunks(plan, progress));
}

MapResult attractor_map(const Parameters& base, const MapOptions& options, const std::function<void(double)>& progress) {
  return run(MapPlan(base, options), progress);
}

}  // namespace stickslip
