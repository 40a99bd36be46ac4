#pragma once
// The bench's progress on stderr: on a terminal one line redrawn in place (bar, runs done,
// failures, ETA); in a log file one line per finished item, so the log reads as a record.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace pgdvio::suite {

/// "1 h 02 min", "3 min 05 s", "12 s"; "--" for a negative (unknown) time.
std::string format_duration(double seconds);

class ProgressBar {
 public:
  /// `what` names the items ("runs", "sequences"); `total` counts those still to do.
  ProgressBar(std::string what, std::size_t total, bool tty);
  /// One item finished after `weight` units of work out of `total_weight`; `note` is printed
  /// on its own line (always in a log; on a terminal only for failures, when `failed`).
  void finish_item(double weight, double total_weight, bool failed, const std::string& note);
  /// Redraws the line (terminal only) at most 4 times a second.
  void tick();
  /// Ends the line on a terminal.
  void close();

 private:
  using Clock = std::chrono::steady_clock;
  std::string line_locked() const;
  std::string what_;
  std::size_t total_, done_ = 0, failed_ = 0;
  double weight_done_ = 0.0, weight_total_ = 0.0;
  bool tty_;
  Clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace pgdvio::suite
