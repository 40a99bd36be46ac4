#pragma once
// The bench's figure: median RMSE ATE per sequence (groups) and mode (bars), log scale, failures
// marked "/". Drawn with PLplot like `pgdvio eval --plot` (pgdvio/eval/trajectory_plot.hpp).
#include <filesystem>

#include "pgdvio/suite/results.hpp"

namespace pgdvio::suite {

/// Writes FILE.png or FILE.svg, complete or not at all (temporary name, then renamed). Throws
/// InputError on another extension, a missing PLplot driver or an unwritable path. PLplot keeps
/// process-wide state: call it from one thread at a time.
void plot_ate(const Results& results, const std::filesystem::path& file);

}  // namespace pgdvio::suite
