#pragma once
// Figure of an evaluation: estimate vs ground truth seen from above, and the ATE over time.
#include <filesystem>

#include "pgdvio/eval/trajectory_eval.hpp"

namespace pgdvio {

/// Writes a PNG (".png") or SVG (".svg") with PLplot. The file appears complete or not at all
/// (written to a temporary name, then renamed). Throws InputError on an unknown extension, a
/// missing PLplot driver or an unwritable path. PLplot keeps process-wide state: call it from one
/// thread at a time.
void plot_trajectory_eval(const TrajectoryEvalResult& result, const std::filesystem::path& file);

}  // namespace pgdvio
