// Output files: CSV tables with units in the header and round-trip precision, JSON summaries with
// metadata. (The command line tool writes a run's files as one transaction: apps/stickslip/staging.hpp.)
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stickslip/model/parameters.hpp"

namespace stickslip {

/// A table stored by columns. Header cells are "name [unit]" (unit omitted when empty or "1").
struct CsvTable {
  std::vector<std::string> names;  ///< the column names
  std::vector<std::string> units;  ///< their units ("" or "1": none)
  std::vector<std::vector<double>> columns;  ///< the values, one vector per column
  /// Per column: a NaN is written as an empty cell (a value that does not exist, such as the
  /// parameter's value of a study without a parameter), not as `nan` (a value that could not be
  /// computed).
  std::vector<bool> nan_as_empty;

  /// Append a column (`empty_nan`: NaN written as an empty cell). @throws std::logic_error for a
  /// length other than the table's.
  void add_column(std::string name, std::string unit, std::vector<double> values, bool empty_nan = false);
  /// The number of rows (0 without columns).
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

/// The units of the quantities the commands print for a model (docs/cli.md, "Units"). The built-in
/// models are in SI. A model file has the units it declares: its states' (`units`), its switching
/// functions' (`unit`, for v_r), and a time in seconds when one of its states has a physical unit
/// (not "" or "1"; a forced model's time is its time state's, [model.forcing] time_unit). A file
/// without units is dimensionless: every field here is empty and nothing prints a unit.
struct OutputUnits {
  std::string time;       ///< t, periods, durations: "s" or ""
  std::string rate;       ///< eigenvalues: "1/s" or ""
  std::string angular;    ///< omega: "rad/s" or ""
  std::string amplitude;  ///< a cycle's amplitude (of the first state): "m" for the belt
  std::string vr;         ///< min v_r (the first switching function): "m/s" for the belt
  std::string force;      ///< friction forces: "N" where the time is in seconds (SI), else ""
};
/// The units of `model`'s quantities (see OutputUnits).
OutputUnits output_units(const ModelInfo& model);

/// " s" to put after a number in text; "" for no unit ("" or "1").
std::string unit_suffix(const std::string& unit);

/// CSV text: header line, then one line per row, numbers in shortest round-trip form.
std::string to_csv(const CsvTable& table);

/// The resolved parameters as a JSON object {name: value}.
nlohmann::json parameters_json(const Parameters& p);

/// Metadata of every output: tool name and version, command, resolved parameters, seeds (none of
/// the linear analyses uses randomness: the list is empty), and the time of the run (UTC, ISO 8601).
nlohmann::json metadata_json(const std::string& command, const Parameters& p,
                             const std::vector<std::string>& argv = {});

}  // namespace stickslip
