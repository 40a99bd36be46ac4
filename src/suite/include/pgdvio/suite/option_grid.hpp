#pragma once
// The option grid of a suite: its cross product gives the variants, and a variant's run
// configuration is the base configuration file with the variant's keys set. `pgdvio run` reads
// options only from --config FILE, so every (configuration, variant) pair becomes one file.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pgdvio/suite/suite.hpp"

namespace pgdvio::suite {

struct Variant {
  /// (dotted key, value as written), in the suite's order.
  std::vector<std::pair<std::string, std::string>> values;
  /// "sigma_floor=0.02" style: the last key component and the value, comma separated; "" when
  /// the suite has no grid.
  std::string label() const;
};

/// The cross product of the axes, the first axis varying slowest; one empty variant without a grid.
std::vector<Variant> expand_grid(const std::vector<GridAxis>& grid);

/// Writes `base` (a config file; "" = built-in defaults) with the variant's keys set to `out`,
/// then loads it back as `pgdvio run` would, so a misspelt key fails here, before any run, with
/// its name. A relative sensors.calibration is made absolute (the file moves). Returns the text.
std::string write_variant_config(const std::string& base, const Variant& variant, const std::filesystem::path& out);

}  // namespace pgdvio::suite
