#include "pgdvio/report/frame_log.hpp"

#include <fmt/format.h>

#include <string>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/text_table.hpp"

namespace pgdvio {
namespace {

// The columns after the stamp, in file order (docs/report.md).
constexpr const char* kHeader =
    "# t total_ms cpu_total_ms tracking_ms propagation_ms update_ms planes_ms drift_ms "
    "marginalization_ms tracked_points slam_points planes_in_state\n";
constexpr int kColumns = 11;

double number_at(const TextRow& row, int i, const std::string& path) {
  const auto v = parse_double(row.fields[static_cast<std::size_t>(i)]);
  if (!v) throw InputError(path, row.line, fmt::format("column {} is not a number", i + 2));
  return *v;
}

}  // namespace

FrameLogWriter::FrameLogWriter(const std::filesystem::path& file) : file_(file) {
  f_ = std::fopen(file.c_str(), "w");
  if (!f_) throw InputError(file.string(), 0, "cannot create the per-frame timing file");
  ok_ = std::fputs(kHeader, f_) >= 0;
}

FrameLogWriter::~FrameLogWriter() {
  if (f_) std::fclose(f_);
}

void FrameLogWriter::write(const FrameLogRecord& r) {
  if (!ok_) return;
  // 4 decimals of a ms (0.1 µs) is below the clock's meaning and keeps the rows short.
  const std::string row =
      fmt::format("{} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f} {} {} {}\n", seconds_text(r.t),
                  r.total_ms, r.cpu_total_ms, r.tracking_ms, r.propagation_ms, r.update_ms, r.planes_ms,
                  r.drift_ms, r.marginalization_ms, r.tracked_points, r.slam_points, r.planes_in_state);
  ok_ = std::fputs(row.c_str(), f_) >= 0;
}

void FrameLogWriter::finish() {
  const bool closed = f_ && std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok_ || !closed) throw InputError(file_.string(), 0, "failed writing the per-frame timing file");
}

std::vector<FrameLogRecord> read_frame_log(const std::filesystem::path& file) {
  const std::string path = file.string();
  TimedTextReader reader(path, kColumns, kColumns);
  std::vector<FrameLogRecord> out;
  while (reader.peek()) {
    const TextRow row = reader.pop();
    FrameLogRecord r;
    r.t = row.t;
    double* times[] = {&r.total_ms,  &r.cpu_total_ms, &r.tracking_ms, &r.propagation_ms,
                       &r.update_ms, &r.planes_ms,    &r.drift_ms,    &r.marginalization_ms};
    int i = 0;
    for (double* v : times) *v = number_at(row, i++, path);
    r.tracked_points = static_cast<long>(number_at(row, i++, path));
    r.slam_points = static_cast<long>(number_at(row, i++, path));
    r.planes_in_state = static_cast<long>(number_at(row, i++, path));
    out.push_back(r);
  }
  return out;
}

}  // namespace pgdvio
