// docs/scene-format.md documents every key the scene parser accepts.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "pgdvio/sim/features.hpp"
#include "pgdvio/sim/fault_options.hpp"
#include "pgdvio/sim/scene.hpp"

namespace pgdvio::sim {
namespace {

struct KeyLister {
  std::vector<std::string> keys;
  std::string prefix;
  template <class T>
  void operator()(const char* name, T&, const char*) { keys.push_back(name); }
  template <class S>
  void section(const char* name, S& s) {
    keys.push_back(std::string("sensors.") + name);  // documented as a heading
    s.visit(*this);
  }
};

TEST(Docs, SceneFormatDocumentsEveryKey) {
  std::ifstream in(std::string(PGDVIO_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_TRUE(in) << "docs/scene-format.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  KeyLister l;
  SensorOptions s;
  s.visit(l);
  FaultOptions faults;
  faults.visit(l);
  for (const char* k : {"faults", "motion", "velocity", "duration", "name", "seed", "floor_z", "ceiling_z", "walls", "boxes", "cylinders", "trajectory",
                        "sensors", "from", "to", "texture", "mirror", "pattern", "min", "max", "center", "radius",
                        "height", "kind", "waypoints", "speed", "camera_height", "start_still", "end_still", "loops",
                        "corner_radius", "max_yaw_rate", "max_accel", "look_around_deg", "look_around_period",
                        "pitch_deg", "plain", "poster", "brick", "wood", "noise", "wheeled", "handheld"})
    l.keys.push_back(k);
  for (const std::string& k : l.keys) EXPECT_NE(doc.find("`" + k + "`"), std::string::npos) << k;
}

}  // namespace
}  // namespace pgdvio::sim
