#include "pgdvio/estimator/estimator.hpp"

#include "pgdvio/estimator/dynamic_initializer.hpp"
#include "pgdvio/estimator/frame_preparer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/points/point_projection.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/points/stage_clock.hpp"

namespace pgdvio {

namespace {

/// `s` with every run of digits (and the decimal points between them) replaced by one '#'.
std::string numbers_blanked(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const bool digit = std::isdigit(static_cast<unsigned char>(s[i])) != 0;
    const bool inner_point = s[i] == '.' && i > 0 && i + 1 < s.size() &&
                             std::isdigit(static_cast<unsigned char>(s[i - 1])) != 0 &&
                             std::isdigit(static_cast<unsigned char>(s[i + 1])) != 0;
    if (!digit && !inner_point) {
      out += s[i];
    } else if (out.empty() || out.back() != '#') {
      out += '#';
    }
  }
  return out;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Algorithm 1 (pgdvio/drift/drift_detector.hpp) as the drift stage calls it.
DriftDetectFn make_drift_detector(const EstimatorOptions& options) {
  auto detector = std::make_shared<DriftDetector>(options.drift.detector);
  return [detector](const std::vector<PlanePatch>& local, const std::vector<PlanePatch>& global,
                    const Vec3& up_G, DriftCheckCounts* counts) {
    return detector->detect(local, global, up_G, counts);
  };
}

}  // namespace

Estimator::Estimator(const EstimatorOptions& options, const SensorCalibration& calib, Logger* logger)
    : options_(options),
      calib_(calib),
      logger_(logger ? logger : &null_logger_),
      propagator_(calib.imu, calib.gravity),
      tracker_(std::make_unique<PointTracker>(calib.camera, options.tracker)),
      updater_(nullptr),
      monitor_(options.health) {
  PGDVIO_ASSERT(options_.max_clones >= 2);
  options_.points.triangulation.use_depth = options_.use_depth();
  if (!options_.use_depth()) options_.state.first_estimate_jacobians = options_.mono_first_estimate_jacobians;
  updater_ = std::make_unique<PointUpdater>(options_.points);
  if (options_.use_planes()) {
    // The depth image is registered to the colour camera (RgbdFrame), so its model is the camera's.
    plane_extractor_ = std::make_unique<PlaneExtractor>(calib.camera, options_.plane_extractor);
    plane_updater_ = std::make_unique<PlaneUpdater>(options_.planes);
  }
  if (options_.use_drift()) drift_ = std::make_unique<DriftStage>(options_.drift, make_drift_detector(options_));
}

void Estimator::set_drift_detector(DriftDetectFn detect) {
  PGDVIO_ASSERT(drift_ != nullptr);
  drift_ = std::make_unique<DriftStage>(options_.drift, std::move(detect));
}

Estimator::~Estimator() = default;

void Estimator::warn(const std::string& kind, const std::string& message) {
  ++stats_.warnings[kind];
  // Every warning kind is logged the first time and then every 100th time, not per frame.
  const long n = stats_.warnings[kind];
  if (n == 1 || n % 100 == 0)
    logger_->log(LogLevel::kWarn, message + (n > 1 ? " (" + std::to_string(n) + " times)" : ""));
}

std::vector<PoseEstimate> Estimator::process(const SensorEvent& event) {
  if (const auto* imu = std::get_if<ImuSample>(&event)) {
    on_imu(*imu);
  } else {
    ++stats_.frames;
    pending_.push_back(std::get<RgbdFrame>(event));
  }
  return drain_frames();
}

void Estimator::on_imu(const ImuSample& s) {
  const auto newest = propagator_.newest();
  if (newest && s.t <= *newest) {
    ++stats_.imu_out_of_order;
    warn("imu_out_of_order", "IMU reading with a non-increasing stamp dropped");
    return;
  }
  ++stats_.imu_samples;
  propagator_.feed(s);
  // Before initialization the initializer needs its window; after, propagation needs only the
  // readings from the current state on.
  Timestamp keep_from = state_ ? state_->imu().t
                               : s.t - seconds_to_ns(options_.init.window + 0.5);
  // While re-initializing, the dead-reckoned pose is carried on from the last good state.
  if (!state_ && lost_ && last_good_) keep_from = std::min(keep_from, last_good_->t);
  propagator_.discard_before(keep_from);
}

std::vector<PoseEstimate> Estimator::drain_frames() {
  std::vector<PoseEstimate> out;
  const auto newest = propagator_.newest();
  while (!pending_.empty() && newest) {
    const RgbdFrame& f = pending_.front();
    const double td = state_ ? state_->time_offset() : ns_to_seconds(calib_.time_offset);
    const Timestamp t_imu = f.t + seconds_to_ns(td);
    if (t_imu > *newest) {
      // Wait for the IMU, unless the frame has waited too long (then the IMU has a gap).
      if (pending_.size() < 2 ||
          pending_.back().t - f.t < seconds_to_ns(options_.max_frame_wait))
        break;
      ++stats_.propagation_gaps;
      warn("imu_gap", "frame dropped: no IMU readings cover its time");
      pending_.pop_front();
      continue;
    }
    RgbdFrame frame = std::move(pending_.front());
    pending_.pop_front();
    if (auto pose = process_frame(frame)) out.push_back(*pose);
  }
  return out;
}

bool Estimator::try_initialize(const RgbdFrame& frame, const FrameObservations& obs) {
  const Timestamp t_imu = frame.t + calib_.time_offset;
  init_frames_.push_back(obs);
  while (static_cast<int>(init_frames_.size()) > std::max(1, options_.init_dynamic.frames))
    init_frames_.pop_front();
  InitAttempt a =
      try_static_init(propagator_.buffer(), t_imu, calib_.gravity, calib_.imu, options_.init);
  const char* how = "static";
  if (a.init && lost_ && last_good_ && last_good_->v_IinG.norm() > options_.health.reinit_max_still_speed) {
    a.init.reset();  // moving at constant velocity, not still: the moving start must do it
    a.moving = true;
    a.reason = "re-initializing while moving: waiting for depth matches";
  }
  if (!a.init && a.moving && options_.dynamic_init && options_.use_depth()) {
    a = try_dynamic_init(init_frames_, propagator_.buffer(), calib_, options_.init, options_.init_dynamic);
    how = "moving start, depth + IMU";
  }
  if (!a.init) {
    // One line per kind of reason: a reason that changes only in its figures (frames collected,
    // a gravity estimate) is not repeated on every frame.
    if (numbers_blanked(a.reason) != numbers_blanked(last_init_reason_))
      logger_->log(LogLevel::kInfo, "initialization: cannot start yet: " + a.reason);
    last_init_reason_ = a.reason;
    return false;
  }
  state_ = std::make_unique<State>(options_.state, calib_);
  if (lost_) anchor_reinitialization(a.init->x);
  state_->set_imu(a.init->x);
  state_->set_imu_covariance(a.init->P);
  init_frames_.clear();
  logger_->log(LogLevel::kInfo, std::string(lost_ ? "re-initialized (" : "initialized (") + how + ") at t = " +
                                    std::to_string(ns_to_seconds(frame.t)) + " s");
  if (lost_) {
    lost_ = false;
    ++health_.reinitializations;
    health_.lost_intervals.back().second = ns_to_seconds(frame.t);
    monitor_.reset(frame.t);
  }
  return true;
}

std::optional<PoseEstimate> Estimator::process_frame(const RgbdFrame& frame) {
  const auto t_start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_ms();
  FrameTimings tm;
  // Tracking needs no state (only the intrinsics), so it runs first: before initialization it
  // keeps the front end warm and feeds the moving-start initializer its depth matches.
  auto t0 = std::chrono::steady_clock::now();
  if (state_ && options_.state.estimate_intrinsics) tracker_->set_camera(state_->camera());
  const FrameMotion motion = frame_motion(frame.t);
  last_motion_t_ = frame.t + seconds_to_ns(state_ ? state_->time_offset() : ns_to_seconds(calib_.time_offset));
  // Work on the images alone may have been done ahead (frame_preparer.hpp): the same result.
  const PreparedFrame* ahead = frame.prepared.get();
  FrameObservations obs = tracker_->track(frame, &motion, ahead ? &ahead->image : nullptr);
  if (obs_hook_) obs_hook_(obs);
  if (!options_.use_depth())
    for (PointObservation& p : obs.points) p.depth = 0.0;
  tm.tracking = ms_since(t0);
  tm.cpu_pyramid = obs.stats.pyramid_ms;
  tm.cpu_klt = obs.stats.klt_ms;
  tm.cpu_ransac = obs.stats.ransac_ms;
  tm.cpu_detection = obs.stats.detection_ms;
  tm.cpu_depth = obs.stats.depth_ms;
  if (!state_ && !try_initialize(frame, obs)) {
    if (lost_) {
      std::optional<PoseEstimate> p = dead_reckoned_pose(frame.t);
      if (p) ++stats_.frames_processed;
      return p;
    }
    ++stats_.frames_before_init;
    return std::nullopt;
  }
  stats_.observations += static_cast<long>(obs.points.size());
  stats_.depth_valid += obs.stats.depth_valid;
  stats_.depth_missing += obs.stats.depth_missing;
  stats_.depth_out_of_range += obs.stats.depth_out_of_range;
  stats_.depth_discontinuous += obs.stats.depth_discontinuous;

  t0 = std::chrono::steady_clock::now();
  double c0 = thread_cpu_ms();
  if (!propagate_and_clone(frame.t)) return std::nullopt;
  tm.propagation = ms_since(t0);
  tm.cpu_propagation = thread_cpu_ms() - c0;

  t0 = std::chrono::steady_clock::now();
  const PointUpdateStats s = update_points(obs);
  tm.update = ms_since(t0);
  tm.cpu_msckf = s.msckf_ms;
  tm.cpu_slam = s.slam_ms;
  tm.cpu_promotion = s.promotion_ms;
  const long plane_updates_before = stats_.plane_updates;
  if (plane_updater_) update_planes(frame, tm);
  record_health(frame.t, s, stats_.plane_updates - plane_updates_before);
  if (drift_) suppress_drift(frame, tm);

  t0 = std::chrono::steady_clock::now();
  c0 = thread_cpu_ms();
  marginalize();
  tm.marginalization = ms_since(t0);
  tm.cpu_marginalization = thread_cpu_ms() - c0;
  // Health (health_monitor.hpp): a broken covariance or state cannot go on; a long stretch
  // without any visual update means the filter no longer follows the camera. Either way the
  // frame still gets a pose, and the filter starts over.
  monitor_.on_frame(frame.t, s.chi2_accepted, s.chi2_rejected);
  bool covariance_ok = true;
  if (monitor_.covariance_due()) {
    // The newest clone is the IMU pose (Eq. 4): exactly dependent on it, so left out.
    const Variable& newest = state_->clones().rbegin()->second.var;
    covariance_ok = monitor_.check(frame.t, without_block(state_->covariance(), newest.offset, newest.size));
  }
  std::optional<PoseEstimate> pose = pose_at(frame.t);
  const bool finite = pose->p_IinG.allFinite() && pose->R_GtoI.allFinite() && state_->imu().v_IinG.allFinite();
  if (!covariance_ok || !finite) {
    declare_lost(frame.t, finite ? "the covariance is no longer positive definite" : "the state is not finite");
    pose = dead_reckoned_pose(frame.t);
  } else {
    last_good_ = state_->imu();
    const double blind = ns_to_seconds(frame.t - last_visual_update_);
    if (blind > options_.health.lost_after)
      declare_lost(frame.t, "no visual update for " + std::to_string(blind).substr(0, 4) + " s");
  }
  tm.total = ms_since(t_start);
  tm.cpu_total = thread_cpu_ms() - cpu_start;
  timings_.add(tm);
  ++stats_.frames_processed;
  return pose;
}

void Estimator::declare_lost(Timestamp t, const std::string& why) {
  warn("tracking_lost", "tracking lost at t = " + std::to_string(ns_to_seconds(t)) + " s (" + why +
                            "): re-initializing");
  health_.lost_intervals.emplace_back(ns_to_seconds(t), -1.0);
  state_.reset();
  lost_ = true;
  reset_stages();
  init_frames_.clear();
  last_init_reason_.clear();
  last_visual_update_ = -1;
  imu_only_ = imu_only_warned_ = false;
}

void Estimator::reset_stages() {
  tracker_ = std::make_unique<PointTracker>(calib_.camera, options_.tracker);
  updater_ = std::make_unique<PointUpdater>(options_.points);
  if (plane_updater_) plane_updater_ = std::make_unique<PlaneUpdater>(options_.planes);
  if (drift_) drift_ = std::make_unique<DriftStage>(options_.drift, make_drift_detector(options_));
}

std::optional<PoseEstimate> Estimator::dead_reckoned_pose(Timestamp t_cam) {
  if (!last_good_) return std::nullopt;
  const Timestamp t_imu = t_cam + calib_.time_offset;
  if (t_imu > last_good_->t) {
    const auto x = propagator_.predict(*last_good_, t_imu);
    if (x && x->p_IinG.allFinite() && x->R_GtoI.allFinite() && x->v_IinG.allFinite()) last_good_ = *x;
  }
  ++health_.frames_dead_reckoned;
  PoseEstimate p;
  p.t = t_cam;
  p.t_imu = t_imu;
  p.R_GtoI = last_good_->R_GtoI;
  p.p_IinG = last_good_->p_IinG;
  p.v_IinG = last_good_->v_IinG;
  const CameraPose cp = camera_pose(p.R_GtoI, p.p_IinG, calib_.R_ItoC, calib_.p_IinC);
  p.R_GtoC = cp.R_GtoC;
  p.p_CinG = cp.p_CinG;
  return p;
}

void Estimator::anchor_reinitialization(ImuState& x) const {
  if (!last_good_) return;
  ImuState old = *last_good_;
  if (x.t > old.t)
    if (const auto at = propagator_.predict(old, x.t)) old = *at;
  // Yaw (and position) are the gauge of a VIO: the initializer fixes them at 0, the lost filter
  // had them. Measure yaw on the body axis that lies flattest in the old attitude.
  const Mat3 R_old = old.R_GtoI.transpose(), R_new = x.R_GtoI.transpose();  // {I} -> {G}
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (R_old.col(c).head<2>().norm() > R_old.col(axis).head<2>().norm()) axis = c;
  const double yaw_old = std::atan2(R_old(1, axis), R_old(0, axis));
  const double yaw_new = std::atan2(R_new(1, axis), R_new(0, axis));
  const Mat3 Rz = Eigen::AngleAxisd(yaw_old - yaw_new, Vec3::UnitZ()).toRotationMatrix();  // {G_new} -> {G}
  x.R_GtoI = x.R_GtoI * Rz.transpose();
  x.v_IinG = Rz * x.v_IinG;
  x.p_IinG = old.p_IinG;
}

FrameMotion Estimator::frame_motion(Timestamp t_cam) const {
  // The gyroscope reading at the frame's IMU time (linear between the neighbouring readings),
  // less the bias estimate; the velocity of the latest state. Before initialization: the raw
  // rate and no velocity.
  FrameMotion m;
  const std::deque<ImuSample>& buf = propagator_.buffer();
  if (buf.empty()) return m;
  const double td = state_ ? state_->time_offset() : ns_to_seconds(calib_.time_offset);
  const Timestamp t = t_cam + seconds_to_ns(td);
  const std::optional<ImuSample> at = propagator_.interpolate(t);
  Vec3 w = at ? at->gyro : (t < buf.front().t ? buf.front() : buf.back()).gyro;
  const Mat3& R_ItoC = state_ ? state_->R_ItoC() : calib_.R_ItoC;
  if (state_) w -= state_->imu().bg;
  m.omega_C = R_ItoC * w;
  if (state_) {
    m.v_C = R_ItoC * (state_->imu().R_GtoI * state_->imu().v_IinG);
    m.has_velocity = true;
  }
  // The gyroscope integrated since the last frame (readings linear in between, less the bias).
  if (options_.tracker.scale_prior && last_motion_t_ && *last_motion_t_ < t) {  // its only reader
    if (const auto r = propagator_.readings_between(*last_motion_t_, t)) {
      const Vec3 bg = state_ ? Vec3(state_->imu().bg) : Vec3::Zero();
      Mat3 R_I = Mat3::Identity();
      for (std::size_t i = 1; i < r->size(); ++i) {
        const double h = ns_to_seconds((*r)[i].t - (*r)[i - 1].t);
        if (h > 0.0) R_I = R_I * exp_so3((0.5 * ((*r)[i - 1].gyro + (*r)[i].gyro) - bg) * h);
      }
      m.R_CtoClast = R_ItoC * R_I * R_ItoC.transpose();
    }
  }
  return m;
}

bool Estimator::propagate_and_clone(Timestamp t_cam) {
  const Timestamp t_imu = t_cam + seconds_to_ns(state_->time_offset());
  if (t_imu <= state_->imu().t && !state_->clones().empty()) {
    warn("frame_out_of_order", "frame not after the current state dropped");
    return false;
  }
  const auto prop = propagator_.propagate(state_->imu(), std::max(t_imu, state_->imu().t));
  if (!prop) {
    ++stats_.propagation_gaps;
    warn("imu_gap", "frame dropped: no IMU readings cover its time");
    return false;
  }
  state_->propagate(prop->x, prop->Phi, prop->Q);
  // The clone is the pose at IMU time t_cam + t_d: d[δθ, δp]/dt_d = [ω, ^G v] at that time.
  Vec6 d_pose_d_td;
  d_pose_d_td << prop->omega, prop->x.v_IinG;
  state_->clone(t_cam, d_pose_d_td);
  propagator_.discard_before(state_->imu().t);
  return true;
}

PointUpdateStats Estimator::update_points(const FrameObservations& obs) {
  // Tracks seen in the clone that leaves the window next are used now (Sec. III-C, MSCKF).
  std::optional<Timestamp> leaving;
  if (static_cast<int>(state_->clones().size()) > options_.max_clones) leaving = state_->oldest_clone();
  const PointUpdateStats s = updater_->update(*state_, obs, leaving);
  stats_.points_msckf += s.msckf_used;
  stats_.points_slam += s.slam_added;
  stats_.slam_updates += s.slam_updated;
  stats_.slam_out_of_view += s.slam_out_of_view;
  stats_.slam_biased += s.slam_biased;
  stats_.updates_rejected += s.msckf_rejected + s.slam_rejected;
  stats_.no_triangulation += s.msckf_no_triangulation;
  for (double v : s.chi2_accepted) health_.chi2_accepted.add(v);
  for (double v : s.chi2_rejected) health_.chi2_rejected.add(v);
  if (s.msckf_used == 0 && s.slam_updated == 0 && state_->clones().size() > 2) {
    // Say which step left the frame without an update.
    const int gated = s.msckf_rejected + s.slam_rejected;
    if (gated > 0)
      warn("no_visual_update", "frame without any point update: the chi2 gate rejected all " +
                                   std::to_string(gated) + " point measurements");
    else if (s.msckf_no_triangulation > 0)
      warn("no_visual_update", "frame without any point update: all " +
                                   std::to_string(s.msckf_no_triangulation) + " ending tracks failed triangulation");
    else
      warn("no_visual_update", "frame without any point update: no track ended or was held as a SLAM point (" +
                                   std::to_string(obs.points.size()) + " features tracked)");
  }
  return s;
}

void Estimator::update_planes(const RgbdFrame& frame, FrameTimings& tm) {
  // Sec. III-E: planes of this frame's depth image update the plane landmarks at its clone.
  const auto t0 = std::chrono::steady_clock::now();
  double c0 = thread_cpu_ms();
  const PreparedFrame* ahead = frame.prepared.get();
  const std::vector<PlaneObservation> planes =
      ahead && ahead->planes ? *ahead->planes
      : frame.depth.empty()  ? std::vector<PlaneObservation>{}
                             : plane_extractor_->extract(frame.depth);
  tm.cpu_plane_extraction = thread_cpu_ms() - c0;
  c0 = thread_cpu_ms();
  const PlaneUpdateStats s = plane_updater_->update(*state_, planes, frame.t);
  tm.cpu_plane_update = thread_cpu_ms() - c0;
  tm.planes = ms_since(t0);
  stats_.planes_extracted += s.observations;
  stats_.plane_updates += s.updated;
  stats_.plane_updates_rejected += s.rejected;
  stats_.planes_added += s.added;
  stats_.planes_marginalized += s.marginalized;
  stats_.planes_merged += s.merged;
}

void Estimator::suppress_drift(const RgbdFrame& frame, FrameTimings& tm) {
  // Sec. III-F: ghosts of older planes among the ones seen now, removed by the de-drift update.
  const auto t0 = std::chrono::steady_clock::now();
  drift_->run(*state_, *plane_updater_, frame.t);
  tm.drift = ms_since(t0);
}

void Estimator::record_health(Timestamp t, const PointUpdateStats& points, long plane_updates) {
  const bool visual = points.msckf_used > 0 || points.slam_updated > 0 || plane_updates > 0;
  if (last_visual_update_ < 0) last_visual_update_ = t;  // the first frame starts the clock
  if (visual) {
    ++health_.frames_with_visual_update;
    last_visual_update_ = t;
    imu_only_ = imu_only_warned_ = false;
  } else {
    if (!imu_only_) ++health_.imu_only_stretches;
    imu_only_ = true;
    if (last_frame_ >= 0) health_.imu_only_total_s += ns_to_seconds(t - last_frame_);
    const double stretch = ns_to_seconds(t - last_visual_update_);
    health_.imu_only_longest_s = std::max(health_.imu_only_longest_s, stretch);
    if (stretch > options_.imu_only_warning && !imu_only_warned_) {
      imu_only_warned_ = true;
      warn("imu_only", "no visual update for " + std::to_string(stretch).substr(0, 4) +
                           " s: the filter runs on the IMU alone (see warnings.no_visual_update)");
    }
  }
  last_frame_ = t;
}

void Estimator::marginalize() {
  while (static_cast<int>(state_->clones().size()) > options_.max_clones)
    state_->marginalize_clone(*state_->oldest_clone());
}

PointNoise Estimator::point_noise() const { return {updater_->pixel_sigma(), updater_->depth_scale()}; }

std::vector<MapPlane> Estimator::plane_map() const {
  if (!plane_updater_ || !state_) return {};
  return plane_updater_->plane_map(*state_);
}

std::string Estimator::init_status() const {
  if (state_) return "";
  if (stats_.imu_samples == 0) return "no IMU readings received (the filter needs an IMU)";
  if (last_init_reason_.empty()) return "waiting for a frame covered by IMU readings";
  return last_init_reason_;
}

PoseEstimate Estimator::pose_at(Timestamp t_cam) const {
  const Clone* c = state_->clone_at(t_cam);
  PGDVIO_ASSERT(c != nullptr);
  PoseEstimate p;
  p.t = t_cam;
  p.t_imu = t_cam + seconds_to_ns(state_->time_offset());  // the clone follows t_d (propagate_and_clone)
  p.R_GtoI = c->R_GtoI;
  p.p_IinG = c->p_IinG;
  p.v_IinG = state_->imu().v_IinG;
  const CameraPose cp = camera_pose(c->R_GtoI, c->p_IinG, state_->R_ItoC(), state_->p_IinC());
  p.R_GtoC = cp.R_GtoC;
  p.p_CinG = cp.p_CinG;
  return p;
}

std::optional<ImuState> Estimator::fast_pose() const {
  if (!state_ || !propagator_.newest()) return std::nullopt;
  return propagator_.predict(state_->imu(), *propagator_.newest());
}

}  // namespace pgdvio
