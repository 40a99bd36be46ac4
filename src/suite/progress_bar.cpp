#include "pgdvio/suite/progress_bar.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace pgdvio::suite {

std::string format_duration(double s) {
  if (s < 0) return "--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{} h {:02d} min", t / 3600, static_cast<int>(t % 3600 / 60));
  if (t >= 60) return fmt::format("{} min {:02d} s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{} s", t);
}

ProgressBar::ProgressBar(std::string what, std::size_t total, bool tty)
    : what_(std::move(what)), total_(total), tty_(tty), start_(Clock::now()), last_draw_(start_) {}

std::string ProgressBar::line_locked() const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  // Work done so far sets the rate; with parallel jobs the wall time already accounts for them.
  const double eta = weight_done_ > 0 ? elapsed * (weight_total_ - weight_done_) / weight_done_ : -1.0;
  const int width = 30;
  const int fill = total_ ? static_cast<int>(width * done_ / total_) : width;
  return fmt::format("[{}{}] {} {}/{}  failed {}  elapsed {}  ETA {}", std::string(fill, '#'),
                     std::string(width - fill, '.'), what_, done_, total_, failed_, format_duration(elapsed),
                     done_ == total_ ? "0 s" : format_duration(eta));
}

void ProgressBar::finish_item(double weight, double total_weight, bool failed, const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  failed_ += failed ? 1 : 0;
  weight_done_ += weight;
  weight_total_ = total_weight;
  if (tty_) {
    if (failed) std::fprintf(stderr, "\r\033[K%s\n", note.c_str());
    std::fprintf(stderr, "\r\033[K%s", line_locked().c_str());
  } else {
    std::fprintf(stderr, "%s  |  %s\n", note.c_str(), line_locked().c_str());
  }
  std::fflush(stderr);
  last_draw_ = Clock::now();
}

void ProgressBar::tick() {
  if (!tty_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (Clock::now() - last_draw_ < std::chrono::milliseconds(250)) return;
  std::fprintf(stderr, "\r\033[K%s", line_locked().c_str());
  std::fflush(stderr);
  last_draw_ = Clock::now();
}

void ProgressBar::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_) std::fprintf(stderr, "\r\033[K%s\n", line_locked().c_str());
  std::fflush(stderr);
}

}  // namespace pgdvio::suite
