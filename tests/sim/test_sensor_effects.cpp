// The real-sensor effects of docs/simulator.md ("Sensor effects"), each measured in the rendered
// output under a known motion, and each off in the exact (default) preset.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numbers>
#include <sstream>

#include "pgdvio/sim/capture.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/sensor_presets.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/sim/writer.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 320, kH = 240;

/// The test room at 320x240 with `sensors` (a YAML mapping body).
Simulation room(const std::string& sensors, double duration = 2.0, const std::string& kind = "wheeled") {
  SimulationOverrides o;
  o.width = kW;
  o.height = kH;
  o.duration = duration;
  return Simulation(parse_scene(testing::room_yaml(kind, "sensors: " + sensors + "\n"), "room.yaml"), o);
}

/// A camera at scene point (2, 3, 0.6) turning at a constant yaw rate ω (rad/s) about the
/// vertical, facing +x (the cabinet, 2 m away) at t = t_mid. B-splines reproduce linear
/// functions, so the yaw is exactly linear in time.
Trajectory yaw_trajectory(const Simulation& sim, double omega, Timestamp t0, double t_mid) {
  const double dt = 0.05;
  std::vector<Eigen::Vector3d> pos, ypr;
  const Eigen::Vector3d p = Eigen::Vector3d(2.0, 3.0, 0.6) - sim.origin_shift();
  for (int k = 0; k < 40; ++k) {
    pos.push_back(p);
    ypr.emplace_back(omega * ((k - 1) * dt - t_mid), 0.0, 0.0);
  }
  return Trajectory::from_euler(UniformBSpline<3>(pos, 0.0, dt), UniformBSpline<3>(ypr, 0.0, dt), t0);
}

constexpr Timestamp kT0 = 1'000'000'000;
constexpr double kMid = 0.9;  // s after kT0: the camera faces +x
const Timestamp kTmid = kT0 + seconds_to_ns(kMid);

/// Column (sub-pixel: between the last background and the first foreground pixel) where row y
/// of a depth image first drops below `near` from the left, or NaN.
double edge_column(const cv::Mat& depth, int y, float near, int x_from = 0) {
  for (int x = std::max(1, x_from); x < depth.cols; ++x) {
    const float a = depth.at<float>(y, x - 1), b = depth.at<float>(y, x);
    if (b > 0.0f && b < near && (a == 0.0f || a > near)) return x - 0.5;
  }
  return std::nan("");
}

/// Image column of the cabinet's left vertical edge (scene x = 4, y = 3.5) for a pose.
double predicted_edge(const Simulation& sim, const CameraModel& cam, const CameraMotion& m) {
  const Eigen::Vector3d P = Eigen::Vector3d(4.0, 3.5, 0.6) - sim.origin_shift();
  const Eigen::Vector3d pc = m.R_CtoG.transpose() * (P - m.p_CinG);
  return cam.fx * pc.x() / pc.z() + cam.cx;
}

/// Least-squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) { mx += x[i] / x.size(); my += y[i] / y.size(); }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) { sxy += (x[i] - mx) * (y[i] - my); sxx += (x[i] - mx) * (x[i] - mx); }
  return sxy / sxx;
}

CameraMotion facing_cabinet(const Simulation& sim) {
  const Trajectory tr = yaw_trajectory(sim, 0.0, kT0, kMid);
  return tr.camera_at(kTmid);
}

// ---- presets and parsing -------------------------------------------------------------------

TEST(SensorPresets, ExactIsTheDefaultAndEveryEffectIsOff) {
  const SensorOptions s = *sensor_preset("exact");
  EXPECT_EQ(s.camera.readout_time, 0.0);
  EXPECT_EQ(s.camera.exposure_time, 0.0);
  EXPECT_FALSE(s.camera.explicit_distortion());
  EXPECT_EQ(s.depth.time_offset, 0.0);
  EXPECT_EQ(s.depth.readout_time, 0.0);
  EXPECT_EQ(s.depth.edge_fattening_px, 0);
  EXPECT_EQ(s.depth.dark_threshold, 0.0);
  EXPECT_EQ(s.depth.disparity_step, 0.0);
  EXPECT_EQ(s.color.gain_drift, 0.0);
  EXPECT_EQ(s.color.wb_red, 1.0);
  EXPECT_EQ(s.color.wb_blue, 1.0);
  EXPECT_FALSE(s.imu.has_axis_errors());
  const Scene plain = parse_scene(testing::room_yaml(), "room.yaml");
  EXPECT_EQ(plain.sensors.camera.readout_time, 0.0);
  EXPECT_FALSE(plain.sensors.imu.has_axis_errors());
}

TEST(SensorPresets, ScenesSelectPresetsAndExplicitKeysOverrideThem) {
  const Scene a = parse_scene(testing::room_yaml("wheeled", "sensors: kinect_v1\n"), "a.yaml");
  EXPECT_DOUBLE_EQ(a.sensors.camera.readout_time, 0.030);
  EXPECT_DOUBLE_EQ(a.sensors.depth.time_offset, 0.012);
  EXPECT_DOUBLE_EQ(a.sensors.camera.fx, 517.3);
  const Scene b = parse_scene(
      testing::room_yaml("wheeled", "sensors: {preset: kinect_v1, camera: {readout_time: 0.01}, imu: consumer_mems}\n"),
      "b.yaml");
  EXPECT_DOUBLE_EQ(b.sensors.camera.readout_time, 0.01);
  EXPECT_DOUBLE_EQ(b.sensors.camera.exposure_time, 0.015);  // still the preset's
  EXPECT_DOUBLE_EQ(b.sensors.imu.accel_noise, imu_preset("consumer_mems")->accel_noise);
  const Scene c = parse_scene(testing::room_yaml("wheeled", "sensors: {imu: {preset: consumer_mems, gyro_noise: 1e-3}}\n"), "c.yaml");
  EXPECT_DOUBLE_EQ(c.sensors.imu.gyro_noise, 1e-3);
  EXPECT_DOUBLE_EQ(c.sensors.imu.gyro_scale_sigma, 0.01);
  EXPECT_EQ(c.sensors.camera.readout_time, 0.0);
  // A preset given by the caller (pgdvio simulate --sensors) replaces the file's; keys still apply.
  const Scene d = parse_scene(testing::room_yaml("wheeled", "sensors: {preset: kinect_v1, depth: {time_offset: 0.005}}\n"),
                              "d.yaml", "realsense_d455");
  EXPECT_EQ(d.sensors.camera.readout_time, 0.0);
  EXPECT_TRUE(d.sensors.camera.distortion);
  EXPECT_DOUBLE_EQ(d.sensors.depth.time_offset, 0.005);
  try {
    parse_scene(testing::room_yaml("wheeled", "sensors: {preset: kinect_v2}\n"), "e.yaml");
    FAIL() << "unknown preset accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.preset: unknown sensor preset 'kinect_v2'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene(testing::room_yaml("wheeled", "sensors: {imu: mems}\n"), "f.yaml"), InputError);
  EXPECT_THROW(parse_scene(testing::room_yaml("wheeled", "sensors: {camera: {distortion: true, k1: 0.1}}\n"), "g.yaml"),
               InputError);
}

TEST(SensorPresets, ExactCaptureIsOneRender) {
  const Simulation sim = room("{}");
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
  for (std::size_t k : {0ul, 20ul}) {
    const CameraMotion m = sim.camera_at_frame(k);
    const RenderedFrame a = r.render(m.R_CtoG, m.p_CinG, k, true);
    const RenderedFrame b = capture_frame(sim, r, k, true);
    EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
    EXPECT_EQ(sim.depth_stamp(k), sim.frame_stamp(k));
  }
}

// ---- rolling shutter -----------------------------------------------------------------------

/// Edge column per row of the cabinet under a yaw rate, and the prediction from the pose of
/// each row's time t0 + y · readout / height.
void check_rolling_shutter(double readout) {
  const double omega = 2.0;  // rad/s
  const Simulation sim = room("{depth: {noise: false}, color: {pixel_noise: 0}}");
  const CameraModel& cam = sim.true_calibration().camera;
  const Renderer r(sim.geometry(), cam, sim.scene().sensors, 3);
  const Trajectory tr = yaw_trajectory(sim, omega, kT0, kMid);
  const RenderedFrame f = r.render_rows(row_band_poses(tr, kTmid, readout, kH, 1), 1, 0, RenderOutput::kDepth, true);
  std::vector<double> rows, cols, predicted;
  // Rows where the cabinet (2 m) stands in front of the far wall or the floor beyond 2.5 m.
  for (int y = 70; y < 150; ++y) {
    const double c = edge_column(f.depth_true, y, 2.5f);
    ASSERT_FALSE(std::isnan(c)) << y;
    const double p = predicted_edge(sim, cam, tr.camera_at(kTmid + seconds_to_ns(y * readout / kH)));
    EXPECT_NEAR(c, p, 0.75) << "row " << y;
    rows.push_back(y);
    cols.push_back(c);
    predicted.push_back(p);
  }
  const double measured = slope(rows, cols), expected = slope(rows, predicted);
  std::printf("readout %.3f s: edge slope %.5f px/row measured, %.5f predicted\n", readout, measured, expected);
  if (readout == 0.0) {
    EXPECT_NEAR(measured, 0.0, 1e-3);
  } else {
    // about −fx ω readout / height = −193 · 2 · 0.03 / 240 = −0.048 px per row
    EXPECT_GT(std::abs(expected), 0.04);
    EXPECT_NEAR(measured, expected, 0.05 * std::abs(expected));
  }
}

TEST(RollingShutter, EdgeShiftsLinearlyWithTheRow) { check_rolling_shutter(0.030); }
TEST(RollingShutter, GlobalShutterEdgeIsStraight) { check_rolling_shutter(0.0); }

TEST(RollingShutter, CaptureFrameExposesRowsAtTheirOwnTimes) {
  // End to end: capture_frame's rows are the rows of global-shutter renders at t0 + y readout / h.
  const Simulation sim = room("{camera: {readout_time: 0.03, rows_per_band: 12}, depth: {readout_time: 0.03}}", 6.0);
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
  const std::size_t k = 150;
  const RenderedFrame f = capture_frame(sim, r, k);
  for (int band : {0, 7, 19}) {
    const double mid = band * 12 + 5.5;
    const CameraMotion m = sim.trajectory().camera_at(sim.frame_capture_time(k) + seconds_to_ns(mid * 0.03 / kH));
    const RenderedFrame g = r.render(m.R_CtoG, m.p_CinG, k);
    const cv::Rect rows(0, band * 12, kW, 12);
    EXPECT_EQ(cv::norm(f.color(rows), g.color(rows), cv::NORM_INF), 0.0) << band;
  }
}

// ---- motion blur ---------------------------------------------------------------------------

/// Horizontal box filter of width w pixels (fractional end taps), centred.
cv::Mat box_blur(const cv::Mat& grey, double w) {
  if (w < 1e-6) return grey.clone();
  const int half = static_cast<int>(std::ceil(0.5 * w));
  cv::Mat k(1, 2 * half + 1, CV_32F, cv::Scalar(0));
  for (int i = -half; i <= half; ++i) {
    const double a = std::max(i - 0.5, -0.5 * w), b = std::min(i + 0.5, 0.5 * w);
    k.at<float>(0, i + half) = static_cast<float>(std::max(0.0, b - a) / w);
  }
  cv::Mat out;
  cv::filter2D(grey, out, CV_32F, k);
  return out;
}

/// The box width that best turns `sharp` into `blurred` in the image centre.
double blur_width(const cv::Mat& sharp, const cv::Mat& blurred) {
  cv::Mat s, b;
  cv::cvtColor(sharp, s, cv::COLOR_BGR2GRAY);
  cv::cvtColor(blurred, b, cv::COLOR_BGR2GRAY);
  s.convertTo(s, CV_32F);
  b.convertTo(b, CV_32F);
  const cv::Rect centre(kW / 2 - 60, 40, 120, 160);
  double best = 0.0, best_err = 1e300;
  for (double w = 0.0; w <= 24.0; w += 0.1) {
    const double err = cv::norm(box_blur(s, w)(centre), b(centre), cv::NORM_L2SQR);
    if (err < best_err) { best_err = err; best = w; }
  }
  return best;
}

void check_blur(double exposure) {
  const double omega = 2.0;
  const Simulation sim = room("{camera: {exposure_time: " + std::to_string(exposure) +
                              ", blur_samples: 32}, color: {pixel_noise: 0}}");
  const CameraModel& cam = sim.true_calibration().camera;
  const Renderer r(sim.geometry(), cam, sim.scene().sensors, 3);
  const Trajectory tr = yaw_trajectory(sim, omega, kT0, kMid);
  const RenderedFrame sharp = r.render(tr.camera_at(kTmid).R_CtoG, tr.camera_at(kTmid).p_CinG, 0);
  const RenderedFrame blurred = capture(tr, r, sim.scene().sensors, kTmid, kTmid, 0);
  const double w = blur_width(sharp.color, blurred.color);
  // A pure rotation smears every point by fx ω T (1 + x²) pixels: ~ 193 · 2 · 0.03 = 11.6 px.
  const double expected = cam.fx * omega * exposure;
  std::printf("exposure %.3f s at %.1f rad/s: blur width %.2f px measured, fx w T = %.2f px\n", exposure, omega, w, expected);
  if (exposure == 0.0) {
    EXPECT_LT(w, 0.3);
  } else {
    EXPECT_NEAR(w, expected, 0.08 * expected) << "expected " << expected;
  }
}

TEST(MotionBlur, EdgeSpreadsOverTheDistanceTravelledInTheExposure) { check_blur(0.03); }
TEST(MotionBlur, ShorterExposureSmearsLess) { check_blur(0.012); }
TEST(MotionBlur, NoExposureNoBlur) { check_blur(0.0); }

// ---- depth-colour offset -------------------------------------------------------------------

TEST(DepthColourOffset, DepthEdgeLagsTheColourEdgeByTheOffset) {
  const double omega = 2.0, offset = 0.012;
  const Simulation sim = room("{depth: {noise: false, time_offset: 0.012}, color: {pixel_noise: 0}}");
  const CameraModel& cam = sim.true_calibration().camera;
  const Renderer r(sim.geometry(), cam, sim.scene().sensors, 3);
  const Trajectory tr = yaw_trajectory(sim, omega, kT0, kMid);
  const Timestamp t_depth = kTmid + seconds_to_ns(offset);
  const RenderedFrame f = capture(tr, r, sim.scene().sensors, kTmid, t_depth, 0);
  // The colour edge: where the grey level steps across the cabinet's edge, found as the
  // column of the largest horizontal gradient near the edge of a global render at the colour time.
  const RenderedFrame at_color = r.render(tr.camera_at(kTmid).R_CtoG, tr.camera_at(kTmid).p_CinG, 0, true);
  cv::Mat grey;
  cv::cvtColor(f.color, grey, cv::COLOR_BGR2GRAY);
  std::vector<double> shifts;
  // Rows where the light far wall stands behind the cabinet's (wooden) edge.
  for (int y = 70; y < 132; ++y) {
    const double truth_c = edge_column(at_color.depth_true, y, 2.5f);
    int best = -1, best_g = 0;
    for (int x = static_cast<int>(truth_c) - 3; x <= static_cast<int>(truth_c) + 3; ++x) {
      const int g = std::abs(grey.at<std::uint8_t>(y, x + 1) - grey.at<std::uint8_t>(y, x));
      if (g > best_g) { best_g = g; best = x; }
    }
    if (best_g < 15) continue;  // a dark patch of the wall: no colour edge in this row
    const double color_edge = best + 0.5;
    const double depth_edge = edge_column(f.depth, y, 2.5f);
    shifts.push_back(depth_edge - color_edge);
  }
  ASSERT_GE(shifts.size(), 30u);
  std::sort(shifts.begin(), shifts.end());
  const double measured = shifts[shifts.size() / 2];
  const double expected = predicted_edge(sim, cam, tr.camera_at(t_depth)) - predicted_edge(sim, cam, tr.camera_at(kTmid));
  std::printf("depth offset %.3f s at %.1f rad/s: depth edge - colour edge %.2f px (median of %zu rows), predicted %.2f px\n",
              offset, omega, measured, shifts.size(), expected);
  EXPECT_GT(std::abs(expected), 4.0);  // fx ω offset = 193 · 2 · 0.012 = 4.6 px
  EXPECT_NEAR(measured, expected, 0.6);
}

TEST(DepthColourOffset, WriterStampsDepthFilesAtTheDepthTime) {
  SimulationOverrides o;
  o.width = 80;
  o.height = 60;
  o.duration = 0.5;
  const Simulation sim(parse_scene(testing::room_yaml("wheeled", "sensors: {depth: {time_offset: 0.012}}\n"), "r.yaml"), o);
  const fs::path dir = fs::path(PGDVIO_BINARY_DIR) / "test_sim_out" / "depth_offset";
  fs::remove_all(dir);
  write_cid_sims(sim, dir.string());
  std::ifstream in(dir / "associations.txt");
  std::string tc, c, td, d;
  int n = 0;
  while (in >> tc >> c >> td >> d) {
    EXPECT_NEAR(std::stod(td) - std::stod(tc), 0.012, 1e-6);
    EXPECT_EQ(d, "depth/" + td + ".png");
    EXPECT_TRUE(fs::exists(dir / d));
    ++n;
  }
  EXPECT_EQ(n, static_cast<int>(sim.frame_count()));
}

// ---- lens distortion -----------------------------------------------------------------------

/// Bilinear interpolation of a CV_32F image at (x, y).
double bilinear(const cv::Mat& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  return (1 - fy) * ((1 - fx) * m.at<float>(y0, x0) + fx * m.at<float>(y0, x0 + 1)) +
         fy * ((1 - fx) * m.at<float>(y0 + 1, x0) + fx * m.at<float>(y0 + 1, x0 + 1));
}

/// OpenCV's pixel of a point in {C}: cv::projectPoints (radtan) or cv::fisheye::projectPoints.
using OpenCvProjection = cv::Point2d (*)(const Eigen::Vector3d& p_C, const cv::Mat& K, const cv::Mat& dist);

cv::Point2d opencv_radtan(const Eigen::Vector3d& pc, const cv::Mat& K, const cv::Mat& dist) {
  std::vector<cv::Point3d> obj{{pc.x(), pc.y(), pc.z()}};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Mat::zeros(3, 1, CV_64F), cv::Mat::zeros(3, 1, CV_64F), K, dist, img);
  return img[0];
}

cv::Point2d opencv_fisheye(const Eigen::Vector3d& pc, const cv::Mat& K, const cv::Mat& dist) {
  std::vector<cv::Point3d> obj{{pc.x(), pc.y(), pc.z()}};
  std::vector<cv::Point2d> img;
  cv::fisheye::projectPoints(obj, img, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist);
  return img[0];
}

void check_distortion(const std::string& coefficients, const cv::Mat& dist, double max_radius,
                      OpenCvProjection project = opencv_radtan) {
  const Simulation sim = room("{camera: {" + coefficients + "}, depth: {noise: false}}");
  const CameraModel& cam = sim.true_calibration().camera;
  const Renderer r(sim.geometry(), cam, sim.scene().sensors, 3);
  // Look down at the floor with a roll, so the floor's depth varies along rows and columns:
  // a point's rendered depth then pins down both pixel coordinates.
  const CameraMotion m0 = facing_cabinet(sim);
  const Eigen::Matrix3d R_CtoG = m0.R_CtoG * Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                                 Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p = m0.p_CinG + Eigen::Vector3d(0.0, 0.0, 0.6);
  const RenderedFrame f = r.render(R_CtoG, p, 0, true);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  const int floor_id = 0;
  ASSERT_EQ(sim.geometry().planes()[floor_id].kind, "floor");
  int checked = 0;
  double max_shift = 0.0, max_err = 0.0, max_err_pinhole = 0.0;
  for (double fwd = 0.6; fwd < 3.0; fwd += 0.15)
    for (double side = -2.0; side <= 2.0; side += 0.2) {
      const Eigen::Vector3d P(p.x() + fwd, p.y() + side, sim.geometry().floor_z());
      const Eigen::Vector3d pc = R_CtoG.transpose() * (P - p);
      if (pc.z() < 0.3 || std::hypot(pc.x() / pc.z(), pc.y() / pc.z()) > max_radius) continue;
      const cv::Point2d img = project(pc, K, dist);
      const double u = img.x, v = img.y;
      const double up = cam.fx * pc.x() / pc.z() + cam.cx, vp = cam.fy * pc.y() / pc.z() + cam.cy;
      if (u < 2 || v < 2 || u > kW - 3 || v > kH - 3 || up < 2 || vp < 2 || up > kW - 3 || vp > kH - 3) continue;
      bool on_floor = true;
      for (int dy = -1; dy <= 2; ++dy)
        for (int dx = -1; dx <= 2; ++dx)
          on_floor = on_floor && f.plane_id.at<int>(static_cast<int>(v) + dy, static_cast<int>(u) + dx) == floor_id &&
                     f.plane_id.at<int>(static_cast<int>(vp) + dy, static_cast<int>(up) + dx) == floor_id;
      if (!on_floor) continue;
      max_err = std::max(max_err, std::abs(bilinear(f.depth_true, u, v) - pc.z()) / pc.z());
      max_err_pinhole = std::max(max_err_pinhole, std::abs(bilinear(f.depth_true, up, vp) - pc.z()) / pc.z());
      max_shift = std::max(max_shift, std::hypot(u - up, v - vp));
      ++checked;
    }
  EXPECT_GE(checked, 40);
  // The depth at OpenCV's pixel is the point's depth (to the interpolation error, < 0.05 %);
  // at the pinhole pixel it is not.
  EXPECT_LT(max_err, 5e-4);
  EXPECT_GT(max_shift, 4.0);
  EXPECT_GT(max_err_pinhole, 10 * max_err);
  std::printf("%d floor points: OpenCV pixel depth error %.2e (relative), distortion moves them up to %.1f px, "
              "pinhole pixel depth error %.2e\n", checked, max_err, max_shift, max_err_pinhole);
}

TEST(Distortion, ARenderedPointLandsAtOpenCvsDistortedPixel) {
  // TUM fr1's plumb_bob lens, k3 included, over the whole image.
  check_distortion("k1: 0.2624, k2: -0.9531, p1: -0.0054, p2: 0.0026, k3: 1.1633",
                   (cv::Mat_<double>(1, 5) << 0.2624, -0.9531, -0.0054, 0.0026, 1.1633), 10.0);
}

TEST(Distortion, EquidistantLensMatchesOpenCvFisheye) {
  check_distortion("distortion_model: equidistant, k1: 0.08, k2: -0.02, k3: 0.004, k4: -0.001",
                   (cv::Mat_<double>(1, 4) << 0.08, -0.02, 0.004, -0.001), 10.0, opencv_fisheye);
}

TEST(Distortion, ALensThatFoldsInsideTheImageIsRejected) {
  // fr1's coefficients without k3: r (1 + k1 r² + k2 r⁴) stops growing at r = 0.74, inside the image.
  EXPECT_THROW(parse_scene(testing::room_yaml("wheeled", "sensors: {camera: {k1: 0.2624, k2: -0.9531}}\n"), "r.yaml"),
               InputError);
}

// ---- depth artefacts -----------------------------------------------------------------------

TEST(DepthArtefacts, DisparityQuantizationStepGrowsWithRangeSquared) {
  for (double c : {0.0, 0.00285}) {
    const Simulation sim = room("{depth: {noise: false, disparity_step: " + std::to_string(c) + "}}");
    const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
    // Look down the room along +x with a downward pitch: the floor spans 1..6 m.
    const CameraMotion m = facing_cabinet(sim);
    // Yaw and roll as well, so depth varies along rows and columns (every millimetre level occurs).
    const Eigen::Matrix3d R = m.R_CtoG * Eigen::AngleAxisd(-0.25, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                              Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                              Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d p = m.p_CinG + Eigen::Vector3d(-1.5, 0.4, 0.8);
    const RenderedFrame f = r.render(R, p, 0);
    std::vector<float> values;
    for (int i = 0; i < f.depth.rows * f.depth.cols; ++i)
      if (f.depth.ptr<float>()[i] > 0.0f) values.push_back(f.depth.ptr<float>()[i]);
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    std::map<int, std::vector<double>> ratio_by_metre;  // step / (c z²) per metre of range
    std::vector<double> ones;                           // steps below 2 m without disparity steps
    for (std::size_t i = 1; i < values.size(); ++i) {
      const double z = 0.5 * (values[i] + values[i - 1]), step = values[i] - values[i - 1];
      if (c == 0.0) {
        // Only the 1 mm of the PNG: every step is a whole number of millimetres.
        EXPECT_NEAR(step * 1000.0, std::round(step * 1000.0), 0.01) << z;
        if (z < 2.0) ones.push_back(step);
      } else if (c * z * z > 0.005) {
        ratio_by_metre[static_cast<int>(z)].push_back(step / (c * z * z));
      }
    }
    if (c == 0.0) {
      ASSERT_GT(ones.size(), 100u);
      std::sort(ones.begin(), ones.end());
      EXPECT_NEAR(ones[ones.size() / 2], 0.001, 1e-5);
      continue;
    }
    ASSERT_GE(ratio_by_metre.size(), 3u);
    for (auto& [metre, r] : ratio_by_metre) {
      std::sort(r.begin(), r.end());
      EXPECT_NEAR(r[r.size() / 2], 1.0, 0.05) << "at " << metre << " m (" << r.size() << " steps)";
      std::printf("%d-%d m: median step / (c z^2) = %.3f over %zu steps\n", metre, metre + 1, r[r.size() / 2], r.size());
    }
  }
}

TEST(DepthArtefacts, EdgeFatteningWidensTheForegroundByThePixelsGiven) {
  for (int px : {0, 3}) {
    const Simulation sim = room("{depth: {noise: false, edge_fattening_px: " + std::to_string(px) + "}}");
    const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
    const CameraMotion m = facing_cabinet(sim);
    const RenderedFrame f = r.render(m.R_CtoG, m.p_CinG, 0, true);
    double grown = 0.0;
    int rows = 0;
    for (int y = 80; y < 170; ++y) {  // the cabinet's rows
      int fg_true = 0, fg_meas = 0;
      for (int x = 0; x < kW; ++x) {
        const float zt = f.depth_true.at<float>(y, x), z = f.depth.at<float>(y, x);
        fg_true += zt > 0.0f && zt < 2.2f;
        fg_meas += z > 0.0f && z < 2.2f;
      }
      grown += fg_meas - fg_true;
      ++rows;
    }
    // Both vertical edges of the cabinet grow by px pixels each.
    EXPECT_NEAR(grown / rows, 2.0 * px, 0.1) << px;
    std::printf("edge_fattening_px %d: foreground %.2f px wider per row\n", px, grown / rows);
  }
}

TEST(DepthArtefacts, DarkSurfacesLoseDepth) {
  for (double prob : {0.0, 0.8}) {
    const Simulation sim = room("{depth: {noise: false, dark_threshold: 90, dark_hole_prob: " + std::to_string(prob) +
                                "}, color: {pixel_noise: 0}}");
    const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
    const CameraMotion m = facing_cabinet(sim);
    const RenderedFrame f = r.render(m.R_CtoG, m.p_CinG, 0, true);
    int dark = 0, dark_holes = 0, bright = 0, bright_holes = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const float zt = f.depth_true.at<float>(y, x);
        if (zt < 0.4f || zt > 5.5f) continue;
        const cv::Vec3b c = f.color.at<cv::Vec3b>(y, x);
        const bool is_dark = c[0] + c[1] + c[2] < 3 * 90;
        const bool hole = f.depth.at<float>(y, x) == 0.0f;
        (is_dark ? dark : bright) += 1;
        (is_dark ? dark_holes : bright_holes) += hole;
      }
    ASSERT_GT(dark, 2000);
    ASSERT_GT(bright, 2000);
    EXPECT_NEAR(static_cast<double>(dark_holes) / dark, prob, 0.03);
    std::printf("dark_hole_prob %.1f: holes on %.3f of %d dark pixels, %d of %d bright\n", prob,
                static_cast<double>(dark_holes) / dark, dark, bright_holes, bright);
    EXPECT_EQ(bright_holes, 0);
  }
}

// ---- exposure and white balance ------------------------------------------------------------

TEST(Exposure, WhiteBalanceScalesTheChannels) {
  const Simulation base = room("{color: {pixel_noise: 0}}");
  const Simulation wb = room("{color: {pixel_noise: 0, wb_red: 1.15, wb_blue: 0.8}}");
  const CameraMotion m = facing_cabinet(base);
  const Renderer ra(base.geometry(), base.true_calibration().camera, base.scene().sensors, 3);
  const Renderer rb(wb.geometry(), wb.true_calibration().camera, wb.scene().sensors, 3);
  const cv::Scalar a = cv::mean(ra.render(m.R_CtoG, m.p_CinG, 5).color);
  const cv::Scalar b = cv::mean(rb.render(m.R_CtoG, m.p_CinG, 5).color);
  EXPECT_NEAR(b[0] / a[0], 0.8, 0.01);
  EXPECT_NEAR(b[1] / a[1], 1.0, 1e-9);
  EXPECT_NEAR(b[2] / a[2], 1.15, 0.015);  // a little clipping at 255
}

TEST(Exposure, GainDriftsSlowlyWithTheGivenAmplitude) {
  const Simulation base = room("{color: {pixel_noise: 0}}");
  const Simulation drift = room("{color: {pixel_noise: 0, gain_drift: 0.15, wb_drift: 0.05}}");
  const Renderer ra(base.geometry(), base.true_calibration().camera, base.scene().sensors, 3);
  const Renderer rb(drift.geometry(), drift.true_calibration().camera, drift.scene().sensors, 3);
  double lo = 1e9, hi = -1e9, max_step = 0.0, prev = 0.0;
  for (std::size_t k = 0; k < 1500; k += 30) {  // 50 s at 30 Hz, one sample a second
    const Eigen::Vector3d ga = ra.color_gains(k), gb = rb.color_gains(k);
    const double g = gb(1) / ga(1);
    lo = std::min(lo, g);
    hi = std::max(hi, g);
    if (k > 0) max_step = std::max(max_step, std::abs(g - prev));
    prev = g;
  }
  EXPECT_GT(hi - lo, 0.15);  // swings over most of ±15 % in 50 s
  EXPECT_LT(hi, 1.15 + 1e-9);
  EXPECT_GT(lo, 0.85 - 1e-9);
  // Slowly: the drift's fastest rate is 0.15 · 2π (0.6 / 23 s + 0.4 / 8.3 s) = 7 % per second.
  EXPECT_LT(max_step, 0.0705);
  // And the image follows the gain.
  const CameraMotion m = facing_cabinet(base);
  const double ratio = cv::mean(rb.render(m.R_CtoG, m.p_CinG, 600).color)[1] / cv::mean(ra.render(m.R_CtoG, m.p_CinG, 600).color)[1];
  EXPECT_NEAR(ratio, rb.color_gains(600)(1) / ra.color_gains(600)(1), 0.02);
  EXPECT_EQ(ra.color_gains(600)(0), ra.color_gains(600)(1));  // the exact preset has no white balance
}

// ---- IMU scale and misalignment ------------------------------------------------------------

std::vector<std::vector<double>> read_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    rows.push_back(v);
  }
  return rows;
}

TEST(ImuAxes, ScaleAndMisalignmentAreRecoveredFromTheWrittenReadings) {
  SimulationOverrides o;
  o.width = 64;
  o.height = 48;
  o.duration = 6.0;
  const Simulation sim(
      parse_scene(testing::room_yaml("handheld", "sensors: {imu: {preset: consumer_mems, noise: false}}\n"), "r.yaml"), o);
  const fs::path dir = fs::path(PGDVIO_BINARY_DIR) / "test_sim_out" / "imu_axes";
  fs::remove_all(dir);
  write_cid_sims(sim, dir.string());
  ASSERT_TRUE(fs::exists(dir / "imu_axes_true.yaml"));
  const auto imu = read_rows(dir / "imu.txt");
  ASSERT_EQ(imu.size(), sim.imu().size());
  // Least squares M = Σ m tᵀ (Σ t tᵀ)⁻¹ of the readings m against the true rates t.
  Eigen::Matrix3d mg = Eigen::Matrix3d::Zero(), tg = Eigen::Matrix3d::Zero(), ma = mg, ta = mg;
  const SensorCalibration& c = sim.true_calibration();
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const Timestamp t = sim.imu()[i].t;
    const ImuKinematics k = sim.trajectory().imu_at(t, c.R_ItoC, c.p_IinC, c.gravity);
    const Eigen::Vector3d w(imu[i][1], imu[i][2], imu[i][3]), f(imu[i][4], imu[i][5], imu[i][6]);
    mg += w * k.gyro.transpose();
    tg += k.gyro * k.gyro.transpose();
    ma += f * k.accel.transpose();
    ta += k.accel * k.accel.transpose();
  }
  const Eigen::Matrix3d Mg = mg * tg.inverse(), Ma = ma * ta.inverse();
  const ImuAxisErrors& e = sim.imu_axis_errors();
  std::printf("axis matrices recovered from imu.txt: max error gyro %.2e, accel %.2e; largest true error %.4f\n",
              (Mg - e.M_gyro).cwiseAbs().maxCoeff(), (Ma - e.M_accel).cwiseAbs().maxCoeff(),
              (e.M_gyro - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
  EXPECT_LT((Mg - e.M_gyro).cwiseAbs().maxCoeff(), 2e-5) << Mg << "\n" << e.M_gyro;
  EXPECT_LT((Ma - e.M_accel).cwiseAbs().maxCoeff(), 2e-5) << Ma << "\n" << e.M_accel;
  // The errors are of the preset's size (1 % scale, 0.7 % couplings).
  EXPECT_GT((e.M_gyro - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((e.M_gyro - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(ImuAxes, AxisErrorsLeaveTheNoiseStreamUnchanged) {
  SimulationOverrides o;
  o.duration = 3.0;
  const Simulation a(parse_scene(testing::room_yaml("wheeled", ""), "a.yaml"), o);
  const Simulation b(parse_scene(testing::room_yaml("wheeled", "sensors: {imu: {gyro_scale_sigma: 0.02, accel_misalignment_sigma: 0.01}}\n"), "b.yaml"), o);
  ASSERT_EQ(a.imu().size(), b.imu().size());
  const SensorCalibration& c = a.true_calibration();
  const ImuAxisErrors& e = b.imu_axis_errors();
  EXPECT_TRUE(a.imu_axis_errors().identity);
  for (std::size_t i = 0; i < a.imu().size(); i += 7) {
    const ImuKinematics k = a.trajectory().imu_at(a.imu()[i].t, c.R_ItoC, c.p_IinC, c.gravity);
    EXPECT_LT((b.imu()[i].gyro - a.imu()[i].gyro - (e.M_gyro - Eigen::Matrix3d::Identity()) * k.gyro).norm(), 1e-12);
    EXPECT_LT((b.imu()[i].accel - a.imu()[i].accel - (e.M_accel - Eigen::Matrix3d::Identity()) * k.accel).norm(), 1e-12);
  }
}

// ---- area sampling -------------------------------------------------------------------------

/// The room's brick wall (scene y = 0) seen square on from 3.2 m (camera at (2.5, 3.2, 1.3)
/// facing −y): at fx 193 its 1.2 cm mortar is 0.72 px wide and a brick 13 x 4.5 px.
CameraPose facing_brick_wall(const Simulation& sim) {
  CameraPose p;
  p.R_CtoG << -1, 0, 0, 0, 0, -1, 0, -1, 0;  // camera x = −x, y = −z (down), z = −y
  p.p_CinG = Eigen::Vector3d(2.5, 3.2, 1.3) - sim.origin_shift();
  return p;
}

/// The grey image of rows 60-179, columns 60-269 of a render, as float: only the brick wall,
/// and within 125 px of the image centre, where a pixel's footprint (1.66 cm at the centre)
/// stays under the 2.4 cm below which the texture draws the mortar.
cv::Mat wall_grey(const cv::Mat& color) {
  cv::Mat grey, f;
  cv::cvtColor(color(cv::Rect(60, 60, 210, 120)), grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(f, CV_32F);
  return f;
}

/// The wall rendered with the principal point moved by (dx, dy) px: the image moves by (dx, dy).
cv::Mat shifted_render(const Simulation& sim, const SensorOptions& s, double dx, double dy,
                       const Eigen::Vector3d& at_in_scene = {2.5, 3.2, 1.3}) {
  CameraModel cam = sim.true_calibration().camera;
  cam.cx += dx;
  cam.cy += dy;
  const Renderer r(sim.geometry(), cam, s, 3);
  CameraPose p = facing_brick_wall(sim);
  p.p_CinG = at_in_scene - sim.origin_shift();
  return r.render(p.R_CtoG, p.p_CinG, 0).color;
}

constexpr const char* kQuiet = "{color: {pixel_noise: 0}, depth: {noise: false}}";

TEST(AreaSampling, OffInTheExactPresetOnInTheRealCameraPresets) {
  EXPECT_EQ(sensor_preset("exact")->camera.area_samples, 1);
  EXPECT_EQ(parse_scene(testing::room_yaml(), "room.yaml").sensors.camera.area_samples, 1);
  EXPECT_GT(sensor_preset("kinect_v1")->camera.area_samples, 1);
  EXPECT_GT(sensor_preset("realsense_d455")->camera.area_samples, 1);
  EXPECT_THROW(parse_scene(testing::room_yaml("wheeled", "sensors: {camera: {area_samples: 8}}\n"), "a.yaml"), InputError);
  EXPECT_THROW(parse_scene(testing::room_yaml("wheeled", "sensors: {camera: {area_samples: 81}}\n"), "a.yaml"), InputError);
}

/// 64-bit FNV-1a over the bytes of each image, rows in order (a Mat's padding left out).
std::uint64_t image_bytes_fnv1a(std::initializer_list<const cv::Mat*> images) {
  std::uint64_t h = 14695981039346656037ull;
  for (const cv::Mat* m : images)
    for (int y = 0; y < m->rows; ++y) {
      const unsigned char* row = m->ptr<unsigned char>(y);
      for (std::size_t i = 0; i < m->cols * m->elemSize(); ++i) h = (h ^ row[i]) * 1099511628211ull;
    }
  return h;
}

// The exact preset's frames, byte for byte: frames 0 (still) and 40 (driving, 0.33 s into the
// first leg) of the test room at 320x240 with the exact preset's noise on, colour and depth (the
// depth's float bytes), hashed. The README's and docs' simulated figures are measured with the
// exact preset, so a change of its images must be deliberate: any change to the renderer, the
// capture or the noise streams that alters a byte of them fails here. When the change is
// intended, the new value (the test prints it) replaces kExactFrames, in the same commit as the
// figures the change moves, re-measured.
// The value holds across build types: nothing is built with -ffast-math; renderer.cpp is built
// with -O3 -ffp-contract=off in every build type, and its AVX2 clone does the same IEEE
// operations as the baseline one (docs/simulator.md, "Rendering"); the rest is plain IEEE code
// without FMA (no -march), and OpenCV only merges channels here. Release and the sanitizer
// build (RelWithDebInfo, ASan + UBSan) give the same value.
TEST(AreaSampling, ExactPresetFramesAreByteForByteTheStoredOnes) {
  constexpr std::uint64_t kExactFrames = 0xd513cd86301d2dcbull;
  SimulationOverrides o;
  o.width = kW;
  o.height = kH;
  o.duration = 2.0;
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"), o);
  ASSERT_EQ(sim.scene().sensors.camera.area_samples, 1);
  const SimulatedSource source(sim);
  const RgbdFrame still = source.render_frame(0), driving = source.render_frame(40);
  ASSERT_EQ(still.depth.type(), CV_32FC1);
  const std::uint64_t h = image_bytes_fnv1a({&still.color, &still.depth, &driving.color, &driving.depth});
  std::printf("exact preset frames 0 and 40: 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, kExactFrames) << "the exact preset's images changed (see the comment above)";
}

// The box filter over the pixel, measured: the mean of 8 x 8 point-sampled renders whose image
// is moved by sub-pixel offsets spread over the pixel is what a sensor integrating light over
// its pixels records. Area sampling must match it; point sampling does not (a mortar line 0.72
// px wide is either drawn at full contrast or missed, so the lines appear, vanish and shift by a
// pixel as the camera moves).
TEST(AreaSampling, BrickWallMatchesTheMeanOfSubPixelShiftedRenders) {
  const Simulation sim = room(kQuiet);
  const SensorOptions point = sim.scene().sensors;
  cv::Mat reference = cv::Mat::zeros(120, 210, CV_32F);
  const int k = 8;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      reference += wall_grey(shifted_render(sim, point, (i + 0.5) / k - 0.5, (j + 0.5) / k - 0.5)) / (k * k);
  const double contrast = cv::norm(wall_grey(shifted_render(sim, point, 0, 0)), reference, cv::NORM_L1) / reference.total();
  std::printf("point sampled: mean |error| %.2f grey levels against the box filter\n", contrast);
  EXPECT_GT(contrast, 5.0);
  double err[3];
  const int samples[3] = {4, 16, 64};
  for (int m = 0; m < 3; ++m) {
    SensorOptions area = point;
    area.camera.area_samples = samples[m];
    const cv::Mat a = wall_grey(shifted_render(sim, area, 0, 0));
    err[m] = cv::norm(a, reference, cv::NORM_L1) / reference.total();
    double lo, hi;
    cv::minMaxLoc(cv::abs(a - reference), &lo, &hi);
    std::printf("area_samples %d: mean |error| %.2f, largest %.1f grey levels\n", samples[m], err[m], hi);
  }
  // 4 samples (the presets') take point sampling's error down by more than 2/3 and 16 by more
  // than 4/5; more samples come closer (the rest is the reference's own 64 samples and its
  // 8-bit renders).
  EXPECT_LT(err[0], 0.3 * contrast);
  EXPECT_LT(err[1], 0.2 * contrast);
  EXPECT_LT(err[1], err[0]);
  EXPECT_LT(err[2], err[1]);
}

// The same on the curved side of the pillar (cylinders sample along their tangent plane), seen
// from 1.15 m: its 3 cm noise cells are 5 px, so only their edges differ.
TEST(AreaSampling, CylinderMatchesTheMeanOfSubPixelShiftedRenders) {
  const Simulation sim = room(kQuiet);
  const SensorOptions point = sim.scene().sensors;
  SensorOptions area = point;
  area.camera.area_samples = 16;
  const Eigen::Vector3d at(6.5, 4.4, 1.0);
  auto pillar = [](const cv::Mat& color) {
    cv::Mat grey, f;
    cv::cvtColor(color(cv::Rect(135, 40, 50, 160)), grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(f, CV_32F);
    return f;
  };
  cv::Mat reference = cv::Mat::zeros(160, 50, CV_32F);
  const int k = 8;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      reference += pillar(shifted_render(sim, point, (i + 0.5) / k - 0.5, (j + 0.5) / k - 0.5, at)) / (k * k);
  const double e_point = cv::norm(pillar(shifted_render(sim, point, 0, 0, at)), reference, cv::NORM_L1) / reference.total();
  const double e_area = cv::norm(pillar(shifted_render(sim, area, 0, 0, at)), reference, cv::NORM_L1) / reference.total();
  std::printf("pillar: mean |error| against the box filter %.2f point sampled, %.2f with 16 samples\n", e_point, e_area);
  EXPECT_LT(e_area, 0.3 * e_point);
}

// Geometry edges: the crease where the plain wall (scene x = 0) meets the wood floor, and the
// wall's corners, seen from 2.5 m, tilted down 20 deg and rolled 10 deg (so the crease runs
// across the pixel grid). With area sampling a pixel that an edge crosses averages what its
// samples' rays hit, as a sensor integrating light over its pixel does: its grey level must
// match the box filter (the mean of 8 x 8 point-sampled renders moved by sub-pixel offsets),
// and must move with it when the camera moves by a quarter of a pixel. Point sampled, an edge
// pixel shows one surface or the other, so the edge moves a whole pixel at a time.
TEST(AreaSampling, GeometryEdgeMovesSubPixelWithTheCamera) {
  const Simulation sim = room(kQuiet);
  const SensorOptions point = sim.scene().sensors;
  SensorOptions area = point;
  area.camera.area_samples = 16;
  const double tilt = 20.0 * std::numbers::pi / 180.0, roll = 10.0 * std::numbers::pi / 180.0;
  Eigen::Matrix3d facing;  // camera x = +y, y = −z (down), z = −x
  facing << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d R = facing * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p = Eigen::Vector3d(2.5, 3.0, 1.3) - sim.origin_shift();
  auto render = [&](const SensorOptions& s, double dx, double dy, bool truth = false) {
    CameraModel cam = sim.true_calibration().camera;
    cam.cx += dx;
    cam.cy += dy;
    return Renderer(sim.geometry(), cam, s, 3).render(R, p, 0, truth);
  };
  auto grey = [](const cv::Mat& color) {
    cv::Mat g, f;
    cv::cvtColor(color, g, cv::COLOR_BGR2GRAY);
    g.convertTo(f, CV_32F);
    return f;
  };
  // Edge pixels: a neighbour shows another plane (the truth of the unshifted render).
  const cv::Mat id = render(point, 0, 0, true).plane_id;
  cv::Mat edge = cv::Mat::zeros(id.size(), CV_8U);
  for (int y = 1; y + 1 < id.rows; ++y)
    for (int x = 1; x + 1 < id.cols; ++x)
      for (int d = 0; d < 9; ++d)
        if (id.at<int>(y + d / 3 - 1, x + d % 3 - 1) != id.at<int>(y, x)) edge.at<std::uint8_t>(y, x) = 1;
  const int n_edge = cv::countNonZero(edge);
  ASSERT_GT(n_edge, 200);  // the crease crosses the view
  const double shifts[2] = {0.0, 0.25};
  cv::Mat ref[2], pt[2], ar[2];
  for (int m = 0; m < 2; ++m) {
    ref[m] = cv::Mat::zeros(id.size(), CV_32F);
    const int k = 8;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        ref[m] += grey(render(point, (i + 0.5) / k - 0.5, shifts[m] + (j + 0.5) / k - 0.5).color) / (k * k);
    pt[m] = grey(render(point, 0, shifts[m]).color);
    ar[m] = grey(render(area, 0, shifts[m]).color);
  }
  cv::Mat mask;
  edge.convertTo(mask, CV_32F);
  auto on_edges = [&](const cv::Mat& a) { return cv::sum(cv::abs(a).mul(mask))[0] / n_edge; };
  const double e_point = on_edges(pt[0] - ref[0]), e_area = on_edges(ar[0] - ref[0]);
  // The image moving down by a quarter pixel: how the edge pixels' grey levels change.
  const double moved = on_edges(ref[1] - ref[0]);
  const double d_point = on_edges((pt[1] - pt[0]) - (ref[1] - ref[0]));
  const double d_area = on_edges((ar[1] - ar[0]) - (ref[1] - ref[0]));
  std::printf("%d edge pixels: mean |error| against the box filter %.2f point sampled, %.2f with 16 samples; "
              "moved by 1/4 px: box filter changes by %.2f, error of the change %.2f point sampled, %.2f area\n",
              n_edge, e_point, e_area, moved, d_point, d_area);
  EXPECT_GT(moved, 2.0);  // the crease's contrast is measurable in the output
  EXPECT_LT(e_area, 0.3 * e_point);
  EXPECT_LT(d_area, 0.3 * d_point);
  EXPECT_LT(d_area, 0.3 * moved);
}

// ---- presets end to end --------------------------------------------------------------------

TEST(SensorPresets, KinectFrameRendersWithEveryEffect) {
  SimulationOverrides o;
  o.duration = 5.0;
  const Simulation sim(parse_scene(testing::room_yaml("wheeled", "sensors: kinect_v1\n"), "k.yaml"), o);
  EXPECT_DOUBLE_EQ(sim.true_calibration().camera.k3, 1.1633);
  const SimulatedSource src(sim);
  const RgbdFrame f = src.render_frame(120);
  EXPECT_EQ(f.color.cols, 640);
  EXPECT_EQ(sim.depth_stamp(120) - sim.frame_stamp(120), 12'000'000);
  int valid = 0;
  for (int i = 0; i < f.depth.rows * f.depth.cols; ++i) valid += f.depth.ptr<float>()[i] > 0.0f;
  EXPECT_GT(valid, f.depth.rows * f.depth.cols / 3);
}

}  // namespace
}  // namespace pgdvio::sim
