// The bag source on bags written here with rosbag's own writer (VCU-RVI layout and edge cases).
// Built as C++17 because it writes ROS messages directly.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"
#include "synthetic_bag.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;
using testing::SyntheticBagSpec;

constexpr double kVcuRviAccelScale = -9.81;

class BagSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pgdvio_bag_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    calib_.camera.width = 8;
    calib_.camera.height = 6;
    calib_.camera.fx = calib_.camera.fy = 5.0;
    calib_.camera.cx = 3.5;
    calib_.camera.cy = 2.5;
    options_.accel_scale = kVcuRviAccelScale;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Reads the whole stream, checking on the way that it is ordered on the IMU clock.
  void read_all(const std::string& bag) {
    BagSource source(bag, options_, calib_);
    frame_count_ = source.frame_count();
    Timestamp last_key = std::numeric_limits<Timestamp>::min();
    while (auto event = source.next()) {
      if (auto* imu = std::get_if<ImuSample>(&*event)) {
        EXPECT_GE(imu->t, last_key);
        last_key = imu->t;
        imus_.push_back(*imu);
      } else {
        auto& frame = std::get<RgbdFrame>(*event);
        const Timestamp key = frame.t + calib_.time_offset;
        EXPECT_GE(key, last_key);
        last_key = key;
        imu_before_frame_.push_back(static_cast<long>(imus_.size()));
        frames_.push_back(std::move(frame));
      }
    }
    stats_ = source.stats();
  }

  std::string error_of(const std::string& bag) {
    try {
      BagSource source(bag, options_, calib_);
      while (source.next()) {
      }
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }

  void expect_synthetic_frames(const SyntheticBagSpec& spec) {
    ASSERT_EQ(frames_.size(), static_cast<std::size_t>(spec.frames));
    for (int i = 0; i < spec.frames; ++i) {
      const RgbdFrame& f = frames_[i];
      EXPECT_EQ(f.t, spec.t0 + i * spec.frame_period);
      ASSERT_EQ(f.color.type(), CV_8UC3);
      ASSERT_EQ(f.depth.type(), CV_32FC1);
      ASSERT_EQ(f.color.cols, spec.width);
      ASSERT_EQ(f.color.rows, spec.height);
      for (int y = 0; y < spec.height; ++y)
        for (int x = 0; x < spec.width; ++x) {
          const auto rgb = testing::synthetic_rgb(i, x, y);
          const cv::Vec3b bgr = f.color.at<cv::Vec3b>(y, x);
          EXPECT_EQ(bgr[0], rgb[2]);
          EXPECT_EQ(bgr[1], rgb[1]);
          EXPECT_EQ(bgr[2], rgb[0]);
          const std::uint16_t mm = testing::synthetic_depth_mm(i, x, y);
          EXPECT_EQ(f.depth.at<float>(y, x), static_cast<float>(mm / 1000.0)) << x << "," << y;
        }
      EXPECT_EQ(f.depth.at<float>(0, 0), 0.0f);
    }
  }

  fs::path dir_;
  BagOptions options_;
  SensorCalibration calib_;
  std::vector<ImuSample> imus_;
  std::vector<RgbdFrame> frames_;
  std::vector<long> imu_before_frame_;
  BagStats stats_;
  long frame_count_ = 0;
};

ros::Time ros_time(Timestamp t) {
  ros::Time r;
  r.sec = static_cast<std::uint32_t>(t / kNanosPerSecond);
  r.nsec = static_cast<std::uint32_t>(t % kNanosPerSecond);
  return r;
}

sensor_msgs::Image image_msg(const std::string& encoding, int w, int h, int bytes_per_pixel,
                             Timestamp t) {
  sensor_msgs::Image m;
  m.header.stamp = ros_time(t);
  m.width = w;
  m.height = h;
  m.encoding = encoding;
  m.step = w * bytes_per_pixel;
  m.data.assign(static_cast<std::size_t>(m.step) * h, 0);
  return m;
}

sensor_msgs::Imu imu_msg(Timestamp t) {
  sensor_msgs::Imu m;
  m.header.stamp = ros_time(t);
  m.linear_acceleration.z = -1.0;
  return m;
}

constexpr Timestamp kT0 = 1'000 * kNanosPerSecond;
constexpr Timestamp kMs = 1'000'000;

TEST_F(BagSourceTest, VcuRviLayoutReadsBackExactly) {
  SyntheticBagSpec spec;  // /cam0/color rgb8, /cam0/depth 16UC1 mm, /imu in g units, sign flipped
  const std::string bag = path("vcu_rvi.bag");
  testing::write_synthetic_bag(bag, spec);
  read_all(bag);

  expect_synthetic_frames(spec);
  const int n_imu = testing::synthetic_imu_count(spec);
  EXPECT_EQ(n_imu, 30);  // 100 Hz from t0 to the last frame at t0 + 299.999997 ms
  ASSERT_EQ(imus_.size(), static_cast<std::size_t>(n_imu));
  for (int j = 0; j < n_imu; ++j) {
    EXPECT_EQ(imus_[j].t, spec.t0 + j * spec.imu_period);
    EXPECT_EQ(imus_[j].gyro, testing::synthetic_gyro(j));
    EXPECT_EQ(imus_[j].accel, kVcuRviAccelScale * testing::synthetic_accel_g(j));
  }
  EXPECT_EQ(imus_[0].accel.z(), 9.81);  // -1 g, sign flipped -> +9.81 m/s² up
  // Frame i at t0 + i/30 s follows every IMU sample at or before it (IMU first on a tie).
  for (int i = 0; i < spec.frames; ++i)
    EXPECT_EQ(imu_before_frame_[i], (i * spec.frame_period) / spec.imu_period + 1) << i;
  EXPECT_EQ(frame_count_, spec.frames);
  EXPECT_EQ(stats_.frames, spec.frames);
  EXPECT_EQ(stats_.imu_samples, n_imu);
  EXPECT_EQ(stats_.unpaired_color, 0);
  EXPECT_EQ(stats_.unpaired_depth, 0);
  EXPECT_EQ(stats_.zero_stamps, 0);
  EXPECT_NE(frames_[3].source.find("/cam0/color #3"), std::string::npos);
}

TEST_F(BagSourceTest, CompressedChunksReadTheSame) {
  for (const char* compression : {"lz4", "bz2"}) {
    SyntheticBagSpec spec;
    spec.compression = compression;
    const std::string bag = path(std::string(compression) + ".bag");
    testing::write_synthetic_bag(bag, spec);
    frames_.clear();
    imus_.clear();
    read_all(bag);
    SCOPED_TRACE(compression);
    expect_synthetic_frames(spec);
    EXPECT_EQ(imus_.size(), static_cast<std::size_t>(testing::synthetic_imu_count(spec)));
  }
}

TEST_F(BagSourceTest, TimeOffsetOrdersFramesOnTheImuClock) {
  SyntheticBagSpec spec;
  const std::string bag = path("offset.bag");
  testing::write_synthetic_bag(bag, spec);
  calib_.time_offset = 15 * kMs;  // t_imu = t_cam + 15 ms
  read_all(bag);
  ASSERT_EQ(frames_.size(), 10u);
  EXPECT_EQ(frames_[0].t, spec.t0);  // the frame keeps its camera stamp
  for (int i = 0; i < spec.frames; ++i)
    EXPECT_EQ(imu_before_frame_[i],
              std::min<long>((i * spec.frame_period + 15 * kMs) / spec.imu_period + 1, imus_.size()));
}

TEST_F(BagSourceTest, Bgr8Mono8And32FC1) {
  SyntheticBagSpec spec;
  spec.color_encoding = "bgr8";
  spec.depth_encoding = "32FC1";
  const std::string bag = path("bgr.bag");
  testing::write_synthetic_bag(bag, spec);
  read_all(bag);
  expect_synthetic_frames(spec);

  spec.color_encoding = "mono8";
  const std::string mono = path("mono.bag");
  testing::write_synthetic_bag(mono, spec);
  frames_.clear();
  imus_.clear();
  read_all(mono);
  ASSERT_EQ(frames_.size(), 10u);
  ASSERT_EQ(frames_[2].color.type(), CV_8UC1);
  const auto rgb = testing::synthetic_rgb(2, 5, 4);
  cv::Mat one(1, 1, CV_8UC3, cv::Scalar(rgb[2], rgb[1], rgb[0])), grey;
  cv::cvtColor(one, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(frames_[2].color.at<std::uint8_t>(4, 5), grey.at<std::uint8_t>(0, 0));
}

TEST_F(BagSourceTest, CompressedPngColorAndDepthAreExact) {
  for (const char* depth_format : {"png", "compressedDepth"}) {
    SyntheticBagSpec spec;
    spec.color_encoding = "png";
    spec.depth_encoding = depth_format;
    const std::string bag = path(std::string(depth_format) + ".bag");
    testing::write_synthetic_bag(bag, spec);
    frames_.clear();
    imus_.clear();
    read_all(bag);
    SCOPED_TRACE(depth_format);
    expect_synthetic_frames(spec);
  }
}

TEST_F(BagSourceTest, CompressedJpegColorKeepsChannelOrder) {
  SyntheticBagSpec spec;
  spec.color_encoding = "jpeg";
  spec.width = 64;
  spec.height = 48;
  calib_.camera.width = 64;
  calib_.camera.height = 48;
  const std::string bag = path("jpeg.bag");
  testing::write_synthetic_bag(bag, spec);
  read_all(bag);
  ASSERT_EQ(frames_.size(), 10u);
  const cv::Mat& c = frames_[0].color;
  ASSERT_EQ(c.type(), CV_8UC3);
  cv::Scalar expected(0, 0, 0);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const auto rgb = testing::synthetic_rgb(0, x, y);
      expected += cv::Scalar(rgb[2], rgb[1], rgb[0]);
    }
  expected /= static_cast<double>(spec.width * spec.height);
  const cv::Scalar mean = cv::mean(c);
  // Lossy, but the channel means (B, G, R differ by tens) survive; a swap would not pass.
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(mean[ch], expected[ch], 4.0) << ch;
}

TEST_F(BagSourceTest, CompressedDepthInverseQuantization) {
  // compressed_depth_image_transport's 32FC1 coding: q = A / z + B, A = Z0 (Z0 + 1), B = 1 - A / max.
  const float z0 = 100.0f, depth_max = 10.0f;
  const float quant_a = z0 * (z0 + 1.0f), quant_b = 1.0f - quant_a / depth_max;
  const std::vector<float> depths = {0.0f, 0.5f, 1.25f, 3.0f, 7.5f, 9.9f};
  cv::Mat q(1, static_cast<int>(depths.size()), CV_16UC1);
  for (std::size_t k = 0; k < depths.size(); ++k)
    q.at<std::uint16_t>(0, k) =
        depths[k] == 0.0f ? 0 : static_cast<std::uint16_t>(quant_a / depths[k] + quant_b);
  sensor_msgs::CompressedImage depth;
  depth.format = "32FC1; compressedDepth";
  std::vector<std::uint8_t> png;
  cv::imencode(".png", q, png);
  depth.data.resize(12);
  const std::int32_t format = 0;
  std::memcpy(depth.data.data(), &format, 4);
  std::memcpy(depth.data.data() + 4, &quant_a, 4);
  std::memcpy(depth.data.data() + 8, &quant_b, 4);
  depth.data.insert(depth.data.end(), png.begin(), png.end());
  depth.header.stamp = ros_time(kT0);
  sensor_msgs::Image color = image_msg("mono8", q.cols, 1, 1, kT0);

  const std::string bag = path("inv.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), color);
    b.write("/cam0/depth", ros_time(kT0), depth);
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  calib_.camera.fx = 0.0;  // no calibration: size not checked
  read_all(bag);
  ASSERT_EQ(frames_.size(), 1u);
  const cv::Mat& z = frames_[0].depth;
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
  for (std::size_t k = 1; k < depths.size(); ++k) {
    const double step = depths[k] * depths[k] / quant_a;  // one quantization level at z
    EXPECT_NEAR(z.at<float>(0, k), depths[k], step) << k;
  }
}

TEST_F(BagSourceTest, InvalidDepthValuesBecomeZero) {
  sensor_msgs::Image depth = image_msg("32FC1", 4, 1, 4, kT0);
  const float values[4] = {std::numeric_limits<float>::quiet_NaN(), -1.0f,
                           std::numeric_limits<float>::infinity(), 2.5f};
  std::memcpy(depth.data.data(), values, sizeof(values));
  const std::string bag = path("nan.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 4, 1, 1, kT0));
    b.write("/cam0/depth", ros_time(kT0), depth);
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  calib_.camera.fx = 0.0;
  read_all(bag);
  ASSERT_EQ(frames_.size(), 1u);
  EXPECT_EQ(frames_[0].depth.at<float>(0, 0), 0.0f);
  EXPECT_EQ(frames_[0].depth.at<float>(0, 1), 0.0f);
  EXPECT_EQ(frames_[0].depth.at<float>(0, 2), 0.0f);
  EXPECT_EQ(frames_[0].depth.at<float>(0, 3), 2.5f);
}

TEST_F(BagSourceTest, BigEndian16UC1IsSwapped) {
  sensor_msgs::Image depth = image_msg("16UC1", 1, 1, 2, kT0);
  depth.is_bigendian = 1;
  depth.data = {0x04, 0xD2};  // 1234 mm
  const std::string bag = path("be.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 1, 1, 1, kT0));
    b.write("/cam0/depth", ros_time(kT0), depth);
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  calib_.camera.fx = 0.0;
  read_all(bag);
  ASSERT_EQ(frames_.size(), 1u);
  EXPECT_EQ(frames_[0].depth.at<float>(0, 0), static_cast<float>(1234 / 1000.0));
}

TEST_F(BagSourceTest, DepthWithinToleranceIsPairedAtTheColorStamp) {
  SyntheticBagSpec spec;
  spec.depth_offset = 4 * kMs;
  const std::string bag = path("near.bag");
  testing::write_synthetic_bag(bag, spec);
  read_all(bag);
  expect_synthetic_frames(spec);

  spec.depth_offset = 12 * kMs;  // beyond max_pair_dt = 10 ms: nothing pairs
  const std::string far = path("far.bag");
  testing::write_synthetic_bag(far, spec);
  frames_.clear();
  imus_.clear();
  read_all(far);
  EXPECT_EQ(frames_.size(), 0u);
  EXPECT_EQ(stats_.unpaired_color, 10);
  EXPECT_EQ(stats_.unpaired_depth, 10);
  EXPECT_EQ(stats_.imu_samples, testing::synthetic_imu_count(spec));

  options_.max_pair_dt = 0.015;
  frames_.clear();
  imus_.clear();
  read_all(far);
  EXPECT_EQ(frames_.size(), 10u);

  // Depth 20 ms after each color is nearer to the next color (13.3 ms): that one wins the pair.
  spec.depth_offset = 20 * kMs;
  const std::string late = path("late.bag");
  testing::write_synthetic_bag(late, spec);
  options_.max_pair_dt = 0.025;
  frames_.clear();
  imus_.clear();
  read_all(late);
  ASSERT_EQ(frames_.size(), 9u);
  EXPECT_EQ(frames_[0].t, spec.t0 + spec.frame_period);
  EXPECT_EQ(stats_.unpaired_color, 1);
  EXPECT_EQ(stats_.unpaired_depth, 1);
}

TEST_F(BagSourceTest, NearestDepthWinsAndMissingOnesAreCounted) {
  // Color at 0, 33, 66 ms. Depth at -8 and +2 ms (the nearer wins), none near 33, one at 66.
  const std::string bag = path("pairs.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    for (int i = 0; i < 3; ++i) {
      auto c = image_msg("mono8", 8, 6, 1, kT0 + i * 33 * kMs);
      c.data.assign(c.data.size(), static_cast<std::uint8_t>(10 * (i + 1)));
      b.write("/cam0/color", ros_time(kT0 + i * 33 * kMs), c);
    }
    for (Timestamp t : {kT0 - 8 * kMs, kT0 + 2 * kMs, kT0 + 66 * kMs}) {
      auto d = image_msg("16UC1", 8, 6, 2, t);
      b.write("/cam0/depth", ros_time(t), d);
    }
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  read_all(bag);
  ASSERT_EQ(frames_.size(), 2u);
  EXPECT_EQ(frames_[0].t, kT0);
  EXPECT_EQ(frames_[0].color.at<std::uint8_t>(0, 0), 10);
  EXPECT_EQ(frames_[1].t, kT0 + 66 * kMs);
  EXPECT_EQ(frames_[1].color.at<std::uint8_t>(0, 0), 30);
  EXPECT_EQ(stats_.unpaired_color, 1);
  EXPECT_EQ(stats_.unpaired_depth, 1);
  EXPECT_EQ(frame_count_, 3);
}

TEST_F(BagSourceTest, MissingTopicIsNamedWithTheTopicsPresent) {
  SyntheticBagSpec spec;
  spec.depth_topic = "/camera/depth/image_raw";
  const std::string bag = path("bag.bag");
  testing::write_synthetic_bag(bag, spec);
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/depth not found (topics present: /cam0/color, "
                                 "/camera/depth/image_raw, /imu)");
  options_.depth_topic = "/camera/depth/image_raw";
  options_.imu_topic = "/imu0";
  EXPECT_EQ(error_of(bag), bag + ": topic /imu0 not found (topics present: /cam0/color, "
                                 "/camera/depth/image_raw, /imu)");
}

TEST_F(BagSourceTest, EmptyImuTopicReadsFramesOnly) {
  SyntheticBagSpec spec;
  spec.write_imu = false;
  const std::string bag = path("noimu.bag");
  testing::write_synthetic_bag(bag, spec);
  EXPECT_EQ(error_of(bag), bag + ": topic /imu not found (topics present: /cam0/color, /cam0/depth)");
  options_.imu_topic = "";
  read_all(bag);
  expect_synthetic_frames(spec);
  EXPECT_TRUE(imus_.empty());
}

TEST_F(BagSourceTest, EmptyBag) {
  const std::string bag = path("empty.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
  }
  EXPECT_EQ(error_of(bag), bag + ": empty bag (no messages)");
}

TEST_F(BagSourceTest, CorruptMissingAndTruncatedFiles) {
  const std::string junk = path("junk.bag");
  {
    std::ofstream out(junk, std::ios::binary);
    for (int k = 0; k < 4096; ++k) out.put(static_cast<char>((k * 131 + 7) % 256));
  }
  const std::string junk_error = error_of(junk);
  EXPECT_EQ(junk_error.rfind(junk + ": cannot read the bag (corrupt or not a ROS1 bag)", 0), 0u)
      << junk_error;
  EXPECT_EQ(junk_error.find('\n'), std::string::npos);

  EXPECT_EQ(error_of(path("absent.bag")), path("absent.bag") + ": no such bag file");

  // A recording cut short: the header and some chunks are there, the index is not.
  SyntheticBagSpec spec;
  spec.frames = 20;
  const std::string whole = path("whole.bag");
  testing::write_synthetic_bag(whole, spec);
  const std::string cut = path("cut.bag");
  fs::copy_file(whole, cut);
  fs::resize_file(cut, fs::file_size(whole) / 2);
  const std::string cut_error = error_of(cut);
  EXPECT_EQ(cut_error.rfind(cut + ": ", 0), 0u) << cut_error;
  EXPECT_EQ(cut_error.find('\n'), std::string::npos);
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST_F(BagSourceTest, DamagedRecordLengthIsReportedNotFollowed) {
  SyntheticBagSpec spec;
  const std::string bag = path("damaged.bag");
  testing::write_synthetic_bag(bag, spec);
  std::vector<char> bytes = file_bytes(bag);
  // A message record's header is <u32 len><9>conn=<u32><4>op=\x02<13>time=<u64>: find the first
  // one and make its length absurd (librosbag alone would read far past its chunk buffer).
  const std::string op_field("\x04\x00\x00\x00op=\x02", 8);
  const auto at = std::search(bytes.begin(), bytes.end(), op_field.begin(), op_field.end());
  ASSERT_NE(at, bytes.end());
  const std::size_t header_len_pos = static_cast<std::size_t>(at - bytes.begin()) - 13 - 4;
  const std::uint32_t absurd = 0x7fffffff;
  std::memcpy(&bytes[header_len_pos], &absurd, 4);
  write_bytes(bag, bytes);
  EXPECT_EQ(error_of(bag), bag + ": damaged bag: implausible record header length (at byte " +
                               std::to_string(header_len_pos) + ")");
}

TEST_F(BagSourceTest, RandomByteDamageGivesDataOrAnInputErrorNeverACrash) {
  SyntheticBagSpec spec;
  spec.frames = 6;
  const std::string whole = path("whole.bag");
  testing::write_synthetic_bag(whole, spec);
  const std::vector<char> original = file_bytes(whole);
  const std::string bag = path("fuzz.bag");
  std::mt19937 rng(7);
  int errors = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<char> bytes = original;
    const int flips = 1 << (trial % 4);  // 1, 2, 4 or 8 damaged bytes
    for (int k = 0; k < flips; ++k)
      bytes[std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng)] =
          static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
    write_bytes(bag, bytes);
    const std::string error = error_of(bag);
    if (error == "no error") continue;
    ++errors;
    EXPECT_EQ(error.rfind(bag + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  EXPECT_GT(errors, 20);  // the damage is real: many trials must be rejected
}

TEST_F(BagSourceTest, WrongEncodingsAndTypesNameTheTopic) {
  const std::string bag = path("enc.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("16UC1", 8, 6, 2, kT0));
    b.write("/cam0/depth", ros_time(kT0), image_msg("rgb8", 8, 6, 3, kT0));
    b.write("/imu", ros_time(kT0), image_msg("mono8", 8, 6, 1, kT0));
    b.write("/imu0", ros_time(kT0), imu_msg(kT0));
  }
  EXPECT_EQ(error_of(bag), bag + ": topic /imu has type sensor_msgs/Image, expected sensor_msgs/Imu");
  options_.imu_topic = "/imu0";
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/color message 0: encoding '16UC1' is not a color "
                                 "encoding (rgb8, bgr8, rgba8, bgra8, mono8)");
  options_.color_topic = "/cam0/depth";
  options_.depth_topic = "/cam0/color";
  read_all(bag);  // the two swapped back are fine
  EXPECT_EQ(frames_.size(), 1u);
  options_.color_topic = options_.depth_topic = "/cam0/depth";
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/depth message 0: encoding 'rgb8' is not a depth "
                                 "encoding (16UC1 in mm, 32FC1 in m)");
}

TEST_F(BagSourceTest, EightBitPngWhereDepthIsExpected) {
  cv::Mat grey(6, 8, CV_8UC1, cv::Scalar(7));
  sensor_msgs::CompressedImage depth;
  depth.header.stamp = ros_time(kT0);
  depth.format = "16UC1; png compressed";
  cv::imencode(".png", grey, depth.data);
  const std::string bag = path("png8.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 8, 6, 1, kT0));
    b.write("/cam0/depth", ros_time(kT0), depth);
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/depth message 0: depth image is not a 16-bit "
                                 "single-channel PNG (it is 8-bit 1-channel)");
}

TEST_F(BagSourceTest, UndecodableCompressedImageNamesTheTopic) {
  sensor_msgs::CompressedImage color;
  color.header.stamp = ros_time(kT0);
  color.format = "rgb8; jpeg compressed bgr8";
  color.data = {0xff, 0xd8, 0xff, 0x00, 0x13, 0x37, 0x00, 0x42};  // a JPEG start, then garbage
  const std::string bag = path("garbage.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), color);
    b.write("/cam0/depth", ros_time(kT0), image_msg("16UC1", 8, 6, 2, kT0));
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  const std::string error = error_of(bag);
  EXPECT_EQ(error.rfind(bag + ": topic /cam0/color message 0: cannot decode", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST_F(BagSourceTest, NonIncreasingStampsAreRejected) {
  const std::string bag = path("order.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 8, 6, 1, kT0));
    b.write("/cam0/depth", ros_time(kT0), image_msg("16UC1", 8, 6, 2, kT0));
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
    b.write("/imu", ros_time(kT0 + kMs), imu_msg(kT0 + 10 * kMs));
    b.write("/imu", ros_time(kT0 + 2 * kMs), imu_msg(kT0 + 10 * kMs));
  }
  EXPECT_EQ(error_of(bag), bag + ": topic /imu message 2: stamp 1000.010000000 s is not after the "
                                 "previous message's 1000.010000000 s");
}

TEST_F(BagSourceTest, SizesMustAgreeWithEachOtherAndTheCalibration) {
  const std::string bag = path("size.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 8, 6, 1, kT0));
    b.write("/cam0/depth", ros_time(kT0), image_msg("16UC1", 4, 3, 2, kT0));
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/color message 0: color image 8x6 and depth image 4x3 "
                                 "(/cam0/depth message 0) differ in size; depth must be registered "
                                 "to color");
  SyntheticBagSpec spec;
  const std::string ok = path("ok.bag");
  testing::write_synthetic_bag(ok, spec);
  calib_.camera.width = 640;
  calib_.camera.height = 480;
  EXPECT_EQ(error_of(ok), ok + ": topic /cam0/color message 0: image 8x6 does not match the "
                               "calibration's 640x480");
}

TEST_F(BagSourceTest, ZeroHeaderStampFallsBackToRecordTime) {
  const std::string bag = path("zero.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), image_msg("mono8", 8, 6, 1, 0));
    b.write("/cam0/depth", ros_time(kT0), image_msg("16UC1", 8, 6, 2, kT0));
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  read_all(bag);
  ASSERT_EQ(frames_.size(), 1u);
  EXPECT_EQ(frames_[0].t, kT0);
  EXPECT_EQ(stats_.zero_stamps, 1);
}

TEST_F(BagSourceTest, TruncatedImageDataIsReported) {
  auto color = image_msg("rgb8", 8, 6, 3, kT0);
  color.data.resize(100);
  const std::string bag = path("short.bag");
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/cam0/color", ros_time(kT0), color);
    b.write("/cam0/depth", ros_time(kT0), image_msg("16UC1", 8, 6, 2, kT0));
    b.write("/imu", ros_time(kT0), imu_msg(kT0));
  }
  EXPECT_EQ(error_of(bag), bag + ": topic /cam0/color message 0: image data has 100 bytes, "
                                 "expected 144");
}

}  // namespace
}  // namespace pgdvio
