// CheckedSource (pgdvio/io/input_checks.hpp) on hand-made streams: what it drops and counts,
// what it refuses, and the IMU rate it measures.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/input_checks.hpp"

namespace pgdvio {
namespace {

class ListSource final : public DatasetSource {
 public:
  explicit ListSource(std::vector<SensorEvent> events, double rate_hz = 200.0) : events_(std::move(events)) {
    calib_.imu.rate_hz = rate_hz;
  }
  const SensorCalibration& calibration() const override { return calib_; }
  std::optional<SensorEvent> next() override {
    if (i_ >= events_.size()) return std::nullopt;
    return events_[i_++];
  }

 private:
  SensorCalibration calib_;
  std::vector<SensorEvent> events_;
  std::size_t i_ = 0;
};

ImuSample imu(Timestamp t, double gz = 0.0, double az = 9.81) {
  ImuSample s;
  s.t = t;
  s.gyro.z() = gz;
  s.accel.z() = az;
  return s;
}

RgbdFrame frame(Timestamp t) {
  RgbdFrame f;
  f.t = t;
  f.source = std::to_string(t);  // (not "f" + ...: GCC 12 warns falsely on that, -Wrestrict)
  return f;
}

long drain(CheckedSource& s) {
  long n = 0;
  while (s.next()) ++n;
  return n;
}

TEST(InputChecks, DropsAndCountsUnusableImuSamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CheckedSource s(std::make_unique<ListSource>(std::vector<SensorEvent>{
                      imu(0), imu(5, nan), imu(10, 0, inf), imu(15), imu(15), frame(16), imu(20, 500.0),
                      imu(25, 0, -2000.0), imu(30), frame(31)}),
                  "list");
  EXPECT_EQ(drain(s), 5);  // imu 0, 15, a frame, imu 30, a frame
  const InputReport& r = s.report();
  EXPECT_EQ(r.imu_samples, 3);
  EXPECT_EQ(r.frames, 2);
  EXPECT_EQ(r.warnings.at("imu_sample_not_finite"), 2);
  EXPECT_EQ(r.warnings.at("imu_stamp_repeated"), 1);
  EXPECT_EQ(r.warnings.at("imu_sample_implausible"), 2);
}

TEST(InputChecks, RefusesStampsThatGoBackwards) {
  CheckedSource imu_back(std::make_unique<ListSource>(std::vector<SensorEvent>{imu(10), frame(11), imu(5)}), "list");
  EXPECT_THROW(drain(imu_back), InputError);
  CheckedSource frame_back(std::make_unique<ListSource>(std::vector<SensorEvent>{frame(10), frame(9)}), "list");
  EXPECT_THROW(drain(frame_back), InputError);
  CheckedSource frame_repeat(std::make_unique<ListSource>(std::vector<SensorEvent>{frame(10), frame(10)}), "list");
  try {
    drain(frame_repeat);
    FAIL() << "a repeated frame stamp passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("repeats the previous frame's"), std::string::npos) << e.what();
  }
}

TEST(InputChecks, RefusesAStreamWithFewerThanTwoFrames) {
  CheckedSource s(std::make_unique<ListSource>(std::vector<SensorEvent>{imu(0), imu(5)}), "list");
  try {
    drain(s);
    FAIL() << "an IMU-only stream passed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "list: the dataset holds no RGB-D frame");
  }
  CheckedSource one(std::make_unique<ListSource>(std::vector<SensorEvent>{imu(0), frame(3), imu(5)}), "list");
  try {
    drain(one);
    FAIL() << "a single frame passed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "list: the dataset holds a single frame: odometry needs two or more");
  }
}

std::vector<SensorEvent> imu_at(double hz, int n) {
  std::vector<SensorEvent> ev{frame(1)};
  for (int i = 0; i < n; ++i) ev.push_back(imu(2 + static_cast<Timestamp>(std::llround(i * 1e9 / hz))));
  ev.push_back(frame(10 * kNanosPerSecond));
  return ev;
}

TEST(InputChecks, MeasuresTheImuRateAndWarnsWhenFarFromTheCalibrations) {
  CheckedSource match(std::make_unique<ListSource>(imu_at(200.0, 150), 200.0), "list");
  drain(match);
  EXPECT_NEAR(match.report().imu_rate_measured, 200.0, 1e-6);
  EXPECT_EQ(match.report().warnings.count("imu_rate_mismatch"), 0u);
  CheckedSource slow(std::make_unique<ListSource>(imu_at(100.0, 150), 200.0), "list");
  drain(slow);
  EXPECT_NEAR(slow.report().imu_rate_measured, 100.0, 1e-6);
  EXPECT_EQ(slow.report().warnings.at("imu_rate_mismatch"), 1);
  // Within the tolerance (1.5x): no warning. Too few samples: nothing measured.
  CheckedSource near(std::make_unique<ListSource>(imu_at(250.0, 150), 200.0), "list");
  drain(near);
  EXPECT_EQ(near.report().warnings.count("imu_rate_mismatch"), 0u);
  CheckedSource few(std::make_unique<ListSource>(imu_at(100.0, 50), 200.0), "list");
  drain(few);
  EXPECT_EQ(few.report().imu_rate_measured, 0.0);
}

}  // namespace
}  // namespace pgdvio
