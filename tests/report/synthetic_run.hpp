#pragma once
// A run folder made by hand, with what `pgdvio run` writes (trajectory.tum, summary.json,
// planes.json, timings.txt, config.yaml) and the ground truth beside it, all written with the
// project's own writers where it has them. The ground truth drives a 8 m × 4 m rectangle loop in
// a room at 30 Hz; the estimate is that path in another world frame (yaw 30°, shifted) with a
// drift growing linearly to `drift_end` metres, so the alignment and the error have known shapes.
// The map: floor, ceiling, four walls and one ghost of the x = 11 wall merged into it, found by
// one drift detection at t = 30 s.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pgdvio/core/plane_map.hpp"
#include "pgdvio/core/so3.hpp"
#include "pgdvio/io/plane_map_io.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/report/frame_log.hpp"

namespace pgdvio::test {

struct SyntheticRun {
  std::filesystem::path dir, gt, planes_gt;
  std::size_t poses = 0;
  long ghost_id = 16, wall_id = 13;
  double detection_t = 0.0;  ///< s since the first pose
};

/// The estimate's world from the truth's: yaw 30° and a shift.
inline Mat3 synthetic_R() { return Eigen::AngleAxisd(M_PI / 6, Vec3::UnitZ()).toRotationMatrix(); }
inline Vec3 synthetic_t() { return Vec3(2.0, -1.0, 0.3); }

/// The true position on the loop after s metres (corners at (1,1), (9,1), (9,5), (1,5)).
inline Vec3 loop_position(double s) {
  s = std::fmod(s, 24.0);
  if (s < 8) return {1 + s, 1, 1.2};
  if (s < 12) return {9, 1 + (s - 8), 1.2};
  if (s < 20) return {9 - (s - 12), 5, 1.2};
  return {1, 5 - (s - 20), 1.2};
}

inline MapPlane synthetic_plane(long id, const std::vector<Vec3>& corners_gt, long merged_into = -1) {
  MapPlane p;
  p.id = id;
  const Mat3 R = synthetic_R();
  for (const Vec3& c : corners_gt) p.outline.push_back(R * c + synthetic_t());
  Vec3 n = (p.outline[1] - p.outline[0]).cross(p.outline[2] - p.outline[0]).normalized();
  double d = n.dot(p.outline[0]);
  if (d < 0) n = -n, d = -d;
  p.n = n;
  p.d = d;
  p.area = 10.0;
  p.observations = 50;
  p.merged_into = merged_into;
  return p;
}

/// The room's planes in the truth's frame: id, kind, corners.
struct RoomPlane {
  long id;
  const char* kind;
  std::vector<Vec3> corners;
};

inline std::vector<RoomPlane> room_planes() {
  return {{10, "floor", {{-1, -1, 0}, {11, -1, 0}, {11, 7, 0}, {-1, 7, 0}}},
          {11, "ceiling", {{-1, -1, 2.6}, {11, -1, 2.6}, {11, 7, 2.6}, {-1, 7, 2.6}}},
          {12, "wall", {{-1, -1, 0}, {-1, 7, 0}, {-1, 7, 2.6}, {-1, -1, 2.6}}},
          {13, "wall", {{11, -1, 0}, {11, 7, 0}, {11, 7, 2.6}, {11, -1, 2.6}}},
          {14, "wall", {{-1, -1, 0}, {11, -1, 0}, {11, -1, 2.6}, {-1, -1, 2.6}}},
          {15, "wall", {{-1, 7, 0}, {11, 7, 0}, {11, 7, 2.6}, {-1, 7, 2.6}}}};
}

inline void write_planes_gt(const std::filesystem::path& file) {
  std::string planes;
  for (const RoomPlane& p : room_planes()) {
    const Vec3 n = (p.corners[1] - p.corners[0]).cross(p.corners[2] - p.corners[0]).normalized();
    std::string poly;
    for (const Vec3& c : p.corners) poly += fmt::format("{}[{}, {}, {}]", poly.empty() ? "" : ", ", c.x(), c.y(), c.z());
    planes += fmt::format("{}{{\"id\": {}, \"kind\": \"{}\", \"normal\": [{}, {}, {}], \"d\": {}, \"polygon\": [{}]}}",
                          planes.empty() ? "" : ",\n", p.id - 10, p.kind, n.x(), n.y(), n.z(), n.dot(p.corners[0]), poly);
  }
  std::ofstream(file) << "{\"frame\": \"G\", \"planes\": [\n" << planes << "]}\n";
}

inline void write_summary(const SyntheticRun& r, double t0, double duration) {
  std::ofstream(r.dir / "summary.json") << fmt::format(R"({{
 "dataset": "{}", "dataset_kind": "CID-SIMS folder", "mode": "full", "frames": {}, "frames_processed": {},
 "frames_before_init": 0, "poses": {}, "data_duration_s": {}, "wall_time_s": {}, "real_time_factor": 4.0,
 "timings_ms": {{"total": {{"mean": 9.1, "p50": 8.7, "p99": 15.2, "max": 21.0}},
                 "tracking": {{"mean": 3.0, "p50": 2.9, "p99": 5.0, "max": 7.0}},
                 "planes": {{"mean": 4.0, "p50": 3.9, "p99": 7.0, "max": 9.0}},
                 "drift": {{"mean": 0.1, "p50": 0.05, "p99": 1.0, "max": 4.0}}}},
 "landmarks": {{"msckf_features": 50000, "planes_added": 7, "planes_merged": 1}},
 "health": {{"visual_update_share": 0.998}},
 "warnings": {{"imu_gap": 2}},
 "drift": {{"attempts": 900, "accepted": 1, "detections": [
   {{"t": {}, "pairs": [[{}, {}]], "correction": {{"translation_m": 0.12, "rotation_deg": 0.4}}}}]}}
}})",
                                                       r.dir.parent_path().string(), r.poses, r.poses, r.poses,
                                                       duration, duration / 4.0, t0 + r.detection_t, r.ghost_id,
                                                       r.wall_id);
}

inline void write_timings(const SyntheticRun& r, const Trajectory& est) {
  FrameLogWriter log(r.dir / "timings.txt");
  for (std::size_t i = 0; i < est.size(); ++i) {
    FrameLogRecord f;
    f.t = est.stamps[i];
    f.tracking_ms = 3.0 + std::sin(0.1 * double(i));
    f.propagation_ms = 0.2;
    f.update_ms = 1.5 + (i % 30 == 0 ? 3.0 : 0.0);
    f.planes_ms = 4.0;
    f.drift_ms = i % 15 == 0 ? 0.8 : 0.0;
    f.marginalization_ms = 0.1;
    f.total_ms = f.tracking_ms + f.propagation_ms + f.update_ms + f.planes_ms + f.drift_ms + f.marginalization_ms;
    f.cpu_total_ms = f.total_ms * 0.9;
    f.tracked_points = 150 + long(i % 50);
    f.slam_points = 25;
    f.planes_in_state = std::min<long>(6, 1 + long(i / 100));
    log.write(f);
  }
  log.finish();
}

/// Writes the run into `root`/run and the ground truth into `root` (groundtruth.txt,
/// planes_gt.json): summary.json names `root` as the dataset, as `pgdvio run` would.
inline SyntheticRun make_synthetic_run(const std::filesystem::path& root, double drift_end = 0.15,
                                       double duration = 40.0) {
  SyntheticRun r;
  r.dir = root / "run";
  std::filesystem::create_directories(r.dir);
  r.gt = root / "groundtruth.txt";
  r.planes_gt = root / "planes_gt.json";
  const double t0 = 1000.0, rate = 30.0, speed = 0.6;
  Trajectory gt, est;
  const auto n = static_cast<std::size_t>(duration * rate);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    const Vec3 p = loop_position(speed * t);
    const Vec3 ahead = loop_position(speed * t + 0.05) - p;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(std::atan2(ahead.y(), ahead.x()), Vec3::UnitZ()));
    const Timestamp stamp = seconds_to_ns(t0 + t);
    gt.push_back(stamp, p, q);
    const Vec3 drift = Vec3(0.8, -0.5, 0.1).normalized() * drift_end * t / duration;
    const Eigen::Quaterniond q_drift(Eigen::AngleAxisd(0.02 * t / duration, Vec3::UnitZ()));
    est.push_back(stamp, synthetic_R() * (p + drift) + synthetic_t(),
                  Eigen::Quaterniond(synthetic_R()) * q * q_drift);
  }
  r.poses = est.size();
  r.detection_t = 30.0;
  write_tum_trajectory(r.gt, gt);
  write_tum_trajectory(r.dir / "trajectory.tum", est);
  std::vector<MapPlane> map;
  for (const RoomPlane& p : room_planes()) map.push_back(synthetic_plane(p.id, p.corners));
  std::vector<Vec3> ghost = room_planes()[3].corners;
  for (Vec3& c : ghost) c.x() += 0.3;
  map.push_back(synthetic_plane(r.ghost_id, ghost, r.wall_id));
  write_plane_map_json(r.dir / "planes.json", map);
  write_planes_gt(r.planes_gt);
  write_summary(r, t0, duration);
  write_timings(r, est);
  std::ofstream(r.dir / "config.yaml") << "estimator:\n  mode: \"full\"  # synthetic\n";
  return r;
}

}  // namespace pgdvio::test
