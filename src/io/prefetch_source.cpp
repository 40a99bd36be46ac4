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
    double wall = 0.0, cpu = 0.0;
    try {
      item.event = inner_->next();
      wall = source_wall_ms() - w0;
      cpu = source_thread_cpu_ms() - c0;
    } catch (...) {
      item.error = std::current_exception();  // handed to the consumer in stream order
      item.event.reset();
    }
    const bool frame = item.event && std::holds_alternative<RgbdFrame>(*item.event);
    const bool last = !item.event;  // the end of the stream, or an error
    item.bytes = item.event ? event_image_bytes(*item.event) : 0;
    std::unique_lock<std::mutex> lock(mutex_);
    if (item.event) (frame ? profile_.frames : profile_.imu).add(wall, cpu);
    // Room for the frame as it will be once prepared: its preparation's bytes are not known yet,
    // so those of the last one stand in (the same for every frame but the planes' outlines).
    const std::size_t room = item.bytes + (frame && prepare_ ? prepared_bytes_estimate_ : 0);
    not_full_.wait(lock, [&] { return stop_ || has_room(room, frame); });
    if (stop_) return;
    // With no frame ahead of this one in the queue the consumer needs it next, often at once:
    // it gets the frame as it is and does the work itself, while this thread goes on decoding.
    // Otherwise this thread prepares it in the queue. Whichever thread is the slower, the other
    // then takes work off it: a reader-bound run leaves frames to the consumer until frames
    // queue up, a consumer-bound one always has frames queued.
    const bool next_up = queued_frames_ == 0 || consumer_waiting_;  // waiting: for the frame before, done now
    const bool prepare_here = frame && prepare_ && !(opt_.share_preparation && next_up);
    if (frame && prepare_ && !prepare_here) ++profile_.frames_unprepared;
    item.preparing = prepare_here;
    queued_bytes_ += item.bytes;
    queued_frames_ += frame ? 1 : 0;
    profile_.queue_max_frames = std::max<long>(profile_.queue_max_frames, queued_frames_);
    profile_.queue_max_mb = std::max(profile_.queue_max_mb, static_cast<double>(queued_bytes_) / (1024.0 * 1024.0));
    queue_.push_back(std::move(item));
    // Stays valid while the consumer pops the events before it (a deque keeps its references
    // on push_back and pop_front), and the consumer does not pop it while `preparing`.
    Item& queued = queue_.back();
    lock.unlock();
    not_empty_.notify_one();
    if (prepare_here) {
      const double pw0 = source_wall_ms(), pc0 = source_thread_cpu_ms();
      std::size_t bytes = 0;
      std::exception_ptr error;
      try {
        bytes = prepare_(std::get<RgbdFrame>(*queued.event));
      } catch (...) {
        error = std::current_exception();
      }
      const double pwall = source_wall_ms() - pw0, pcpu = source_thread_cpu_ms() - pc0;
      lock.lock();
      profile_.prepare.add(pwall, pcpu);
      queued.preparing = false;
      if (error) {  // the frame becomes the error, the last item of the stream
        queued_bytes_ -= queued.bytes;
        --queued_frames_;
        queued.bytes = 0;
        queued.event.reset();
        queued.error = error;
      } else {
        queued.bytes += bytes;
        queued_bytes_ += bytes;
        prepared_bytes_estimate_ = bytes;
        profile_.queue_max_mb = std::max(profile_.queue_max_mb, static_cast<double>(queued_bytes_) / (1024.0 * 1024.0));
      }
      lock.unlock();
      not_empty_.notify_one();
      if (error) return;
    }
    if (last) return;
  }
}

std::optional<SensorEvent> PrefetchSource::next() {
  if (ended_) return std::nullopt;
  const double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
  std::unique_lock<std::mutex> lock(mutex_);
  consumer_waiting_ = true;
  not_empty_.wait(lock, [&] { return !queue_.empty() && !queue_.front().preparing; });
  consumer_waiting_ = false;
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
