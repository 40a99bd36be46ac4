// The RealSense SDK's bag layout: which topics hold the streams, and the calibration its static
// messages carry (intrinsics, extrinsics, depth units).
#include "pgdvio/io/realsense_bag.hpp"

#include <geometry_msgs/Transform.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Float32.h>

#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <map>
#include <regex>
#include <cstdio>
#include <cstdlib>

#include "bag_structure.hpp"
#include "camera_info.hpp"
#include "pgdvio/core/error.hpp"

namespace pgdvio {
namespace {

using ros_common::MessageRef;
using ros_common::one_line;

// /device_<d>/sensor_<s>/<Stream>_<i>/(image|imu)/data
const std::regex kStreamData(R"(^/device_0/sensor_(\d+)/([A-Za-z]+)_(\d+)/(image|imu)/data$)");
const std::regex kStreamTf(R"(^(/device_0/sensor_\d+/[A-Za-z]+_\d+)/tf/(\d+)$)");
constexpr const char* kDepthUnitsOption = "Depth Units";

struct Stream {
  std::string prefix;  ///< /device_0/sensor_<s>/<Stream>_<i>
  std::string data;    ///< its data topic
  int sensor = 0;
};

/// The bag's topics and, per stream type, its streams by index.
struct Layout {
  std::map<std::string, std::string> types;  ///< topic -> message type
  std::map<std::string, std::map<int, Stream>> streams;
};

void open(rosbag::Bag& bag, const std::string& path) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  rosbag_io::check_bag_structure(path);
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "cannot read the bag (corrupt or not a ROS1 bag): " + one_line(e.what()));
  }
}

Layout read_layout(const rosbag::Bag& bag) {
  Layout l;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    l.types[c->topic] = c->datatype;
    std::smatch m;
    if (!std::regex_match(c->topic, m, kStreamData)) continue;
    const std::string prefix = c->topic.substr(0, c->topic.size() - m[4].length() - 6);  // drop /<kind>/data
    l.streams[m[2]][std::stoi(m[3])] = Stream{prefix, c->topic, std::stoi(m[1])};
  }
  return l;
}

std::string streams_found(const Layout& l) {
  std::string s;
  for (const auto& [type, by_index] : l.streams)
    for (const auto& [index, stream] : by_index) s += (s.empty() ? "" : ", ") + type + "_" + std::to_string(index);
  return s.empty() ? "none" : s;
}

/// The first message of `topic` as M; InputError when absent or of another type.
template <class M>
M first_message(const rosbag::Bag& bag, const Layout& l, const std::string& path, const std::string& topic,
                const char* type) {
  const auto t = l.types.find(topic);
  if (t == l.types.end()) throw InputError(path, 0, "RealSense recording without " + topic);
  if (t->second != type)
    throw InputError(path, 0, "topic " + topic + " has type " + one_line(t->second) + ", expected " + type);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  for (const rosbag::MessageInstance& m : view)
    if (auto msg = m.instantiate<M>()) return *msg;
  throw InputError(path, 0, "topic " + topic + " has no readable message");
}

CameraModel stream_camera(const rosbag::Bag& bag, const Layout& l, const std::string& path,
                          const Stream& s, std::vector<std::string>& notes) {
  const std::string topic = s.prefix + "/info/camera_info";
  const auto msg = first_message<sensor_msgs::CameraInfo>(bag, l, path, topic, "sensor_msgs/CameraInfo");
  ros_common::CameraInfo info;
  info.height = msg.height;
  info.width = msg.width;
  info.distortion_model = msg.distortion_model;
  info.d = msg.D;
  std::copy(msg.K.begin(), msg.K.end(), info.k.begin());
  const CameraModel cam = ros_common::camera_from_info(info, MessageRef{path, topic, 0});
  notes.push_back(s.prefix + ": " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                  ", distortion '" + one_line(msg.distortion_model) + "'" +
                  (msg.distortion_model == "Inverse Brown Conrady" && cam.has_distortion()
                       ? " (fitted to radtan)" : ""));
  return cam;
}

/// The stream's extrinsics: its group and the transform from the group's reference stream.
struct StreamPose {
  int group = 0;
  Eigen::Matrix3d R_RtoS;
  Eigen::Vector3d p_RinS;
};

StreamPose stream_pose(const rosbag::Bag& bag, const Layout& l, const std::string& path, const Stream& s) {
  for (const auto& [topic, type] : l.types) {
    std::smatch m;
    if (!std::regex_match(topic, m, kStreamTf) || m[1] != s.prefix) continue;
    const auto tf = first_message<geometry_msgs::Transform>(bag, l, path, topic, "geometry_msgs/Transform");
    const Eigen::Quaterniond q(tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw InputError(path, 0, "topic " + topic + ": rotation is not a unit quaternion");
    return {std::stoi(m[2]), q.normalized().toRotationMatrix(),
            Eigen::Vector3d(tf.translation.x, tf.translation.y, tf.translation.z)};
  }
  throw InputError(path, 0, "RealSense recording without extrinsics " + s.prefix + "/tf/<group>");
}

/// Pose of stream A in stream B from their poses against the shared reference:
/// p_B = R_B R_A^T (p_A - t_A) + t_B.
void relative_pose(const StreamPose& a, const StreamPose& b, Eigen::Matrix3d& R_AtoB, Eigen::Vector3d& p_AinB) {
  R_AtoB = b.R_RtoS * a.R_RtoS.transpose();
  p_AinB = b.p_RinS - R_AtoB * a.p_RinS;
}

const Stream& require_stream(const Layout& l, const std::string& path, const char* type) {
  const auto it = l.streams.find(type);
  if (it == l.streams.end() || it->second.empty())
    throw InputError(path, 0, std::string("RealSense recording without a ") + type +
                                  " stream (streams found: " + streams_found(l) + ")");
  return it->second.begin()->second;
}

void read_depth_units(const rosbag::Bag& bag, const Layout& l, const std::string& path, const Stream& depth,
                      RealSenseRecording& r) {
  const std::string topic = "/device_0/sensor_" + std::to_string(depth.sensor) + "/option/" +
                            kDepthUnitsOption + "/value";
  if (!l.types.count(topic)) {
    r.notes.push_back("depth units: no '" + std::string(kDepthUnitsOption) + "' option; 1 mm assumed");
    return;
  }
  const float unit = first_message<std_msgs::Float32>(bag, l, path, topic, "std_msgs/Float32").data;
  if (!(unit > 0.0f) || !(unit < 1.0f))
    throw InputError(path, 0, "topic " + topic + ": depth unit " + std::to_string(unit) + " m is not plausible");
  // The option is a float: 0.001f is 0.0010000000475 m. Its shortest decimal (7 significant
  // digits) is the unit the camera was set to, and what the Viewer shows.
  char text[32];
  std::snprintf(text, sizeof(text), "%.7g", static_cast<double>(unit));
  r.depth_unit_m = std::strtod(text, nullptr);
  r.depth_unit_from_file = true;
  r.notes.push_back(std::string("depth units: ") + text + " m");
}

}  // namespace

bool is_realsense_bag(const std::string& path) {
  rosbag::Bag bag;
  open(bag, path);
  const Layout l = read_layout(bag);
  return l.streams.count("Color") || l.streams.count("Depth");
}

RealSenseRecording probe_realsense_bag(const std::string& path) {
  rosbag::Bag bag;
  open(bag, path);
  try {
    const Layout l = read_layout(bag);
    RealSenseRecording r;
    const Stream& color = require_stream(l, path, "Color");
    const Stream& depth = require_stream(l, path, "Depth");
    r.color_topic = color.data;
    r.depth_topic = depth.data;
    r.color_camera = stream_camera(bag, l, path, color, r.notes);
    r.depth_camera = stream_camera(bag, l, path, depth, r.notes);
    const StreamPose pc = stream_pose(bag, l, path, color);
    const StreamPose pd = stream_pose(bag, l, path, depth);
    if (pc.group != pd.group)
      throw InputError(path, 0, "color and depth extrinsics refer to different groups (tf/" +
                                    std::to_string(pc.group) + ", tf/" + std::to_string(pd.group) + ")");
    relative_pose(pd, pc, r.R_DtoC, r.p_DinC);
    read_depth_units(bag, l, path, depth, r);
    if (l.streams.count("Gyro") && l.streams.count("Accel")) {
      const Stream& gyro = require_stream(l, path, "Gyro");
      r.gyro_topic = gyro.data;
      r.accel_topic = require_stream(l, path, "Accel").data;
      const StreamPose pi = stream_pose(bag, l, path, gyro);
      if (pi.group != pc.group)
        throw InputError(path, 0, "gyro and color extrinsics refer to different groups");
      relative_pose(pi, pc, r.R_ItoC, r.p_IinC);
      r.notes.push_back("imu: " + r.gyro_topic + " + " + r.accel_topic +
                        ", accel interpolated onto the gyro stamps");
    } else {
      r.notes.push_back("imu: none (no Gyro and Accel streams)");
    }
    return r;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, 0, "cannot read the bag: " + one_line(e.what()));
  }
}

}  // namespace pgdvio
