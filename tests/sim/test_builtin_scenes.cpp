// The shipped scenes parse, have the advertised sizes, and render.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>

#include "pgdvio/sim/source.hpp"

namespace pgdvio::sim {
namespace {

struct Expect {
  const char* name;
  double min_length, max_length;
};

class BuiltinScene : public ::testing::TestWithParam<Expect> {};

TEST_P(BuiltinScene, LoadsAndRenders) {
  const Expect e = GetParam();
  Scene s = load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/" + e.name + ".yaml");
  EXPECT_EQ(s.name, e.name);
  SimulationOverrides o;
  o.width = 80;
  o.height = 60;
  o.duration = 0.3;
  const Simulation sim(std::move(s), o);
  const double len = sim.trajectory().path_length();
  EXPECT_GT(len, e.min_length);
  EXPECT_LT(len, e.max_length);
  const SimulatedSource src(sim);
  const RgbdFrame f = src.render_frame(0);
  // Long views (corridors) leave much beyond the 6 m range or at grazing angles on the floor.
  EXPECT_GT(cv::countNonZero(f.depth), 80 * 60 / 10);
  cv::Scalar mean, stddev;
  cv::meanStdDev(f.color, mean, stddev);
  EXPECT_GT(stddev[0], 5.0);  // not a blank image
}

INSTANTIATE_TEST_SUITE_P(Scenes, BuiltinScene,
                         ::testing::Values(Expect{"corridor-loop", 170, 230}, Expect{"office", 40, 90},
                                           Expect{"apartment", 20, 60}, Expect{"twin-rooms", 40, 90}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace pgdvio::sim
