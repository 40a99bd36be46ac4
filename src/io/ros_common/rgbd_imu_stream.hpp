#pragma once
// The part of every ROS recording reader that does not depend on the container (ROS1 bag, ROS 2
// sqlite3 or MCAP): topics read one message at a time, color and depth paired by stamp, IMU
// samples merged in, events handed out in time order. The containers supply one reader per topic.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/bag_options.hpp"
#include "pgdvio/io/depth_registration.hpp"
#include "ros_image.hpp"

namespace pgdvio::ros_common {

/// An image message read from its container but not yet turned into pixels.
struct ImageMessage {
  Timestamp t = 0;          ///< header stamp, ns (0 = unset)
  Timestamp receive_t = 0;  ///< when the recorder wrote it (bag time / log time), ns
  long index = 0;           ///< position within its topic (set by the stream)
  bool compressed = false;  ///< which of raw / jpeg_png holds the image
  RawImage raw;
  CompressedImage jpeg_png;
};

/// A sensor_msgs/Imu message: angular rate and linear acceleration as recorded.
struct ImuMessage {
  Timestamp t = 0;          ///< header stamp, ns (0 = unset)
  Timestamp receive_t = 0;  ///< when the recorder wrote it, ns
  long index = 0;           ///< position within its topic (set by the stream)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
};

/// Reads the next message of one topic in record order (`ref.index` is its position); nullopt
/// at the end of the topic. Throws InputError for a message that cannot be used.
template <class T>
using MessageReader = std::function<std::optional<T>(const MessageRef& ref)>;

template <class T>
struct TopicInput {
  std::string topic;
  MessageReader<T> read;
  long total = -1;  ///< messages on the topic (frame_count, the unpaired tail); -1 = unknown
};

struct StreamInputs {
  TopicInput<ImageMessage> color;
  TopicInput<ImageMessage> depth;
  /// IMU (gyro and accel), or the gyroscope alone when `accel` is given; absent = no IMU.
  std::optional<TopicInput<ImuMessage>> imu;
  /// A separate accelerometer topic (RealSense): merged onto the gyroscope's stamps.
  std::optional<TopicInput<ImuMessage>> accel;
};

struct StreamSettings {
  double max_pair_dt = 0.01;  ///< s, largest color-depth stamp difference of a pair
  double accel_scale = 1.0;   ///< factor from the recorded acceleration to m/s²
  double depth_units_per_metre = kMillimetresPerMetre;  ///< 16-bit depth units per metre
  /// Maps depth images into the color camera (RealSense recordings); null = already registered.
  std::shared_ptr<const DepthRegistration> registration;
};

/// Streams a recording's color, depth and IMU topics, merged in stamp order.
///
/// Only the next one or two messages of a topic are held, so memory does not grow with the
/// length of the recording. A color image is paired with the depth image nearest in stamp if they
/// are at most max_pair_dt apart; the frame carries the color stamp. Frames and IMU samples are
/// ordered on the IMU clock (frame stamp + calibration time_offset); on a tie the IMU sample comes
/// first. Stamps must increase strictly within each topic; a zero header stamp is replaced by the
/// recorder's time and counted.
///
/// With a separate accelerometer topic, each gyroscope sample becomes one IMU sample whose
/// acceleration is linearly interpolated between the two accelerometer samples around it: the
/// gyroscope is the faster stream on RealSense IMUs (200/400 Hz against 63-250 Hz), so its stamps
/// keep the angular rate as measured, and acceleration changes slowly relative to the accel rate.
/// Gyroscope samples before the first or after the last accelerometer sample are dropped (counted).
class RgbdImuStream {
 public:
  /// Reads the first message of each topic, so a wrong type or encoding is reported here.
  RgbdImuStream(std::string path, StreamInputs inputs, StreamSettings settings,
                const SensorCalibration& calib);
  ~RgbdImuStream();
  RgbdImuStream(const RgbdImuStream&) = delete;
  RgbdImuStream& operator=(const RgbdImuStream&) = delete;

  std::optional<SensorEvent> next();
  /// Upper bound: the smaller of the color and depth message counts (unpaired ones are dropped);
  /// -1 when a count is unknown.
  long frame_count() const;
  const BagStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgdvio::ros_common
