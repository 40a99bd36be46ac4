// Opens generated reports in a real headless Chromium (Debian's, WebGL through SwiftShader):
// the page loads with no error, the error plot has its samples, and a screenshot of the 3D view
// is not blank and shows both trajectories in their colours. A page whose data is broken must
// say so, which shows the error capture the first test relies on works.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

#include "chromium.hpp"
#include "pgdvio/report/report.hpp"
#include "synthetic_run.hpp"

namespace pgdvio {
namespace {

using namespace pgdvio::test;

#define PGDVIO_REQUIRE_CHROMIUM() \
  do {                            \
    if (!have_chromium()) GTEST_SKIP() << kChromium << " absent: no browser to open the report in"; \
  } while (0)

/// Pixels within `tol` (max over channels) of an RGB colour.
int pixels_near(const cv::Mat& bgr, int r, int g, int b, int tol) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[0] - b) <= tol) ++n;
    }
  return n;
}

struct Report {
  ScratchDir scratch;
  SyntheticRun run;
  std::filesystem::path html;
  ReportStats stats;
  Report() {
    run = make_synthetic_run(scratch.path());
    html = scratch.path() / "report.html";
    stats = write_report({run.dir, run.gt, run.planes_gt}, ReportOptions{}, html);
  }
};

TEST(ReportBrowser, LoadsWithoutErrorsAndPlotsTheError) {
  PGDVIO_REQUIRE_CHROMIUM();
  const Report r;
  const auto dom_file = r.scratch.path() / "dom.html";
  ASSERT_EQ(run_chromium("file://" + r.html.string(), "--dump-dom", r.scratch.path(), dom_file), 0)
      << read_file(r.scratch.path() / "chromium.err");
  const std::string dom = read_file(dom_file);
  const auto body = body_attributes(dom);
  ASSERT_EQ(body.count("status"), 1u) << dom.substr(0, 2000);
  EXPECT_EQ(body.at("status"), "ready");
  EXPECT_EQ(body.at("errors"), "0") << dom.substr(dom.find("<ul id=\"errors\">"), 2000);
  // Every associated pose has an error sample (1,200 poses, below the series cap).
  EXPECT_EQ(std::stol(body.at("error-points")), static_cast<long>(r.run.poses));
  EXPECT_EQ(std::stol(body.at("timing-points")), static_cast<long>(r.run.poses));
  EXPECT_EQ(std::stol(body.at("path-points")), static_cast<long>(r.run.poses));
  EXPECT_EQ(body.at("planes"), "7");
  // uPlot drew canvases for the three plots, three.js one for the view.
  std::size_t canvases = 0;
  for (std::size_t at = dom.find("<canvas"); at != std::string::npos; at = dom.find("<canvas", at + 1)) ++canvases;
  EXPECT_GE(canvases, 4u);
}

TEST(ReportBrowser, ScreenshotOfThe3dViewShowsBothTrajectories) {
  PGDVIO_REQUIRE_CHROMIUM();
  const Report r;
  const auto png = r.scratch.path() / "view.png";
  ASSERT_EQ(run_chromium("file://" + r.html.string() + "#3d", "--window-size=900,600 --screenshot=" + png.string(),
                         r.scratch.path(), r.scratch.path() / "out.txt"),
            0)
      << read_file(r.scratch.path() / "chromium.err");
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  cv::Scalar mean, stddev;
  cv::meanStdDev(img.reshape(1), mean, stddev);
  const int est = pixels_near(img, 0xe6, 0x55, 0x0d, 24), truth = pixels_near(img, 0x31, 0x82, 0xbd, 24),
            drift = pixels_near(img, 0xd6, 0x00, 0x6f, 24);
  std::printf("screenshot: grey-level std %.1f, estimate %d px, truth %d px, drift %d px\n", stddev[0], est, truth, drift);
  EXPECT_GT(stddev[0], 12.0) << "a blank or nearly uniform view";
  // The two paths in their colours (web/src/view3d.js COLORS: est #e6550d, truth #3182bd); a
  // line a few pixels wide over a 24 m loop covers thousands of pixels.
  EXPECT_GT(est, 1000);
  EXPECT_GT(truth, 1000);
  // And the drift mark (#d6006f) where the detection fired.
  EXPECT_GT(drift, 20);
}

TEST(ReportBrowser, BrokenDataIsReportedInThePage) {
  PGDVIO_REQUIRE_CHROMIUM();
  const Report r;
  std::string page = read_file(r.html);
  const std::string marker = "id=\"pgdvio-data\">";
  const auto at = page.find(marker);
  ASSERT_NE(at, std::string::npos);
  page.insert(at + marker.size(), "{broken");
  const auto broken = r.scratch.path() / "broken.html";
  std::ofstream(broken) << page;
  const auto dom_file = r.scratch.path() / "dom.html";
  ASSERT_EQ(run_chromium("file://" + broken.string(), "--dump-dom", r.scratch.path(), dom_file), 0);
  const auto body = body_attributes(read_file(dom_file));
  EXPECT_EQ(body.at("status"), "failed");
  EXPECT_GE(std::stol(body.at("errors")), 1);
}

}  // namespace
}  // namespace pgdvio
