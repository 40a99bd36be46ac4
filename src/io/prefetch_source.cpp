#include "pgdvio/io/prefetch_source.hpp"

#include <algorithm>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

PrefetchSource::PrefetchSource(std::unique_ptr<DatasetSource> inner, const PrefetchOptions& opt,
                               FramePrepareFn prepare)
    : inner_(std::move(inner)), opt_(opt), prepare_(std::move(prepare)) {
  PGDVIO_ASSERT(inner_ != nullptr);
  PGDVIO_ASSERT(opt_.max_frames >= 1 && opt_.max_events >= 1);
  // Copied before the reader starts: from now on only the reader thread touches inner_.
  calib_ = inner_->calibration();
  frame_count_ = inner_->frame_count();
  reader_ = std::thread([this] { read_loop(); });
}

PrefetchSource::~PrefetchSource() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  not_full_.notify_all();
  reader_.join();
}

bool PrefetchSource::has_room(std::size_t bytes, bool frame) const {
  // An empty queue always takes the next event, so one frame larger than max_mb still passes.
  if (queue_.empty()) return true;
  if (static_cast<int>(queue_.size()) >= opt_.max_events) return false;
  if (!frame) return true;
  const double mb = static_cast<double>(queued_bytes_ + bytes) / (1024.0 * 1024.0);
  return queued_frames_ < opt_.max_frames && mb <= opt_.max_mb;
}

void PrefetchSource::read_loop() {
  for (;;) {
    Item item;
    const double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
    double wall = 0.0, cpu = 0.0, prepare_wall = 0.0, prepare_cpu = 0.0;
    std::size_t prepared_bytes = 0;
    try {
      item.event = inner_->next();
      wall = source_wall_ms() - w0;
      cpu = source_thread_cpu_ms() - c0;
      RgbdFrame* f = item.event ? std::get_if<RgbdFrame>(&*item.event) : nullptr;
      if (f && prepare_) {
        const double pw0 = source_wall_ms(), pc0 = source_thread_cpu_ms();
        prepared_bytes = prepare_(*f);
        prepare_wall = source_wall_ms() - pw0;
        prepare_cpu = source_thread_cpu_ms() - pc0;
      }
    } catch (...) {
      item.error = std::current_exception();  // handed to the consumer in stream order
      item.event.reset();
    }
    const bool frame = item.event && std::holds_alternative<RgbdFrame>(*item.event);
    const bool last = !item.event;  // the end of the stream, or an error
    item.bytes = item.event ? event_image_bytes(*item.event) + prepared_bytes : 0;
    std::unique_lock<std::mutex> lock(mutex_);
    if (item.event) (frame ? profile_.frames : profile_.imu).add(wall, cpu);
    if (frame && prepare_) profile_.prepare.add(prepare_wall, prepare_cpu);
    not_full_.wait(lock, [&] { return stop_ || has_room(item.bytes, frame); });
    if (stop_) return;
    queued_bytes_ += item.bytes;
    queued_frames_ += frame ? 1 : 0;
    profile_.queue_max_frames = std::max<long>(profile_.queue_max_frames, queued_frames_);
    profile_.queue_max_mb = std::max(profile_.queue_max_mb, static_cast<double>(queued_bytes_) / (1024.0 * 1024.0));
    queue_.push_back(std::move(item));
    lock.unlock();
    not_empty_.notify_one();
    if (last) return;
  }
}

std::optional<SensorEvent> PrefetchSource::next() {
  if (ended_) return std::nullopt;
  const double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
  std::unique_lock<std::mutex> lock(mutex_);
  not_empty_.wait(lock, [&] { return !queue_.empty(); });
  Item item = std::move(queue_.front());
  queue_.pop_front();
  queued_bytes_ -= item.bytes;
  if (item.event && std::holds_alternative<RgbdFrame>(*item.event)) --queued_frames_;
  profile_.wait.add(source_wall_ms() - w0, source_thread_cpu_ms() - c0);
  lock.unlock();
  not_full_.notify_one();
  if (item.error) {
    ended_ = true;
    std::rethrow_exception(item.error);
  }
  if (!item.event) ended_ = true;
  return std::move(item.event);
}

SourceProfile PrefetchSource::profile() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return profile_;
}

const DatasetSource& PrefetchSource::inner() const {
  PGDVIO_ASSERT(ended_);  // the reader has returned: inner_ is no longer in use
  return *inner_;
}

}  // namespace pgdvio
