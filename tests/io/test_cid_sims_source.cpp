// CID-SIMS folders: time-ordered merge with the time offset, lazy decoding, depth in metres,
// and every kind of bad input as an InputError naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "folder_writer.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/folder_source.hpp"

namespace pgdvio {
namespace {

using testing::stamp;
using testing::write_cid_sims;

std::string error_reading(const std::string& dir, const Config& cfg = Config{}) {
  try {
    auto src = open_dataset(dir, cfg);
    while (src->next()) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void replace_line(const std::string& file, int line, const std::string& text) {
  std::ifstream in(file);
  std::string all, l;
  for (int i = 1; std::getline(in, l); ++i) all += (i == line ? text : l) + "\n";
  in.close();
  std::ofstream(file) << all;
}

TEST(CidSimsSource, MergesInTimeOrderWithOffsetAndDecodes) {
  const TempDir dir;
  write_cid_sims(dir.path(), 4);
  EXPECT_EQ(detect_dataset(dir.path()), DatasetKind::kCidSims);
  auto src = open_dataset(dir.path(), Config{});
  EXPECT_EQ(src->frame_count(), 4);
  const SensorCalibration& c = src->calibration();
  EXPECT_EQ(c.camera.width, 8);
  EXPECT_EQ(c.time_offset, 2'000'000);
  EXPECT_DOUBLE_EQ(c.p_IinC.x(), 0.1);
  EXPECT_DOUBLE_EQ(c.imu.accel_noise, 0.002);

  long frames = 0, imus = 0;
  Timestamp last_clock = std::numeric_limits<Timestamp>::min();
  while (auto ev = src->next()) {
    Timestamp on_imu_clock = 0;
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) {
      on_imu_clock = f->t + c.time_offset;
      EXPECT_EQ(f->t, *parse_seconds(stamp(1000.0 + frames / 30.0))) << frames;
      ASSERT_EQ(f->color.type(), CV_8UC3);
      ASSERT_EQ(f->depth.type(), CV_32FC1);
      EXPECT_EQ(f->color.at<cv::Vec3b>(0, 0)[0], frames);
      EXPECT_FLOAT_EQ(f->depth.at<float>(2, 3), (1000 + 10 * frames + 3) / 1000.0f);
      EXPECT_EQ(f->depth.at<float>(5, 7), 0.0f);
      ++frames;
    } else {
      const ImuSample& s = std::get<ImuSample>(*ev);
      on_imu_clock = s.t;
      EXPECT_DOUBLE_EQ(s.gyro.y(), 0.2);
      EXPECT_DOUBLE_EQ(s.accel.x(), imus);
      EXPECT_DOUBLE_EQ(s.accel.z(), 9.81);
      ++imus;
    }
    EXPECT_GE(on_imu_clock, last_clock);
    last_clock = on_imu_clock;
  }
  EXPECT_EQ(frames, 4);
  EXPECT_EQ(imus, 27);
  EXPECT_EQ(find_groundtruth(dir.path()), dir.path() + "/groundtruth.txt");
}

TEST(CidSimsSource, FrameStampsAreExactNanoseconds) {
  const TempDir dir;
  write_cid_sims(dir.path(), 2);
  auto src = open_dataset(dir.path(), Config{});
  std::vector<Timestamp> stamps;
  while (auto ev = src->next()) {
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) stamps.push_back(f->t);
  }
  ASSERT_EQ(stamps.size(), 2u);
  EXPECT_EQ(stamps[0], 1000'000'000'000);
  EXPECT_EQ(stamps[1], 1000'033'333'000);  // "1000.033333"
}

TEST(CidSimsSource, ImagesAreDecodedOnlyWhenReturned) {
  const TempDir dir;
  write_cid_sims(dir.path(), 3);
  auto src = open_dataset(dir.path(), Config{});
  // Removing the last frame's image after opening only fails when that frame is reached.
  const std::string last = stamp(1000.0 + 2 / 30.0);
  std::filesystem::remove(dir.path() + "/depth/" + last + ".png");
  int frames = 0;
  try {
    while (auto ev = src->next()) frames += std::holds_alternative<RgbdFrame>(*ev);
    FAIL() << "missing image not reported";
  } catch (const InputError& e) {
    EXPECT_EQ(frames, 2);
    EXPECT_NE(std::string(e.what()).find("associations.txt:3: depth image"), std::string::npos)
        << e.what();
  }
}

TEST(CidSimsSource, ConfigOverridesCalibrationAndDepthScale) {
  const TempDir dir;
  write_cid_sims(dir.path(), 1);
  Config cfg;
  cfg.sensors.camera.fx = 7.5;
  cfg.sensors.time_offset = -0.001;
  cfg.dataset.depth_scale = 500;
  auto src = open_dataset(dir.path(), cfg);
  EXPECT_EQ(src->calibration().camera.fx, 7.5);
  EXPECT_EQ(src->calibration().camera.fy, 5.0);
  EXPECT_EQ(src->calibration().time_offset, -1'000'000);
  while (auto ev = src->next()) {
    if (auto* f = std::get_if<RgbdFrame>(&*ev)) {
      EXPECT_FLOAT_EQ(f->depth.at<float>(0, 0), 2.0f);
    }
  }
}

TEST(CidSimsSource, MalformedInputIsInputErrorWithFileAndLine) {
  struct Case {
    const char* file;
    int line;
    std::string text;
    std::string expect;
  };
  const std::string t1 = stamp(1000.0 + 1 / 30.0);
  const std::vector<Case> cases = {
      {"imu.txt", 3, "1.0 2.0 3.0", "imu.txt:3: expected 7 columns, found 3"},
      {"imu.txt", 4, "999.991 0 0 0 0 0 0", "imu.txt:4: timestamp 999.991 is earlier than"},
      {"imu.txt", 4, "999.995000 0 0 0 0 0 0", "imu.txt:4: duplicate timestamp"},
      {"imu.txt", 5, "1000.5 0 0 x 0 0 0", "imu.txt:5: column 4: bad number 'x'"},
      {"imu.txt", 5, "abc 0 0 0 0 0 0", "imu.txt:5: bad timestamp 'abc'"},
      {"associations.txt", 2, stamp(1000.0) + " color/a.png " + stamp(1000.0) + " depth/a.png",
       "associations.txt:2: duplicate timestamp"},
      {"associations.txt", 2, t1 + " color/x.png", "associations.txt:2: expected 3 to 4 columns"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expect);
    const TempDir dir;
    write_cid_sims(dir.path(), 3);
    replace_line(dir.path() + "/" + c.file, c.line, c.text);
    const std::string msg = error_reading(dir.path());
    EXPECT_NE(msg.find(dir.path() + "/" + c.expect), std::string::npos) << msg;
  }
}

TEST(CidSimsSource, EightBitDepthIsRejected) {
  const TempDir dir;
  write_cid_sims(dir.path(), 2);
  const std::string t = stamp(1000.0 + 1 / 30.0);
  cv::imwrite(dir.path() + "/depth/" + t + ".png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(3)));
  const std::string msg = error_reading(dir.path());
  EXPECT_NE(msg.find("associations.txt:2: depth image "), std::string::npos) << msg;
  EXPECT_NE(msg.find(t + ".png is 8-bit 1-channel, expected 16-bit single-channel"),
            std::string::npos)
      << msg;
}

TEST(CidSimsSource, CorruptPngAndWrongSizeAreRejected) {
  const TempDir dir;
  write_cid_sims(dir.path(), 2);
  const std::string t = stamp(1000.0);
  std::ofstream(dir.path() + "/color/" + t + ".png") << "not a png";
  EXPECT_NE(error_reading(dir.path()).find("cannot decode"), std::string::npos);
  write_cid_sims(dir.path(), 2);
  Config cfg;
  cfg.sensors.camera.width = 640;
  EXPECT_NE(error_reading(dir.path(), cfg).find("but the calibration says 640x6"),
            std::string::npos);
}

// A PNG damaged inside its image data (a flipped byte: the IDAT chunk's CRC no longer matches)
// is refused by libpng too; the message says what pgdvio's decoder found.
TEST(CidSimsSource, DamagedPngSaysWhere) {
  const TempDir dir;
  write_cid_sims(dir.path(), 2);
  const std::string png = dir.path() + "/depth/" + stamp(1000.0) + ".png";
  std::string bytes;
  {
    std::ifstream in(png, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  bytes[idat + 6] = static_cast<char>(bytes[idat + 6] ^ 0x21);
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes;
  const std::string msg = error_reading(dir.path());
  EXPECT_NE(msg.find("associations.txt:1: depth image "), std::string::npos) << msg;
  EXPECT_NE(msg.find(".png: cannot decode (IDAT: CRC mismatch)"), std::string::npos) << msg;
}

TEST(CidSimsSource, MissingFilesAreReported) {
  const TempDir dir;
  write_cid_sims(dir.path(), 1);
  std::filesystem::remove(dir.path() + "/imu.txt");
  EXPECT_EQ(error_reading(dir.path()), dir.path() + "/imu.txt: no such file");
  write_cid_sims(dir.path(), 1);
  std::filesystem::remove(dir.path() + "/calibration.yaml");
  EXPECT_NE(error_reading(dir.path()).find("no calibration.yaml in the folder"), std::string::npos);
  EXPECT_NE(error_reading(dir.path() + "/nothing").find("no such file or folder"),
            std::string::npos);
  write_cid_sims(dir.path(), 1);
  std::ofstream(dir.path() + "/imu.txt") << "# nothing\n";
  EXPECT_EQ(error_reading(dir.path()), dir.path() + "/imu.txt: no IMU samples");
  write_cid_sims(dir.path(), 1);
  std::ofstream(dir.path() + "/associations.txt") << "\n";
  EXPECT_EQ(error_reading(dir.path()), dir.path() + "/associations.txt: no frames");
  const TempDir empty;
  EXPECT_NE(error_reading(empty.path()).find("not a dataset folder"), std::string::npos);
}

}  // namespace
}  // namespace pgdvio
