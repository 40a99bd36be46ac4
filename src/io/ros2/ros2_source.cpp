// ROS 2 bags: metadata.yaml and the storage files it lists, CDR decoding per topic, and the
// shared RgbdImuStream for pairing and ordering.
#include "pgdvio/io/ros2_source.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>

#include "bag_storage.hpp"
#include "cdr.hpp"
#include "pgdvio/core/error.hpp"

namespace fs = std::filesystem;

namespace pgdvio {
namespace {

using ros_common::ImageMessage;
using ros_common::ImuMessage;
using ros_common::MessageRef;
using ros_common::one_line;

constexpr const char* kMetadataFile = "metadata.yaml";
constexpr const char* kCdr = "cdr";

bool has_extension(const fs::path& p, const char* ext) { return p.extension() == ext; }

/// The storage kind and files of the bag at `path` (a folder is described by its metadata.yaml).
ros2::TopicInfo* find(std::vector<ros2::TopicInfo>& topics, const std::string& name) {
  for (auto& t : topics)
    if (t.name == name) return &t;
  return nullptr;
}

struct BagFiles {
  std::string storage;  ///< "sqlite3" or "mcap"
  std::vector<std::string> files;
};

BagFiles bag_files(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) {
    if (has_extension(p, ".db3")) return {"sqlite3", {path}};
    if (has_extension(p, ".mcap")) return {"mcap", {path}};
    throw InputError(path, 0, "not a ROS 2 bag: expected a .db3 or .mcap file or a rosbag2 folder");
  }
  const std::string meta = (p / kMetadataFile).string();
  if (!fs::is_regular_file(meta, ec)) throw InputError(path, 0, "not a ROS 2 bag folder: no metadata.yaml");
  YAML::Node info;
  try {
    info = YAML::LoadFile(meta)["rosbag2_bagfile_information"];
  } catch (const YAML::Exception& e) {
    throw InputError(meta, e.mark.line + 1, "cannot read metadata.yaml: " + e.msg);
  }
  if (!info || !info.IsMap()) throw InputError(meta, 0, "no rosbag2_bagfile_information section");
  BagFiles out;
  try {
    out.storage = info["storage_identifier"].as<std::string>("");
    for (const auto& f : info["relative_file_paths"]) out.files.push_back((p / f.as<std::string>()).string());
  } catch (const YAML::Exception& e) {
    throw InputError(meta, e.mark.line + 1, "malformed rosbag2 metadata: " + e.msg);
  }
  if (out.storage != "sqlite3" && out.storage != "mcap")
    throw InputError(meta, 0, "storage_identifier '" + out.storage + "' is not sqlite3 or mcap");
  if (out.files.empty()) throw InputError(meta, 0, "relative_file_paths lists no storage file");
  for (const auto& f : out.files)
    if (!fs::is_regular_file(f, ec)) throw InputError(meta, 0, "storage file " + f + " does not exist");
  return out;
}

/// A cursor over one topic across a bag's split files, one file after the other.
class ChainedCursor final : public ros2::TopicCursor {
 public:
  explicit ChainedCursor(std::vector<std::unique_ptr<ros2::TopicCursor>> parts) : parts_(std::move(parts)) {}
  std::optional<ros2::StoredMessage> next() override {
    for (; k_ < parts_.size(); ++k_)
      if (auto m = parts_[k_]->next()) return m;
    return std::nullopt;
  }

 private:
  std::vector<std::unique_ptr<ros2::TopicCursor>> parts_;
  std::size_t k_ = 0;
};

/// The storages of a bag's files as one: topics merged (counts summed), cursors chained.
class Bag {
 public:
  explicit Bag(const std::string& path) : files_(bag_files(path)) {
    for (const std::string& f : files_.files) {
      parts_.push_back(files_.storage == "mcap" ? ros2::open_mcap_storage(f) : ros2::open_sqlite_storage(f));
      for (const ros2::TopicInfo& t : parts_.back()->topics()) {
        ros2::TopicInfo* known = find(topics_, t.name);
        if (!known) topics_.push_back(t);
        else known->count = known->count < 0 || t.count < 0 ? -1 : known->count + t.count;
      }
    }
  }
  const BagFiles& files() const { return files_; }
  const std::vector<ros2::TopicInfo>& topics() const { return topics_; }

  std::unique_ptr<ros2::TopicCursor> open_topic(const std::string& topic) {
    std::vector<std::unique_ptr<ros2::TopicCursor>> parts;
    for (auto& s : parts_)
      for (const auto& t : s->topics())
        if (t.name == topic) parts.push_back(s->open_topic(topic));
    return std::make_unique<ChainedCursor>(std::move(parts));
  }

  /// The topic, checked to exist with one of `allowed` types and CDR serialization.
  const ros2::TopicInfo& require(const std::string& topic, const std::set<std::string>& allowed,
                                 const std::string& path) {
    const ros2::TopicInfo* t = find(topics_, topic);
    if (!t) {
      std::string present;
      for (const auto& x : topics_) present += (present.empty() ? "" : ", ") + one_line(x.name);
      throw InputError(path, 0, "topic " + topic + " not found (topics present: " + present + ")");
    }
    if (!allowed.count(t->type)) {
      std::string expected;
      for (const std::string& a : allowed) expected += (expected.empty() ? "" : " or ") + a;
      throw InputError(path, 0, "topic " + topic + " has type " + one_line(t->type) + ", expected " + expected);
    }
    if (t->encoding != kCdr)
      throw InputError(path, 0, "topic " + topic + " is serialized as '" + one_line(t->encoding) + "', not cdr");
    return *t;
  }

 private:
  BagFiles files_;
  std::vector<std::unique_ptr<ros2::BagStorage>> parts_;
  std::vector<ros2::TopicInfo> topics_;
};

template <class T, class Decode>
ros_common::TopicInput<T> topic_input(Bag& bag, const ros2::TopicInfo& info, Decode decode) {
  std::shared_ptr<ros2::TopicCursor> cursor = bag.open_topic(info.name);
  ros_common::TopicInput<T> in;
  in.topic = info.name;
  in.total = info.count;
  in.read = [cursor, decode](const MessageRef& ref) -> std::optional<T> {
    std::optional<ros2::StoredMessage> m = cursor->next();
    if (!m) return std::nullopt;
    T item = decode(m->data, ref);
    item.receive_t = m->receive_t;
    return item;
  };
  return in;
}

ros_common::TopicInput<ImageMessage> image_input(Bag& bag, const ros2::TopicInfo& info, bool depth) {
  const bool compressed = info.type == ros2::kCompressedImageType;
  return topic_input<ImageMessage>(bag, info, [compressed, depth](const auto& data, const MessageRef& ref) {
    ImageMessage m = compressed ? ros2::decode_compressed_image(data, ref) : ros2::decode_image(data, ref);
    if (compressed && depth) ros_common::check_depth_format(m.jpeg_png, ref);
    if (!compressed) depth ? ros_common::check_depth_encoding(m.raw, ref) : ros_common::check_color_encoding(m.raw, ref);
    return m;
  });
}

class Ros2Source final : public DatasetSource {
 public:
  Ros2Source(const std::string& path, const BagOptions& options, const SensorCalibration& calib,
             double depth_units_per_metre)
      : calib_(calib), bag_(path) {
    const std::set<std::string> images = {ros2::kImageType, ros2::kCompressedImageType};
    ros_common::StreamInputs in;
    in.color = image_input(bag_, bag_.require(options.color_topic, images, path), false);
    in.depth = image_input(bag_, bag_.require(options.depth_topic, images, path), true);
    if (!options.imu_topic.empty()) {
      in.imu = topic_input<ImuMessage>(bag_, bag_.require(options.imu_topic, {ros2::kImuType}, path), ros2::decode_imu);
      if (!options.accel_topic.empty())
        in.accel = topic_input<ImuMessage>(bag_, bag_.require(options.accel_topic, {ros2::kImuType}, path), ros2::decode_imu);
    }
    ros_common::StreamSettings settings;
    settings.max_pair_dt = options.max_pair_dt;
    settings.accel_scale = options.accel_scale;
    settings.depth_units_per_metre = depth_units_per_metre;
    stream_ = std::make_unique<ros_common::RgbdImuStream>(path, std::move(in), settings, calib_);
  }

  const SensorCalibration& calibration() const override { return calib_; }
  std::optional<SensorEvent> next() override { return stream_->next(); }
  long frame_count() const override { return stream_->frame_count(); }

 private:
  SensorCalibration calib_;
  Bag bag_;  ///< outlives the stream, whose readers hold cursors into it
  std::unique_ptr<ros_common::RgbdImuStream> stream_;
};

}  // namespace

bool is_ros2_bag(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return has_extension(p, ".db3") || has_extension(p, ".mcap");
  return fs::is_regular_file(p / kMetadataFile, ec);
}

Ros2BagSummary ros2_bag_summary(const std::string& path) {
  Bag bag(path);
  Ros2BagSummary s;
  s.storage = bag.files().storage;
  s.files = bag.files().files;
  for (const auto& t : bag.topics()) s.topics.push_back({one_line(t.name), one_line(t.type), t.count});
  return s;
}

std::unique_ptr<DatasetSource> open_ros2_source(const std::string& path, const BagOptions& options,
                                                const SensorCalibration& calib,
                                                double depth_units_per_metre) {
  return std::make_unique<Ros2Source>(path, options, calib, depth_units_per_metre);
}

CameraModel ros2_camera_info(const std::string& path, const std::string& topic) {
  Bag bag(path);
  const ros2::TopicInfo& info = bag.require(topic, {ros2::kCameraInfoType}, path);
  auto cursor = bag.open_topic(info.name);
  const MessageRef ref{path, topic, 0};
  std::optional<ros2::StoredMessage> m;
  try {
    m = cursor->next();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    ref.fail("cannot read the message (corrupt file?): " + one_line(e.what()));
  }
  if (!m) throw InputError(path, 0, "topic " + topic + " has no messages");
  return ros_common::camera_from_info(ros2::decode_camera_info(m->data, ref), ref);
}

}  // namespace pgdvio
