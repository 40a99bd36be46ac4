// ROS1 bag source: one rosbag::View per topic, read message by message into RgbdImuStream.
#include "pgdvio/io/bag_source.hpp"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <filesystem>
#include <map>
#include <set>

#include <console_bridge/console.h>

#include "bag_structure.hpp"
#include "camera_info.hpp"
#include "pgdvio/core/error.hpp"
#include "rgbd_imu_stream.hpp"

namespace pgdvio {
namespace {

using ros_common::ImageMessage;
using ros_common::ImuMessage;
using ros_common::MessageRef;
using ros_common::one_line;

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
constexpr const char* kImuType = "sensor_msgs/Imu";

Timestamp to_ns(const ros::Time& t) {
  return static_cast<Timestamp>(t.sec) * kNanosPerSecond + static_cast<Timestamp>(t.nsec);
}

ros_common::RawImage to_raw(const sensor_msgs::Image& msg) {
  ros_common::RawImage r;
  r.height = msg.height;
  r.width = msg.width;
  r.encoding = msg.encoding;
  r.is_bigendian = msg.is_bigendian;
  r.step = msg.step;
  r.data = msg.data;
  return r;
}

ImageMessage load_image(const rosbag::MessageInstance& m, const MessageRef& ref, bool depth) {
  ImageMessage out;
  out.receive_t = to_ns(m.getTime());
  if (auto raw = m.instantiate<sensor_msgs::Image>()) {
    out.t = to_ns(raw->header.stamp);
    out.raw = to_raw(*raw);
    depth ? ros_common::check_depth_encoding(out.raw, ref) : ros_common::check_color_encoding(out.raw, ref);
  } else if (auto compressed = m.instantiate<sensor_msgs::CompressedImage>()) {
    out.t = to_ns(compressed->header.stamp);
    out.compressed = true;
    out.jpeg_png.format = compressed->format;
    out.jpeg_png.data = compressed->data;
    if (depth) ros_common::check_depth_format(out.jpeg_png, ref);
  } else {
    ref.fail("message type " + one_line(m.getDataType()) +
             " cannot be read as an image (definition checksum " + one_line(m.getMD5Sum()) + ")");
  }
  return out;
}

ImuMessage load_imu(const rosbag::MessageInstance& m, const MessageRef& ref) {
  const auto msg = m.instantiate<sensor_msgs::Imu>();
  if (!msg)
    ref.fail("message type " + one_line(m.getDataType()) + " cannot be read as " + kImuType +
             " (definition checksum " + one_line(m.getMD5Sum()) + ")");
  ImuMessage s;
  s.t = to_ns(msg->header.stamp);
  s.receive_t = to_ns(m.getTime());
  s.gyro = {msg->angular_velocity.x, msg->angular_velocity.y, msg->angular_velocity.z};
  const auto& a = msg->linear_acceleration;
  s.accel = {a.x, a.y, a.z};
  return s;
}

/// The messages of one topic in record order, one at a time (the iterator points into the view,
/// so a cursor never moves).
class TopicCursor {
 public:
  TopicCursor(const rosbag::Bag& bag, const std::string& topic)
      : view_(bag, rosbag::TopicQuery(topic)), it_(view_.begin()) {}
  TopicCursor(const TopicCursor&) = delete;
  TopicCursor& operator=(const TopicCursor&) = delete;

  long size() { return static_cast<long>(view_.size()); }

  template <class Load>
  auto read(Load&& load) -> std::optional<decltype(load(std::declval<const rosbag::MessageInstance&>()))> {
    if (it_ == view_.end()) return std::nullopt;
    auto item = load(*it_);
    ++it_;
    return item;
  }

 private:
  rosbag::View view_;
  rosbag::View::iterator it_;
};

template <class T, class Load>
ros_common::TopicInput<T> topic_input(const rosbag::Bag& bag, const std::string& topic, Load load) {
  auto cursor = std::make_shared<TopicCursor>(bag, topic);
  ros_common::TopicInput<T> in;
  in.topic = topic;
  in.total = cursor->size();
  in.read = [cursor, load](const MessageRef& ref) {
    return cursor->read([&](const rosbag::MessageInstance& m) { return load(m, ref); });
  };
  return in;
}

void open_bag(rosbag::Bag& bag, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such bag file");
  // librosbag would report problems on stderr through console_bridge; here they reach the caller
  // as InputError only (the library never prints).
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  rosbag_io::check_bag_structure(path);  // librosbag itself reads damaged lengths out of bounds
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw InputError(path, 0, "bag is not indexed (recording interrupted?); run `rosbag reindex`");
  } catch (const std::exception& e) {
    throw InputError(path, 0, "cannot read the bag (corrupt or not a ROS1 bag): " + one_line(e.what()));
  }
}

/// Every topic of the bag with its message types; throws if the bag holds no message at all.
std::map<std::string, std::set<std::string>> topic_types(const rosbag::Bag& bag,
                                                         const std::string& path) {
  rosbag::View all(bag);
  if (all.size() == 0) throw InputError(path, 0, "empty bag (no messages)");
  std::map<std::string, std::set<std::string>> types;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    types[one_line(c->topic)].insert(one_line(c->datatype));
  return types;
}

void require_topic(const std::map<std::string, std::set<std::string>>& types,
                   const std::string& topic, const std::set<std::string>& allowed,
                   const std::string& path) {
  const auto found = types.find(topic);
  if (found == types.end()) {
    std::string present;
    for (const auto& [name, unused] : types) present += (present.empty() ? "" : ", ") + name;
    throw InputError(path, 0, "topic " + topic + " not found (topics present: " + present + ")");
  }
  for (const std::string& type : found->second) {
    if (allowed.count(type)) continue;
    std::string expected;
    for (const std::string& a : allowed) expected += (expected.empty() ? "" : " or ") + a;
    throw InputError(path, 0, "topic " + topic + " has type " + type + ", expected " + expected);
  }
}

}  // namespace

struct BagSource::Impl {
  std::string path;
  SensorCalibration calib;
  rosbag::Bag bag;  ///< outlives the stream, whose readers hold views into it
  std::unique_ptr<ros_common::RgbdImuStream> stream;

  void open(const BagOptions& options, const BagExtras& extras);
};

void BagSource::Impl::open(const BagOptions& options, const BagExtras& extras) {
  open_bag(bag, path);
  const auto types = topic_types(bag, path);
  require_topic(types, options.color_topic, {kImageType, kCompressedType}, path);
  require_topic(types, options.depth_topic, {kImageType, kCompressedType}, path);
  if (!options.imu_topic.empty()) require_topic(types, options.imu_topic, {kImuType}, path);
  if (!options.imu_topic.empty() && !options.accel_topic.empty())
    require_topic(types, options.accel_topic, {kImuType}, path);

  const auto image_loader = [](bool is_depth) {
    return [is_depth](const rosbag::MessageInstance& m, const MessageRef& ref) {
      return load_image(m, ref, is_depth);
    };
  };
  ros_common::StreamInputs in;
  in.color = topic_input<ImageMessage>(bag, options.color_topic, image_loader(false));
  in.depth = topic_input<ImageMessage>(bag, options.depth_topic, image_loader(true));
  if (!options.imu_topic.empty()) {
    in.imu = topic_input<ImuMessage>(bag, options.imu_topic, load_imu);
    if (!options.accel_topic.empty()) in.accel = topic_input<ImuMessage>(bag, options.accel_topic, load_imu);
  }
  ros_common::StreamSettings settings;
  settings.max_pair_dt = options.max_pair_dt;
  settings.accel_scale = options.accel_scale;
  settings.depth_units_per_metre = extras.depth_units_per_metre;
  settings.registration = extras.registration;
  stream = std::make_unique<ros_common::RgbdImuStream>(path, std::move(in), settings, calib);
}

BagSource::BagSource(const std::string& path, const BagOptions& options,
                     const SensorCalibration& calib, const BagExtras& extras)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->calib = calib;
  try {
    impl_->open(options, extras);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // librosbag's view set-up: only InputError leaves here
    throw InputError(path, 0, "cannot read the bag: " + one_line(e.what()));
  }
}

BagSource::~BagSource() = default;

const SensorCalibration& BagSource::calibration() const { return impl_->calib; }

long BagSource::frame_count() const { return impl_->stream->frame_count(); }

const BagStats& BagSource::stats() const { return impl_->stream->stats(); }

std::optional<SensorEvent> BagSource::next() { return impl_->stream->next(); }

std::unique_ptr<DatasetSource> open_bag_source(const std::string& path, const BagOptions& options,
                                               const SensorCalibration& calib,
                                               const BagExtras& extras) {
  return std::make_unique<BagSource>(path, options, calib, extras);
}

CameraModel bag_camera_info(const std::string& path, const std::string& topic) {
  rosbag::Bag bag;
  open_bag(bag, path);
  try {
    require_topic(topic_types(bag, path), topic, {"sensor_msgs/CameraInfo"}, path);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    const MessageRef ref{path, topic, 0};
    for (const rosbag::MessageInstance& m : view) {
      const auto msg = m.instantiate<sensor_msgs::CameraInfo>();
      if (!msg) ref.fail("message type " + one_line(m.getDataType()) + " cannot be read as sensor_msgs/CameraInfo");
      ros_common::CameraInfo info;
      info.height = msg->height;
      info.width = msg->width;
      info.distortion_model = msg->distortion_model;
      info.d = msg->D;
      std::copy(msg->K.begin(), msg->K.end(), info.k.begin());
      return ros_common::camera_from_info(info, ref);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, 0, "cannot read the bag: " + one_line(e.what()));
  }
  throw InputError(path, 0, "topic " + topic + " has no messages");
}

}  // namespace pgdvio
