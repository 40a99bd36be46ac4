// TUM RGB-D folders: the real fixtures (associate.txt; rgb.txt/depth.txt key frames), pairing of
// rgb.txt with depth.txt within 20 ms, optional imu.txt in the camera frame, malformed input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "folder_writer.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/folder_source.hpp"

namespace pgdvio {
namespace {

using testing::stamp;
using testing::write_images;

std::vector<RgbdFrame> read_frames(DatasetSource& src, long* imu = nullptr) {
  std::vector<RgbdFrame> out;
  while (auto ev = src.next()) {
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) {
      out.push_back(std::move(*f));
    } else if (imu) {
      ++*imu;
    }
  }
  return out;
}

TEST(TumSource, Fr1DeskAssociateFixture) {
  PGDVIO_REQUIRE_SHARED_DATA();
  const std::string dir = shared_data() + "/tum_fr1_desk_9frames";
  EXPECT_EQ(detect_dataset(dir), DatasetKind::kTum);
  const Config cfg = load_config(std::string(PGDVIO_SOURCE_DIR) + "/config/tum_fr1.yaml");
  auto src = open_dataset(dir, cfg);
  EXPECT_EQ(src->frame_count(), 2);
  EXPECT_EQ(src->calibration().camera.fx, 517.3);
  EXPECT_EQ(src->calibration().camera.cy, 255.3);
  EXPECT_TRUE(src->calibration().R_ItoC.isIdentity());
  EXPECT_EQ(src->calibration().time_offset, 0);
  const std::vector<RgbdFrame> frames = read_frames(*src);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].t, 1305031453'359684000);
  EXPECT_EQ(frames[1].t, 1305031453'391690000);
  ASSERT_EQ(frames[0].color.type(), CV_8UC3);
  ASSERT_EQ(frames[0].depth.type(), CV_32FC1);
  EXPECT_EQ(frames[0].depth.cols, 640);
  // Depth in metres is the raw 16-bit value / 5000.
  const cv::Mat raw = cv::imread(dir + "/depth/1305031453.374112.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  int checked = 0;
  for (int v = 0; v < raw.rows; v += 37) {
    for (int u = 0; u < raw.cols; u += 41) {
      EXPECT_FLOAT_EQ(frames[0].depth.at<float>(v, u), raw.at<uint16_t>(v, u) / 5000.0f);
      checked += raw.at<uint16_t>(v, u) > 0;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(find_groundtruth(dir), dir + "/groundtruth.txt");
}

TEST(TumSource, Fr3CabinetKeyFramesWithMovedImageFolders) {
  PGDVIO_REQUIRE_SHARED_DATA();
  const std::string dir = shared_data() + "/tum_fr3_cabinet_keyframes";
  auto src = open_dataset(dir, Config{});
  // The folder's TUM3.yaml (ORB-SLAM format) supplies the intrinsics.
  EXPECT_EQ(src->calibration().camera.fx, 535.4);
  EXPECT_EQ(src->calibration().camera.cy, 247.6);
  EXPECT_EQ(src->frame_count(), 58);
  const std::vector<RgbdFrame> frames = read_frames(*src);
  ASSERT_EQ(frames.size(), 58u);
  EXPECT_EQ(frames[57].t, 57 * kNanosPerSecond);  // its lists stamp frames by index
  EXPECT_NE(frames[3].source.find("rgb/0003_rgb_raw.jpg"), std::string::npos);
  EXPECT_EQ(frames[3].color.type(), CV_8UC3);
  int valid = cv::countNonZero(frames[3].depth > 0.1f);
  EXPECT_GT(valid, 640 * 480 / 2);
  EXPECT_EQ(find_groundtruth(dir), dir + "/truth_cam_poses.txt");
}

// rgb at 30 Hz; depth offset by +8 ms except: depth for rgb #2 missing, and an extra depth
// 30 ms before rgb #0 (too far). Pairs must be (0,0) (1,1) (3,3) (4,4); rgb #2 unpaired.
void write_tum(const std::string& dir, bool with_imu) {
  std::filesystem::create_directories(dir + "/rgb");
  std::filesystem::create_directories(dir + "/depth");
  std::ofstream rgb(dir + "/rgb.txt"), depth(dir + "/depth.txt");
  rgb << "# color images\n# timestamp filename\n";
  depth << "# depth maps\n# timestamp filename\n";
  depth << stamp(99.97) << " depth/" << stamp(99.97) << ".png\n";
  write_images(dir, "rgb/x.png", "depth/" + stamp(99.97) + ".png", 99, 8, 6);
  for (int i = 0; i < 5; ++i) {
    const std::string tr = stamp(100.0 + i / 30.0), td = stamp(100.008 + i / 30.0);
    write_images(dir, "rgb/" + tr + ".png", "depth/" + td + ".png", i, 8, 6);
    rgb << tr << " rgb/" << tr << ".png\n";
    if (i != 2) depth << td << " depth/" << td << ".png\n";
  }
  std::filesystem::remove(dir + "/rgb/x.png");
  if (with_imu) {
    std::ofstream imu(dir + "/imu.txt");
    for (int k = 0; k < 40; ++k) imu << stamp(99.99 + k * 0.005) << " 0 0 0 0 0 9.81\n";
  }
}

TEST(TumSource, PairsRgbAndDepthWithin20ms) {
  const TempDir dir;
  write_tum(dir.path(), false);
  Config cfg;
  cfg.sensors.camera.width = 8;
  cfg.sensors.camera.height = 6;
  auto src = open_dataset(dir.path(), cfg);
  EXPECT_EQ(src->frame_count(), 4);
  EXPECT_EQ(src->calibration().camera.fx, 525.0);  // the benchmark's default intrinsics
  const std::vector<RgbdFrame> frames = read_frames(*src);
  ASSERT_EQ(frames.size(), 4u);
  const int expect[] = {0, 1, 3, 4};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(frames[k].color.at<cv::Vec3b>(0, 0)[0], expect[k]);
    EXPECT_FLOAT_EQ(frames[k].depth.at<float>(0, 0), (1000 + 10 * expect[k]) / 5000.0f);
    EXPECT_EQ(frames[k].t, *parse_seconds(stamp(100.0 + expect[k] / 30.0)));
  }
  EXPECT_EQ(dynamic_cast<FolderSource&>(*src).stats().unpaired_color, 1);
  // A tighter tolerance than the 8 ms offset pairs nothing, which is an error.
  cfg.dataset.max_pair_dt = 0.005;
  try {
    open_dataset(dir.path(), cfg);
    FAIL() << "opened a folder without pairs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no colour/depth pairs"), std::string::npos) << e.what();
  }
}

TEST(TumSource, PairingPrefersTheNearestOfTwoCandidates) {
  const TempDir dir;
  const std::string d = dir.path();
  std::filesystem::create_directories(d + "/rgb");
  std::filesystem::create_directories(d + "/depth");
  // rgb at 0 and 0.030; depth at 0.012 and 0.018: each rgb gets its nearer depth.
  std::ofstream(d + "/rgb.txt") << "0.000 rgb/a.png\n0.030 rgb/b.png\n";
  std::ofstream(d + "/depth.txt") << "0.012 depth/a.png\n0.018 depth/b.png\n";
  write_images(d, "rgb/a.png", "depth/a.png", 1, 8, 6);
  write_images(d, "rgb/b.png", "depth/b.png", 2, 8, 6);
  Config cfg;
  cfg.sensors.camera.width = 8;
  cfg.sensors.camera.height = 6;
  auto src = open_dataset(d, cfg);
  const std::vector<RgbdFrame> frames = read_frames(*src);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FLOAT_EQ(frames[0].depth.at<float>(0, 0), 1010 / 5000.0f);
  EXPECT_FLOAT_EQ(frames[1].depth.at<float>(0, 0), 1020 / 5000.0f);
}

TEST(TumSource, ImuFileIsInCameraFrameWithZeroOffsetUnlessConfigured) {
  const TempDir dir;
  write_tum(dir.path(), true);
  Config cfg;
  cfg.sensors.camera.width = 8;
  cfg.sensors.camera.height = 6;
  {
    auto src = open_dataset(dir.path(), cfg);
    EXPECT_TRUE(src->calibration().R_ItoC.isIdentity());
    EXPECT_EQ(src->calibration().time_offset, 0);
    long imu = 0;
    // The first frame (t = 100.0) follows the IMU samples at 99.990, 99.995 and 100.000.
    auto ev = src->next();
    for (int k = 0; k < 3; ++k, ev = src->next()) ASSERT_TRUE(std::holds_alternative<ImuSample>(*ev));
    EXPECT_TRUE(std::holds_alternative<RgbdFrame>(*ev));
    read_frames(*src, &imu);
    EXPECT_EQ(imu, 37);
  }
  cfg.sensors.time_offset = 0.012;
  cfg.sensors.T_ItoC = {0, -1, 0, 0.05, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  auto src = open_dataset(dir.path(), cfg);
  EXPECT_EQ(src->calibration().time_offset, 12'000'000);
  EXPECT_EQ(src->calibration().R_ItoC(0, 1), -1.0);
  EXPECT_EQ(src->calibration().p_IinC.x(), 0.05);
  int before_first = 0;
  while (auto ev = src->next()) {
    if (std::holds_alternative<RgbdFrame>(*ev)) break;
    ++before_first;
  }
  EXPECT_EQ(before_first, 5);  // 100.000 + 0.012 on the IMU clock: samples up to 100.010
}

TEST(TumSource, MalformedInputIsInputErrorWithFileAndLine) {
  const auto error_of = [](const std::string& dir) {
    Config cfg;
    cfg.sensors.camera.width = 8;
    cfg.sensors.camera.height = 6;
    try {
      auto src = open_dataset(dir, cfg);
      read_frames(*src);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  {
    const TempDir dir;
    write_tum(dir.path(), false);
    std::ofstream(dir.path() + "/depth.txt", std::ios::app) << "100.01 depth/late.png\n";
    EXPECT_NE(error_of(dir.path()).find("depth.txt:8: timestamp 100.01 is earlier than the one on line 7"),
              std::string::npos)
        << error_of(dir.path());
  }
  {
    const TempDir dir;
    write_tum(dir.path(), true);
    std::ofstream(dir.path() + "/imu.txt", std::ios::app) << "200 0 0 0 0 0\n";
    EXPECT_NE(error_of(dir.path()).find("imu.txt:41: expected 7 columns, found 6"),
              std::string::npos)
        << error_of(dir.path());
  }
  {
    const TempDir dir;
    write_tum(dir.path(), false);
    const std::string td = stamp(100.008 + 1 / 30.0);
    cv::imwrite(dir.path() + "/depth/" + td + ".png", cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
    const std::string msg = error_of(dir.path());
    EXPECT_NE(msg.find("rgb.txt:4: depth image"), std::string::npos) << msg;
    EXPECT_NE(msg.find("is 8-bit 3-channel, expected 16-bit single-channel"), std::string::npos);
  }
  {
    const TempDir dir;
    write_tum(dir.path(), false);
    std::ofstream(dir.path() + "/rgb.txt", std::ios::app) << "101 rgb/a.png extra\n";
    EXPECT_NE(error_of(dir.path()).find("rgb.txt:8: expected 2 columns, found 3"),
              std::string::npos)
        << error_of(dir.path());
  }
}

}  // namespace
}  // namespace pgdvio
