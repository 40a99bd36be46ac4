// The plain-wall fault's approach (docs/robustness.md): with the wall this close, the tracks
// left are on the floor next to the blank wall, and KLT windows that take in the floor/wall
// corner follow the corner, which moves slower on the image than their surface points.
// `tracker.max_window_crease` refuses such windows; here it must remove those slides and keep
// the floor tracks.
#include <gtest/gtest.h>

#include <cstdio>

#include "plain_tracker.hpp"
#include "plain_wall_scene.hpp"
#include "track_drift.hpp"

namespace pgdvio {
namespace {

struct Drift {
  long observations = 0, over_3px = 0, lagging = 0;  // continued observations at 8-10.5 s
};

Drift approach_drift(double max_window_crease) {
  sim::Scene scene = testing::wall_room("plain");
  scene.sensors.camera.area_samples = 4;
  sim::SimulationOverrides o;
  o.seed = 1;
  o.duration = 9.5;  // the sequence starts at 1 s: frames up to 10.5 s
  o.width = 320;
  o.height = 240;
  const sim::Simulation simulation(scene, o);
  TrackerOptions options = testing::plain_tracker();  // the crease check alone
  options.max_window_crease = max_window_crease;
  Drift d;
  testing::walk_tracks(simulation, options, [&](double t, const FrameObservations&, const sim::CameraMotion&,
                                                const std::vector<testing::TrackedObservation>& continued) {
    if (t < 8.0) return;
    for (const testing::TrackedObservation& c : continued) {
      ++d.observations;
      if (c.drift_px.norm() <= 3.0) continue;
      ++d.over_3px;
      d.lagging += c.drift_px.dot(c.flow_px) < 0.0;
    }
  });
  return d;
}

TEST(PlainWallTracks, WindowCreaseCheckEndsTheTracksThatFollowTheCorner) {
  const Drift plain = approach_drift(0.0), checked = approach_drift(0.03);
  std::printf("8-10.5 s, continued observations / > 3 px off / of those lagging: default %ld / %ld / %ld, "
              "max_window_crease 0.03 %ld / %ld / %ld\n",
              plain.observations, plain.over_3px, plain.lagging, checked.observations, checked.over_3px,
              checked.lagging);
  // Without the check a sixth of the floor observations slide, all behind the motion (measured 353 of 1774).
  EXPECT_GT(plain.over_3px, plain.observations / 10);
  EXPECT_GE(plain.lagging, plain.over_3px * 9 / 10);
  // With it they are gone (measured 0 of 1196), and the floor keeps being tracked (75 frames).
  EXPECT_LE(checked.over_3px, checked.observations / 50);
  EXPECT_GE(checked.observations, 10 * 75);
}

}  // namespace
}  // namespace pgdvio
