#pragma once
// The plain-wall fault's scene (docs/robustness.md): shared by the rendered fault test
// (test_faults.cpp) and the filter's consistency test on exact tracks (test_plain_wall_filter.cpp).
#include <string>

#include "pgdvio/sim/scene.hpp"

namespace pgdvio::testing {

/// A room whose east wall (x = 10) the camera drives up to and turns away from at 1.1 m, with
/// the camera at 1.4 m: within about 2 m of that wall it fills the whole view (no floor, no
/// ceiling, no other wall). `texture` is that wall's texture.
inline sim::Scene wall_room(const std::string& texture) {
  const std::string yaml = R"(
name: plain-wall
seed: 1
ceiling_z: 2.8
walls:
  - {from: [0, 0], to: [10, 0], texture: brick}
  - {from: [10, 0], to: [10, 8], texture: )" + texture + R"(}
  - {from: [10, 8], to: [0, 8], texture: noise}
  - {from: [0, 8], to: [0, 0], texture: poster}
boxes:
  - {min: [3.0, 6.5, 0.0], max: [4.0, 7.5, 0.8], texture: wood}
  - {min: [6.0, 0.5, 0.0], max: [7.0, 1.5, 1.2], texture: noise}
trajectory:
  kind: wheeled
  waypoints: [[5, 4], [8.9, 4], [8.9, 2.2], [3, 2.2]]
  speed: 0.4
  camera_height: 1.4
  start_still: 3.0
)";
  return sim::parse_scene(yaml, "plain-wall (test)");
}

}  // namespace pgdvio::testing
