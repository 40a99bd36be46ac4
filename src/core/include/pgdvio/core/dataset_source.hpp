#pragma once
// One interface for every dataset: a time-ordered stream of IMU samples and RGB-D frames.
// Frames are decoded when they are returned, never ahead, so memory does not grow with length.
#include <optional>
#include <variant>

#include "pgdvio/core/sensor_data.hpp"

namespace pgdvio {

using SensorEvent = std::variant<ImuSample, RgbdFrame>;

class DatasetSource {
 public:
  virtual ~DatasetSource() = default;
  /// Calibration of the sensors (from the dataset, possibly overridden by config).
  virtual const SensorCalibration& calibration() const = 0;
  /// Next measurement in time order (IMU and camera stamps compared on one clock, with the
  /// time offset applied); nullopt at the end. Throws InputError on bad data.
  virtual std::optional<SensorEvent> next() = 0;
  /// Number of RGB-D frames if known in advance (for progress), else -1.
  virtual long frame_count() const { return -1; }
};

}  // namespace pgdvio
