#include "pgdvio/sim/simulation.hpp"

#include <cmath>
#include <numbers>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/core/so3.hpp"
#include "pgdvio/sim/imu_synthesis.hpp"

namespace pgdvio::sim {

namespace {

constexpr Timestamp kStartTime = kNanosPerSecond;  // sequences start at t = 1 s (IMU clock)
constexpr Timestamp kFirstFrameDelay = 100'000'000;  // IMU data precede the first frame by 0.1 s

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d v(n01(rng), n01(rng), n01(rng));
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
}

Scene apply_overrides(Scene s, const SimulationOverrides& o) {
  if (o.seed >= 0) s.seed = static_cast<std::uint64_t>(o.seed);
  if (o.width > 0) s.sensors.camera.width = o.width;
  if (o.height > 0) s.sensors.camera.height = o.height;
  return s;
}

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, const char* stream) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the stream name
  for (const char* c = stream; *c; ++c) h = (h ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  return splitmix64(seed ^ splitmix64(h));
}

SensorCalibration cid_sims_calibration(const SensorOptions& s) {
  SensorCalibration c;
  const CameraOptions& o = s.camera;
  c.camera.width = o.width;
  c.camera.height = o.height;
  const double sx = o.width / 640.0, sy = o.height / 480.0;
  c.camera.fx = o.fx * sx;
  c.camera.fy = o.fy * sy;
  c.camera.cx = (o.cx + 0.5) * sx - 0.5;  // pixel centres scale about the image corner
  c.camera.cy = (o.cy + 0.5) * sy - 0.5;
  if (o.distortion) {
    c.camera.k1 = -0.04604118637879282;
    c.camera.k2 = 0.03505887527496214;
    c.camera.p1 = 0.0001787943036668921;
    c.camera.p2 = -0.00024723627967045646;
  } else if (o.explicit_distortion()) {
    // validate_scene checked the model name and that the lens does not fold inside the image.
    c.camera.distortion = parse_distortion_model(o.distortion_model).value_or(DistortionModel::kRadtan);
    c.camera.k1 = o.k1;
    c.camera.k2 = o.k2;
    c.camera.p1 = o.p1;
    c.camera.p2 = o.p2;
    c.camera.k3 = o.k3;
    c.camera.k4 = o.k4;
  }
  // T_ItoC of cid_sims_calibration.yaml (point from {I} to {C}).
  c.R_ItoC << 0.9999691, 0.00720362, -0.00314765, -0.0071841, 0.99995517, 0.0061682, 0.00319195,
      -0.0061454, 0.99997602;
  c.R_ItoC = orthonormalize(c.R_ItoC);
  c.p_IinC = Eigen::Vector3d(-0.02707507, -0.004337, -0.01595186);
  c.time_offset = seconds_to_ns(s.calibration.time_offset);
  c.imu.gyro_noise = s.imu.gyro_noise;
  c.imu.gyro_walk = s.imu.gyro_walk;
  c.imu.accel_noise = s.imu.accel_noise;
  c.imu.accel_walk = s.imu.accel_walk;
  c.imu.rate_hz = s.imu.rate_hz;
  c.gravity = 9.81;
  return c;
}

Simulation::Simulation(Scene scene, const SimulationOverrides& o)
    : scene_(apply_overrides(std::move(scene), o)),
      shift_(scene_start_position(scene_)),
      geometry_(scene_, shift_) {
  std::mt19937_64 traj_rng(stream_seed(scene_.seed, "trajectory"));
  trajectory_ = make_scene_trajectory(scene_, shift_, kStartTime, traj_rng);
  true_calib_ = cid_sims_calibration(scene_.sensors);
  written_calib_ = true_calib_;
  const CalibrationOptions& p = scene_.sensors.calibration;
  std::mt19937_64 cal_rng(stream_seed(scene_.seed, "calibration"));
  const Eigen::Vector3d axis = random_unit(cal_rng), dir = random_unit(cal_rng);
  written_calib_.R_ItoC = exp_so3(axis * p.perturb_rotation_deg * std::numbers::pi / 180.0) * true_calib_.R_ItoC;
  written_calib_.p_IinC = true_calib_.p_IinC + dir * p.perturb_translation;
  written_calib_.time_offset = true_calib_.time_offset + seconds_to_ns(p.perturb_time_offset);
  written_calib_.camera.fx *= 1.0 + p.perturb_focal;
  written_calib_.camera.fy *= 1.0 + p.perturb_focal;
  t_begin_ = kStartTime;
  t_end_ = o.duration > 0.0 ? kStartTime + seconds_to_ns(o.duration) : trajectory_.t_end();
  synthesize_imu();
  make_frame_times();
}

void Simulation::synthesize_imu() {
  const SensorCalibration& c = true_calib_;
  // The axis errors draw from their own stream, so turning them on leaves the noise unchanged.
  imu_axes_ = sample_axis_errors(scene_.sensors.imu, stream_seed(scene_.seed, "imu-axes"));
  SyntheticImu imu = sim::synthesize_imu(trajectory_, t_begin_, t_end_, scene_.sensors.imu, c.R_ItoC, c.p_IinC,
                                         c.gravity, stream_seed(scene_.seed, "imu"), imu_axes_);
  imu_ = std::move(imu.samples);
  states_ = std::move(imu.states);
  remove_imu_gap();
}

void Simulation::remove_imu_gap() {
  // faults.imu_gap: the readings (and their truth rows, which writer.cpp pairs by index) of the
  // stretch are never delivered.
  const FaultOptions& f = scene_.faults;
  if (f.imu_gap_start < 0.0 || f.imu_gap_duration <= 0.0) return;
  const Timestamp a = t_begin_ + seconds_to_ns(f.imu_gap_start), b = a + seconds_to_ns(f.imu_gap_duration);
  std::size_t out = 0;
  for (std::size_t i = 0; i < imu_.size(); ++i) {
    if (imu_[i].t >= a && imu_[i].t < b) continue;
    imu_[out] = imu_[i];
    states_[out] = states_[i];
    ++out;
  }
  imu_.resize(out);
  states_.resize(out);
}

void Simulation::make_frame_times() {
  const double period = 1.0 / scene_.sensors.camera.rate_hz;
  const Timestamp off = true_calib_.time_offset;
  const FaultOptions& f = scene_.faults;
  depth_offset_ = (seconds_to_ns(scene_.sensors.depth.time_offset) / 1000) * 1000;
  // The fault streams: one draw of each per nominal frame, dropped or not, so a frame's fate
  // does not depend on the other faults.
  std::mt19937_64 drop_rng(stream_seed(scene_.seed, "faults-frame-drop"));
  std::mt19937_64 jitter_rng(stream_seed(scene_.seed, "faults-jitter"));
  std::mt19937_64 depth_rng(stream_seed(scene_.seed, "faults-depth-drop"));
  std::uniform_real_distribution<double> u01(0.0, 1.0), jitter(-f.timestamp_jitter, f.timestamp_jitter);
  const Timestamp burst_a = t_begin_ + seconds_to_ns(f.drop_burst_start);
  const Timestamp burst_b = burst_a + seconds_to_ns(f.drop_burst_duration);
  for (long k = 0;; ++k) {
    Timestamp capture = t_begin_ + kFirstFrameDelay + seconds_to_ns(k * period);
    capture = ((capture - off) / 1000) * 1000 + off;  // stamps are whole microseconds: file names carry 6 decimals
    if (capture > t_end_ - kFirstFrameDelay / 2) break;
    const bool dropped = u01(drop_rng) < f.frame_drop_prob ||
                         (f.drop_burst_start >= 0.0 && capture >= burst_a && capture < burst_b);
    const double dt = f.timestamp_jitter > 0.0 ? jitter(jitter_rng) : 0.0;
    const bool no_depth = u01(depth_rng) < f.depth_drop_prob;
    if (dropped) continue;
    const Timestamp stamp = ((capture - off + seconds_to_ns(dt)) / 1000) * 1000;
    frame_stamps_.push_back(stamp);
    capture_times_.push_back(capture);
    no_depth_.push_back(no_depth);
  }
}

ImuStateGt Simulation::imu_state_at(Timestamp t) const {
  const SensorCalibration& c = true_calib_;
  const ImuKinematics k = trajectory_.imu_at(t, c.R_ItoC, c.p_IinC, c.gravity);
  ImuStateGt s{t, k.R_ItoG, k.p_IinG, k.v_IinG, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (states_.empty()) return s;
  auto it = std::lower_bound(states_.begin(), states_.end(), t,
                             [](const ImuStateGt& a, Timestamp b) { return a.t < b; });
  if (it == states_.begin()) { s.bg = it->bg; s.ba = it->ba; return s; }
  if (it == states_.end()) { s.bg = states_.back().bg; s.ba = states_.back().ba; return s; }
  const auto prev = it - 1;
  const double u = static_cast<double>(t - prev->t) / static_cast<double>(it->t - prev->t);
  s.bg = prev->bg + u * (it->bg - prev->bg);
  s.ba = prev->ba + u * (it->ba - prev->ba);
  return s;
}

}  // namespace pgdvio::sim
