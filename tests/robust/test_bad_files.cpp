// Bad dataset files through the real `pgdvio run`: missing or damaged files, images of the wrong
// kind or size, stamps that go backwards or repeat, IMU rows that cannot be read, datasets with no
// or one frame. Each is refused with one error line and exit code 2, and leaves no output folder
// (docs/robustness.md, "Bad input").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "dataset_edit.hpp"

namespace pgdvio::robust {
namespace {

using BadFiles = SequenceTest;

TEST_F(BadFiles, DatasetPathMissing) {
  expect_refused(run(tmp_.path() + "/nowhere"), "no such file or folder", out());
}

TEST_F(BadFiles, DatasetIsAPlainFile) {
  expect_refused(run(tmp_.file("notes.txt", "hello\n")), "not a dataset", out());
}

TEST_F(BadFiles, FolderWithoutLists) {
  fs::create_directories(tmp_.path() + "/empty");
  expect_refused(run(tmp_.path() + "/empty"), "not a dataset folder", out());
}

TEST_F(BadFiles, ImuFileMissing) {
  const std::string seq = copy();
  fs::remove(seq + "/imu.txt");
  expect_refused(run(seq), "imu.txt: no such file", out());
}

TEST_F(BadFiles, CalibrationMissing) {
  const std::string seq = copy();
  fs::remove(seq + "/calibration.yaml");
  expect_refused(run(seq), "no calibration.yaml in the folder", out());
}

TEST_F(BadFiles, CalibrationCorrupt) {
  const std::string seq = copy();
  std::ofstream(seq + "/calibration.yaml") << "%YAML:1.0\ncam_k: [1, 2\n  ]]: :\n";
  expect_refused(run(seq), "calibration.yaml", out());
}

TEST_F(BadFiles, CalibrationTransformNotRigid) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/calibration.yaml");
  for (std::size_t i = 0; i + 4 < lines.size(); ++i)
    if (lines[i].rfind("T_ItoC:", 0) == 0) lines[i + 4] = "   data: [ 2., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]";
  // The matrix spans several lines; drop its continuation lines.
  std::vector<std::string> kept;
  bool in_data = false;
  for (const std::string& l : lines) {
    if (in_data && l.rfind("      ", 0) == 0) continue;
    in_data = l.find("data: [ 2.") != std::string::npos;
    kept.push_back(l);
  }
  write_lines(seq + "/calibration.yaml", kept);
  expect_refused(run(seq), "T_ItoC is not a rigid transform", out());
}

TEST_F(BadFiles, CalibrationDistortionFoldsBack) {
  const std::string seq = copy();
  std::string text = read_text(seq + "/calibration.yaml");
  const std::string zero = "data: [ 0., 0., 0., 0. ]";
  ASSERT_NE(text.find(zero), std::string::npos);
  text.replace(text.find(zero), zero.size(), "data: [ -2.5, 0., 0., 0. ]");
  std::ofstream(seq + "/calibration.yaml") << text;
  expect_refused(run(seq), "has no inverse over the whole 160x120 image", out());
}

TEST_F(BadFiles, CalibrationTimeOffsetOutOfRange) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/calibration.yaml");
  int replaced = 0;
  for (std::string& l : lines)
    if (l.rfind("timeshift_CtoI:", 0) == 0) l = "timeshift_CtoI: 1.0e+12", ++replaced;
  ASSERT_EQ(replaced, 1);
  write_lines(seq + "/calibration.yaml", lines);
  expect_refused(run(seq), "'timeshift_CtoI' = ", out());
}

TEST_F(BadFiles, CalibrationImageSizeOutOfRange) {
  const std::string seq = copy();
  std::string text = read_text(seq + "/calibration.yaml");
  text.replace(text.find("cam_width: 160"), 14, "cam_width: 1.0e+12");
  std::ofstream(seq + "/calibration.yaml") << text;
  expect_refused(run(seq), "'cam_width' = ", out());
}

TEST_F(BadFiles, ColourImageMissing) {
  const std::string seq = copy();
  fs::remove(image_of(seq, 60, 0));
  expect_refused(run(seq), ": no such file", out());
}

TEST_F(BadFiles, PngTruncated) {
  const std::string seq = copy();
  const std::string png = image_of(seq, 60, 0);
  const std::string bytes = read_text(png);
  std::ofstream(png, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 3));
  expect_refused(run(seq), "cannot decode (truncated PNG)", out());
}

TEST_F(BadFiles, ImageFileIsNotAnImage) {
  const std::string seq = copy();
  std::ofstream(image_of(seq, 10, 1), std::ios::trunc) << "this is text\n";
  expect_refused(run(seq), "cannot decode", out());
}

TEST_F(BadFiles, DepthEightBit) {
  const std::string seq = copy();
  const std::string png = image_of(seq, 30, 1);
  cv::Mat d8;
  cv::imread(png, cv::IMREAD_UNCHANGED).convertTo(d8, CV_8U, 1.0 / 16);
  cv::imwrite(png, d8);
  expect_refused(run(seq), "is 8-bit 1-channel, expected 16-bit single-channel", out());
}

TEST_F(BadFiles, DepthWrongSize) {
  const std::string seq = copy();
  const std::string png = image_of(seq, 30, 1);
  cv::Mat big;
  cv::resize(cv::imread(png, cv::IMREAD_UNCHANGED), big, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  cv::imwrite(png, big);
  expect_refused(run(seq), "colour 160x120 and depth 320x240 sizes differ", out());
}

TEST_F(BadFiles, ImagesDisagreeWithCalibration) {
  const std::string seq = copy();
  for (int which : {0, 1}) {
    const std::string png = image_of(seq, 0, which);
    cv::Mat small;
    cv::resize(cv::imread(png, cv::IMREAD_UNCHANGED), small, cv::Size(80, 60), 0, 0, cv::INTER_NEAREST);
    cv::imwrite(png, small);
  }
  expect_refused(run(seq), "is 80x60 but the calibration says 160x120", out());
}

TEST_F(BadFiles, FrameStampsGoBackwards) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/associations.txt");
  std::swap(lines[data_row(lines, 50)], lines[data_row(lines, 51)]);
  write_lines(seq + "/associations.txt", lines);
  expect_refused(run(seq), "is earlier than the one on line", out());
}

TEST_F(BadFiles, FrameStampsRepeat) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/associations.txt");
  const std::size_t i = data_row(lines, 50);
  lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
  write_lines(seq + "/associations.txt", lines);
  expect_refused(run(seq), "duplicate timestamp", out());
}

TEST_F(BadFiles, ImuStampsGoBackwards) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  std::swap(lines[data_row(lines, 300)], lines[data_row(lines, 301)]);
  write_lines(seq + "/imu.txt", lines);
  expect_refused(run(seq), "imu.txt:", out());
}

TEST_F(BadFiles, ImuStampsRepeat) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  const std::size_t i = data_row(lines, 300);
  lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
  write_lines(seq + "/imu.txt", lines);
  expect_refused(run(seq), "duplicate timestamp", out());
}

TEST_F(BadFiles, ImuRowWithWrongColumnCount) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  lines[data_row(lines, 400)] = "3.0 0.1 0.2 0.3 0.4 0.5";
  write_lines(seq + "/imu.txt", lines);
  expect_refused(run(seq), "expected 7 columns, found 6", out());
}

TEST_F(BadFiles, ImuValueNotANumber) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  std::vector<std::string> f = fields(lines[data_row(lines, 400)]);
  lines[data_row(lines, 400)] = f[0] + " 0.1 0.2 zero 0.4 0.5 9.8";
  write_lines(seq + "/imu.txt", lines);
  expect_refused(run(seq), "column 4: bad number 'zero'", out());
}

TEST_F(BadFiles, EmptyDataset) {
  const std::string seq = copy();
  write_lines(seq + "/associations.txt", {"# t color t depth"});
  expect_refused(run(seq), "associations.txt: no frames", out());
}

TEST_F(BadFiles, ImuFileEmpty) {
  const std::string seq = copy();
  write_lines(seq + "/imu.txt", {"# t gx gy gz ax ay az"});
  expect_refused(run(seq), "imu.txt: no IMU samples", out());
}

TEST_F(BadFiles, SingleFrame) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/associations.txt");
  write_lines(seq + "/associations.txt", {lines[data_row(lines, 40)]});
  expect_refused(run(seq), "the dataset holds a single frame", out());
}

TEST_F(BadFiles, TumColourWithoutDepthPartner) {
  const TempDir& t = tmp_;
  const std::string seq = t.path() + "/tum";
  fs::create_directories(seq);
  const std::string base = copy();
  std::vector<std::string> rgb = {"# colour"}, depth = {"# depth"};
  for (int n = 0; n < 5; ++n) {
    rgb.push_back("10" + std::to_string(n) + ".0 " + image_of(base, n, 0));
    depth.push_back("20" + std::to_string(n) + ".0 " + image_of(base, n, 1));  // 100 s later: no pairs
  }
  write_lines(seq + "/rgb.txt", rgb);
  write_lines(seq + "/depth.txt", depth);
  expect_refused(run(seq), "no colour/depth pairs", out());
}

TEST_F(BadFiles, OutputPathIsAFile) {
  const std::string file = tmp_.file("taken", "mine\n");
  const CliResult r = run_cli("run --quiet --dataset " + base_ + " --out " + file, tmp_.path());
  expect_refused(r, "--out names a file, not a folder");
  EXPECT_EQ(read_text(file), "mine\n");  // the user's file is untouched
}

}  // namespace
}  // namespace pgdvio::robust
