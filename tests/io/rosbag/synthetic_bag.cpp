#include "synthetic_bag.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace pgdvio::testing {
namespace {

ros::Time to_ros(Timestamp t) {
  ros::Time r;
  r.sec = static_cast<std::uint32_t>(t / kNanosPerSecond);
  r.nsec = static_cast<std::uint32_t>(t % kNanosPerSecond);
  return r;
}

cv::Mat color_bgr(const SyntheticBagSpec& spec, int i) {
  cv::Mat m(spec.height, spec.width, CV_8UC3);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const auto rgb = synthetic_rgb(i, x, y);
      m.at<cv::Vec3b>(y, x) = {rgb[2], rgb[1], rgb[0]};
    }
  return m;
}

cv::Mat depth_mm(const SyntheticBagSpec& spec, int i) {
  cv::Mat m(spec.height, spec.width, CV_16UC1);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) m.at<std::uint16_t>(y, x) = synthetic_depth_mm(i, x, y);
  return m;
}

sensor_msgs::Image raw_image(const cv::Mat& m, const std::string& encoding, Timestamp t) {
  sensor_msgs::Image msg;
  msg.header.stamp = to_ros(t);
  msg.header.frame_id = "cam0";
  msg.width = m.cols;
  msg.height = m.rows;
  msg.encoding = encoding;
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(m.cols * m.elemSize());
  msg.data.resize(static_cast<std::size_t>(msg.step) * m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(&msg.data[y * msg.step], m.ptr(y), msg.step);
  return msg;
}

sensor_msgs::CompressedImage compressed_image(const cv::Mat& m, const std::string& format,
                                              const std::string& ext, Timestamp t) {
  sensor_msgs::CompressedImage msg;
  msg.header.stamp = to_ros(t);
  msg.format = format;
  cv::imencode(ext, m, msg.data);
  return msg;
}

void write_color(rosbag::Bag& bag, const SyntheticBagSpec& spec, int i, Timestamp t) {
  const cv::Mat bgr = color_bgr(spec, i);
  const std::string& e = spec.color_encoding;
  if (e == "png" || e == "jpeg") {
    bag.write(spec.color_topic, to_ros(t),
              compressed_image(bgr, "rgb8; " + e + " compressed bgr8", e == "png" ? ".png" : ".jpg", t));
    return;
  }
  cv::Mat out;
  if (e == "rgb8") cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
  else if (e == "mono8") cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
  else out = bgr;
  bag.write(spec.color_topic, to_ros(t), raw_image(out, e, t));
}

void write_depth(rosbag::Bag& bag, const SyntheticBagSpec& spec, int i, Timestamp t) {
  const cv::Mat mm = depth_mm(spec, i);
  const std::string& e = spec.depth_encoding;
  if (e == "16UC1") {
    bag.write(spec.depth_topic, to_ros(t), raw_image(mm, e, t));
  } else if (e == "32FC1") {
    cv::Mat metres(mm.rows, mm.cols, CV_32FC1);
    for (int y = 0; y < mm.rows; ++y)
      for (int x = 0; x < mm.cols; ++x)
        metres.at<float>(y, x) = static_cast<float>(mm.at<std::uint16_t>(y, x) / 1000.0);
    bag.write(spec.depth_topic, to_ros(t), raw_image(metres, e, t));
  } else if (e == "png") {
    bag.write(spec.depth_topic, to_ros(t), compressed_image(mm, "16UC1; png compressed", ".png", t));
  } else if (e == "compressedDepth") {
    // compressed_depth_image_transport's layout: {int32 format; float params[2]} then the PNG.
    sensor_msgs::CompressedImage msg = compressed_image(mm, "16UC1; compressedDepth", ".png", t);
    std::vector<std::uint8_t> header(12, 0);
    msg.data.insert(msg.data.begin(), header.begin(), header.end());
    bag.write(spec.depth_topic, to_ros(t), msg);
  } else {
    throw std::invalid_argument("unknown synthetic depth encoding " + e);
  }
}

void write_imu(rosbag::Bag& bag, const SyntheticBagSpec& spec, int j, Timestamp t) {
  sensor_msgs::Imu msg;
  msg.header.stamp = to_ros(t);
  const Eigen::Vector3d w = synthetic_gyro(j);
  const Eigen::Vector3d a = synthetic_accel_g(j);
  msg.angular_velocity.x = w.x();
  msg.angular_velocity.y = w.y();
  msg.angular_velocity.z = w.z();
  msg.linear_acceleration.x = a.x();
  msg.linear_acceleration.y = a.y();
  msg.linear_acceleration.z = a.z();
  bag.write(spec.imu_topic, to_ros(t), msg);
}

}  // namespace

std::array<std::uint8_t, 3> synthetic_rgb(int i, int x, int y) {
  return {static_cast<std::uint8_t>((10 * x + i) % 256), static_cast<std::uint8_t>((20 * y + 3 * i) % 256),
          static_cast<std::uint8_t>((x * y + 7 * i) % 256)};
}

std::uint16_t synthetic_depth_mm(int i, int x, int y) {
  if (x == 0 && y == 0) return 0;
  return static_cast<std::uint16_t>(500 + 37 * x + 101 * y + i % 1000);
}

Eigen::Vector3d synthetic_gyro(int j) { return {0.001 * j, -0.002 * j, 0.25}; }

Eigen::Vector3d synthetic_accel_g(int j) { return {0.125, -0.0625 + 0.001 * j, -1.0}; }

int synthetic_imu_count(const SyntheticBagSpec& spec) {
  if (!spec.write_imu) return 0;
  const Timestamp last_frame = spec.t0 + (spec.frames - 1) * spec.frame_period;
  return static_cast<int>((last_frame - spec.t0) / spec.imu_period) + 1;
}

void write_synthetic_bag(const std::string& path, const SyntheticBagSpec& spec) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  if (spec.compression == "lz4") bag.setCompression(rosbag::compression::LZ4);
  else if (spec.compression == "bz2") bag.setCompression(rosbag::compression::BZ2);
  else if (spec.compression != "none") throw std::invalid_argument("unknown compression " + spec.compression);
  if (spec.camera_info) {
    sensor_msgs::CameraInfo info;
    info.header.stamp = to_ros(spec.t0);
    info.width = spec.width;
    info.height = spec.height;
    info.distortion_model = "plumb_bob";
    info.D = {0.01, -0.002, 0.0, 0.0, 0.0};
    info.K = {7.5, 0, 3.5, 0, 7.25, 2.5, 0, 0, 1};
    bag.write("/cam0/camera_info", to_ros(spec.t0), info);
  }
  // Record order = stamp order, as a recorder with no latency would write it.
  const int imu_count = synthetic_imu_count(spec);
  int j = 0;
  for (int i = 0; i < spec.frames; ++i) {
    const Timestamp tc = spec.t0 + i * spec.frame_period;
    for (; j < imu_count && spec.t0 + j * spec.imu_period <= tc; ++j)
      write_imu(bag, spec, j, spec.t0 + j * spec.imu_period);
    write_color(bag, spec, i, tc);
    write_depth(bag, spec, i, tc + spec.depth_offset);
  }
  bag.close();
}

}  // namespace pgdvio::testing
