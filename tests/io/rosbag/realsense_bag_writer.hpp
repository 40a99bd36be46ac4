#pragma once
// Writes ROS1 bags in the RealSense SDK's layout (as rs2::recorder and the RealSense Viewer do)
// with known content, for the RealSense reader's tests. The interface has no ROS types.
#include <Eigen/Core>
#include <string>

#include "pgdvio/core/time.hpp"

namespace pgdvio::testing {

struct RealSenseBagSpec {
  int frames = 5;
  int color_width = 12, color_height = 8;  ///< color: fx = fy = 10, cx = 5.5, cy = 3.5
  int depth_width = 10, depth_height = 6;  ///< depth: fx = fy = 8, cx = 4.5, cy = 2.5
  float depth_unit = 0.0001f;              ///< metres per depth unit (the "Depth Units" option)
  double plane_z = 2.0;                    ///< every depth pixel but (0, 0) sees a wall this far, m
  Eigen::Vector3d p_color = {0.02, 0.0, 0.0};  ///< tf/0 of Color_0: depth (reference) -> color
  Eigen::Vector4d q_gyro = {0.0, 0.0, 0.0436194, 0.9990482};  ///< tf/0 of Gyro_0 (x y z w): 5° about z
  Eigen::Vector3d p_gyro = {0.005, 0.003, -0.01};
  Timestamp t0 = 1'700'000'000LL * kNanosPerSecond;  ///< first frame and first gyro stamp
  Timestamp frame_period = 33'333'333;
  Timestamp gyro_period = 5'000'000;    ///< 200 Hz
  Timestamp accel_period = 16'000'000;  ///< 62.5 Hz
  Timestamp accel_start = 2'000'000;    ///< first accel sample after t0: the first gyro sample has none before it
  bool imu = true;
  /// A topic left out (to make a damaged recording): "color_info", "color_tf", "depth_units".
  std::string omit;
};

/// The accelerometer at time t (m/s², linear in t, so interpolation recovers it exactly).
Eigen::Vector3d realsense_accel_at(Timestamp t);
/// Color pixel (x, y) of frame i as R, G, B.
Eigen::Vector3i realsense_rgb(int i, int x, int y);

void write_realsense_bag(const std::string& path, const RealSenseBagSpec& spec);

}  // namespace pgdvio::testing
