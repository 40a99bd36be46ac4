// Bad input the run can go on with, through the real `pgdvio run`: IMU samples that are NaN, Inf
// or beyond any sensor's range are dropped, and an IMU rate far from the calibration's is
// reported; each is counted in summary.json's `warnings` and the trajectory stays finite
// (docs/robustness.md, "Bad input").
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dataset_edit.hpp"

namespace pgdvio::robust {
namespace {

using WarnedInput = SequenceTest;

/// Every number of every pose row is finite, and there are `poses` of them.
void expect_finite_trajectory(const std::string& file, std::size_t poses) {
  std::size_t rows = 0;
  for (const std::string& line : read_lines(file)) {
    if (line.empty() || line[0] == '#') continue;
    ++rows;
    const std::vector<std::string> f = fields(line);
    ASSERT_EQ(f.size(), 8u) << line;
    for (const std::string& v : f) EXPECT_TRUE(std::isfinite(std::stod(v))) << line;
  }
  EXPECT_EQ(rows, poses);
}

nlohmann::json summary_of(const std::string& out) { return nlohmann::json::parse(read_text(out + "/summary.json")); }

TEST_F(WarnedInput, ImuNanAndInfAreDroppedAndCounted) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  for (int n : {400, 401, 700}) {
    std::vector<std::string> f = fields(lines[data_row(lines, n)]);
    f[n == 700 ? 5 : 2] = n == 401 ? "-inf" : (n == 700 ? "inf" : "nan");
    std::string row;
    for (const std::string& v : f) row += v + " ";
    lines[data_row(lines, n)] = row;
  }
  write_lines(seq + "/imu.txt", lines);
  const CliResult r = run(seq);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = summary_of(out());
  EXPECT_EQ(s["warnings"]["imu_sample_not_finite"], 3);
  EXPECT_NE(r.err.find("[warn] input: imu_sample_not_finite x 3"), std::string::npos) << r.err;
  expect_finite_trajectory(out() + "/trajectory.tum", s["poses"].get<std::size_t>());
  // Every other sample went through: the clean run has exactly three more.
  const CliResult clean = run_cli("run --quiet --dataset " + base_ + " --out " + tmp_.path() + "/clean", tmp_.path());
  ASSERT_EQ(clean.code, 0) << clean.err;
  EXPECT_EQ(summary_of(tmp_.path() + "/clean")["imu_samples"].get<long>(), s["imu_samples"].get<long>() + 3);
}

TEST_F(WarnedInput, ImuReadingsBeyondAnySensorAreDroppedAndCounted) {
  const std::string seq = copy();
  std::vector<std::string> lines = read_lines(seq + "/imu.txt");
  std::vector<std::string> f = fields(lines[data_row(lines, 500)]);
  lines[data_row(lines, 500)] = f[0] + " 0.0 0.0 0.0 1.0e+7 0.0 9.8";
  write_lines(seq + "/imu.txt", lines);
  const CliResult r = run(seq);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = summary_of(out());
  EXPECT_EQ(s["warnings"]["imu_sample_implausible"], 1);
  expect_finite_trajectory(out() + "/trajectory.tum", s["poses"].get<std::size_t>());
}

TEST_F(WarnedInput, ImuRateFarFromTheCalibrationsIsReported) {
  // The simulator's IMU runs at 200 Hz; the config claims 1000 Hz.
  const CliResult r = run_with_config(base_, "sensors:\n  imu:\n    rate_hz: 1000\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = summary_of(out());
  EXPECT_EQ(s["warnings"]["imu_rate_mismatch"], 1);
  EXPECT_NEAR(s["input"]["imu_rate_hz_measured"].get<double>(), 200.0, 1e-6);
  EXPECT_EQ(s["input"]["imu_rate_hz_configured"].get<double>(), 1000.0);
  EXPECT_NE(r.err.find("the IMU runs at 200.0 Hz but the calibration says 1000.0 Hz"), std::string::npos) << r.err;
  // The clean run has none of these warnings.
  const CliResult clean = run_cli("run --quiet --dataset " + base_ + " --out " + tmp_.path() + "/clean", tmp_.path());
  ASSERT_EQ(clean.code, 0) << clean.err;
  const nlohmann::json c = summary_of(tmp_.path() + "/clean");
  for (const char* kind : {"imu_rate_mismatch", "imu_sample_not_finite", "imu_sample_implausible"})
    EXPECT_FALSE(c["warnings"].contains(kind)) << kind;
}

}  // namespace
}  // namespace pgdvio::robust
