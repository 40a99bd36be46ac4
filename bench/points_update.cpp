// Per-frame cost of the point updates (MSCKF with nullspace projection and compression, SLAM
// update and promotion) at the estimator's working size: 11 clones, ~200 tracked features per
// frame, up to 25 SLAM points, extrinsics and time offset estimated online.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/points/point_projection.hpp"
#include "pgdvio/points/point_updater.hpp"

namespace {

using namespace pgdvio;

constexpr double kFrameDt = 1.0 / 30.0;
constexpr int kClones = 11;

// The camera circles inside a cylinder of points, looking outwards, so tracks start and end
// at a steady rate forever.
struct Cylinder {
  SensorCalibration calib;
  std::vector<Vec3> points;
  explicit Cylinder(unsigned seed) {
    calib.camera.fx = calib.camera.fy = 460.0;
    calib.camera.cx = 320.0;
    calib.camera.cy = 240.0;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ua(0.0, 2 * M_PI), uz(-1.5, 1.5), ur(3.0, 5.0);
    for (int i = 0; i < 2500; ++i) {
      const double a = ua(rng), r = ur(rng);
      points.emplace_back(r * std::cos(a), r * std::sin(a), uz(rng));
    }
  }
  // IMU pose at time t: on a circle of radius 1 m, the camera's z pointing outwards.
  void pose(double t, Mat3& R_GtoI, Vec3& p_IinG) const {
    const double a = 0.4 * t;
    p_IinG = Vec3(std::cos(a), std::sin(a), 0.1 * std::sin(t));
    Mat3 R_CtoG;
    R_CtoG.col(2) = Vec3(std::cos(a), std::sin(a), 0.0);
    R_CtoG.col(1) = Vec3(0, 0, -1);
    R_CtoG.col(0) = R_CtoG.col(1).cross(R_CtoG.col(2));
    R_GtoI = (R_CtoG * calib.R_ItoC).transpose();
  }
};

FrameObservations observe(const Cylinder& c, double t, Timestamp stamp, std::mt19937& rng) {
  std::normal_distribution<double> px(0.0, 1.0);
  Mat3 R_GtoI;
  Vec3 p_IinG;
  c.pose(t, R_GtoI, p_IinG);
  const CameraPose cam = camera_pose(R_GtoI, p_IinG, c.calib.R_ItoC, c.calib.p_IinC);
  FrameObservations f;
  f.t = stamp;
  for (size_t i = 0; i < c.points.size() && f.points.size() < 200; ++i) {
    const Vec3 p_C = cam.R_GtoC * (c.points[i] - cam.p_CinG);
    const auto z = c.calib.camera.project(p_C);
    if (!z || !c.calib.camera.in_image(*z)) continue;
    PointObservation o;
    o.id = i;
    o.pixel = *z + Vec2(px(rng), px(rng));
    o.uv_norm = c.calib.camera.undistort(o.pixel);
    o.depth = (i % 3 == 0) ? 0.0 : p_C.z();
    f.points.push_back(o);
  }
  return f;
}

void BM_PointUpdatePerFrame(benchmark::State& bench) {
  const Cylinder c(1);
  StateOptions so;  // extrinsics and time offset online, as the estimator runs by default
  State state(so, c.calib);
  ImuState imu;
  c.pose(0.0, imu.R_GtoI, imu.p_IinG);
  state.set_imu(imu);
  state.set_imu_covariance(Mat15::Identity() * 1e-6);
  PointUpdater updater;
  std::mt19937 rng(2);
  Mat15 Q = Mat15::Identity() * 1e-8;
  long k = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    const double t = k * kFrameDt;
    ImuState next = state.imu();
    c.pose(t, next.R_GtoI, next.p_IinG);  // propagation is not what is measured here
    state.propagate(next, Mat15::Identity(), Q);
    const FrameObservations obs = observe(c, t, k * 33'333'333, rng);
    bench.ResumeTiming();
    state.clone(obs.t);
    std::optional<Timestamp> leaving;
    if (static_cast<int>(state.clones().size()) > kClones) leaving = state.oldest_clone();
    benchmark::DoNotOptimize(updater.update(state, obs, leaving));
    if (leaving) state.marginalize_clone(*leaving);
    ++k;
  }
  bench.counters["slam"] = static_cast<double>(state.points().size());
  bench.counters["dim"] = state.dim();
}
BENCHMARK(BM_PointUpdatePerFrame)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.5);

}  // namespace
