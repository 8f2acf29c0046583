#include "stickslip/io/output.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <stdexcept>

#include "stickslip/version.hpp"

namespace stickslip {

void CsvTable::add_column(std::string name, std::string unit, std::vector<double> values, bool empty_nan) {
  if (!columns.empty() && values.size() != rows())
    throw std::logic_error("CsvTable: column " + name + " has a different length");
  nan_as_empty.push_back(empty_nan);
  names.push_back(std::move(name));
  units.push_back(std::move(unit));
  columns.push_back(std::move(values));
}

namespace {
bool physical(const std::string& unit) { return !unit.empty() && unit != "1"; }
}  // namespace

OutputUnits output_units(const ModelInfo& model) {
  const bool forced_time = model.forcing && model.forcing->time_state >= 0 && model.forcing->time_state < model.dim();
  const bool has_units =
      std::any_of(model.states.begin(), model.states.end(), [](const StateInfo& s) { return physical(s.unit); });
  const std::string time = forced_time ? model.states[std::size_t(model.forcing->time_state)].unit
                                       : std::string(has_units ? "s" : "");
  auto unit = [](const std::string& u) { return physical(u) ? u : std::string(); };
  const bool timed = physical(time);
  return OutputUnits{unit(time),
                     timed ? "1/" + time : std::string(),
                     timed ? "rad/" + time : std::string(),
                     model.states.empty() ? std::string() : unit(model.states.front().unit),
                     model.switching.empty() ? std::string() : unit(model.switching.front().unit),
                     // A model with units is in SI (docs/model_files.md).
                     time == "s" ? std::string("N") : std::string()};
}

std::string unit_suffix(const std::string& unit) { return physical(unit) ? " " + unit : std::string(); }

std::string to_csv(const CsvTable& t) {
  std::string out;
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    if (c) out += ',';
    // No unit, or "1" (what a model file's parameter without a unit has): a bare name.
    out += physical(t.units[c]) ? t.names[c] + " [" + t.units[c] + "]" : t.names[c];
  }
  out += '\n';
  const std::size_t n = t.rows();
  fmt::memory_buffer buf;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c) buf.push_back(',');
      const double v = t.columns[c][r];
      if (std::isnan(v) && c < t.nan_as_empty.size() && t.nan_as_empty[c]) continue;
      fmt::format_to(std::back_inserter(buf), "{}", v);
    }
    buf.push_back('\n');
  }
  out.append(buf.data(), buf.size());
  return out;
}

nlohmann::json parameters_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < p.size(); ++i) j[p.name(i)] = p[i];
  return j;
}

nlohmann::json metadata_json(const std::string& command, const Parameters& p,
                             const std::vector<std::string>& argv) {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  nlohmann::json units = nlohmann::json::object();
  for (const auto& info : p.set().infos()) units[info.name] = info.unit;
  nlohmann::json opts = nlohmann::json::object();
  for (const auto& [k, v] : p.model().info().options) opts[k] = v;
  nlohmann::json states = nlohmann::json::array();
  for (const auto& s : p.model().info().states) states.push_back({{"name", s.name}, {"unit", s.unit}});
  return {{"tool", "stickslip"},        {"version", version},   {"command", command},
          {"argv", argv},               {"parameters", parameters_json(p)},
          {"parameter_units", units},   {"seeds", nlohmann::json::array()},
          {"created_utc", stamp},
          {"model", {{"name", p.model().name()}, {"options", opts}, {"states", states}}}};
}

}  // namespace stickslip
