#pragma once
// summary.json: what a finished run of the Odometry did, as `pgdvio run` writes it (docs/config.md
// lists the outputs; docs/robustness.md the health fields, docs/drift.md the drift section). Kept in
// the library so that a program driving Odometry itself writes the same record as the command line.
#include <string>

#include <nlohmann/json.hpp>

#include "pgdvio/io/input_checks.hpp"
#include "pgdvio/odometry.hpp"

namespace pgdvio {

/// What the record says about the run beside the filter's own figures.
struct RunSummaryInfo {
  std::string dataset;             ///< the input as the user named it
  std::string dataset_kind;        ///< tum | cid_sims | bag | ... (dataset_kind_name)
  bool imu_frame = false;          ///< poses written as the IMU's (else the camera's)
  long poses = 0;                  ///< rows written to the trajectory
  double data_duration_s = 0.0;    ///< first to last frame stamp, s
  double wall_time_s = 0.0;        ///< the run's wall time, s
  const InputReport* input = nullptr;  ///< the stream's checks (CheckedSource); null = not checked
  bool imu_clock = false;          ///< poses stamped on the IMU clock (else the camera's)
};

/// The summary of `odometry`'s run so far: counts, stage timings, landmarks, observations,
/// warnings (the input's included), health, the calibration estimate, and in full mode the drift
/// stage's detections.
nlohmann::json run_summary(const Odometry& odometry, const RunSummaryInfo& info);

}  // namespace pgdvio
