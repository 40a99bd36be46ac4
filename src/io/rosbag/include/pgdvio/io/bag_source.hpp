#pragma once
// ROS1 bag dataset source (VCU-RVI and user recordings), read without a ROS installation.
// The interface carries no ROS types, so C++20 code can use it although ROS headers are C++17.
#include <memory>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/bag_options.hpp"

namespace pgdvio {

/// What a bag source skipped or substituted while streaming (reported in the run summary).
struct BagStats {
  long frames = 0;          ///< RGB-D frames delivered
  long imu_samples = 0;     ///< IMU samples delivered
  long unpaired_color = 0;  ///< color images without a depth image within max_pair_dt (dropped)
  long unpaired_depth = 0;  ///< depth images without a color image within max_pair_dt (dropped)
  long zero_stamps = 0;     ///< messages whose header stamp was 0; their bag time was used instead
};

/// Streams the IMU and the color/depth topics of a bag, merged in stamp order.
///
/// Each topic is read with its own rosbag::View in record order and only the next one or two
/// messages of a topic are held, so memory does not grow with the length of the bag. A color image
/// is paired with the depth image nearest in stamp if they are at most max_pair_dt apart (the depth
/// is expected registered to the color camera); the frame carries the color stamp. Frames and IMU
/// samples are ordered on the IMU clock (frame stamp + calibration time_offset); on a tie the IMU
/// sample comes first. Stamps must increase strictly within each topic.
///
/// Bad input raises InputError "FILE: topic T: ...": unreadable or corrupt bag, empty bag, a topic
/// missing (the message lists the topics present), wrong message type or encoding, non-increasing
/// stamps, color and depth of different sizes or of a size other than the calibration's.
class BagSource final : public DatasetSource {
 public:
  BagSource(const std::string& path, const BagOptions& options, const SensorCalibration& calib);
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
                                               const SensorCalibration& calib);

}  // namespace pgdvio
