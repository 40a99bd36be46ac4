#include <gtest/gtest.h>

#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/scene.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(SceneParse, ReadsAllKeys) {
  const Scene s = parse_scene(testing::room_yaml("wheeled", "sensors: {camera: {width: 320, height: 240}, depth: {dropout: 0.1}}\n"), "room.yaml");
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.seed, 7u);
  ASSERT_EQ(s.walls.size(), 4u);
  EXPECT_EQ(s.walls[1].texture, Texture::kPoster);
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.boxes[0].max.z(), 1.2);
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(s.cylinders[0].radius, 0.25);
  ASSERT_EQ(s.trajectory.waypoints.size(), 5u);
  EXPECT_DOUBLE_EQ(s.trajectory.waypoints[0].z(), 0.26);  // floor + default camera height
  EXPECT_EQ(s.sensors.camera.width, 320);
  EXPECT_DOUBLE_EQ(s.sensors.depth.dropout, 0.1);
}

TEST(SceneParse, UnknownTopLevelKeyNamesKeyAndLine) {
  const std::string e = error_of(testing::room_yaml() + "colour: red\n");
  EXPECT_NE(e.find("bad.yaml:19: colour: unknown key"), std::string::npos) << e;
}

TEST(SceneParse, UnknownNestedKeysNamePath) {
  EXPECT_NE(error_of(replace(testing::room_yaml(), "texture: poster", "texture: poster, colour: 1"))
                .find("walls[1].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(testing::room_yaml("wheeled", "sensors: {imu: {rate: 100}}\n")).find("sensors.imu.rate: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(testing::room_yaml("wheeled", "  turbo: 1\n")).find("trajectory.turbo: unknown key"),
            std::string::npos);
}

TEST(SceneParse, ZeroLengthWall) {
  const std::string e = error_of(replace(testing::room_yaml(), "to: [10, 6]", "to: [10, 0]"));
  EXPECT_NE(e.find("bad.yaml:7: walls[1]: wall of zero length"), std::string::npos) << e;
}

TEST(SceneParse, WaypointInsideBox) {
  const std::string e = error_of(replace(testing::room_yaml(), "[8, 4.5], [2, 4.5]", "[8, 4.5], [4.5, 3.0]"));
  EXPECT_NE(e.find("trajectory.waypoints[3]: waypoint inside boxes[0]"), std::string::npos) << e;
}

TEST(SceneParse, CameraOutsideWalls) {
  EXPECT_NE(error_of(replace(testing::room_yaml(), "[[2, 1.5], [8, 1.5]", "[[2, 1.5], [12, 1.5]"))
                .find("trajectory.waypoints[1]: camera outside the walls"),
            std::string::npos);
  EXPECT_NE(error_of(testing::room_yaml("wheeled", "  camera_height: 3.5\n")).find("trajectory.waypoints[0]: camera outside the walls"),
            std::string::npos);
}

TEST(SceneParse, BadValuesNamePath) {
  EXPECT_NE(error_of(replace(testing::room_yaml(), "texture: brick", "texture: marble")).find("walls[0].texture: unknown texture 'marble'"),
            std::string::npos);
  EXPECT_NE(error_of(replace(testing::room_yaml(), "speed: 0.7", "speed: fast")).find("trajectory.speed: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of(replace(testing::room_yaml(), "from: [0, 0]", "from: [0]")).find("walls[0].from: expected a list of 2 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("walls: [\n").find("bad.yaml"), std::string::npos);
}

}  // namespace
}  // namespace pgdvio::sim
