// ROS 2 bags written by the tests' own CDR, sqlite3 and MCAP writers (ros2_bag_writer.cpp, from
// the format documents) read back through open_ros2_source / open_dataset: every pixel, stamp and
// IMU value as written, in every storage (db3, MCAP uncompressed / zstd / lz4, without summary,
// rosbag2 folders, split files), and damaged files rejected with a message naming the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/ros2_source.hpp"
#include "ros2_bag_writer.hpp"
#include "synthetic_bag.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;
using testing::SyntheticRos2Spec;

struct Events {
  std::vector<RgbdFrame> frames;
  std::vector<ImuSample> imu;
  std::vector<int> order;  ///< 0 = IMU, 1 = frame
};

Events read_all(DatasetSource& src) {
  Events e;
  while (auto ev = src.next()) {
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) {
      e.frames.push_back(*f);
      e.order.push_back(1);
    } else {
      e.imu.push_back(std::get<ImuSample>(*ev));
      e.order.push_back(0);
    }
  }
  return e;
}

BagOptions topics() {
  BagOptions o;
  o.color_topic = "/cam0/color";
  o.depth_topic = "/cam0/depth";
  o.imu_topic = "/imu";
  return o;
}

SensorCalibration calib(const SyntheticRos2Spec& spec) {
  SensorCalibration c;
  c.camera.width = spec.width;
  c.camera.height = spec.height;
  c.camera.fx = c.camera.fy = 7.0;
  c.camera.cx = 3.5;
  c.camera.cy = 2.5;
  return c;
}

/// Writes the synthetic bag as `kind` under dir and returns the path to give the reader.
std::string write_bag(const std::string& dir, const std::string& kind, const SyntheticRos2Spec& spec) {
  if (kind == "db3") {
    const std::string p = dir + "/seq.db3";
    testing::write_synthetic_ros2(*testing::make_db3_writer(p), spec);
    return p;
  }
  if (kind == "db3-folder" || kind == "mcap-folder") {
    const std::string bag = dir + "/rosbag2_seq";
    fs::create_directories(bag);
    const bool db3 = kind == "db3-folder";
    const std::string name = db3 ? "seq_0.db3" : "seq_0.mcap";
    auto w = db3 ? testing::make_db3_writer(bag + "/" + name) : testing::make_mcap_writer(bag + "/" + name);
    testing::write_synthetic_ros2(*w, spec);
    testing::write_metadata_yaml(bag, db3 ? "sqlite3" : "mcap", {name});
    return bag;
  }
  testing::McapOptions o;
  o.compression = kind == "mcap-zstd" ? "zstd" : kind == "mcap-lz4" ? "lz4" : "";
  o.summary = kind != "mcap-no-summary";
  const std::string p = dir + "/seq.mcap";
  testing::write_synthetic_ros2(*testing::make_mcap_writer(p, o), spec);
  return p;
}

void expect_synthetic(const Events& e, const SyntheticRos2Spec& spec) {
  ASSERT_EQ(e.frames.size(), static_cast<std::size_t>(spec.frames));
  for (int i = 0; i < spec.frames; ++i) {
    const RgbdFrame& f = e.frames[i];
    EXPECT_EQ(f.t, spec.t0 + i * spec.frame_period);
    ASSERT_EQ(f.color.type(), CV_8UC3);
    ASSERT_EQ(f.depth.type(), CV_32FC1);
    for (int y = 0; y < spec.height; ++y)
      for (int x = 0; x < spec.width; ++x) {
        const auto rgb = testing::synthetic_rgb(i, x, y);
        const cv::Vec3b bgr = f.color.at<cv::Vec3b>(y, x);
        ASSERT_EQ(bgr, cv::Vec3b(rgb[2], rgb[1], rgb[0])) << i << " " << x << " " << y;
        const float z = static_cast<float>(testing::synthetic_depth_mm(i, x, y) / 1000.0);
        ASSERT_EQ(f.depth.at<float>(y, x), z) << i << " " << x << " " << y;
      }
  }
  const int imu_count = static_cast<int>((spec.frames - 1) * spec.frame_period / spec.imu_period) + 1;
  ASSERT_EQ(e.imu.size(), static_cast<std::size_t>(imu_count));
  for (int j = 0; j < imu_count; ++j) {
    const ImuSample& s = e.imu[j];
    EXPECT_EQ(s.t, spec.t0 + j * spec.imu_period);
    EXPECT_EQ(s.gyro, testing::synthetic_gyro(j));
    EXPECT_NEAR((s.accel - testing::synthetic_accel_at(s.t)).norm(), 0.0, 1e-12) << j;
  }
  // IMU up to a frame's stamp (ties included) comes before the frame.
  std::size_t k = 0, fi = 0, ii = 0;
  for (; k < e.order.size(); ++k) {
    if (e.order[k] == 1) {
      if (ii < e.imu.size()) {
        EXPECT_GT(e.imu[ii].t, e.frames[fi].t);
      }
      ++fi;
    } else {
      ++ii;
    }
  }
}

class Ros2Storages : public ::testing::TestWithParam<std::string> {};

TEST_P(Ros2Storages, ReadsBackEveryPixelStampAndImuValue) {
  const TempDir dir;
  SyntheticRos2Spec spec;
  const std::string bag = write_bag(dir.path(), GetParam(), spec);
  EXPECT_TRUE(is_ros2_bag(bag));
  EXPECT_EQ(detect_dataset(bag), DatasetKind::kRos2);
  auto src = open_ros2_source(bag, topics(), calib(spec));
  EXPECT_EQ(src->frame_count(), spec.frames);  // counted by the file's summary or a scan
  expect_synthetic(read_all(*src), spec);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, Ros2Storages,
                         ::testing::Values("db3", "db3-folder", "mcap", "mcap-zstd", "mcap-lz4",
                                           "mcap-no-summary", "mcap-folder"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(Ros2Source, CompressedAndFloatImagesDecode) {
  for (const auto& [color, depth] : std::vector<std::pair<std::string, std::string>>{
           {"png", "png"}, {"bgr8", "32FC1"}}) {
    const TempDir dir;
    SyntheticRos2Spec spec;
    spec.color = color;
    spec.depth = depth;
    const std::string bag = write_bag(dir.path(), "mcap-zstd", spec);
    auto src = open_ros2_source(bag, topics(), calib(spec));
    expect_synthetic(read_all(*src), spec);
  }
}

TEST(Ros2Source, SeparateAccelerometerIsInterpolatedOntoGyroStamps) {
  const TempDir dir;
  SyntheticRos2Spec spec;
  spec.separate_accel = true;  // gyro 200 Hz, accel 62.5 Hz
  const std::string bag = write_bag(dir.path(), "db3", spec);
  BagOptions o = topics();
  o.accel_topic = "/accel";
  auto src = open_ros2_source(bag, o, calib(spec));
  // The synthetic acceleration is linear in time, so interpolation recovers it exactly.
  expect_synthetic(read_all(*src), spec);
}

TEST(Ros2Source, CameraInfoTopicGivesTheIntrinsics) {
  const TempDir dir;
  SyntheticRos2Spec spec;
  const std::string bag = write_bag(dir.path(), "mcap", spec);
  Config cfg;
  cfg.bag = topics();
  cfg.bag.camera_info_topic = "/cam0/camera_info";
  const SensorCalibration c = dataset_calibration(bag, cfg);
  EXPECT_EQ(c.camera.width, 8);
  EXPECT_EQ(c.camera.height, 6);
  EXPECT_EQ(c.camera.fx, 7.5);
  EXPECT_EQ(c.camera.fy, 7.25);
  EXPECT_EQ(c.camera.cx, 3.5);
  EXPECT_EQ(c.camera.cy, 2.5);
  EXPECT_EQ(c.camera.k1, 0.01);
  EXPECT_EQ(c.camera.k2, -0.002);
  auto src = open_dataset(bag, cfg);
  expect_synthetic(read_all(*src), spec);
  Config none;
  none.bag = topics();
  try {
    dataset_calibration(bag, none);
    FAIL() << "a ROS 2 bag without a calibration was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a ROS 2 bag carries no calibration"), std::string::npos) << e.what();
  }
}

TEST(Ros2Source, SplitFolderIsReadFileAfterFile) {
  const TempDir dir;
  const std::string bag = dir.path() + "/split";
  fs::create_directories(bag);
  SyntheticRos2Spec a, b;
  a.frames = b.frames = 3;
  b.t0 = a.t0 + 3 * a.frame_period;
  testing::write_synthetic_ros2(*testing::make_mcap_writer(bag + "/s_0.mcap"), a);
  testing::write_synthetic_ros2(*testing::make_mcap_writer(bag + "/s_1.mcap"), b);
  testing::write_metadata_yaml(bag, "mcap", {"s_0.mcap", "s_1.mcap"});
  auto src = open_ros2_source(bag, topics(), calib(a));
  EXPECT_EQ(src->frame_count(), 6);
  const Events e = read_all(*src);
  ASSERT_EQ(e.frames.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(e.frames[i].t, a.t0 + i * a.frame_period);
}

std::string error_of(const std::string& bag, const BagOptions& o = topics()) {
  try {
    SyntheticRos2Spec spec;
    auto src = open_ros2_source(bag, o, calib(spec));
    read_all(*src);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void truncate_file(const std::string& p, double keep) {
  fs::resize_file(p, static_cast<std::uintmax_t>(static_cast<double>(fs::file_size(p)) * keep));
}

void flip_byte(const std::string& p, std::uintmax_t at) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at));
  char c;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(at));
  f.put(static_cast<char>(c ^ 0x5a));
}

TEST(Ros2Damaged, MissingTopicListsThosePresentAndWrongTypeIsNamed) {
  const TempDir dir;
  const std::string bag = write_bag(dir.path(), "db3", SyntheticRos2Spec{});
  BagOptions o = topics();
  o.color_topic = "/nope";
  EXPECT_EQ(error_of(bag, o), bag + ": topic /nope not found (topics present: /cam0/color, /cam0/depth, "
                                    "/imu, /cam0/camera_info)");
  o = topics();
  o.color_topic = "/imu";
  EXPECT_EQ(error_of(bag, o), bag + ": topic /imu has type sensor_msgs/msg/Imu, expected "
                                    "sensor_msgs/msg/CompressedImage or sensor_msgs/msg/Image");
}

TEST(Ros2Damaged, NotABagAndTruncatedFilesAreReported) {
  const TempDir dir;
  const std::string junk_db3 = dir.file("junk.db3", "this is not a database");
  EXPECT_EQ(error_of(junk_db3), junk_db3 + ": not a ROS 2 sqlite3 bag (the file does not start with "
                                           "'SQLite format 3')");
  const std::string junk_mcap = dir.file("junk.mcap", "this is not an mcap file either");
  EXPECT_EQ(error_of(junk_mcap), junk_mcap + ": not an MCAP file (it does not start with the MCAP magic)");

  const std::string mcap = write_bag(dir.path(), "mcap-zstd", SyntheticRos2Spec{});
  truncate_file(mcap, 0.6);
  EXPECT_EQ(error_of(mcap), mcap + ": damaged MCAP: the file does not end with the MCAP magic "
                                   "(truncated recording?)");

  fs::create_directories(dir.path() + "/d");
  const std::string db3 = write_bag(dir.path() + "/d", "db3", SyntheticRos2Spec{});
  truncate_file(db3, 0.5);
  const std::string e = error_of(db3);
  EXPECT_EQ(e.rfind(db3 + ": cannot read the ROS 2 bag (sqlite3: ", 0), 0u) << e;
}

TEST(Ros2Damaged, CorruptChunkFailsItsCrc) {
  const TempDir dir;
  testing::McapOptions o;
  o.compression = "";
  o.chunk_bytes = 1u << 20;  // one chunk: its bytes sit between the channels and the summary
  const std::string p = dir.path() + "/seq.mcap";
  testing::write_synthetic_ros2(*testing::make_mcap_writer(p, o), SyntheticRos2Spec{});
  flip_byte(p, fs::file_size(p) / 2);
  const std::string e = error_of(p);
  EXPECT_NE(e.find("damaged MCAP: chunk at byte "), std::string::npos) << e;
  EXPECT_NE(e.find("fails its CRC check"), std::string::npos) << e;
  EXPECT_EQ(e.rfind(p + ": topic /cam0/color message 0: cannot read the message", 0), 0u) << e;
}

TEST(Ros2Damaged, TruncatedCdrMessageIsReported) {
  const TempDir dir;
  const std::string p = dir.path() + "/seq.db3";
  auto w = testing::make_db3_writer(p);
  w->add_topic("/cam0/color", "sensor_msgs/msg/Image");
  w->add_topic("/cam0/depth", "sensor_msgs/msg/Image");
  w->add_topic("/imu", "sensor_msgs/msg/Imu");
  std::vector<std::uint8_t> image = testing::cdr_image(5, cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)), "rgb8");
  image.resize(image.size() - 10);
  w->write("/cam0/color", 5, image);
  w->write("/cam0/depth", 5, testing::cdr_image(5, cv::Mat(6, 8, CV_16UC1, cv::Scalar(900)), "16UC1"));
  w->write("/imu", 5, testing::cdr_imu(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  w->close();
  EXPECT_EQ(error_of(p), p + ": topic /cam0/color message 0: truncated message: CDR data end at byte " +
                             std::to_string(image.size()) + ", 144 more needed at byte " +
                             std::to_string(image.size() - 134));
}

TEST(Ros2Cli, InfoListsTheTopicsAndDamagedBagsExitWith2) {
  const TempDir dir;
  SyntheticRos2Spec spec;
  const std::string bag = write_bag(dir.path(), "mcap-lz4", spec);
  const std::string cfg = dir.file("cfg.yaml",
                                   "sensors:\n  camera: {width: 8, height: 6, fx: 7, fy: 7, cx: 3.5, cy: 2.5}\n"
                                   "bag:\n  color_topic: /cam0/color\n  depth_topic: /cam0/depth\n"
                                   "  imu_topic: /imu\n");
  const std::string out = dir.path() + "/info.txt";
  ASSERT_EQ(run_pgdvio("info --dataset " + bag + " --config " + cfg, out), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("(ROS 2 bag)"), std::string::npos) << text;
  EXPECT_NE(text.find("found         storage mcap, 1 file(s)"), std::string::npos) << text;
  EXPECT_NE(text.find("found         topic /cam0/color sensor_msgs/msg/Image 6 messages"), std::string::npos) << text;
  EXPECT_NE(text.find("frames        6"), std::string::npos) << text;
  truncate_file(bag, 0.7);
  EXPECT_EQ(run_pgdvio("info --dataset " + bag + " --config " + cfg), 2);
  EXPECT_EQ(run_pgdvio("run --quiet --dataset " + bag + " --config " + cfg + " --out " + dir.path() + "/run"), 2);
  EXPECT_FALSE(fs::exists(dir.path() + "/run"));
}

}  // namespace
}  // namespace pgdvio
