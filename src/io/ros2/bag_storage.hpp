#pragma once
// The two ROS 2 bag storages (sqlite3 .db3 and .mcap) behind one interface: the topics they
// hold, and each topic's serialized messages in record order, one at a time.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio::ros2 {

struct TopicInfo {
  std::string name;
  std::string type;      ///< "sensor_msgs/msg/Image"
  std::string encoding;  ///< serialization format: "cdr" for ROS 2
  long count = -1;       ///< messages on the topic; -1 = unknown
};

struct StoredMessage {
  Timestamp receive_t = 0;  ///< when the recorder received it (rosbag2's timestamp, MCAP log_time), ns
  std::vector<std::uint8_t> data;
};

class TopicCursor {
 public:
  virtual ~TopicCursor() = default;
  /// The next message, nullopt at the topic's end. Throws std::runtime_error on a damaged file
  /// (the caller names the topic and message).
  virtual std::optional<StoredMessage> next() = 0;
};

class BagStorage {
 public:
  virtual ~BagStorage() = default;
  virtual const std::vector<TopicInfo>& topics() const = 0;
  /// A cursor over `topic` (which must be one of topics()); several cursors of one storage work
  /// side by side. The storage must outlive its cursors.
  virtual std::unique_ptr<TopicCursor> open_topic(const std::string& topic) = 0;
};

/// rosbag2's sqlite3 storage: tables topics(id, name, type, serialization_format, ...) and
/// messages(id, topic_id, timestamp, data). InputError "FILE: ..." when it cannot be read.
std::unique_ptr<BagStorage> open_sqlite_storage(const std::string& file);

/// An MCAP file with ROS 2 (cdr) channels. InputError "FILE: ..." when it cannot be read.
std::unique_ptr<BagStorage> open_mcap_storage(const std::string& file);

}  // namespace pgdvio::ros2
