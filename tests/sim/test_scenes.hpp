#pragma once
// Small scenes shared by the simulator tests.
#include <string>

namespace pgdvio::sim::testing {

/// A 10 m x 6 m room with a cabinet, a pillar and a 4-leg wheeled drive.
inline std::string room_yaml(const std::string& kind = "wheeled", const std::string& extra = "") {
  std::string wp = kind == "wheeled" ? "[[2, 1.5], [8, 1.5], [8, 4.5], [2, 4.5], [2, 1.5]]"
                                     : "[[2, 1.5, 1.3], [8, 1.5, 1.5], [8, 4.5, 1.4], [2, 4.5, 1.2]]";
  return "name: room\n"
         "seed: 7\n"
         "floor_z: 0.0\n"
         "ceiling_z: 2.6\n"
         "walls:\n"
         "  - {from: [0, 0], to: [10, 0], texture: brick}\n"
         "  - {from: [10, 0], to: [10, 6], texture: poster}\n"
         "  - {from: [10, 6], to: [0, 6], texture: wood}\n"
         "  - {from: [0, 6], to: [0, 0], texture: plain}\n"
         "boxes:\n"
         "  - {min: [4.0, 2.5, 0.0], max: [5.0, 3.5, 1.2], texture: wood}\n"
         "cylinders:\n"
         "  - {center: [6.5, 3.0], radius: 0.25, height: 2.0, texture: noise}\n"
         "trajectory:\n"
         "  kind: " + kind + "\n"
         "  waypoints: " + wp + "\n"
         "  speed: 0.7\n"
         "  start_still: 1.0\n" + extra;
}

}  // namespace pgdvio::sim::testing
