// The CID-SIMS reader of src/io reads what the simulator writes, exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <utility>
#include <vector>

#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/sim/writer.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

/// Half a second of the test room with `sensors` overrides, at width x height.
Simulation room(const std::string& sensors, int width, int height) {
  SimulationOverrides o;
  o.width = width;
  o.height = height;
  o.duration = 0.5;
  return Simulation(parse_scene(testing::room_yaml("wheeled", "sensors: " + sensors + "\n"), "room.yaml"), o);
}

/// Writes `sim` into a fresh folder `name` under the build tree and returns its path.
std::string write_fresh(const Simulation& sim, const std::string& name) {
  const auto dir = std::filesystem::path(PGDVIO_BINARY_DIR) / "test_sim_out" / name;
  std::filesystem::remove_all(dir);
  write_cid_sims(sim, dir.string());
  return dir.string();
}

TEST(CidSimsRoundTrip, ReaderSeesWhatTheSimulatorWrote) {
  const Simulation sim = room("{camera: {distortion: true}, calibration: {perturb_rotation_deg: 0.5}}", 160, 120);
  const auto src = open_dataset(write_fresh(sim, "roundtrip"), Config{});
  const SensorCalibration& c = src->calibration();
  const SensorCalibration& w = sim.written_calibration();
  EXPECT_NEAR(c.camera.fx, w.camera.fx, 1e-9);
  EXPECT_NEAR(c.camera.k1, w.camera.k1, 1e-12);
  EXPECT_LT((c.R_ItoC - w.R_ItoC).norm(), 1e-9);
  EXPECT_GT((c.R_ItoC - sim.true_calibration().R_ItoC).norm(), 1e-3);  // the perturbation is written
  EXPECT_LT((c.p_IinC - w.p_IinC).norm(), 1e-12);
  EXPECT_EQ(c.time_offset, w.time_offset);

  const SimulatedSource direct(sim);
  std::size_t frames = 0, imu = 0;
  while (auto e = src->next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) {
      ASSERT_LT(frames, sim.frame_count());
      EXPECT_EQ(f->t, sim.frame_stamp(frames));
      const RgbdFrame g = direct.render_frame(frames);
      EXPECT_LT(cv::norm(f->depth, g.depth, cv::NORM_INF), 1e-6);  // same mm, float rounding
      EXPECT_EQ(cv::norm(f->color, g.color, cv::NORM_INF), 0.0);
      ++frames;
    } else {
      const ImuSample& s = std::get<ImuSample>(*e);
      ASSERT_LT(imu, sim.imu().size());
      EXPECT_EQ(s.t, sim.imu()[imu].t);
      EXPECT_LT((s.gyro - sim.imu()[imu].gyro).norm(), 1e-8);
      EXPECT_LT((s.accel - sim.imu()[imu].accel).norm(), 1e-8);
      ++imu;
    }
  }
  EXPECT_EQ(frames, sim.frame_count());
  EXPECT_EQ(imu, sim.imu().size());
}

// The simulator writes its PNGs with pgdvio's own encoder: any reader (here OpenCV's libpng)
// gets the rendered pixels back, colour bit for bit and depth as the millimetres written.
TEST(CidSimsRoundTrip, ImagesOpenInOpenCvWithTheRenderedPixels) {
  const Simulation sim = room("{}", 161, 121);  // odd sizes
  const std::filesystem::path dir = write_fresh(sim, "opencv_reads");
  const SimulatedSource direct(sim);
  for (std::size_t k = 0; k < sim.frame_count(); ++k) {
    const RgbdFrame g = direct.render_frame(k);
    const cv::Mat color = cv::imread((dir / "color" / (stamp_name(g.t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(color.type(), CV_8UC3) << k;
    EXPECT_EQ(cv::norm(color, g.color, cv::NORM_INF), 0.0) << k;
    cv::Mat mm;
    g.depth.convertTo(mm, CV_16UC1, 1000.0);
    const cv::Mat depth = cv::imread((dir / "depth" / (stamp_name(sim.depth_stamp(k)) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16UC1) << k;
    EXPECT_EQ(cv::norm(depth, mm, cv::NORM_INF), 0.0) << k;
  }
}

/// The order of events (frame or IMU, and stamp) a source delivers.
std::vector<std::pair<bool, Timestamp>> event_order(DatasetSource& src) {
  std::vector<std::pair<bool, Timestamp>> order;
  while (auto e = src.next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*e)) order.emplace_back(true, f->t);
    else order.emplace_back(false, std::get<ImuSample>(*e).t);
  }
  return order;
}

TEST(CidSimsRoundTrip, InProcessSourceOrdersEventsLikeTheFolderReader) {
  // The written time offset is 12 ms off the true one (more than two IMU periods): a reader
  // can only interleave by the written one, and the in-process source must do the same.
  const Simulation sim = room("{calibration: {perturb_time_offset: 0.012}}", 64, 48);
  ASSERT_NE(sim.written_calibration().time_offset, sim.true_calibration().time_offset);
  const auto folder = open_dataset(write_fresh(sim, "order"), Config{});
  SimulatedSource direct(sim);
  const auto read = event_order(*folder), produced = event_order(direct);
  ASSERT_EQ(read.size(), sim.frame_count() + sim.imu().size());
  EXPECT_EQ(produced, read);
}

}  // namespace
}  // namespace pgdvio::sim
