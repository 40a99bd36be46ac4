// The simulator's `faults:` section and moving boxes (docs/scene-format.md): each fault does
// what the format says, and only that.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <numbers>
#include <set>

#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/scene.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

Simulation small(const std::string& faults, double duration = 8.0, const std::string& boxes = "") {
  std::string yaml = testing::room_yaml("wheeled", faults.empty() ? "" : "faults: " + faults + "\n");
  if (!boxes.empty()) {
    const std::size_t at = yaml.find("cylinders:");
    yaml.insert(at, boxes);
  }
  SimulationOverrides o;
  o.duration = duration;
  o.width = 160;
  o.height = 120;
  return Simulation(parse_scene(yaml, "room.yaml"), o);
}

TEST(SimFaults, ParseRejectsBadValuesAndUnknownKeys) {
  EXPECT_THROW(small("{frame_drop_prob: 1.5}"), InputError);
  EXPECT_THROW(small("{timestamp_jitter: 0.02}"), InputError);  // more than half a frame period
  EXPECT_THROW(small("{spin_rate_deg: 0}"), InputError);
  EXPECT_THROW(small("{drop_rate: 0.1}"), InputError);
  try {
    small("{depth_scale_error: 0.7}");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("faults.depth_scale_error"), std::string::npos) << e.what();
  }
  EXPECT_THROW(small("", 8.0, "  - {min: [1, 1, 0], max: [1.5, 1.4, 1.8], motion: {velocity: [1, 0, 0]}}\n"),
               InputError);  // needs a duration
}

TEST(SimFaults, FrameDropsTakeTheirShareAndTheBurstItsWindow) {
  const Simulation clean = small("", 20.0);
  const Simulation drops = small("{frame_drop_prob: 0.1}", 20.0);
  const double share = 1.0 - double(drops.frame_count()) / double(clean.frame_count());
  EXPECT_NEAR(share, 0.1, 0.03);
  const Simulation burst = small("{drop_burst_start: 4.0, drop_burst_duration: 1.0}", 20.0);
  EXPECT_EQ(clean.frame_count() - burst.frame_count(), 30u);  // 1 s at 30 Hz
  for (std::size_t k = 0; k < burst.frame_count(); ++k) {
    const double t = ns_to_seconds(burst.frame_capture_time(k) - burst.t_begin());
    EXPECT_FALSE(t >= 4.0 && t < 5.0) << t;
  }
  // The frames kept are the clean run's, exposure for exposure.
  std::set<Timestamp> all;
  for (std::size_t k = 0; k < clean.frame_count(); ++k) all.insert(clean.frame_capture_time(k));
  for (std::size_t k = 0; k < drops.frame_count(); ++k) EXPECT_TRUE(all.count(drops.frame_capture_time(k)));
}

TEST(SimFaults, ImuGapRemovesExactlyItsReadings) {
  const Simulation clean = small(""), gap = small("{imu_gap_start: 3.0, imu_gap_duration: 0.2}");
  EXPECT_EQ(clean.imu().size() - gap.imu().size(), 40u);  // 0.2 s at 200 Hz
  EXPECT_EQ(gap.imu().size(), gap.imu_states().size());
  Timestamp longest = 0;
  for (std::size_t i = 1; i < gap.imu().size(); ++i) longest = std::max(longest, gap.imu()[i].t - gap.imu()[i - 1].t);
  EXPECT_NEAR(ns_to_seconds(longest), 0.205, 1e-6);
}

TEST(SimFaults, StampJitterStaysWithinItsBoundAndLeavesTheExposure) {
  const Simulation clean = small(""), j = small("{timestamp_jitter: 0.002}");
  ASSERT_EQ(clean.frame_count(), j.frame_count());
  double worst = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < j.frame_count(); ++k) {
    EXPECT_EQ(j.frame_capture_time(k), clean.frame_capture_time(k));
    const double d = ns_to_seconds(j.frame_stamp(k) - clean.frame_stamp(k));
    worst = std::max(worst, std::abs(d));
    sum2 += d * d;
  }
  EXPECT_LE(worst, 0.002 + 1e-6);
  EXPECT_NEAR(std::sqrt(sum2 / double(j.frame_count())), 0.002 / std::sqrt(3.0), 0.0003);  // uniform
}

TEST(SimFaults, SpinTurnsByItsAngleAtItsPeakRate) {
  const Simulation s = small("{spin_start: 3.0, spin_angle_deg: 360, spin_rate_deg: 300}");
  const Simulation clean = small("");
  double peak = 0.0, turned = 0.0;
  for (std::size_t i = 0; i < s.imu_states().size(); ++i) {
    const Timestamp t = s.imu_states()[i].t;
    const double w = s.trajectory().camera_at(t).w_C.norm() * 180.0 / std::numbers::pi;
    peak = std::max(peak, w);
    if (i > 0) turned += ns_to_seconds(t - s.imu_states()[i - 1].t) * (w - clean.trajectory().camera_at(t).w_C.norm() * 180.0 / std::numbers::pi);
  }
  EXPECT_NEAR(peak, 300.0, 20.0);  // on top of the path's own turning, through the 0.05 s spline
  EXPECT_NEAR(turned, 360.0, 20.0);
}

TEST(SimFaults, DepthDropsAndScale) {
  const Simulation clean = small(""), faulty = small("{depth_drop_prob: 0.5, depth_scale_error: 0.03}");
  SimulatedSource a(clean), b(faulty);
  int dropped = 0, compared = 0;
  for (std::size_t k = 0; k < 40; ++k) {
    const RgbdFrame fa = a.render_frame(k), fb = b.render_frame(k);
    if (faulty.depth_dropped(k)) {
      ++dropped;
      EXPECT_EQ(cv::countNonZero(fb.depth), 0);
      continue;
    }
    for (int y = 0; y < fa.depth.rows; y += 7)
      for (int x = 0; x < fa.depth.cols; x += 7)
        if (fa.depth.at<float>(y, x) > 0.0f) {
          EXPECT_NEAR(fb.depth.at<float>(y, x), 1.03f * fa.depth.at<float>(y, x), 1e-5);
          ++compared;
        }
  }
  EXPECT_GT(dropped, 10);
  EXPECT_LT(dropped, 30);
  EXPECT_GT(compared, 100);
}

TEST(SimFaults, BlackoutDeliversEmptyFramesInItsWindow) {
  const Simulation s = small("{blackout_start: 2.0, blackout_duration: 0.5}");
  SimulatedSource src(s);
  int black = 0;
  for (std::size_t k = 40; k < 80; ++k) {
    const double t = ns_to_seconds(s.frame_capture_time(k) - s.t_begin());
    const RgbdFrame f = src.render_frame(k);
    const bool in = t >= 2.0 && t < 2.5;
    black += in;
    EXPECT_EQ(cv::countNonZero(f.depth) == 0, in) << t;
    EXPECT_EQ(cv::norm(f.color, cv::NORM_INF) == 0.0, in) << t;
  }
  EXPECT_EQ(black, 15);
}

TEST(SimFaults, AMovingBoxMovesAndIsNoMapPlane) {
  // The drive starts along y = 1.5 towards +x; a box crosses its view 3 m ahead.
  const std::string box = "  - {min: [5.0, 2.0, 0.0], max: [5.4, 2.5, 1.8], texture: noise, "
                          "motion: {velocity: [0, -1.0, 0], start: 1.0, duration: 1.5}}\n";
  const Simulation moving = small("", 8.0, box);
  const Simulation still = small("");
  EXPECT_EQ(moving.geometry().planes().size(), still.geometry().planes().size());
  SimulatedSource src(moving), ref(still);
  // Before it moves it stands beside the path; after 1.5 s it is 1.5 m further in -y, in view.
  int differ_early = 0, differ_late = 0;
  const std::size_t early = 10, late = 70;  // frames at 1.4 s and 3.4 s
  const cv::Mat a0 = src.render_frame(early).depth, b0 = ref.render_frame(early).depth;
  const cv::Mat a1 = src.render_frame(late).depth, b1 = ref.render_frame(late).depth;
  for (int y = 0; y < a0.rows; ++y)
    for (int x = 0; x < a0.cols; ++x) {
      differ_early += std::abs(a0.at<float>(y, x) - b0.at<float>(y, x)) > 0.2f;
      differ_late += std::abs(a1.at<float>(y, x) - b1.at<float>(y, x)) > 0.2f;
    }
  EXPECT_GT(differ_late, 200);       // the box is in view
  EXPECT_NE(differ_early, differ_late);
}

}  // namespace
}  // namespace pgdvio::sim
