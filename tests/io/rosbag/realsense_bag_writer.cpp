#include "realsense_bag_writer.hpp"

#include <geometry_msgs/Transform.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Float32.h>
#include <std_msgs/UInt32.h>

#include <cmath>
#include <cstring>

#include "synthetic_bag.hpp"

namespace pgdvio::testing {
namespace {

const std::string kDepth = "/device_0/sensor_0/Depth_0";
const std::string kColor = "/device_0/sensor_1/Color_0";
const std::string kGyro = "/device_0/sensor_2/Gyro_0";
const std::string kAccel = "/device_0/sensor_2/Accel_0";

ros::Time to_ros(Timestamp t) {
  ros::Time r;
  r.sec = static_cast<std::uint32_t>(t / kNanosPerSecond);
  r.nsec = static_cast<std::uint32_t>(t % kNanosPerSecond);
  return r;
}

/// The SDK writes static information at the smallest bag time and data at the time since start.
const ros::Time kStatic(0, 1);

sensor_msgs::CameraInfo camera_info(int w, int h, double f, double cx, double cy, const char* model) {
  sensor_msgs::CameraInfo c;
  c.width = w;
  c.height = h;
  c.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  c.D = {0, 0, 0, 0, 0};
  c.distortion_model = model;
  return c;
}

geometry_msgs::Transform transform(const Eigen::Vector4d& q, const Eigen::Vector3d& p) {
  geometry_msgs::Transform t;
  t.rotation.x = q(0);
  t.rotation.y = q(1);
  t.rotation.z = q(2);
  t.rotation.w = q(3);
  t.translation.x = p.x();
  t.translation.y = p.y();
  t.translation.z = p.z();
  return t;
}

void write_static(rosbag::Bag& bag, const RealSenseBagSpec& s) {
  std_msgs::UInt32 version;
  version.data = 3;
  bag.write("/file_version", kStatic, version);
  bag.write(kDepth + "/info/camera_info", kStatic,
            camera_info(s.depth_width, s.depth_height, 8.0, 4.5, 2.5, "Brown Conrady"));
  if (s.omit != "color_info")
    bag.write(kColor + "/info/camera_info", kStatic,
              camera_info(s.color_width, s.color_height, 10.0, 5.5, 3.5, "Inverse Brown Conrady"));
  std_msgs::Float32 unit;
  unit.data = s.depth_unit;
  if (s.omit != "depth_units") bag.write("/device_0/sensor_0/option/Depth Units/value", kStatic, unit);
  const Eigen::Vector4d identity(0, 0, 0, 1);
  bag.write(kDepth + "/tf/0", kStatic, transform(identity, Eigen::Vector3d::Zero()));
  if (s.omit != "color_tf") bag.write(kColor + "/tf/0", kStatic, transform(identity, s.p_color));
  if (s.imu) {
    bag.write(kGyro + "/tf/0", kStatic, transform(s.q_gyro, s.p_gyro));
    bag.write(kAccel + "/tf/0", kStatic, transform(s.q_gyro, s.p_gyro));
  }
}

sensor_msgs::Image image(int w, int h, const char* encoding, int bytes_per_pixel, Timestamp t) {
  sensor_msgs::Image m;
  m.header.stamp = to_ros(t);
  m.width = w;
  m.height = h;
  m.encoding = encoding;
  m.step = w * bytes_per_pixel;
  m.data.resize(static_cast<std::size_t>(m.step) * h);
  return m;
}

void write_frame(rosbag::Bag& bag, const RealSenseBagSpec& s, int i, Timestamp t, const ros::Time& bag_t) {
  sensor_msgs::Image c = image(s.color_width, s.color_height, "rgb8", 3, t);
  for (int y = 0; y < s.color_height; ++y)
    for (int x = 0; x < s.color_width; ++x)
      for (int k = 0; k < 3; ++k) c.data[y * c.step + 3 * x + k] = static_cast<std::uint8_t>(realsense_rgb(i, x, y)(k));
  bag.write(kColor + "/image/data", bag_t, c);
  sensor_msgs::Image d = image(s.depth_width, s.depth_height, "mono16", 2, t);
  const auto raw = static_cast<std::uint16_t>(std::lround(s.plane_z / s.depth_unit));
  for (int y = 0; y < s.depth_height; ++y)
    for (int x = 0; x < s.depth_width; ++x) {
      const std::uint16_t v = (x == 0 && y == 0) ? 0 : raw;
      std::memcpy(&d.data[y * d.step + 2 * x], &v, 2);
    }
  bag.write(kDepth + "/image/data", bag_t, d);
}

void write_motion(rosbag::Bag& bag, const std::string& topic, Timestamp t, const Eigen::Vector3d& gyro,
                  const Eigen::Vector3d& accel, const ros::Time& bag_t) {
  sensor_msgs::Imu m;
  m.header.stamp = to_ros(t);
  m.angular_velocity.x = gyro.x();
  m.angular_velocity.y = gyro.y();
  m.angular_velocity.z = gyro.z();
  m.linear_acceleration.x = accel.x();
  m.linear_acceleration.y = accel.y();
  m.linear_acceleration.z = accel.z();
  bag.write(topic, bag_t, m);
}

}  // namespace

Eigen::Vector3d realsense_accel_at(Timestamp t) {
  const double s = ns_to_seconds(t - 1'700'000'000LL * kNanosPerSecond);
  return {0.3 - 0.2 * s, -9.7 + 0.1 * s, 0.05 + 0.4 * s};
}

Eigen::Vector3i realsense_rgb(int i, int x, int y) { return {(20 * x + i) % 256, (30 * y + 5 * i) % 256, (x * y + 9 * i) % 256}; }

void write_realsense_bag(const std::string& path, const RealSenseBagSpec& s) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  write_static(bag, s);
  const auto since_start = [&](Timestamp t) { return to_ros(t - s.t0 + kNanosPerSecond); };
  Timestamp tg = s.t0, ta = s.t0 + s.accel_start;
  int j = 0;
  for (int i = 0; i < s.frames; ++i) {
    const Timestamp tc = s.t0 + i * s.frame_period;
    for (; s.imu && tg <= tc; tg += s.gyro_period, ++j) {
      for (; ta <= tg; ta += s.accel_period)
        write_motion(bag, kAccel + "/imu/data", ta, Eigen::Vector3d::Zero(), realsense_accel_at(ta), since_start(ta));
      write_motion(bag, kGyro + "/imu/data", tg, synthetic_gyro(j), Eigen::Vector3d::Zero(), since_start(tg));
    }
    write_frame(bag, s, i, tc, since_start(tc));
  }
  if (s.imu)  // the accelerometer runs on past the last gyro sample written
    write_motion(bag, kAccel + "/imu/data", ta, Eigen::Vector3d::Zero(), realsense_accel_at(ta), since_start(ta));
  bag.close();
}

}  // namespace pgdvio::testing
