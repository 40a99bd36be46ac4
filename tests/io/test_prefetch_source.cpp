// The reader thread of `pgdvio run` (PrefetchSource): the same events in the same order as the
// wrapped source, a queue that never holds more than its bounds, an error of the source rethrown
// after exactly the events before it, a consumer that stops early without hanging, and the
// per-frame preparation done on the reader thread, or left to the consumer when it needs the
// frame at once.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/prefetch_source.hpp"

namespace pgdvio {
namespace {

/// Three IMU samples, then a 100x100 frame, repeated; event k carries k in its stamp. Optionally
/// throws at event `fail_at`. Counts how far the producer has run ahead.
class CountingSource final : public DatasetSource {
 public:
  CountingSource(long n, std::atomic<long>* produced, long fail_at = -1)
      : n_(n), produced_(produced), fail_at_(fail_at) {}
  const SensorCalibration& calibration() const override { return calib_; }
  long frame_count() const override { return n_ / 4; }
  std::optional<SensorEvent> next() override {
    if (k_ == n_) return std::nullopt;
    if (k_ == fail_at_) throw InputError("list.txt", k_, "bad image");
    const long k = k_++;
    ++*produced_;
    if (k % 4 != 3) {
      ImuSample s;
      s.t = k;
      s.gyro.x() = static_cast<double>(k);
      return SensorEvent(s);
    }
    RgbdFrame f;
    f.t = k;
    f.color = cv::Mat(100, 100, CV_8UC3, cv::Scalar(k % 256, 1, 2));
    f.depth = cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.001f * static_cast<float>(k)));
    return SensorEvent(std::move(f));
  }

 private:
  SensorCalibration calib_;
  long n_, k_ = 0;
  std::atomic<long>* produced_;
  long fail_at_;
};

Timestamp stamp_of(const SensorEvent& e) {
  return std::visit([](const auto& x) { return x.t; }, e);
}

TEST(PrefetchSource, SameEventsInOrder) {
  std::atomic<long> produced{0};
  PrefetchSource src(std::make_unique<CountingSource>(4000, &produced), PrefetchOptions{});
  EXPECT_EQ(src.frame_count(), 1000);
  long k = 0;
  while (auto e = src.next()) {
    ASSERT_EQ(stamp_of(*e), k);
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) {
      ASSERT_EQ(k % 4, 3);
      EXPECT_EQ(f->color.at<cv::Vec3b>(5, 7)[0], k % 256);
      EXPECT_FLOAT_EQ(f->depth.at<float>(9, 9), 0.001f * static_cast<float>(k));
    } else {
      EXPECT_EQ(std::get<ImuSample>(*e).gyro.x(), static_cast<double>(k));
    }
    ++k;
  }
  EXPECT_EQ(k, 4000);
  EXPECT_FALSE(src.next());  // stays at the end
  const SourceProfile p = src.profile();
  EXPECT_EQ(p.frames.count, 1000);
  EXPECT_EQ(p.imu.count, 3000);
}

TEST(PrefetchSource, QueueStaysWithinItsBounds) {
  // Each frame holds 100·100·(3 + 4) bytes = 0.0668 MB: 3 frames fit in 0.25 MB, not 4.
  for (const auto& [max_frames, max_mb, want] : {std::tuple{2, 100.0, 2L}, std::tuple{8, 0.25, 3L}}) {
    std::atomic<long> produced{0};
    PrefetchOptions opt;
    opt.max_frames = max_frames;
    opt.max_mb = max_mb;
    PrefetchSource src(std::make_unique<CountingSource>(400, &produced), opt);
    // Let the reader fill the queue while nothing is taken out.
    for (int i = 0; i < 200 && produced.load() < 4 * want + 4; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Ahead: `want` frames queued, the IMU samples before the next one, and that frame in hand.
    EXPECT_LE(produced.load(), 4 * want + 4) << max_frames << " frames, " << max_mb << " MB";
    long n = 0;
    while (src.next()) ++n;
    EXPECT_EQ(n, 400);
    EXPECT_EQ(src.profile().queue_max_frames, want);
    EXPECT_LE(src.profile().queue_max_mb, max_mb);
  }
}

TEST(PrefetchSource, PreparesEveryFrameOnTheReaderAndCountsItsBytes) {
  // The hook runs on the reader thread, once per frame, before the frame is queued; the bytes it
  // attaches count against max_mb: 0.0668 MB of images + 0.1 MB prepared, so only 1 frame fits
  // in 0.25 MB (3 without the hook, above).
  std::atomic<long> produced{0}, prepared{0};
  const std::thread::id consumer = std::this_thread::get_id();
  std::atomic<bool> on_consumer{false};
  PrefetchOptions opt;
  opt.max_mb = 0.25;
  opt.share_preparation = false;
  PrefetchSource src(std::make_unique<CountingSource>(400, &produced), opt, [&](RgbdFrame& f) {
    if (std::this_thread::get_id() == consumer) on_consumer = true;
    f.source = "prepared " + std::to_string(f.t);
    ++prepared;
    return std::size_t{100000};
  });
  for (int i = 0; i < 200 && produced.load() < 8; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_LE(produced.load(), 8);
  long frames = 0;
  while (auto e = src.next())
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) {
      EXPECT_EQ(f->source, "prepared " + std::to_string(f->t));
      ++frames;
    }
  EXPECT_EQ(frames, 100);
  EXPECT_EQ(prepared.load(), 100);
  EXPECT_FALSE(on_consumer.load());
  EXPECT_EQ(src.profile().prepare.count, 100);
  EXPECT_EQ(src.profile().queue_max_frames, 1);
}

TEST(PrefetchSource, LeavesTheFrameTheConsumerNeedsNextUnprepared) {
  // Shared preparation: the first frame has no frame queued ahead of it, so it is handed over
  // unprepared; with the consumer not yet reading, the next three queue up behind it and are
  // prepared on the reader, until the 4-frame bound stops it. After that the split depends on
  // the threads' timing, but every frame is prepared once on the reader or not at all, and the
  // counts add up.
  std::atomic<long> produced{0}, prepared{0};
  const std::thread::id consumer = std::this_thread::get_id();
  std::atomic<bool> on_consumer{false};
  PrefetchOptions opt;
  opt.max_frames = 4;
  PrefetchSource src(std::make_unique<CountingSource>(400, &produced), opt, [&](RgbdFrame& f) {
    if (std::this_thread::get_id() == consumer) on_consumer = true;
    f.source = "prepared " + std::to_string(f.t);
    ++prepared;
    std::this_thread::sleep_for(std::chrono::microseconds(300));
    return std::size_t{1000};
  });
  for (int i = 0; i < 500 && prepared.load() < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(prepared.load(), 3);  // the bound holds the reader: frames 2-4 prepared, frame 1 not
  long frames = 0, untouched = 0;
  while (auto e = src.next())
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) {
      if (frames == 0) {
        EXPECT_TRUE(f->source.empty()) << "the first frame is the consumer's";
      }
      if (frames >= 1 && frames <= 3) {
        EXPECT_EQ(f->source, "prepared " + std::to_string(f->t));
      }
      if (f->source.empty()) {
        ++untouched;
      } else {
        EXPECT_EQ(f->source, "prepared " + std::to_string(f->t));
      }
      ++frames;
    }
  EXPECT_EQ(frames, 100);
  EXPECT_FALSE(on_consumer.load());
  EXPECT_EQ(src.profile().prepare.count, prepared.load());
  EXPECT_EQ(src.profile().frames_unprepared, untouched);
  EXPECT_EQ(prepared.load() + untouched, 100);
  EXPECT_LE(src.profile().queue_max_frames, 4);
}

TEST(PrefetchSource, AnErrorOfThePreparationArrivesInItsPlace) {
  std::atomic<long> produced{0};
  PrefetchOptions opt;
  opt.share_preparation = false;
  PrefetchSource src(std::make_unique<CountingSource>(400, &produced), opt, [](RgbdFrame& f) -> std::size_t {
    if (f.t == 43) throw InputError("rgb.txt", 7, "cannot prepare");
    return 0;
  });
  long n = 0;
  try {
    while (src.next()) ++n;
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "rgb.txt:7: cannot prepare");
  }
  EXPECT_EQ(n, 43);  // events 0-42
}

TEST(PrefetchSource, ErrorArrivesAfterTheEventsBeforeIt) {
  std::atomic<long> produced{0};
  PrefetchSource src(std::make_unique<CountingSource>(400, &produced, 123), PrefetchOptions{});
  long n = 0;
  try {
    while (src.next()) ++n;
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "list.txt:123: bad image");
  }
  EXPECT_EQ(n, 123);
}

TEST(PrefetchSource, StoppingEarlyJoinsTheReader) {
  std::atomic<long> produced{0};
  {
    PrefetchSource src(std::make_unique<CountingSource>(1000000, &produced), PrefetchOptions{});
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(src.next());
  }  // the destructor must return with the reader blocked on a full queue
  EXPECT_LT(produced.load(), 100000);
}

}  // namespace
}  // namespace pgdvio
