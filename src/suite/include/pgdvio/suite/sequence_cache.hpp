#pragma once
// Sequences a suite makes (simulated scenes; recordings given an IMU from their ground truth)
// live in a cache folder keyed by the content hash of their inputs, so a second suite, a
// resumed one or another Slurm task reuses them. An entry is a folder plus a sidecar
// `<folder>.json` written last; making one holds a lock file, so concurrent tasks that need the
// same sequence make it once.
#include <filesystem>
#include <string>

#include "pgdvio/suite/plan.hpp"

namespace pgdvio::suite {

/// What the tables need of a sequence.
struct SequenceInfo {
  double length_m = 0.0;    ///< path length of the ground truth, m
  double duration_s = 0.0;  ///< time span of the ground truth, s
};

/// Makes the sequence unless its cache entry exists with the same key text; returns its info.
/// The `pgdvio simulate` / `simulate-imu` output is appended to `log`. Throws InputError when
/// making it fails (with the child's last line).
SequenceInfo prepare_sequence(const Plan& plan, const SequenceInstance& seq, const std::filesystem::path& log);

/// True when the sequence can be read now (a recording, or a complete cache entry).
bool sequence_ready(const SequenceInstance& seq);

/// Path length and time span of a trajectory file.
SequenceInfo measure_groundtruth(const std::filesystem::path& groundtruth);

}  // namespace pgdvio::suite
