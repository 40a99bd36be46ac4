#pragma once
// A simulator scene: the room geometry, the trajectory through it and sensor overrides, as read
// from the YAML format of docs/scene-format.md. Coordinates here are the scene's own; the
// simulation's {G} is this frame shifted so that the camera starts at its origin (see
// simulation.hpp), which keeps every plane away from the origin (closest-point planes).
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "pgdvio/sim/fault_options.hpp"
#include "pgdvio/sim/sensor_options.hpp"

namespace pgdvio::sim {

enum class Texture { kPlain, kPoster, kBrick, kWood, kNoise };

/// Name used in scene files ("plain", "poster", ...).
const char* texture_name(Texture t);

/// Vertical wall from floor to ceiling between two floor points; both faces are rendered.
struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< end point, m
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< end point, m
  Texture texture = Texture::kPlain;
  bool mirror = false;  ///< a mirror: the depth camera sees the reflection (wrong depth)
  int pattern = -1;     ///< texture variant; equal values look identical (-1: unique)
};

/// Solid axis-aligned box.
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< lower corner, m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< upper corner, m
  Texture texture = Texture::kWood;
  int pattern = -1;  ///< texture variant; equal values look identical (-1: unique)
  /// A dynamic object (`motion:`): from min/max it moves at `velocity` during
  /// [move_start, move_start + move_duration] (s since the sequence's start), then stays.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s
  double move_start = 0.0;     ///< s
  double move_duration = 0.0;  ///< s (0: static)
  bool moves() const { return move_duration > 0.0 && velocity.norm() > 0.0; }
  /// Displacement from the placement at t seconds since the sequence's start, m.
  Eigen::Vector3d offset_at(double t) const {
    return velocity * std::clamp(t - move_start, 0.0, move_duration);
  }
};

/// Vertical solid cylinder standing on the floor.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< axis position, m
  double radius = 0.2;   ///< m
  double height = 1.0;   ///< m above the floor
  Texture texture = Texture::kNoise;
  int pattern = -1;  ///< texture variant; equal values look identical (-1: unique)
};

enum class TrajectoryKind { kWheeled, kHandheld };

struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::kWheeled;
  std::vector<Eigen::Vector3d> waypoints;  ///< z = camera height when given as [x, y]
  double speed = 0.7;           ///< cruise speed, m/s
  double camera_height = 0.26;  ///< camera height above the floor for [x, y] waypoints, m
  double start_still = 3.0;     ///< seconds at rest before moving
  double end_still = 1.0;       ///< seconds at rest after arriving
  int loops = 1;                ///< times the waypoint list is driven
  double corner_radius = 0.6;   ///< radius of the rounded turns, m
  double max_yaw_rate = 0.8;    ///< the speed drops in turns to keep |yaw rate| below this, rad/s
  double max_accel = 0.5;       ///< longitudinal acceleration limit, m/s²
  double look_around_deg = 0.0; ///< amplitude of a slow yaw oscillation while moving, degrees
  double look_around_period = 6.0;  ///< its period, s
  double pitch_deg = 0.0;       ///< constant camera pitch, positive looks down, degrees
};

struct Scene {
  std::string name;
  std::string file;        ///< where it was read from ("" when built in code)
  std::string yaml_text;   ///< the file's text, copied into simulator output
  std::uint64_t seed = 1;  ///< every random choice derives from it
  double floor_z = 0.0;    ///< m
  double ceiling_z = 2.8;  ///< m
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  TrajectorySpec trajectory;
  SensorOptions sensors;
  FaultOptions faults;  ///< sensor faults to inject (all off by default)
};

/// Parses and validates a scene. `file` names the source in error messages.
/// Throws InputError("file", line, "key.path: reason") for unknown keys, wrong types, a wall
/// of zero length, a waypoint inside a box or cylinder, a camera outside the walls, ...
/// A non-empty `sensors_preset` (sensor_presets.hpp) replaces the preset the file names; the
/// file's explicit `sensors:` keys still override the preset's values.
Scene parse_scene(const std::string& yaml_text, const std::string& file, const std::string& sensors_preset = "");

/// Reads a scene file (InputError if it cannot be read).
Scene load_scene(const std::string& path, const std::string& sensors_preset = "");

/// Geometric checks (also run by parse_scene); throws InputError naming the key path.
void validate_scene(const Scene& scene);

}  // namespace pgdvio::sim
