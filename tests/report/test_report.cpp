// The report library without a browser: decimation keeps what it promises, timings.txt reads back
// what was written, and a report holds the run's data (evaluated by src/eval, in the truth's
// frame) with nothing that loads from the network.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <regex>

#include "chromium.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/eval/trajectory_eval.hpp"
#include "pgdvio/report/decimate.hpp"
#include "pgdvio/report/frame_log.hpp"
#include "pgdvio/report/report.hpp"
#include "synthetic_run.hpp"

namespace pgdvio {
namespace {

using namespace pgdvio::test;
using nlohmann::json;

TEST(Decimate, StrideKeepsShortSeriesWholeAndBoundsLongOnes) {
  EXPECT_EQ(stride_indices(10, 20).size(), 10u);
  EXPECT_EQ(stride_indices(20, 20).size(), 20u);
  for (std::size_t n : {1001u, 2000u, 100001u, 123457u}) {
    const auto idx = stride_indices(n, 1000);
    EXPECT_LE(idx.size(), 1000u) << n;
    EXPECT_GE(idx.size(), 500u) << n;
    EXPECT_EQ(idx.front(), 0u);
    EXPECT_EQ(idx.back(), n - 1);
    for (std::size_t i = 1; i + 1 < idx.size(); ++i) EXPECT_EQ(idx[i] - idx[i - 1], idx[1] - idx[0]);
  }
}

TEST(Decimate, MinMaxKeepsSpikesAndSkipsGaps) {
  std::vector<double> v(100000, 1.0);
  v[54321] = 100.0;  // one slow frame
  v[77777] = -5.0;
  for (std::size_t i = 200; i < 300; ++i) v[i] = std::numeric_limits<double>::quiet_NaN();
  const auto idx = min_max_indices(v, 1000);
  EXPECT_LE(idx.size(), 1002u);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), v.size() - 1);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  EXPECT_NE(std::find(idx.begin(), idx.end(), 54321u), idx.end());
  EXPECT_NE(std::find(idx.begin(), idx.end(), 77777u), idx.end());
  for (std::size_t i : idx) EXPECT_FALSE(std::isnan(v[i])) << i;  // 100-sample NaN runs sit inside buckets of 200
  EXPECT_EQ(min_max_indices(std::vector<double>(50, 2.0), 1000).size(), 50u);
}

TEST(FrameLog, ReadsBackWhatWasWritten) {
  const ScratchDir dir;
  FrameLogRecord a{seconds_to_ns(12.5), 9.25, 8.5, 3.0, 0.25, 1.5, 4.0, 0.125, 0.0625, 180, 25, 6};
  FrameLogRecord b = a;
  b.t += seconds_to_ns(1.0 / 30);
  b.tracked_points = 0;
  {
    FrameLogWriter w(dir.path() / "timings.txt");
    w.write(a);
    w.write(b);
    w.finish();
  }
  const auto rows = read_frame_log(dir.path() / "timings.txt");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].t, a.t);
  EXPECT_EQ(rows[1].t, b.t);
  EXPECT_DOUBLE_EQ(rows[0].total_ms, 9.25);
  EXPECT_DOUBLE_EQ(rows[0].marginalization_ms, 0.0625);
  EXPECT_EQ(rows[0].tracked_points, 180);
  EXPECT_EQ(rows[1].tracked_points, 0);
  EXPECT_EQ(rows[0].planes_in_state, 6);
  std::ofstream(dir.path() / "bad.txt") << "1.0 2 3\n";
  EXPECT_THROW(read_frame_log(dir.path() / "bad.txt"), InputError);
}

/// The JSON the page reads.
json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"pgdvio-data\">";
  const auto b = html.find(open);
  const auto e = html.find("</script>", b);
  return json::parse(html.substr(b + open.size(), e - b - open.size()));
}

TEST(Report, HoldsTheEvaluatedRunAndLoadsNothing) {
  const ScratchDir dir;
  const SyntheticRun run = make_synthetic_run(dir.path());
  const auto out = dir.path() / "r.html";
  const ReportStats st = write_report({run.dir, run.gt, run.planes_gt}, ReportOptions{}, out);
  const std::string html = read_file(out);
  EXPECT_EQ(st.bytes, html.size());
  EXPECT_TRUE(st.has_ground_truth);
  EXPECT_EQ(st.poses, run.poses);
  EXPECT_EQ(st.poses_drawn, run.poses);
  EXPECT_EQ(st.frames, run.poses);
  EXPECT_EQ(st.planes, 7u);
  // Self-contained: no external script, style sheet or image.
  EXPECT_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=\s*["']?(https?:)?//)", std::regex::icase)));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);

  const json d = page_data(html);
  const json& v = d["view"];
  ASSERT_EQ(v["est"]["p"].size(), 3 * run.poses);
  // In the truth's frame after se3 alignment: the first estimated pose lies on the truth's first
  // pose within the drift (0.15 m at the end, the fit spreads it).
  const Vec3 e0(v["est"]["p"][0], v["est"]["p"][1], v["est"]["p"][2]);
  const Vec3 g0(v["gt"]["p"][0], v["gt"]["p"][1], v["gt"]["p"][2]);
  EXPECT_LT((e0 - g0).norm(), 0.15);
  EXPECT_GT((e0 - g0).norm(), 1e-4);
  // The error series is src/eval's, pose by pose.
  const TrajectoryEvalResult ev = *evaluate_trajectory(read_trajectory(run.gt), read_trajectory(run.dir / "trajectory.tum"),
                                                       TrajectoryEvalOptions{}).result;
  ASSERT_EQ(v["error"]["translation_m"].size(), ev.translation_errors.size());
  for (std::size_t i = 0; i < ev.translation_errors.size(); i += 97) {
    EXPECT_NEAR(v["error"]["translation_m"][i].get<double>(), ev.translation_errors[i], 1e-5);
    EXPECT_NEAR(v["error"]["rotation_deg"][i].get<double>(), ev.rotation_errors_deg[i], 1e-4);
  }
  // The summary states the same ATE.
  const std::string ate = fmt::format("{:.4f} m", ev.translation.rmse);
  EXPECT_NE(d["summary"].dump().find(ate), std::string::npos) << ate;
  // The detection sits on the path where it fired: 30 s into the loop, at 0.6 m/s.
  ASSERT_EQ(v["drift"].size(), 1u);
  const Vec3 dp(v["drift"][0]["p"][0], v["drift"][0]["p"][1], v["drift"][0]["p"][2]);
  EXPECT_LT((dp - loop_position(0.6 * run.detection_t)).norm(), 0.2);
  EXPECT_EQ(v["drift"][0]["pairs"][0][0], run.ghost_id);
  // Planes moved into the truth's frame: the x = 11 wall is there again (within the fit's error).
  bool wall = false;
  for (const json& p : v["planes"])
    if (p["id"] == run.wall_id) wall = std::abs(p["outline"][0].get<double>() - 11.0) < 0.1;
  EXPECT_TRUE(wall);
  EXPECT_EQ(d["config"].get<std::string>().rfind("estimator:", 0), 0u);
  EXPECT_NE(d["summary"].dump().find("true planes covered"), std::string::npos);
}

TEST(Report, LongRunsAreThinnedToTheCaps) {
  const ScratchDir dir;
  const SyntheticRun run = make_synthetic_run(dir.path(), 0.15, 100.0);  // 3,000 poses
  ReportOptions o;
  o.max_path_points = 500;
  o.max_series_points = 400;
  const ReportStats st = write_report({run.dir, run.gt, {}}, o, dir.path() / "r.html");
  EXPECT_EQ(st.poses, 3000u);
  EXPECT_LE(st.poses_drawn, 500u);
  EXPECT_GE(st.poses_drawn, 250u);
  EXPECT_LE(st.frames_plotted, 402u);
  const json d = page_data(read_file(dir.path() / "r.html"));
  EXPECT_EQ(d["view"]["est"]["p"].size(), 3 * st.poses_drawn);
  EXPECT_LE(d["view"]["error"]["t"].size(), 402u);
}

TEST(Report, WithoutGroundTruthOrTimingsStillWritesAndSaysSo) {
  const ScratchDir dir;
  const SyntheticRun run = make_synthetic_run(dir.path());
  std::filesystem::remove(run.dir / "timings.txt");
  const ReportStats st = write_report({run.dir, {}, {}}, ReportOptions{}, dir.path() / "r.html");
  EXPECT_FALSE(st.has_ground_truth);
  const json d = page_data(read_file(dir.path() / "r.html"));
  EXPECT_TRUE(d["view"]["error"].is_null());
  EXPECT_TRUE(d["view"]["frames"].is_null());
  EXPECT_EQ(find_ground_truth(run.dir), run.gt);  // summary.json names the dataset folder
}

TEST(Report, MissingTrajectoryIsAnInputErrorAndWritesNothing) {
  const ScratchDir dir;
  const SyntheticRun run = make_synthetic_run(dir.path());
  std::filesystem::remove(run.dir / "trajectory.tum");
  EXPECT_THROW(write_report({run.dir, {}, {}}, ReportOptions{}, dir.path() / "r.html"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "r.html"));
}

}  // namespace
}  // namespace pgdvio
