// Runs the built `pgdvio eval` binary: JSON output, exit codes, the figure.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_util.hpp"

namespace pgdvio {
namespace {

using test::read_text;
using test::run_pgdvio;
using test::ShellResult;

class CliEval : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto d = test::shared_data() / "trajectories" / "evo";
    gt_ = (d / "freiburg1_xyz-groundtruth.txt").string();
    est_ = (d / "freiburg1_xyz-rgbdslam.txt").string();
    if (!std::filesystem::exists(gt_)) GTEST_SKIP() << "shared data absent: " << gt_;
  }
  std::string files() const { return "eval --gt " + gt_ + " --est " + est_; }
  std::string gt_, est_;
  test::TempDir dir_;
};

TEST_F(CliEval, JsonMatchesEvo) {
  const ShellResult r = run_pgdvio(files() + " --align se3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("rmse").get<double>(), 0.013470088849733686, 1e-6 * 0.0134);
  EXPECT_EQ(j.at("pairs"), 785);
  EXPECT_EQ(j.at("evaluated"), 785);
  EXPECT_EQ(j.at("align"), "se3");
  EXPECT_EQ(j.at("scale"), 1.0);
  for (const char* k : {"mean", "median", "max", "std", "rotation_deg", "rpe"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j.at("rpe").at("translation").at("rmse").get<double>(), 0.005764370848928307, 1e-8);
}

TEST_F(CliEval, BadOptionsExitTwoWithOneLine) {
  const auto err = (dir_.path() / "err.txt").string();
  for (const std::string bad : {" --align affine", " --max-dt -1", " --rpe-delta 0", " --align-first x", " --bogus"}) {
    const ShellResult r = run_pgdvio(files() + bad, err);
    EXPECT_EQ(r.code, 2) << bad;
    const std::string msg = read_text(err);
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << bad << ": " << msg;
  }
  EXPECT_EQ(run_pgdvio("eval --gt /nonexistent.txt --est " + est_).code, 2);
}

TEST_F(CliEval, MalformedInputNamesFileAndLine) {
  const auto bad = dir_.write("bad.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  const auto err = (dir_.path() / "err.txt").string();
  const ShellResult r = run_pgdvio("eval --gt " + gt_ + " --est " + bad.string(), err);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(read_text(err).find(bad.string() + ":2:"), std::string::npos) << read_text(err);
  // Segments on a ground truth without a gap is bad input too.
  EXPECT_EQ(run_pgdvio(files() + " --segments").code, 2);
}

TEST_F(CliEval, PlotWritesAPngAndSvg) {
  const auto png = dir_.path() / "fig.png";
  ASSERT_EQ(run_pgdvio(files() + " --plot " + png.string()).code, 0);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols, 500);
  const auto svg = dir_.path() / "fig.svg";
  ASSERT_EQ(run_pgdvio(files() + " --plot " + svg.string()).code, 0);
  EXPECT_NE(read_text(svg).find("<svg"), std::string::npos);
  // A bad extension fails cleanly and creates nothing; no temporary files remain.
  EXPECT_EQ(run_pgdvio(files() + " --plot " + (dir_.path() / "fig.pdf").string()).code, 2);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_.path()), {}), 2);
}

}  // namespace
}  // namespace pgdvio
