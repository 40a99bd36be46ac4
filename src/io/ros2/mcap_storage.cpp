// An MCAP reader written from the format specification (mcap.dev/spec): Debian 12 packages no
// MCAP library, and the format is small. Records are <u8 opcode><u64 length><content>, all
// little-endian; chunks hold records compressed with zstd or lz4 (Debian's libzstd, liblz4).
//
// The topics and their counts come from the summary section (Schema, Channel, Statistics); a
// file without one is scanned once for them. Messages are then read in one pass over the data
// section, a chunk at a time, and handed to the topic cursors through small queues: a recorder
// writes messages in arrival order, so the queues hold the few messages between the topics'
// read positions, not the file. Message and chunk indexes are not needed for that and not read.
#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <stdexcept>

#include "bag_storage.hpp"
#include "pgdvio/core/error.hpp"
#include "ros_image.hpp"

namespace pgdvio::ros2 {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::size_t kRecordHead = 9;  // opcode + u64 length
constexpr std::size_t kFooterContent = 20;  // summary_start, summary_offset_start, summary_crc
constexpr std::uint64_t kMaxChunkBytes = 1ull << 31;  // larger: a damaged size, not a chunk
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kStatistics = 0x0B, kDataEnd = 0x0F,
};

[[noreturn]] void damaged(const std::string& what) { throw std::runtime_error("damaged MCAP: " + what); }

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

/// Little-endian fields of one record's content, every read bounds-checked.
class Fields {
 public:
  Fields(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T>
  T uint() {
    T v = 0;
    const std::uint8_t* b = take(sizeof(T));
    for (std::size_t k = 0; k < sizeof(T); ++k) v |= static_cast<T>(b[k]) << (8 * k);
    return v;
  }
  std::string string() {
    const auto len = uint<std::uint32_t>();
    const std::uint8_t* b = take(len);
    return std::string(reinterpret_cast<const char*>(b), len);
  }
  void skip_prefixed32() { take(uint<std::uint32_t>()); }  // bytes or map with a u32 length
  const std::uint8_t* take(std::uint64_t len) {
    if (len > n_ - pos_) damaged("a field runs past the end of its record");
    const std::uint8_t* b = p_ + pos_;
    pos_ += len;
    return b;
  }
  std::size_t left() const { return n_ - pos_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

struct Record {
  std::uint8_t op = 0;
  std::uint64_t pos = 0;  ///< where it starts in the file (inside a chunk: the chunk's)
  std::vector<std::uint8_t> body;
};

void decompress(const std::string& how, const std::uint8_t* src, std::size_t n,
                std::vector<std::uint8_t>& out) {
  if (how.empty()) {
    if (n != out.size()) damaged("uncompressed chunk size disagrees with its records");
    std::memcpy(out.data(), src, n);
  } else if (how == "zstd") {
    const std::size_t r = ZSTD_decompress(out.data(), out.size(), src, n);
    if (ZSTD_isError(r)) damaged(std::string("zstd: ") + ZSTD_getErrorName(r));
    if (r != out.size()) damaged("zstd chunk decompresses to a size other than recorded");
  } else if (how == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::bad_alloc();
    std::size_t in = 0, done = 0, ret = 1;
    while (ret != 0) {
      std::size_t src_n = n - in, dst_n = out.size() - done;
      ret = LZ4F_decompress(ctx, out.data() + done, &dst_n, src + in, &src_n, nullptr);
      if (LZ4F_isError(ret)) {
        LZ4F_freeDecompressionContext(ctx);
        damaged(std::string("lz4: ") + LZ4F_getErrorName(ret));
      }
      in += src_n;
      done += dst_n;
      if (src_n == 0 && dst_n == 0) break;  // input ended inside the frame
    }
    LZ4F_freeDecompressionContext(ctx);
    if (ret != 0 || done != out.size()) damaged("lz4 chunk decompresses to a size other than recorded");
  } else {
    damaged("chunk compression '" + ros_common::one_line(how) + "' is not zstd or lz4");
  }
}

/// The data section's records in file order, with chunks opened (their records are returned in
/// place of the chunk). Ends at DataEnd or the footer.
class RecordStream {
 public:
  explicit RecordStream(const std::string& file) : in_(file, std::ios::binary | std::ios::ate) {
    if (!in_) throw std::runtime_error("cannot open the file");
    size_ = static_cast<std::uint64_t>(in_.tellg());
    pos_ = kMagic.size();
  }

  std::optional<Record> next() {
    while (true) {
      if (chunk_pos_ < chunk_.size()) return chunk_record();
      if (ended_) return std::nullopt;
      Record r = read_top(pos_, size_);
      pos_ += kRecordHead + r.body.size();
      if (r.op == kDataEnd || r.op == kFooter) {
        ended_ = true;
      } else if (r.op == kChunk) {
        open_chunk(r);
      } else {
        return r;
      }
    }
  }

  /// The record at `at`, which must end before `limit`.
  Record read_top(std::uint64_t at, std::uint64_t limit) {
    if (at > limit || limit - at < kRecordHead)
      damaged("the file ends inside a record header at byte " + std::to_string(at) + " (truncated?)");
    std::uint8_t head[kRecordHead];
    read(at, head, kRecordHead);
    Fields f(head + 1, 8);
    const auto len = f.uint<std::uint64_t>();
    if (len > limit - at - kRecordHead)
      damaged("record at byte " + std::to_string(at) + " runs past the end of the file (truncated?)");
    Record r;
    r.op = head[0];
    r.pos = at;
    r.body.resize(len);
    read(at + kRecordHead, r.body.data(), len);
    return r;
  }

  std::uint64_t size() const { return size_; }

  void read(std::uint64_t at, std::uint8_t* dst, std::uint64_t n) {
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (!in_) damaged("cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(at));
  }

 private:
  void open_chunk(const Record& r) {
    Fields f(r.body.data(), r.body.size());
    f.uint<std::uint64_t>();  // message_start_time
    f.uint<std::uint64_t>();  // message_end_time
    const auto size = f.uint<std::uint64_t>();
    const auto crc = f.uint<std::uint32_t>();
    const std::string compression = f.string();
    const auto records = f.uint<std::uint64_t>();
    const std::uint8_t* src = f.take(records);
    if (size > kMaxChunkBytes) damaged("implausible chunk size at byte " + std::to_string(r.pos));
    chunk_.assign(size, 0);
    chunk_pos_ = 0;
    chunk_at_ = r.pos;
    decompress(compression, src, records, chunk_);
    if (crc != 0 && crc32(chunk_.data(), chunk_.size()) != crc)
      damaged("chunk at byte " + std::to_string(r.pos) + " fails its CRC check");
  }

  Record chunk_record() {
    if (chunk_.size() - chunk_pos_ < kRecordHead) damaged("chunk at byte " + std::to_string(chunk_at_) + " ends inside a record");
    Fields f(chunk_.data() + chunk_pos_ + 1, 8);
    const auto len = f.uint<std::uint64_t>();
    if (len > chunk_.size() - chunk_pos_ - kRecordHead)
      damaged("a record runs past the end of the chunk at byte " + std::to_string(chunk_at_));
    Record r;
    r.op = chunk_[chunk_pos_];
    r.pos = chunk_at_;
    const auto* b = chunk_.data() + chunk_pos_ + kRecordHead;
    r.body.assign(b, b + len);
    chunk_pos_ += kRecordHead + len;
    if (chunk_pos_ == chunk_.size()) {
      chunk_.clear();
      chunk_pos_ = 0;
    }
    return r;
  }

  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  bool ended_ = false;
  std::vector<std::uint8_t> chunk_;
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_at_ = 0;
};

class McapStorage;

class McapCursor final : public TopicCursor {
 public:
  McapCursor(McapStorage& storage, std::size_t topic) : storage_(storage), topic_(topic) {}
  std::optional<StoredMessage> next() override;

 private:
  McapStorage& storage_;
  std::size_t topic_;
};

class McapStorage final : public BagStorage {
 public:
  explicit McapStorage(const std::string& file) : file_(file), stream_(file) {
    check_magic_and_footer();
    if (summary_start_ > 0) read_summary();
    else scan_for_topics();
  }

  const std::vector<TopicInfo>& topics() const override { return topics_; }

  std::unique_ptr<TopicCursor> open_topic(const std::string& topic) override {
    for (std::size_t k = 0; k < topics_.size(); ++k)
      if (topics_[k].name == topic) {
        wanted_[k] = true;
        return std::make_unique<McapCursor>(*this, k);
      }
    throw std::logic_error("open_topic: unknown topic " + topic);
  }

  /// The next message of topic k: read on through the file, queueing the other wanted topics'.
  std::optional<StoredMessage> pull(std::size_t k) {
    auto& q = queues_[k];
    while (q.empty()) {
      std::optional<Record> r = stream_.next();
      if (!r) return std::nullopt;
      if (r->op == kChannel || r->op == kSchema) {
        note(*r);
        continue;
      }
      if (r->op != kMessage) continue;
      Fields f(r->body.data(), r->body.size());
      const auto channel = f.uint<std::uint16_t>();
      f.uint<std::uint32_t>();  // sequence
      StoredMessage m;
      m.receive_t = static_cast<Timestamp>(f.uint<std::uint64_t>());  // log_time
      f.uint<std::uint64_t>();  // publish_time
      const auto it = channel_topic_.find(channel);
      if (it == channel_topic_.end()) damaged("message on channel " + std::to_string(channel) + " that no Channel record defines");
      if (!wanted_[it->second]) continue;
      const std::size_t n = f.left();
      const std::uint8_t* data = f.take(n);
      m.data.assign(data, data + n);
      queues_[it->second].push_back(std::move(m));
    }
    StoredMessage m = std::move(q.front());
    q.pop_front();
    return m;
  }

 private:
  void check_magic_and_footer() {
    const std::uint64_t size = stream_.size();
    std::array<std::uint8_t, 8> head{}, tail{};
    if (size < kMagic.size()) throw InputError(file_, 0, "not an MCAP file (shorter than its magic)");
    stream_.read(0, head.data(), head.size());
    if (head != kMagic) throw InputError(file_, 0, "not an MCAP file (it does not start with the MCAP magic)");
    if (size < 2 * kMagic.size() + kRecordHead + kFooterContent) damaged("file too short to hold a footer (truncated recording?)");
    const std::uint64_t footer_at = size - kMagic.size() - kRecordHead - kFooterContent;
    stream_.read(size - kMagic.size(), tail.data(), tail.size());
    if (tail != kMagic) damaged("the file does not end with the MCAP magic (truncated recording?)");
    const Record footer = stream_.read_top(footer_at, size - kMagic.size());
    if (footer.op != kFooter) damaged("no footer record before the closing magic");
    Fields f(footer.body.data(), footer.body.size());
    summary_start_ = f.uint<std::uint64_t>();
    summary_end_ = footer_at;
    const auto offsets = f.uint<std::uint64_t>();
    if (offsets != 0 && offsets < summary_end_) summary_end_ = offsets;
    if (summary_start_ > summary_end_) damaged("summary section starts after the footer");
  }

  void read_summary() {
    for (std::uint64_t at = summary_start_; at < summary_end_;) {
      const Record r = stream_.read_top(at, summary_end_);
      at += kRecordHead + r.body.size();
      if (r.op == kSchema || r.op == kChannel) note(r);
      if (r.op == kStatistics) statistics(r);
    }
    if (!channel_counts_) return;  // no Statistics record: counts stay unknown
    for (auto& t : topics_) t.count = 0;
    for (const auto& [channel, n] : *channel_counts_) {
      const auto it = channel_topic_.find(channel);
      if (it != channel_topic_.end()) topics_[it->second].count += static_cast<long>(n);
    }
  }

  void scan_for_topics() {  // no summary: one pass for the channels and counts, then rewind
    RecordStream scan(file_);
    for (auto& t : topics_) t.count = 0;
    while (std::optional<Record> r = scan.next()) {
      if (r->op == kSchema || r->op == kChannel) note(*r);
      if (r->op != kMessage) continue;
      Fields f(r->body.data(), r->body.size());
      const auto it = channel_topic_.find(f.uint<std::uint16_t>());
      if (it != channel_topic_.end()) ++topics_[it->second].count;
    }
  }

  /// Schema and Channel records: ids -> schema names, channels -> topics.
  void note(const Record& r) {
    Fields f(r.body.data(), r.body.size());
    const auto id = f.uint<std::uint16_t>();
    if (r.op == kSchema) {
      schemas_[id] = f.string();
      return;
    }
    const auto schema = f.uint<std::uint16_t>();
    const std::string topic = f.string();
    const std::string encoding = f.string();
    if (channel_topic_.count(id)) return;
    std::size_t k = 0;
    while (k < topics_.size() && topics_[k].name != topic) ++k;
    if (k == topics_.size()) {
      const auto s = schemas_.find(schema);
      topics_.push_back({topic, s == schemas_.end() ? "" : s->second, encoding, summary_start_ > 0 ? -1 : 0});
      wanted_.push_back(false);
      queues_.emplace_back();
    }
    channel_topic_[id] = k;
  }

  void statistics(const Record& r) {
    Fields f(r.body.data(), r.body.size());
    f.uint<std::uint64_t>();  // message_count
    f.uint<std::uint16_t>();  // schema_count
    for (int k = 0; k < 4; ++k) f.uint<std::uint32_t>();  // channel, attachment, metadata, chunk counts
    f.uint<std::uint64_t>();  // message_start_time
    f.uint<std::uint64_t>();  // message_end_time
    const auto bytes = f.uint<std::uint32_t>();
    Fields counts(f.take(bytes), bytes);
    channel_counts_.emplace();
    while (counts.left() > 0) {
      const auto channel = counts.uint<std::uint16_t>();
      (*channel_counts_)[channel] = counts.uint<std::uint64_t>();
    }
  }

  std::string file_;
  RecordStream stream_;
  std::uint64_t summary_start_ = 0;
  std::uint64_t summary_end_ = 0;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, std::size_t> channel_topic_;
  std::optional<std::map<std::uint16_t, std::uint64_t>> channel_counts_;  ///< from Statistics
  std::vector<TopicInfo> topics_;
  std::vector<bool> wanted_;
  std::vector<std::deque<StoredMessage>> queues_;
};

std::optional<StoredMessage> McapCursor::next() { return storage_.pull(topic_); }

}  // namespace

std::unique_ptr<BagStorage> open_mcap_storage(const std::string& file) {
  try {
    return std::make_unique<McapStorage>(file);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file, 0, ros_common::one_line(e.what()));
  }
}

}  // namespace pgdvio::ros2
