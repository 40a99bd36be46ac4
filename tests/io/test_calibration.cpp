// Calibration files of the supported datasets, read with cv::FileStorage.
#include <gtest/gtest.h>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/calibration.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

TEST(Calibration, CidSimsFixture) {
  PGDVIO_REQUIRE_SHARED_DATA();
  const CalibrationFile f =
      read_calibration_file(shared_data() + "/calibration/cid_sims_calibration.yaml");
  EXPECT_EQ(f.format, CalibrationFormat::kCidSims);
  const SensorCalibration& c = f.calib;
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_EQ(c.camera.height, 480);
  EXPECT_DOUBLE_EQ(c.camera.fx, 386.52199190267083);
  EXPECT_DOUBLE_EQ(c.camera.cy, 237.40293732598795);
  EXPECT_DOUBLE_EQ(c.camera.k1, -0.04604118637879282);
  EXPECT_DOUBLE_EQ(c.camera.p2, -0.00024723627967045646);
  EXPECT_NEAR(c.R_ItoC(0, 1), 0.00720362, 1e-6);  // re-orthonormalized: tiny change only
  EXPECT_DOUBLE_EQ(c.p_IinC.z(), -0.01595186);
  EXPECT_EQ(c.time_offset, -9764878);
  EXPECT_DOUBLE_EQ(c.imu.gyro_noise, 0.000182936867769);
  EXPECT_DOUBLE_EQ(c.imu.accel_walk, 0.000276384606561);
  EXPECT_EQ(f.depth_scale, 1000.0);
  EXPECT_NEAR((c.R_ItoC * c.R_ItoC.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
}

TEST(Calibration, VcuRviFixtureInvertsBodyTCam0) {
  PGDVIO_REQUIRE_SHARED_DATA();
  const CalibrationFile f =
      read_calibration_file(shared_data() + "/calibration/vcu_rvi_struct_core_v2.yaml");
  EXPECT_EQ(f.format, CalibrationFormat::kVcuRvi);
  const SensorCalibration& c = f.calib;
  EXPECT_DOUBLE_EQ(c.camera.fx, 459.357);
  EXPECT_DOUBLE_EQ(c.camera.cy, 258.998);
  EXPECT_EQ(c.camera.k1, 0.0);
  // body_T_cam0 = [R_CtoI p_CinI]: the camera origin lands at p_CinI in {I}.
  const Eigen::Vector3d p_CinI = -c.R_ItoC.transpose() * c.p_IinC;
  EXPECT_NEAR(p_CinI.x(), -0.00817048, 1e-9);
  EXPECT_NEAR(p_CinI.y(), 0.015075, 1e-9);
  EXPECT_NEAR(p_CinI.z(), -0.0110795, 1e-9);
  EXPECT_NEAR(c.R_ItoC(0, 1), -0.999996, 1e-5);  // (R_CtoI)^T
  EXPECT_EQ(c.time_offset, 0);
  EXPECT_DOUBLE_EQ(c.gravity, 9.81);
  EXPECT_DOUBLE_EQ(c.imu.accel_noise, 0.1);
}

TEST(Calibration, OrbSlamStyleTumFixture) {
  PGDVIO_REQUIRE_SHARED_DATA();
  const CalibrationFile f =
      read_calibration_file(shared_data() + "/tum_fr3_cabinet_keyframes/TUM3.yaml");
  EXPECT_EQ(f.format, CalibrationFormat::kOrbSlam);
  EXPECT_DOUBLE_EQ(f.calib.camera.fy, 539.2);
  EXPECT_EQ(f.depth_scale, 5000.0);
  EXPECT_TRUE(f.calib.R_ItoC.isIdentity());
}

TEST(Calibration, MalformedFilesAreInputErrors) {
  const TempDir dir;
  EXPECT_THROW(read_calibration_file(dir.path() + "/none.yaml"), InputError);
  const std::string garbage = dir.file("g.yaml", "%YAML:1.0\ncam_k: [1, 2\n  ]]: :\n");
  EXPECT_THROW(read_calibration_file(garbage), InputError);
  const std::string unknown = dir.file("u.yaml", "%YAML:1.0\nfoo: 1\n");
  EXPECT_THROW(read_calibration_file(unknown), InputError);
  const std::string short_k = dir.file("k.yaml",
                                       "%YAML:1.0\ncam_width: 640\ncam_height: 480\n"
                                       "cam_k: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n"
                                       "  data: [1., 2., 3.]\n");
  try {
    read_calibration_file(short_k);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam_k"), std::string::npos) << e.what();
  }
  const std::string nonrigid = dir.file(
      "r.yaml",
      "%YAML:1.0\ncam_width: 640\ncam_height: 480\n"
      "cam_k: !!opencv-matrix\n  rows: 4\n  cols: 1\n  dt: d\n  data: [500., 500., 320., 240.]\n"
      "T_ItoC: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: d\n"
      "  data: [2., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.]\n");
  try {
    read_calibration_file(nonrigid);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("T_ItoC is not a rigid"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pgdvio
