#include "pgdvio/suite/sequence_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/suite/child_process.hpp"
#include "pgdvio/suite/content_hash.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path sidecar(const SequenceInstance& q) { return q.dataset + ".json"; }

/// An exclusive flock held for the object's life (works across processes and, on NFSv4, nodes).
class FileLock {
 public:
  explicit FileLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw InputError(file.string(), 0, "cannot create the lock file");
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock() { ::close(fd_); }

 private:
  int fd_;
};

std::optional<SequenceInfo> cached(const SequenceInstance& q) {
  std::error_code ec;
  if (!fs::exists(sidecar(q), ec) || !fs::is_directory(q.dataset, ec)) return std::nullopt;
  try {
    const json j = json::parse(read_file_text(sidecar(q)));
    if (j.value("key_text", "") != q.key_text) return std::nullopt;
    return SequenceInfo{j["length_m"], j["duration_s"]};
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

/// The recording's files as links, plus imu.txt from its ground truth, built beside the entry.
void make_with_imu(const Plan& plan, const SequenceInstance& q, const fs::path& log) {
  const fs::path tmp = q.dataset + ".partial";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  for (const fs::directory_entry& e : fs::directory_iterator(q.source))
    if (e.path().filename() != "imu.txt") fs::create_symlink(fs::absolute(e.path()), tmp / e.path().filename());
  std::vector<std::string> argv{plan.pgdvio};
  argv.insert(argv.end(), q.make_args.begin(), q.make_args.end());
  argv.insert(argv.end(), {"--out", (tmp / "imu.txt").string()});
  const ChildResult r = run_child(argv, log);
  if (!r.ok()) throw InputError(q.source, 0, "simulate-imu failed (" + r.describe() + "): " + last_line(log));
  fs::rename(tmp, q.dataset);
}

void make_simulated(const Plan& plan, const SequenceInstance& q, const fs::path& log) {
  std::vector<std::string> argv{plan.pgdvio};
  argv.insert(argv.end(), q.make_args.begin(), q.make_args.end());
  argv.insert(argv.end(), {"--out", q.dataset});
  const ChildResult r = run_child(argv, log);
  if (!r.ok()) throw InputError(q.row, 0, "simulate failed (" + r.describe() + "): " + last_line(log));
}

}  // namespace

SequenceInfo measure_groundtruth(const fs::path& groundtruth) {
  TrajectoryReadOptions opt;
  opt.keep_first_duplicate = true;
  const Trajectory gt = read_trajectory(groundtruth, opt);
  SequenceInfo info;
  for (std::size_t i = 1; i < gt.size(); ++i) info.length_m += (gt.p_BinW[i] - gt.p_BinW[i - 1]).norm();
  if (!gt.empty()) info.duration_s = ns_to_seconds(gt.stamps.back() - gt.stamps.front());
  return info;
}

bool sequence_ready(const SequenceInstance& q) { return q.kind == "recording" || cached(q).has_value(); }

SequenceInfo prepare_sequence(const Plan& plan, const SequenceInstance& q, const fs::path& log) {
  if (q.kind == "recording") return measure_groundtruth(q.groundtruth);
  if (const auto info = cached(q)) return *info;
  fs::create_directories(plan.cache);
  const FileLock lock(q.dataset + ".lock");
  if (const auto info = cached(q)) return *info;  // made by another task while we waited
  std::error_code ec;
  fs::remove(sidecar(q), ec);
  fs::remove_all(q.dataset, ec);
  if (q.kind == "simulate") {
    make_simulated(plan, q, log);
  } else {
    make_with_imu(plan, q, log);
  }
  const SequenceInfo info = measure_groundtruth(q.groundtruth);
  const json j = {{"key_text", q.key_text}, {"key", q.key}, {"length_m", info.length_m},
                  {"duration_s", info.duration_s}, {"made_by", q.make_args}};
  const fs::path tmp = sidecar(q).string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << j.dump(1) << "\n";
  fs::rename(tmp, sidecar(q));
  return info;
}

}  // namespace pgdvio::suite
