#include "bag_structure.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include "pgdvio/core/error.hpp"

namespace pgdvio::rosbag_io {
namespace {

// Bag format 2.0 (the only one librosbag writes): "#ROSBAG V2.0\n", then records
// <u32 header_len><header: <u32 len><name>=<value> ...><u32 data_len><data>.
constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::uint8_t kOpMessage = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
constexpr std::size_t kIndexEntryBytes = 12;      // u32 sec, u32 nsec, u32 offset
constexpr std::size_t kChunkInfoEntryBytes = 8;   // u32 conn, u32 count
// Record headers hold a few short fields; a longer one is a damaged length, not a header.
constexpr std::uint32_t kMaxRecordHeaderBytes = 1u << 20;

struct Record {
  std::uint64_t pos = 0;       ///< where the record starts
  std::map<std::string, std::string> fields;
  std::uint64_t data_pos = 0;  ///< where its data starts
  std::uint32_t data_len = 0;
  std::uint64_t end() const { return data_pos + data_len; }
};

template <class T>
T little_endian(const std::string& bytes) {
  T value = 0;
  for (std::size_t k = 0; k < sizeof(T) && k < bytes.size(); ++k)
    value |= static_cast<T>(static_cast<std::uint8_t>(bytes[k])) << (8 * k);
  return value;
}

class BagFile {
 public:
  explicit BagFile(const std::string& path) : path_(path), in_(path, std::ios::binary | std::ios::ate) {
    if (!in_) fail(0, "cannot open the file");
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }

  std::uint64_t size() const { return size_; }

  [[noreturn]] void fail(std::uint64_t pos, const std::string& what) const {
    throw InputError(path_, 0, "damaged bag: " + what + " (at byte " + std::to_string(pos) + ")");
  }

  std::string read(std::uint64_t pos, std::uint64_t n, std::uint64_t limit) {
    if (pos > limit || n > limit - pos) fail(pos, "a length runs past the end of its region");
    std::string bytes(n, '\0');
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(bytes.data(), static_cast<std::streamsize>(n));
    if (!in_) fail(pos, "cannot read");
    return bytes;
  }

  /// The record at `pos`, which must end at or before `limit`.
  Record record(std::uint64_t pos, std::uint64_t limit) {
    Record r;
    r.pos = pos;
    const auto header_len = little_endian<std::uint32_t>(read(pos, 4, limit));
    if (header_len > kMaxRecordHeaderBytes) fail(pos, "implausible record header length");
    const std::string header = read(pos + 4, header_len, limit);
    parse_fields(header, pos, r.fields);
    r.data_pos = pos + 4 + header_len + 4;
    r.data_len = little_endian<std::uint32_t>(read(pos + 4 + header_len, 4, limit));
    read_check(r.data_pos, r.data_len, limit);
    if (r.fields.count("op") == 0 || r.fields["op"].size() != 1) fail(pos, "record without an op");
    return r;
  }

  /// A connection record's data is a header of fields too (librosbag parses it unchecked).
  void check_connection_data(const Record& r, std::uint64_t limit) {
    if (r.data_len > kMaxRecordHeaderBytes) fail(r.pos, "implausible connection header length");
    std::map<std::string, std::string> fields;
    parse_fields(read(r.data_pos, r.data_len, limit), r.data_pos, fields);
  }

  std::uint8_t op(const Record& r) const { return static_cast<std::uint8_t>(r.fields.at("op")[0]); }

  template <class T>
  T field(const Record& r, const char* name) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end() || it->second.size() != sizeof(T))
      fail(r.pos, std::string("record without a valid '") + name + "' field");
    return little_endian<T>(it->second);
  }

 private:
  void read_check(std::uint64_t pos, std::uint64_t n, std::uint64_t limit) const {
    if (pos > limit || n > limit - pos) fail(pos, "a length runs past the end of its region");
  }

  void parse_fields(const std::string& h, std::uint64_t pos, std::map<std::string, std::string>& out) const {
    std::size_t k = 0;
    while (k < h.size()) {
      if (h.size() - k < 4) fail(pos, "truncated record header");
      const auto len = little_endian<std::uint32_t>(h.substr(k, 4));
      k += 4;
      if (len > h.size() - k) fail(pos, "a header field runs past its record header");
      const std::string field = h.substr(k, len);
      const std::size_t eq = field.find('=');
      if (eq == std::string::npos) fail(pos, "a header field without '='");
      out[field.substr(0, eq)] = field.substr(eq + 1);
      k += len;
    }
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

/// Start offsets (within the chunk's data) of its message records; every record must fit.
std::set<std::uint32_t> message_offsets(BagFile& file, const Record& chunk) {
  std::set<std::uint32_t> starts;
  std::uint64_t pos = chunk.data_pos;
  while (pos < chunk.end()) {
    const Record r = file.record(pos, chunk.end());
    const std::uint8_t op = file.op(r);
    if (op != kOpMessage && op != kOpConnection) file.fail(pos, "unexpected record inside a chunk");
    if (op == kOpMessage) starts.insert(static_cast<std::uint32_t>(pos - chunk.data_pos));
    if (op == kOpConnection) file.check_connection_data(r, chunk.end());
    pos = r.end();
  }
  return starts;
}

/// The chunk at chunk_pos and the index-data records after it, one per connection in the chunk.
void check_chunk(BagFile& file, std::uint64_t chunk_pos, std::uint32_t connections,
                 std::uint64_t index_pos) {
  const Record chunk = file.record(chunk_pos, index_pos);
  if (file.op(chunk) != kOpChunk) file.fail(chunk_pos, "chunk info points at no chunk");
  const auto size = file.field<std::uint32_t>(chunk, "size");
  const auto compression = chunk.fields.find("compression");
  if (compression == chunk.fields.end()) file.fail(chunk_pos, "chunk without compression field");
  const bool raw = compression->second == "none";
  if (raw && size != chunk.data_len) file.fail(chunk_pos, "chunk size disagrees with its data");
  const std::set<std::uint32_t> starts = raw ? message_offsets(file, chunk) : std::set<std::uint32_t>{};
  std::uint64_t pos = chunk.end();
  for (std::uint32_t c = 0; c < connections; ++c) {
    const Record index = file.record(pos, index_pos);
    if (file.op(index) != kOpIndexData) file.fail(pos, "expected a chunk's index record");
    const auto count = file.field<std::uint32_t>(index, "count");
    if (static_cast<std::uint64_t>(count) * kIndexEntryBytes != index.data_len)
      file.fail(pos, "index record length disagrees with its count");
    const std::string entries = file.read(index.data_pos, index.data_len, index_pos);
    for (std::uint32_t e = 0; e < count; ++e) {
      const auto offset = little_endian<std::uint32_t>(entries.substr(e * kIndexEntryBytes + 8, 4));
      if (raw ? starts.count(offset) == 0 : offset >= size)
        file.fail(pos, "index entry points at no message in its chunk");
    }
    pos = index.end();
  }
}

}  // namespace

void check_bag_structure(const std::string& path) {
  BagFile file(path);
  // librosbag accepts any "#ROS... Vx.y" first line; only 2.0 is written since ROS Fuerte.
  if (file.size() < kMagicSize || file.read(0, kMagicSize, file.size()) != kMagic)
    throw InputError(path, 0, "cannot read the bag (corrupt or not a ROS1 bag): it does not start "
                              "with '#ROSBAG V2.0'");
  const Record header = file.record(kMagicSize, file.size());
  if (file.op(header) != kOpBagHeader) file.fail(kMagicSize, "no bag header record");
  const auto index_pos = file.field<std::uint64_t>(header, "index_pos");
  if (index_pos == 0) return;  // unindexed: librosbag says so
  if (index_pos > file.size()) file.fail(kMagicSize, "index position beyond the end of the file");
  const auto conn_count = file.field<std::uint32_t>(header, "conn_count");
  const auto chunk_count = file.field<std::uint32_t>(header, "chunk_count");

  std::uint64_t pos = index_pos;
  for (std::uint32_t c = 0; c < conn_count; ++c) {
    const Record conn = file.record(pos, file.size());
    if (file.op(conn) != kOpConnection) file.fail(pos, "expected a connection record");
    file.check_connection_data(conn, file.size());
    pos = conn.end();
  }
  for (std::uint32_t k = 0; k < chunk_count; ++k) {
    const Record info = file.record(pos, file.size());
    if (file.op(info) != kOpChunkInfo) file.fail(pos, "expected a chunk info record");
    const auto count = file.field<std::uint32_t>(info, "count");
    if (static_cast<std::uint64_t>(count) * kChunkInfoEntryBytes != info.data_len)
      file.fail(pos, "chunk info length disagrees with its count");
    check_chunk(file, file.field<std::uint64_t>(info, "chunk_pos"), count, index_pos);
    pos = info.end();
  }
}

}  // namespace pgdvio::rosbag_io
