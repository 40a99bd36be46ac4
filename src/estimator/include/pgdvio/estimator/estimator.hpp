#pragma once
// The estimator: the pipeline of Fig. 2 for the point modes. Per RGB-D frame, in order:
//   initialize (once), propagate the IMU state to the frame (Sec. III-B), clone the pose (Eq. 4),
//   track points (Sec. III-B front end), point updates (Sec. III-C), marginalize the oldest clone.
// No file I/O, no globals, no printing: messages go to the injected Logger. Two Estimators can
// run side by side in one process.
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/core/logger.hpp"
#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/estimator/timing_stats.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

class PointTracker;
class PointUpdater;

/// The pose estimated for one frame (after its update).
struct PoseEstimate {
  Timestamp t = 0;  ///< frame time, camera clock, ns
  /// The same instant on the IMU clock, t + the time offset the filter held when it gave the pose
  /// (t_imu = t_cam + t_d): the pose is the IMU's at this time, ns. docs/real-data.md.
  Timestamp t_imu = 0;
  Mat3 R_GtoI = Mat3::Identity();
  Vec3 p_IinG = Vec3::Zero();
  Vec3 v_IinG = Vec3::Zero();
  Mat3 R_GtoC = Mat3::Identity();
  Vec3 p_CinG = Vec3::Zero();
};

/// Counters for the summary.
struct EstimatorStats {
  long frames = 0;                ///< frames received
  long frames_processed = 0;      ///< frames that produced a pose
  long frames_before_init = 0;    ///< frames seen before the filter started
  long imu_samples = 0;
  long imu_out_of_order = 0;      ///< readings dropped for a non-increasing stamp
  long propagation_gaps = 0;      ///< frames dropped: IMU did not cover the interval
  long points_msckf = 0;          ///< features used in MSCKF updates
  long points_slam = 0;           ///< SLAM points added to the state
  long slam_updates = 0;          ///< SLAM point observations used
  long slam_out_of_view = 0;      ///< SLAM points dropped: the estimate put them out of the image
  long slam_biased = 0;           ///< SLAM points dropped by the bias test (estimator.points.slam_bias_window)
  long updates_rejected = 0;      ///< MSCKF features and SLAM observations rejected by the chi² gate
  long no_triangulation = 0;      ///< MSCKF features whose triangulation failed
  long depth_valid = 0;           ///< observations with valid depth
  long depth_missing = 0;         ///< observations without a depth value (hole, outside)
  long depth_out_of_range = 0;    ///< depth outside the usable range
  long depth_discontinuous = 0;   ///< depth rejected at a depth edge
  long observations = 0;          ///< all observations
  long planes_extracted = 0;      ///< planes found in the depth images (planes mode)
  long plane_updates = 0;         ///< plane observations that updated a landmark
  long plane_updates_rejected = 0;  ///< associated plane observations rejected by the chi² gate
  long planes_added = 0;          ///< plane landmarks added to the state
  long planes_marginalized = 0;   ///< small plane landmarks marginalized when long unseen
  long planes_merged = 0;         ///< ghost planes merged into older landmarks (full mode)
  std::map<std::string, long> warnings;  ///< warnings by kind
};

/// How well the visual updates hold (summary.json `health`).
struct HealthStats {
  long frames_with_visual_update = 0;  ///< processed frames with a point or plane update
  long imu_only_stretches = 0;         ///< runs of consecutive processed frames without one
  double imu_only_longest_s = 0.0;     ///< longest time without a visual update, s
  double imu_only_total_s = 0.0;       ///< frame intervals ending without a visual update, s
  TimingHistogram chi2_accepted;       ///< χ²/dof of point measurements that passed the gate
  TimingHistogram chi2_rejected;       ///< χ²/dof of those the gate rejected
  /// Stretches in which tracking was lost: from the frame that found it lost to the first frame
  /// of the re-initialized filter (camera clock, s; end −1 if it never came back).
  std::vector<std::pair<double, double>> lost_intervals;
  long reinitializations = 0;          ///< filter restarts after a loss
  long frames_dead_reckoned = 0;       ///< poses emitted from the IMU alone while re-initializing
};

/// The point noise in use (pgdvio/points/noise_estimator.hpp).
struct PointNoise {
  double pixel_sigma = 0.0;  ///< nominal × measured, px
  double depth_scale = 1.0;  ///< factor on the nominal depth σ
};

class Estimator {
 public:
  Estimator(const EstimatorOptions& options, const SensorCalibration& calib,
            Logger* logger = nullptr);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Feeds one measurement; returns the poses of the frames that became ready (a frame waits
  /// until the IMU covers its time plus the time offset, so several may come out at once).
  std::vector<PoseEstimate> process(const SensorEvent& event);

  bool initialized() const { return state_ != nullptr; }
  /// The plane landmarks so far, marginalized ones included (empty unless planes mode).
  std::vector<MapPlane> plane_map() const;
  /// Drift suppression's detections and check counts (nullptr unless full mode).
  const DriftLog* drift_log() const { return drift_ ? &drift_->log() : nullptr; }
  /// Replaces the drift detector (full mode; tests use a stand-in for Algorithm 1).
  void set_drift_detector(DriftDetectFn detect);
  /// Called on each frame's tracked observations before the filter uses them (benchmarks put
  /// the true pixel or depth in place of the tracker's: bench/nees_rendered.cpp). Empty: none.
  void set_observation_hook(std::function<void(FrameObservations&)> hook) { obs_hook_ = std::move(hook); }
  /// The filter state (nullptr before initialization).
  const State* state() const { return state_.get(); }
  /// High-rate pose: the last updated state propagated (mean only) to the newest IMU reading.
  std::optional<ImuState> fast_pose() const;
  const EstimatorStats& stats() const { return stats_; }
  const HealthStats& health() const { return health_; }
  /// The covariance and χ² checks' degradation records (summary.json `health.degradations`).
  const HealthMonitor& health_monitor() const { return monitor_; }
  /// The point noise in use now (nominal × the scale measured online).
  PointNoise point_noise() const;
  /// Per-stage time statistics over the processed frames (fixed size, not one record per frame).
  const TimingStats& timings() const { return timings_; }
  const EstimatorOptions& options() const { return options_; }
  /// Why the filter has not started yet (empty once initialized).
  std::string init_status() const;

 private:
  void on_imu(const ImuSample& s);
  std::vector<PoseEstimate> drain_frames();
  bool try_initialize(const RgbdFrame& frame, const FrameObservations& obs);
  std::optional<PoseEstimate> process_frame(const RgbdFrame& frame);
  bool propagate_and_clone(Timestamp t_cam);
  /// The camera's rate and velocity at a frame, from the IMU (rolling shutter, depth time).
  FrameMotion frame_motion(Timestamp t_cam) const;
  PointUpdateStats update_points(const FrameObservations& obs);
  void update_planes(const RgbdFrame& frame, FrameTimings& tm);
  void suppress_drift(const RgbdFrame& frame, FrameTimings& tm);
  void marginalize();
  /// Visual-update bookkeeping of one processed frame (after the point and plane updates).
  void record_health(Timestamp t, const PointUpdateStats& points, long plane_updates);
  PoseEstimate pose_at(Timestamp t_cam) const;
  /// Tracking is lost (broken covariance, non-finite state, no visual update for
  /// health.lost_after): drop the state and start over, dead-reckoning meanwhile.
  void declare_lost(Timestamp t, const std::string& why);
  /// A pose for a frame while re-initializing: the last good state carried on by the IMU.
  std::optional<PoseEstimate> dead_reckoned_pose(Timestamp t_cam);
  /// Places a fresh initialization where the lost filter was (position and yaw; gravity,
  /// velocity and biases are the initializer's): poses continue without a jump.
  void anchor_reinitialization(ImuState& x) const;
  /// New front end and updaters (their tracks and landmark ids belong to the dropped state).
  void reset_stages();
  void warn(const std::string& kind, const std::string& message);

  EstimatorOptions options_;
  SensorCalibration calib_;
  NullLogger null_logger_;
  Logger* logger_;
  Propagator propagator_;
  std::unique_ptr<State> state_;
  std::unique_ptr<PointTracker> tracker_;
  std::function<void(FrameObservations&)> obs_hook_;
  std::unique_ptr<PointUpdater> updater_;
  std::unique_ptr<PlaneExtractor> plane_extractor_;  // planes mode only
  std::unique_ptr<PlaneUpdater> plane_updater_;
  std::unique_ptr<DriftStage> drift_;  // full mode only
  std::deque<RgbdFrame> pending_;
  std::deque<FrameObservations> init_frames_;  // tracked frames before initialization
  std::string last_init_reason_;
  EstimatorStats stats_;
  HealthStats health_;
  Timestamp last_visual_update_ = -1;  // frame time of the last visual update
  Timestamp last_frame_ = -1;          // frame time of the last processed frame
  std::optional<Timestamp> last_motion_t_;  // IMU time of the last frame_motion() (its gyro integral)
  bool imu_only_ = false;              // inside an IMU-only stretch
  bool imu_only_warned_ = false;       // the stretch was reported
  TimingStats timings_;
  HealthMonitor monitor_;
  std::optional<ImuState> last_good_;  // IMU state of the last healthy frame
  bool lost_ = false;                  // re-initializing after a loss
};

}  // namespace pgdvio
