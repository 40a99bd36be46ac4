#pragma once
// Scenes shared by the filter tests and the benchmarks that measure the same thing on images.
#include <string>

namespace pgdvio::testing {

/// A hand-held walk through a textured 8 m × 6 m room with a box in it: the point filter's room.
/// `seed` draws the textures and the motion's noise; `start_still` s at rest before the walk.
inline std::string handheld_room_scene(const std::string& name, int seed, double start_still) {
  return "name: " + name + "\n"
         "seed: " + std::to_string(seed) + "\n"
         "floor_z: 0.0\n"
         "ceiling_z: 2.6\n"
         "walls:\n"
         "  - {from: [0, 0], to: [8, 0], texture: brick}\n"
         "  - {from: [8, 0], to: [8, 6], texture: poster}\n"
         "  - {from: [8, 6], to: [0, 6], texture: wood}\n"
         "  - {from: [0, 6], to: [0, 0], texture: noise}\n"
         "boxes:\n"
         "  - {min: [3.5, 2.5, 0.0], max: [4.5, 3.5, 1.2], texture: wood}\n"
         "trajectory:\n"
         "  kind: handheld\n"
         "  waypoints: [[1.5, 1.5, 1.3], [6.5, 1.5, 1.5], [6.5, 4.5, 1.4], [1.5, 4.5, 1.2]]\n"
         "  speed: 0.6\n"
         "  start_still: " + std::to_string(start_still) + "\n"
         "  look_around_deg: 20\n";
}

}  // namespace pgdvio::testing
