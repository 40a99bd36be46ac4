#pragma once
// Checks every dataset source's stream before the estimator sees it, where the readers cannot:
// IMU samples that are not finite or beyond any real sensor's range are dropped and counted, a
// repeated IMU stamp is dropped and counted, stamps that go backwards are an InputError, and the
// measured IMU rate is compared with the calibration's. What was dropped goes into summary.json
// as warnings by kind (docs/robustness.md lists them).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"

namespace pgdvio {

struct InputCheckOptions {
  double max_gyro = 100.0;      ///< largest plausible angular rate per axis, rad/s (gyros saturate near 35)
  double max_accel = 1000.0;    ///< largest plausible acceleration per axis, m/s² (about 100 g)
  /// The measured IMU rate may differ from calibration's rate_hz by this factor either way
  /// before a warning (the rate sets the discrete noise of the propagation), unitless.
  double rate_tolerance = 1.5;
  int rate_intervals = 100;     ///< IMU intervals the measured rate is the median of, count
};

/// What the checks found (summary.json `input` and `warnings`).
struct InputReport {
  long frames = 0;                  ///< frames passed on
  long imu_samples = 0;             ///< IMU samples passed on
  double imu_rate_measured = 0.0;   ///< median rate of the first rate_intervals intervals, Hz (0: too few)
  double imu_rate_configured = 0.0; ///< the calibration's rate_hz, Hz
  std::map<std::string, long> warnings;  ///< counts by kind
};

/// Wraps a source; the stream it yields is the wrapped one minus the dropped samples.
class CheckedSource final : public DatasetSource {
 public:
  /// `name` (the dataset path) names the input in errors.
  CheckedSource(std::unique_ptr<DatasetSource> inner, std::string name, InputCheckOptions options = {});

  const SensorCalibration& calibration() const override { return inner_->calibration(); }
  /// Throws InputError for frame or IMU stamps that go backwards, and at the end for a stream
  /// with fewer than two frames.
  std::optional<SensorEvent> next() override;
  long frame_count() const override { return inner_->frame_count(); }
  const InputReport& report() const { return report_; }

 private:
  bool keep_imu(const ImuSample& s);
  void measure_rate(Timestamp t);

  std::unique_ptr<DatasetSource> inner_;
  std::string name_;
  InputCheckOptions options_;
  InputReport report_;
  std::optional<Timestamp> last_imu_, last_frame_;
  std::vector<Timestamp> intervals_;
  bool rate_done_ = false;
};

}  // namespace pgdvio
