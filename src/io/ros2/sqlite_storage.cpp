// rosbag2's sqlite3 storage, read with Debian's libsqlite3. One prepared statement per topic
// walks the messages table in row-id (record) order, which needs no sort: sqlite steps through
// the table and loads a message's blob only when it is returned, so memory stays flat.
#include <sqlite3.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "bag_storage.hpp"
#include "pgdvio/core/error.hpp"
#include "ros_image.hpp"

namespace pgdvio::ros2 {
namespace {

constexpr char kSqliteMagic[] = "SQLite format 3";  // the first 16 bytes, NUL included

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite3: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// True for a row, false at the end; throws on an error (a damaged database).
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("sqlite3: ") + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  sqlite3_stmt* get() { return stmt_; }

  std::string text(int col) {
    const unsigned char* p = sqlite3_column_text(stmt_, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

class SqliteCursor final : public TopicCursor {
 public:
  SqliteCursor(sqlite3* db, long topic_id)
      : stmt_(db, "SELECT timestamp, data FROM messages WHERE topic_id = ? ORDER BY id") {
    sqlite3_bind_int64(stmt_.get(), 1, topic_id);
  }
  std::optional<StoredMessage> next() override {
    if (!stmt_.step()) return std::nullopt;
    StoredMessage m;
    m.receive_t = sqlite3_column_int64(stmt_.get(), 0);
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_.get(), 1));
    const int n = sqlite3_column_bytes(stmt_.get(), 1);
    if (p && n > 0) m.data.assign(p, p + n);
    return m;
  }

 private:
  Statement stmt_;
};

class SqliteStorage final : public BagStorage {
 public:
  explicit SqliteStorage(const std::string& file) : file_(file) {
    check_magic();
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw InputError(file, 0, "cannot open the ROS 2 bag (sqlite3: " + why + ")");
    }
    try {
      read_topics();
    } catch (const std::exception& e) {
      sqlite3_close(db_);
      throw InputError(file, 0, "cannot read the ROS 2 bag (" + ros_common::one_line(e.what()) +
                                    "; damaged, or not a rosbag2 database?)");
    }
  }
  ~SqliteStorage() override { sqlite3_close(db_); }

  const std::vector<TopicInfo>& topics() const override { return topics_; }

  std::unique_ptr<TopicCursor> open_topic(const std::string& topic) override {
    for (std::size_t k = 0; k < topics_.size(); ++k)
      if (topics_[k].name == topic) return std::make_unique<SqliteCursor>(db_, ids_[k]);
    throw std::logic_error("open_topic: unknown topic " + topic);
  }

 private:
  void check_magic() const {
    std::ifstream in(file_, std::ios::binary);
    char head[sizeof(kSqliteMagic)] = {};
    in.read(head, sizeof(head));
    if (!in || std::memcmp(head, kSqliteMagic, sizeof(kSqliteMagic)) != 0)
      throw InputError(file_, 0, "not a ROS 2 sqlite3 bag (the file does not start with 'SQLite format 3')");
  }

  void read_topics() {
    Statement t(db_, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    while (t.step()) {
      ids_.push_back(sqlite3_column_int64(t.get(), 0));
      topics_.push_back({t.text(1), t.text(2), t.text(3), 0});
    }
    // Counts in one pass over the table's rows (blobs are not loaded for it).
    Statement c(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while (c.step()) {
      const long id = sqlite3_column_int64(c.get(), 0);
      for (std::size_t k = 0; k < ids_.size(); ++k)
        if (ids_[k] == id) topics_[k].count = sqlite3_column_int64(c.get(), 1);
    }
  }

  std::string file_;
  sqlite3* db_ = nullptr;
  std::vector<TopicInfo> topics_;
  std::vector<long> ids_;
};

}  // namespace

std::unique_ptr<BagStorage> open_sqlite_storage(const std::string& file) {
  return std::make_unique<SqliteStorage>(file);
}

}  // namespace pgdvio::ros2
