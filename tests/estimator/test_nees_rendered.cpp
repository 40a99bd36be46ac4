// The filter on rendered images is consistent when the measurements have the errors it models:
// with each track's pixel the true projection of its point plus white noise of the modelled σ
// and each depth the true depth plus the depth model's σ, the whole pipeline (render, FAST,
// which tracks live, depth rows, SLAM promotion, online noise, gates) gives a NEES near 3. With
// the tracker's own pixels it does not (README, "Consistency"): the cause is in the front end.
#include <gtest/gtest.h>

#include <cstdio>

#include "pgdvio/sim/scene.hpp"
#include "rendered_nees.hpp"
#include "test_scenes.hpp"

namespace pgdvio {
namespace {

TEST(RenderedNees, ConsistentWithTruePixelsAndDepthsUnderTheModelledNoise) {
  EstimatorOptions opts;
  opts.mode = "points";
  testing::OracleOptions oracle;
  oracle.pixel = opts.points.pixel_sigma;  // 1 px
  oracle.depth = 1.0;
  double pos = 0.0, ori = 0.0;
  int n = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    sim::SimulationOverrides o;
    o.seed = seed;
    o.duration = 10.0;
    o.width = 320;
    o.height = 240;
    const sim::Simulation simulation(sim::parse_scene(testing::handheld_room_scene("nees_room", 1, 1.0), "nees_room.yaml"), o);
    const testing::RenderedNeesResult r = testing::rendered_nees(simulation, opts, oracle, 1.0);
    ASSERT_GT(r.samples, 200) << "seed " << seed;
    std::printf("seed %d: NEES position %.2f, orientation %.2f\n", seed, r.nees_pos / r.samples, r.nees_ori / r.samples);
    pos += r.nees_pos;
    ori += r.nees_ori;
    n += r.samples;
  }
  // Measured: position 2.13, orientation 1.79 (bench_nees_rendered --seeds 1-3 --duration 10
  // --oracle-pixel 1 --oracle-depth 1; over 10 seeds of 20 s 2.89 / 2.62).
  EXPECT_GT(pos / n, 1.0);
  EXPECT_LT(pos / n, 6.0);
  EXPECT_GT(ori / n, 1.0);
  EXPECT_LT(ori / n, 6.0);
}

}  // namespace
}  // namespace pgdvio
