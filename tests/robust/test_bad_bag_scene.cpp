// Bad ROS1 bags through the real `pgdvio run` (a topic missing, a topic of the wrong message
// type, a damaged or truncated bag, a file that is no bag) and bad simulator scenes through the
// real `pgdvio simulate` (degenerate walls, boxes and cylinders, non-finite numbers, keys that are
// not names, waypoints inside solids). Each is refused with one error line and exit code 2 and
// leaves no output; overlapping solids are a valid scene (docs/robustness.md, "Bad input").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "io/test_util.hpp"
#include "synthetic_bag.hpp"

namespace pgdvio::robust {
namespace {

namespace fs = std::filesystem;

// The synthetic bags' 8x6 camera; the topics are the bag section's defaults.
const char* kBagConfig =
    "sensors:\n  camera: {width: 8, height: 6, fx: 6.0, fy: 6.0, cx: 3.5, cy: 2.5}\n";

class BadBag : public ::testing::Test {
 protected:
  std::string bag(const testing::SyntheticBagSpec& spec, const std::string& name = "seq.bag") {
    const std::string p = tmp_.path() + "/" + name;
    testing::write_synthetic_bag(p, spec);
    return p;
  }
  CliResult run(const std::string& bag, const std::string& yaml = kBagConfig) {
    return run_cli("run --quiet --dataset " + bag + " --config " + tmp_.file("c.yaml", yaml) + " --out " + out(),
                   tmp_.path());
  }
  std::string out() const { return tmp_.path() + "/out"; }
  TempDir tmp_;
};

TEST_F(BadBag, TopicMissing) {
  testing::SyntheticBagSpec spec;
  spec.depth_topic = "/camera/depth/image_raw";
  expect_refused(run(bag(spec)), "topic /cam0/depth not found (topics present: ", out());
}

TEST_F(BadBag, TopicOfTheWrongMessageType) {
  const std::string b = bag(testing::SyntheticBagSpec{});
  expect_refused(run(b, std::string(kBagConfig) + "bag: {depth_topic: /imu}\n"),
                 "topic /imu has type sensor_msgs/Imu, expected", out());
}

TEST_F(BadBag, Truncated) {
  testing::SyntheticBagSpec spec;
  spec.frames = 20;
  const std::string b = bag(spec);
  fs::resize_file(b, fs::file_size(b) / 2);
  const CliResult r = run(b);
  expect_refused(r, "seq.bag: ", out());
  EXPECT_TRUE(r.err.find("damaged bag") != std::string::npos || r.err.find("not indexed") != std::string::npos) << r.err;
}

TEST_F(BadBag, DamagedInside) {
  // A chunk's record lengths overwritten: the structure check refuses it before librosbag reads.
  testing::SyntheticBagSpec spec;
  spec.frames = 20;
  const std::string b = bag(spec);
  std::fstream f(b, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(fs::file_size(b) / 3));
  const char junk[64] = {'\xff', '\xff', '\xff', '\x7f', '\xff', '\xff', '\xff', '\x7f'};
  f.write(junk, sizeof junk);
  f.close();
  const CliResult r = run(b);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines_with(r.err, "error:").size(), 1u) << r.err;
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(BadBag, NotABag) {
  const std::string b = tmp_.file("notes.bag", "just text\n");
  expect_refused(run(b), "cannot read the bag", out());
}

TEST_F(BadBag, WithoutCalibration) {
  expect_refused(run(bag(testing::SyntheticBagSpec{}), "dataset: {format: bag}\n"), "a bag carries no calibration", out());
}

// A small valid scene; each case below spoils one part of it.
std::string scene(const std::string& walls_extra, const std::string& boxes, const std::string& waypoints = "[[1.0, 1.0], [3.0, 2.5]]") {
  return "name: t\nwalls:\n  - {from: [0, 0], to: [4, 0]}\n  - {from: [4, 0], to: [4, 4]}\n"
         "  - {from: [4, 4], to: [0, 4]}\n  - {from: [0, 4], to: [0, 0]}\n" + walls_extra +
         (boxes.empty() ? "" : "boxes:\n" + boxes) + "trajectory:\n  waypoints: " + waypoints +
         "\n  start_still: 0.5\n  end_still: 0.2\n";
}

struct SceneCase {
  const char* name;
  std::string yaml;
  const char* message;
};

class BadScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(BadScene, IsRefused) {
  const TempDir tmp;
  const std::string file = tmp.file("scene.yaml", GetParam().yaml);
  const CliResult r = run_cli("simulate --scene " + file + " --duration 1 --width 64 --height 48 --out " + tmp.path() + "/o",
                              tmp.path());
  expect_refused(r, GetParam().message, tmp.path() + "/o");
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, BadScene,
    ::testing::Values(
        SceneCase{"ZeroLengthWall", scene("  - {from: [2, 2], to: [2, 2]}\n", ""), "walls[4]: wall of zero length"},
        SceneCase{"InvertedBox", scene("", "  - {min: [3, 3, 0], max: [2, 3.5, 1]}\n"), "boxes[0]: max must exceed min"},
        SceneCase{"FlatBox", scene("", "  - {min: [3, 3, 0], max: [3.5, 3.5, 0]}\n"), "boxes[0]: max must exceed min"},
        SceneCase{"ZeroRadiusCylinder", scene("cylinders:\n  - {center: [3, 3], radius: 0}\n", ""),
                  "cylinders[0]: radius and height must be > 0"},
        SceneCase{"NotFiniteCoordinate", scene("  - {from: [1, .nan], to: [2, 2]}\n", ""), "expected a finite number"},
        SceneCase{"ListAsKey", scene("  - {[from]: [1, 1], to: [2, 2]}\n", ""), "keys must be plain names"},
        SceneCase{"WaypointInsideBox", scene("", "  - {min: [2.5, 2, 0], max: [3.5, 3, 1]}\n"),
                  "trajectory.waypoints[1]: waypoint inside boxes[0]"},
        SceneCase{"PathThroughWall", scene("  - {from: [2, 0], to: [2, 4]}\n", ""), "passes through walls[4]"},
        SceneCase{"NoWalls", "name: t\ntrajectory:\n  waypoints: [[1, 1], [2, 2]]\n", "walls: missing"}),
    [](const ::testing::TestParamInfo<SceneCase>& i) { return std::string(i.param.name); });

TEST(Scene, OverlappingSolidsAreAValidScene) {
  // Two boxes that interpenetrate and a cylinder inside one: the ray caster takes the nearest
  // surface, so the union is what is seen (no input error, and the run simulates).
  const TempDir tmp;
  const std::string file = tmp.file(
      "scene.yaml", scene("cylinders:\n  - {center: [3.2, 0.8], radius: 0.2, height: 0.5}\n",
                          "  - {min: [2.8, 0.4, 0], max: [3.6, 1.2, 0.8]}\n  - {min: [3.0, 0.6, 0], max: [3.8, 1.4, 1.2]}\n"));
  const CliResult r = run_cli("simulate --scene " + file + " --duration 1 --width 64 --height 48 --out " + tmp.path() + "/o",
                              tmp.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.path() + "/o/associations.txt"));
}

}  // namespace
}  // namespace pgdvio::robust
