#pragma once
// Decoding ahead: a reader thread pulls events from a dataset source (reading the IMU text,
// reading and decoding the images) into a bounded queue, while the estimator takes them out on
// its own thread. The events and their order are exactly the wrapped source's, so a run's output
// does not depend on whether the reader thread is used. The queue is bounded in frames, in MB of
// decoded images and in events, so memory stays flat with the sequence's length.
//
//   PrefetchSource src(open_dataset(path, config), PrefetchOptions{});
//   while (auto e = src.next()) estimator.process(*e);
//
// An exception of the wrapped source (InputError on a bad image) is rethrown by next() at the
// place in the stream where it happened, after every event before it.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/source_profile.hpp"

namespace pgdvio {

struct PrefetchOptions {
  int max_frames = 8;        ///< decoded frames held ahead at most, frames
  double max_mb = 48.0;      ///< decoded image data held ahead at most, MB (one 640x480 frame: 2.1 MB)
  int max_events = 4096;     ///< events (IMU samples and frames) held ahead at most
  /// With a preparation hook: a frame decoded when no other frame is queued ahead of it, or the
  /// consumer waits for input (it needs this frame next), is handed over unprepared, and the consumer does that work itself
  /// (the estimator computes what the hook would have attached: the same output). Neither thread
  /// then idles while the other works, whichever is the slower. Off: the reader prepares every
  /// frame.
  bool share_preparation = true;

  template <class V>
  void visit(V& v) {
    v("max_frames", max_frames, "decoded frames held ahead at most, frames");
    v("max_mb", max_mb, "decoded image data held ahead at most, MB (one 640x480 frame: 2.1 MB)");
    v("max_events", max_events, "events (IMU samples and frames) held ahead at most");
    v("share_preparation", share_preparation,
      "hand a frame over unprepared when no frame is queued ahead of it (the consumer then does the work itself)");
  }
};

/// Work done on the reader thread on each frame after decoding it (FramePreparer::prepare);
/// returns the bytes of data it attached, counted against the queue's MB bound.
using FramePrepareFn = std::function<std::size_t(RgbdFrame&)>;

class PrefetchSource final : public DatasetSource {
 public:
  /// Starts the reader thread. The inner source is used only by that thread from now on, and
  /// so is `prepare` (optional), called on every frame after it is queued and before the
  /// consumer gets it, except on the frames handed over unprepared (share_preparation). The MB
  /// bound counts a frame's prepared bytes as those of the frame prepared before it until its
  /// own are known.
  PrefetchSource(std::unique_ptr<DatasetSource> inner, const PrefetchOptions& opt, FramePrepareFn prepare = {});
  /// Stops the reader (after the event it is producing) and joins it.
  ~PrefetchSource() override;
  PrefetchSource(const PrefetchSource&) = delete;
  PrefetchSource& operator=(const PrefetchSource&) = delete;

  const SensorCalibration& calibration() const override { return calib_; }
  std::optional<SensorEvent> next() override;
  long frame_count() const override { return frame_count_; }

  /// The reader's and the consumer's times so far; complete once next() has returned nullopt.
  SourceProfile profile() const;
  /// The wrapped source, for its own counters: only once next() has returned nullopt.
  const DatasetSource& inner() const;

 private:
  struct Item {
    std::optional<SensorEvent> event;  ///< nullopt with no error: the end of the stream
    std::exception_ptr error;
    std::size_t bytes = 0;
    bool preparing = false;  ///< the reader is preparing this frame: the consumer waits for it
  };
  void read_loop();
  bool has_room(std::size_t bytes, bool frame) const;

  std::unique_ptr<DatasetSource> inner_;
  PrefetchOptions opt_;
  FramePrepareFn prepare_;
  SensorCalibration calib_;
  long frame_count_ = -1;

  mutable std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<Item> queue_;
  std::size_t queued_bytes_ = 0;
  int queued_frames_ = 0;
  bool stop_ = false;
  bool ended_ = false;  ///< consumer side: the end (or an error) was returned
  bool consumer_waiting_ = false;  ///< the consumer is in next(), on an empty queue or a frame being prepared
  std::size_t prepared_bytes_estimate_ = 0;  ///< the bytes the last preparation attached
  SourceProfile profile_;  ///< reader fields written by the reader, wait by the consumer; under mutex_
  std::thread reader_;
};

}  // namespace pgdvio
