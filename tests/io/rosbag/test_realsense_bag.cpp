// RealSense SDK recordings written by the tests (realsense_bag_writer.cpp, the SDK's topic layout)
// read back with no configuration: detection, calibration from the file (intrinsics, the
// extrinsics chain through the reference stream, depth units), depth registered into the color
// camera, gyro and accel merged onto the gyro stamps, and damaged recordings rejected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/realsense_bag.hpp"
#include "realsense_bag_writer.hpp"
#include "synthetic_bag.hpp"
#include "test_util.hpp"

#include <Eigen/Geometry>

namespace pgdvio {
namespace {

namespace fs = std::filesystem;
using testing::RealSenseBagSpec;

std::string write(const TempDir& dir, const RealSenseBagSpec& spec, const std::string& name = "rs.bag") {
  const std::string p = dir.path() + "/" + name;
  testing::write_realsense_bag(p, spec);
  return p;
}

TEST(RealSenseBag, DetectedAndCalibratedFromTheFile) {
  const TempDir dir;
  const RealSenseBagSpec spec;
  const std::string bag = write(dir, spec);
  EXPECT_EQ(detect_dataset(bag), DatasetKind::kRealSense);
  const SensorCalibration c = dataset_calibration(bag, Config{});
  EXPECT_EQ(c.camera.width, 12);
  EXPECT_EQ(c.camera.height, 8);
  EXPECT_EQ(c.camera.fx, 10.0);
  EXPECT_EQ(c.camera.cx, 5.5);
  EXPECT_EQ(c.camera.cy, 3.5);
  EXPECT_FALSE(c.camera.has_distortion());  // "Inverse Brown Conrady" with zero coefficients
  // A point given in the reference (depth) stream, carried to color directly and through the IMU.
  const Eigen::Matrix3d R_RtoI =
      Eigen::Quaterniond(spec.q_gyro(3), spec.q_gyro(0), spec.q_gyro(1), spec.q_gyro(2)).normalized().toRotationMatrix();
  for (const Eigen::Vector3d& p_inR : {Eigen::Vector3d(0.3, -0.2, 1.5), Eigen::Vector3d(-1, 2, 0.5)}) {
    const Eigen::Vector3d p_inC = p_inR + spec.p_color;
    const Eigen::Vector3d p_inI = R_RtoI * p_inR + spec.p_gyro;
    EXPECT_NEAR((c.R_ItoC * p_inI + c.p_IinC - p_inC).norm(), 0.0, 1e-12);
  }
  const RealSenseRecording rs = probe_realsense_bag(bag);
  EXPECT_EQ(rs.depth_unit_m, 0.0001);
  EXPECT_EQ(rs.color_topic, "/device_0/sensor_1/Color_0/image/data");
  EXPECT_EQ(rs.depth_topic, "/device_0/sensor_0/Depth_0/image/data");
  EXPECT_EQ(rs.gyro_topic, "/device_0/sensor_2/Gyro_0/imu/data");
  EXPECT_EQ(rs.accel_topic, "/device_0/sensor_2/Accel_0/imu/data");
  EXPECT_EQ(rs.depth_camera.width, 10);
  EXPECT_EQ(rs.depth_camera.fx, 8.0);
}

TEST(RealSenseBag, StreamsRegisteredDepthAndMergedImu) {
  const TempDir dir;
  const RealSenseBagSpec spec;
  const std::string bag = write(dir, spec);
  auto src = open_dataset(bag, Config{});
  std::vector<RgbdFrame> frames;
  std::vector<ImuSample> imu;
  while (auto ev = src->next()) {
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) frames.push_back(*f);
    else imu.push_back(std::get<ImuSample>(*ev));
  }
  ASSERT_EQ(frames.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const RgbdFrame& f = frames[i];
    EXPECT_EQ(f.t, spec.t0 + i * spec.frame_period);
    ASSERT_EQ(f.color.size(), cv::Size(12, 8));
    ASSERT_EQ(f.depth.size(), cv::Size(12, 8));  // registered into the color camera
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 12; ++x) {
        const Eigen::Vector3i rgb = testing::realsense_rgb(i, x, y);
        ASSERT_EQ(f.color.at<cv::Vec3b>(y, x), cv::Vec3b(rgb(2), rgb(1), rgb(0)));
        // The wall is fronto-parallel and the color camera is 2 cm to the side of the depth
        // camera: z is unchanged, and only color pixel (0, 0) sees depth pixel (0, 0)'s hole.
        ASSERT_EQ(f.depth.at<float>(y, x), (x == 0 && y == 0) ? 0.0f : 2.0f) << x << " " << y;
      }
  }
  // Gyro every 5 ms from t0; accel every 16 ms from t0 + 2 ms: the first gyro sample has no
  // accelerometer sample before it and is dropped.
  const int gyro = static_cast<int>(4 * spec.frame_period / spec.gyro_period) + 1;
  ASSERT_EQ(imu.size(), static_cast<std::size_t>(gyro - 1));
  for (int j = 1; j < gyro; ++j) {
    const ImuSample& s = imu[j - 1];
    EXPECT_EQ(s.t, spec.t0 + j * spec.gyro_period);
    EXPECT_EQ(s.gyro, testing::synthetic_gyro(j));
    EXPECT_NEAR((s.accel - testing::realsense_accel_at(s.t)).norm(), 0.0, 1e-9) << j;
  }
  const auto* bs = dynamic_cast<const BagSource*>(src.get());
  ASSERT_NE(bs, nullptr);
  EXPECT_EQ(bs->stats().imu_unmerged, 1);
  EXPECT_EQ(bs->stats().frames, 5);
}

TEST(RealSenseBag, MissingDepthUnitsAssumeMillimetres) {
  const TempDir dir;
  RealSenseBagSpec spec;
  spec.omit = "depth_units";
  const std::string bag = write(dir, spec);
  const RealSenseRecording rs = probe_realsense_bag(bag);
  EXPECT_FALSE(rs.depth_unit_from_file);
  auto src = open_dataset(bag, Config{});
  while (auto ev = src->next())
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) {
      EXPECT_EQ(f->depth.at<float>(4, 6), 20.0f);  // 20000 raw units at 1 mm
      break;
    }
}

std::string error_of(const std::string& bag) {
  try {
    auto src = open_dataset(bag, Config{});
    while (src->next()) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RealSenseBag, DamagedRecordingsAreRejected) {
  const TempDir dir;
  RealSenseBagSpec spec;
  spec.omit = "color_info";
  const std::string no_info = write(dir, spec, "no_info.bag");
  EXPECT_EQ(error_of(no_info), no_info + ": RealSense recording without /device_0/sensor_1/Color_0/info/camera_info");
  spec.omit = "color_tf";
  const std::string no_tf = write(dir, spec, "no_tf.bag");
  EXPECT_EQ(error_of(no_tf), no_tf + ": RealSense recording without extrinsics /device_0/sensor_1/Color_0/tf/<group>");
  spec.omit = "";
  const std::string cut = write(dir, spec, "cut.bag");
  fs::resize_file(cut, fs::file_size(cut) * 2 / 3);
  const std::string e = error_of(cut);
  EXPECT_EQ(e.rfind(cut + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("bag"), std::string::npos) << e;
}

TEST(RealSenseBag, InfoShowsWhatWasFoundAndDamagedFilesExitWith2) {
  const TempDir dir;
  const std::string bag = write(dir, RealSenseBagSpec{});
  const std::string out = dir.path() + "/info.txt";
  ASSERT_EQ(run_pgdvio("info --dataset " + bag, out), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("(RealSense SDK bag)"), std::string::npos) << text;
  EXPECT_NE(text.find("found         depth /device_0/sensor_0/Depth_0/image/data (registered to color)"), std::string::npos) << text;
  EXPECT_NE(text.find("found         depth units: 0.0001 m"), std::string::npos) << text;
  EXPECT_NE(text.find("accel interpolated onto the gyro stamps"), std::string::npos) << text;
  EXPECT_NE(text.find("frames        5  12x8"), std::string::npos) << text;
  RealSenseBagSpec bad;
  bad.omit = "color_info";
  EXPECT_EQ(run_pgdvio("info --dataset " + write(dir, bad, "bad.bag")), 2);
}

}  // namespace
}  // namespace pgdvio
