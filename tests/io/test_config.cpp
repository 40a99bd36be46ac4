// Config files: every preset loads, unknown keys anywhere are errors naming the key and line,
// sensor overrides apply to a calibration, the estimator section stays raw for later binding.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "pgdvio/core/error.hpp"
#include "pgdvio/core/so3.hpp"
#include "pgdvio/io/config.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

const std::string kConfigDir = std::string(PGDVIO_SOURCE_DIR) + "/config/";

std::string config_error(const std::string& yaml) {
  const TempDir dir;
  const std::string f = dir.file("c.yaml", yaml);
  try {
    load_config(f);
  } catch (const InputError& e) {
    std::string msg = e.what();
    return msg.substr(msg.find("c.yaml"));
  }
  return "";
}

TEST(Config, EveryPresetLoads) {
  for (const char* name : {"cid_sims", "vcu_rvi", "tum_fr1", "tum_fr2", "tum_fr3", "sim"}) {
    SCOPED_TRACE(name);
    const Config c = load_config(kConfigDir + name + ".yaml");
    SensorCalibration calib;
    calib.camera.fx = calib.camera.fy = 500.0;
    EXPECT_NO_THROW(apply_sensor_overrides(c.sensors, c.file, calib));
  }
}

TEST(Config, VcuRviPresetInvertsBodyTCam0) {
  const Config c = load_config(kConfigDir + "vcu_rvi.yaml");
  EXPECT_EQ(c.bag.accel_scale, -9.81);
  EXPECT_EQ(c.bag.color_topic, "/cam0/color");
  SensorCalibration calib;
  apply_sensor_overrides(c.sensors, c.file, calib);
  // body_T_cam0's translation is the camera's origin in {I}: p_CinI = -R_ItoC^T p_IinC.
  const Eigen::Vector3d p_CinI = -calib.R_ItoC.transpose() * calib.p_IinC;
  EXPECT_NEAR(p_CinI.x(), -0.00817048, 1e-12);
  EXPECT_NEAR(p_CinI.y(), 0.015075, 1e-12);
  EXPECT_NEAR(p_CinI.z(), -0.0110795, 1e-12);
  // The camera's z (optical axis) is the IMU's −z (from the authors' axis sketch).
  EXPECT_NEAR((calib.R_ItoC.transpose() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1e-5);
  EXPECT_EQ(calib.camera.fx, 459.357);
}

TEST(Config, CidSimsPresetMatchesItsCalibration) {
  const Config c = load_config(kConfigDir + "cid_sims.yaml");
  EXPECT_EQ(c.dataset.depth_scale, 1000.0);
  SensorCalibration calib;
  apply_sensor_overrides(c.sensors, c.file, calib);
  EXPECT_EQ(calib.camera.cx, 326.5103569741365);
  EXPECT_EQ(calib.time_offset, -9764878);
  EXPECT_NEAR(calib.p_IinC.x(), -0.02707507, 1e-12);
  EXPECT_EQ(calib.imu.rate_hz, 200.0);
}

TEST(Config, UnknownKeysAreErrorsNamingThem) {
  EXPECT_EQ(config_error("dataset:\n  format: tum\nbags:\n  x: 1\n"),
            "c.yaml:3: unknown key 'bags' (known here: bag, dataset, estimator, sensors)");
  const std::string msg = config_error("sensors:\n  camera:\n    fx: 5\n    fz: 3\n");
  EXPECT_EQ(msg.rfind("c.yaml:4: unknown key 'sensors.camera.fz'", 0), 0u) << msg;
}

TEST(Config, BadValuesAreErrors) {
  EXPECT_EQ(config_error("dataset:\n  format: rosbag\n"),
            "c.yaml:2: dataset.format: expected auto, cid_sims, tum, bag, realsense or ros2, got 'rosbag'");
  EXPECT_EQ(config_error("dataset:\n  depth_scale: -1\n"),
            "c.yaml:2: dataset.depth_scale: must be > 0 (raw units per metre)");
  EXPECT_EQ(config_error("estimator: 5\n"), "c.yaml:1: estimator: expected a mapping of keys, got '5'");
  EXPECT_EQ(config_error("- 1\n- 2\n"), "c.yaml:1: top level: expected a mapping of keys, got a list");
}

TEST(Config, SensorOverrideErrors) {
  SensorCalibration calib;
  calib.camera.fx = calib.camera.fy = 500.0;
  SensorOverrides s;
  s.T_ItoC = {1, 0, 0};
  EXPECT_THROW(apply_sensor_overrides(s, "c.yaml", calib), InputError);
  s.T_ItoC = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW(apply_sensor_overrides(s, "c.yaml", calib), InputError);
  s.T_ItoC = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.T_CtoI = s.T_ItoC;
  EXPECT_THROW(apply_sensor_overrides(s, "c.yaml", calib), InputError);
  SensorOverrides f;
  f.camera.fx = -3;
  EXPECT_THROW(apply_sensor_overrides(f, "c.yaml", calib), InputError);
}

TEST(Config, OverridesLeaveUnsetFieldsAlone) {
  SensorCalibration calib;
  calib.camera.fx = 500.0;
  calib.camera.fy = 501.0;
  calib.camera.k1 = 0.1;
  calib.time_offset = 42;
  SensorOverrides s;
  s.camera.fy = 400.0;
  apply_sensor_overrides(s, "", calib);
  EXPECT_EQ(calib.camera.fx, 500.0);
  EXPECT_EQ(calib.camera.fy, 400.0);
  EXPECT_EQ(calib.camera.k1, 0.1);
  EXPECT_EQ(calib.time_offset, 42);
}

TEST(Config, TumPresetsCarryTheFiveCoefficientDistortion) {
  SensorCalibration fr1, fr2;
  const Config c1 = load_config(kConfigDir + "tum_fr1.yaml");
  const Config c2 = load_config(kConfigDir + "tum_fr2.yaml");
  apply_sensor_overrides(c1.sensors, c1.file, fr1);
  apply_sensor_overrides(c2.sensors, c2.file, fr2);
  const CameraModel& a = fr1.camera;
  EXPECT_EQ(a.distortion, DistortionModel::kRadtan);
  EXPECT_EQ(a.fx, 517.3);
  EXPECT_EQ(a.cy, 255.3);
  EXPECT_EQ(a.k1, 0.2624);
  EXPECT_EQ(a.k2, -0.9531);
  EXPECT_EQ(a.p1, -0.0054);
  EXPECT_EQ(a.p2, 0.0026);
  EXPECT_EQ(a.k3, 1.1633);
  const CameraModel& b = fr2.camera;
  EXPECT_EQ(b.fx, 520.9);
  EXPECT_EQ(b.fy, 521.0);
  EXPECT_EQ(b.cx, 325.1);
  EXPECT_EQ(b.cy, 249.7);
  EXPECT_EQ(b.k1, 0.2312);
  EXPECT_EQ(b.k2, -0.7849);
  EXPECT_EQ(b.p1, -0.0033);
  EXPECT_EQ(b.p2, -0.0001);
  EXPECT_EQ(b.k3, 0.9172);
}

TEST(Config, DistortionModelOverrides) {
  SensorCalibration calib;
  calib.camera.fx = calib.camera.fy = 330.0;
  calib.camera.cx = 320.0;
  calib.camera.cy = 240.0;
  calib.camera.k1 = 0.1;
  calib.camera.p1 = 0.002;
  SensorOverrides s;
  s.camera.distortion_model = "kannala_brandt";  // another model: the radtan values go
  s.camera.k2 = 0.04;
  s.camera.k4 = 0.006;
  apply_sensor_overrides(s, "c.yaml", calib);
  EXPECT_EQ(calib.camera.distortion, DistortionModel::kEquidistant);
  EXPECT_EQ(calib.camera.k1, 0.0);
  EXPECT_EQ(calib.camera.p1, 0.0);
  EXPECT_EQ(calib.camera.k2, 0.04);
  EXPECT_EQ(calib.camera.k4, 0.006);
  SensorOverrides same;  // the same model keeps the other coefficients
  same.camera.distortion_model = "fisheye";
  same.camera.k3 = -0.01;
  apply_sensor_overrides(same, "c.yaml", calib);
  EXPECT_EQ(calib.camera.k2, 0.04);
  EXPECT_EQ(calib.camera.k3, -0.01);
  SensorOverrides bad;
  bad.camera.p1 = 0.001;  // p1 is radtan's
  EXPECT_THROW(apply_sensor_overrides(bad, "c.yaml", calib), InputError);
  bad.camera.p1 = kUnset;
  bad.camera.distortion_model = "omni";
  EXPECT_THROW(apply_sensor_overrides(bad, "c.yaml", calib), InputError);
  SensorOverrides radtan_k4;
  radtan_k4.camera.distortion_model = "radtan";
  radtan_k4.camera.k4 = 0.1;
  EXPECT_THROW(apply_sensor_overrides(radtan_k4, "c.yaml", calib), InputError);
  SensorOverrides folds;  // r (1 − 0.9 r²) turns back at r_d = 0.4, inside this image
  folds.camera.distortion_model = "plumb_bob";
  folds.camera.k1 = -0.9;
  EXPECT_THROW(apply_sensor_overrides(folds, "c.yaml", calib), InputError);
  // The keys are in the schema (an unknown one would be an error).
  EXPECT_EQ(config_error("sensors:\n  camera:\n    distortion_model: equidistant\n    k3: 0.1\n    k4: 0.2\n"), "");
}

struct FakeEstimatorOptions {
  int max_features = 150;  ///< count
  double sigma_px = 1.0;   ///< pixels
  template <class V>
  void visit(V& v) {
    v("max_features", max_features, "features kept per frame");
    v("sigma_px", sigma_px, "pixel noise, px");
  }
};

TEST(Config, EstimatorSectionBindsLater) {
  const TempDir dir;
  const std::string f =
      dir.file("c.yaml", "dataset:\n  format: tum\nestimator:\n  max_features: 90\n  sigmaa: 2\n");
  const Config c = load_config(f);
  FakeEstimatorOptions opts;
  try {
    load_estimator_options(c, opts);
    FAIL() << "unknown estimator key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ":5: unknown key 'estimator.sigmaa'"),
              std::string::npos)
        << e.what();
  }
  const std::string g = dir.file("d.yaml", "estimator:\n  max_features: 90\n");
  FakeEstimatorOptions ok;
  load_estimator_options(load_config(g), ok);
  EXPECT_EQ(ok.max_features, 90);
  EXPECT_EQ(ok.sigma_px, 1.0);
  FakeEstimatorOptions none;
  load_estimator_options(Config{}, none);
  EXPECT_EQ(none.max_features, 150);
}

}  // namespace
}  // namespace pgdvio

namespace pgdvio {
namespace {

// docs/config.md documents every key the loader accepts.
TEST(Config, EveryKeyIsDocumented) {
  std::ifstream in(std::string(PGDVIO_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const OptionField& f : list_options(Config{})) {
    EXPECT_NE(doc.find("`" + f.path + "`"), std::string::npos) << f.path << " not in docs/config.md";
  }
}

}  // namespace
}  // namespace pgdvio

namespace pgdvio {
namespace {

TEST(Config, WrittenYamlLoadsBackToTheSameValues) {
  const TempDir dir;
  for (const char* name : {"cid_sims", "vcu_rvi", "tum_fr1", "tum_fr2", "sim"}) {
    SCOPED_TRACE(name);
    Config c = load_config(std::string(PGDVIO_SOURCE_DIR) + "/config/" + name + ".yaml");
    c.estimator = YAML::Load("max_features: 120\nplanes:\n  min_area: 0.25\n");
    const std::string written = dir.file(std::string(name) + ".yaml", config_to_yaml(c));
    const Config back = load_config(written);
    const auto a = list_options(c), b = list_options(back);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].path;
    EXPECT_EQ(back.estimator["planes"]["min_area"].as<double>(), 0.25);
  }
  EXPECT_EQ(option_value_text(0.02), "0.02");
  EXPECT_EQ(option_value_text(1000.0), "1000.0");
  EXPECT_EQ(option_value_text(-9.81), "-9.81");
}

}  // namespace
}  // namespace pgdvio
