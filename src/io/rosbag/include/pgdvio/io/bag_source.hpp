#pragma once
// ROS1 bag dataset source (VCU-RVI and user recordings), read without a ROS installation.
// The interface carries no ROS types, so C++20 code can use it although ROS headers are C++17.
#include <memory>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/bag_options.hpp"
#include "pgdvio/io/depth_registration.hpp"

namespace pgdvio {

/// What a bag's layout tells beyond BagOptions (the RealSense SDK layout carries these).
struct BagExtras {
  double depth_units_per_metre = 1000.0;  ///< 16-bit depth units per metre (REP 118: millimetres)
  /// Maps depth into the color camera when the bag stores it unregistered; null = registered.
  std::shared_ptr<const DepthRegistration> registration;
};

/// Streams the IMU and the color/depth topics of a bag, merged in stamp order.
///
/// Each topic is read with its own rosbag::View in record order and only the next one or two
/// messages of a topic are held, so memory does not grow with the length of the bag. Pairing,
/// ordering and the optional accelerometer merge are RgbdImuStream's (src/io/ros_common): a color
/// image is paired with the depth image nearest in stamp within max_pair_dt (the depth is expected
/// registered to the color camera, or registered by `extras`); frames and IMU samples are ordered
/// on the IMU clock (frame stamp + calibration time_offset), the IMU first on a tie. Stamps must
/// increase strictly within each topic.
///
/// Bad input raises InputError "FILE: topic T: ...": unreadable or corrupt bag, empty bag, a topic
/// missing (the message lists the topics present), wrong message type or encoding, non-increasing
/// stamps, color and depth of different sizes or of a size other than the calibration's.
class BagSource final : public DatasetSource {
 public:
  BagSource(const std::string& path, const BagOptions& options, const SensorCalibration& calib,
            const BagExtras& extras = {});
  ~BagSource() override;
  BagSource(const BagSource&) = delete;
  BagSource& operator=(const BagSource&) = delete;

  const SensorCalibration& calibration() const override;
  std::optional<SensorEvent> next() override;
  /// Upper bound: the smaller of the color and depth message counts (unpaired ones are dropped).
  long frame_count() const override;
  const BagStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Opens `path` as a bag source; throws InputError on the problems listed for BagSource.
std::unique_ptr<DatasetSource> open_bag_source(const std::string& path, const BagOptions& options,
                                               const SensorCalibration& calib,
                                               const BagExtras& extras = {});

/// The intrinsics in the first sensor_msgs/CameraInfo message of `topic` (InputError when the
/// topic is missing, empty, or its model cannot be used).
CameraModel bag_camera_info(const std::string& path, const std::string& topic);

}  // namespace pgdvio
