// Runs the built `pgdvio eval-map`: the fixture's numbers through the command line, one-line errors
// with exit code 2, and end to end on a short simulated drive (`simulate`, `run --mode planes`),
// where the se3 fit of the trajectories puts the map onto the true planes (the office drive turns
// early: on a straight line the fit's rotation about the line would be left to noise).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "plane_map_fixture.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

using test::read_text;
using test::run_pgdvio;
using test::ShellResult;

TEST(CliEvalMap, FixtureNumbersAsJson) {
  const test::TempDir dir;
  const auto gt = dir.write("planes_gt.json", test::fixture_planes_gt());
  const auto map = dir.write("planes.json", test::fixture_planes_map());
  const ShellResult r = run_pgdvio("eval-map --gt " + gt.string() + " --map " + map.string() + " --json");
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["align"], "none");
  EXPECT_EQ(j["ghosts"], 1);
  EXPECT_EQ(j["unmatched"], 1);
  EXPECT_EQ(j["unmatched_ids"], nlohmann::json::array({13}));
  EXPECT_EQ(j["merged"], 1);
  EXPECT_EQ(j["map_planes"], 6);
  EXPECT_EQ(j["planes"][0]["count"], 2);
  EXPECT_NEAR(j["planes"][0]["covered_fraction"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["median_offset"].get<double>(), 0.025, 1e-12);
  // The gates are options.
  const ShellResult tight = run_pgdvio("eval-map --gt " + gt.string() + " --map " + map.string() + " --json --max-offset 0.1");
  ASSERT_EQ(tight.code, 0);
  EXPECT_EQ(nlohmann::json::parse(tight.out)["ghosts"], 0);
  // Text output ends with the totals.
  const ShellResult text = run_pgdvio("eval-map --gt " + gt.string() + " --map " + map.string());
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("ghosts 1"), std::string::npos) << text.out;
}

TEST(CliEvalMap, BadInputIsOneLineAndExitCode2) {
  const test::TempDir dir;
  const auto gt = dir.write("planes_gt.json", test::fixture_planes_gt());
  const auto bad = dir.write("planes.json", "{\"planes\": [{\"id\": 3}]}");
  const auto err = dir.path() / "err.txt";
  ShellResult r = run_pgdvio("eval-map --gt " + gt.string() + " --map " + bad.string(), err.string());
  EXPECT_EQ(r.code, 2);
  std::string e = read_text(err);
  EXPECT_EQ(e.find("planes[0].n: missing"), e.find("planes.json: ") + 13) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  // One trajectory without the other is refused.
  const auto traj = dir.write("t.tum", "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n");
  const auto map = dir.write("good.json", test::fixture_planes_map());
  r = run_pgdvio("eval-map --gt " + gt.string() + " --map " + map.string() + " --gt-trajectory " + traj.string(),
                 err.string());
  EXPECT_EQ(r.code, 2);
  e = read_text(err);
  EXPECT_NE(e.find("go together"), std::string::npos) << e;
}

TEST(CliEvalMap, ShortSimulatedRunEndToEnd) {
  const test::TempDir dir;
  const std::string seq = (dir.path() / "seq").string(), run = (dir.path() / "run").string();
  ASSERT_EQ(run_pgdvio("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 12 --width 320 --height 240 --out " + seq)
                .code,
            0);
  ASSERT_EQ(run_pgdvio("run --quiet --mode planes --dataset " + seq + " --out " + run).code, 0);
  const std::string files = "--gt " + seq + "/planes_gt.json --map " + run + "/planes.json";
  const ShellResult r = run_pgdvio("eval-map " + files + " --gt-trajectory " + seq + "/groundtruth.txt --est-trajectory " +
                                 run + "/trajectory.tum --json");
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  std::cout << "eval-map on 12 s of office: " << j["map_planes"] << " map planes, " << j["matched"] << " matched, "
            << j["ghosts"] << " ghosts, median " << j["median_angle_deg"] << " deg / " << j["median_offset"]
            << " m, ATE " << j["alignment"]["ate_rmse"] << " m\n";
  EXPECT_EQ(j["align"], "se3");
  EXPECT_GT(j["alignment"]["pairs"].get<int>(), 200);
  EXPECT_GE(j["covered_planes"].get<int>(), 3);
  EXPECT_LT(j["median_angle_deg"].get<double>(), 2.0);
  EXPECT_LT(j["median_offset"].get<double>(), 0.05);
  // The run's {G} is not the simulation's: taken as the same frame, the map matches less.
  const ShellResult same = run_pgdvio("eval-map " + files + " --json");
  ASSERT_EQ(same.code, 0);
  EXPECT_LT(nlohmann::json::parse(same.out)["matched"].get<int>(), j["matched"].get<int>());
}

}  // namespace
}  // namespace pgdvio
