// The file model (models/file_model.hpp): its defaults for what a file leaves out, and every
// algorithm instantiated for it (model/model_impl.hpp).
#include "stickslip/models/file_model.hpp"

#include <algorithm>
#include <cmath>

#include "stickslip/model/model_impl.hpp"

namespace stickslip::models {

// The parameter-only lists run at every equilibrium solve (each sample of a scan): scratch per
// thread, no allocation per call.
const std::vector<double>& eval_file_program_at(const FileProgram& prog, const double* p, const double* w) {
  thread_local std::vector<double> slots;
  thread_local std::vector<double> out;
  out.resize(prog.outputs.size());
  eval_file_program(prog, p, w, out.data(), slots);
  return out;
}

namespace {
const std::vector<double>& tail(const FileProgram& prog, const double* p) {
  return eval_file_program_at(prog, p);
}
}  // namespace

// Defaults for what a file leaves out (docs/model_files.md): the initial state 0; the equilibrium
// guess the initial state; a state's scale max(|guess|, |initial|), else 1; a switching
// function's scale its size at the guess and the initial state, else 1; the stick speed the
// scale of the first contact.
void FileModel::initial_state(const double* p, double* w) const {
  const std::vector<double>& v = tail(prog_->initial, p);
  for (std::size_t i = 0; i < v.size(); ++i) w[i] = std::isnan(v[i]) ? 0.0 : v[i];
}

void FileModel::equilibrium_guess(const double* p, double* w) const {
  const std::vector<double> g = tail(prog_->guess, p);
  std::vector<double> w0(g.size());
  initial_state(p, w0.data());
  for (std::size_t i = 0; i < g.size(); ++i) w[i] = std::isnan(g[i]) ? w0[i] : g[i];
}

void FileModel::scales(const double* p, double* s) const {
  const std::vector<double> given = tail(prog_->scales, p);
  const int n = size();
  std::vector<double> g(static_cast<std::size_t>(n)), w0(static_cast<std::size_t>(n));
  equilibrium_guess(p, g.data());
  initial_state(p, w0.data());
  for (int i = 0; i < n; ++i) {
    double v = given[static_cast<std::size_t>(i)];
    if (std::isnan(v)) v = std::max(std::abs(g[static_cast<std::size_t>(i)]), std::abs(w0[static_cast<std::size_t>(i)]));
    s[i] = std::isfinite(v) && v > 0 ? std::abs(v) : 1.0;
  }
}

void FileModel::continuation_scales(const double* p, double* s) const {
  const std::vector<double> given = tail(prog_->continuation_scales, p);
  scales(p, s);
  for (std::size_t i = 0; i < given.size(); ++i)
    if (std::isfinite(given[i]) && given[i] != 0) s[i] = std::abs(given[i]);
}

void FileModel::switching_scales(const double* p, double* s) const {
  const std::vector<double> given = tail(prog_->switching_scales, p);
  const int n = size(), m = switching_count();
  std::vector<double> g(static_cast<std::size_t>(n)), w0(static_cast<std::size_t>(n));
  equilibrium_guess(p, g.data());
  initial_state(p, w0.data());
  std::vector<double> at_g(static_cast<std::size_t>(m)), at_0(static_cast<std::size_t>(m));
  switching(p, g.data(), at_g.data());
  switching(p, w0.data(), at_0.data());
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double v = given[k];
    if (std::isnan(v)) v = std::max(std::abs(at_g[k]), std::abs(at_0[k]));
    s[i] = std::isfinite(v) && v > 0 ? std::abs(v) : 1.0;
  }
}

double FileModel::stick_speed(const double* p) const {
  if (prog_->has_stick_speed) return std::abs(tail(prog_->stick_speed, p)[0]);
  if (prog_->contacts == 0) return 1.0;
  std::vector<double> s(static_cast<std::size_t>(switching_count()));
  switching_scales(p, s.data());
  return s[0];
}

Model make_file_model(std::shared_ptr<const ModelInfo> info, std::shared_ptr<const FilePrograms> programs) {
  if (programs->set_valued) return make_file_contact_model(std::move(info), std::move(programs));
  // Files of 2 or 3 states (forced: with the time) get fixed-size vectors and derivative lanes.
  switch (programs->field.num_states) {
    case 2: return make_file_model_2(std::move(info), std::move(programs));
    case 3: return make_file_model_3(std::move(info), std::move(programs));
    default: break;
  }
  return make_model<FileModel>(std::move(info), std::move(programs));
}

}  // namespace stickslip::models
