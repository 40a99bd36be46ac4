#pragma once
// Sensor faults the simulator injects (a scene's `faults:` section, docs/scene-format.md): the
// misbehaviour of real recordings that an estimator must survive (docs/robustness.md, "Faults
// the estimator survives"). Every fault is off by default. Times are seconds since the
// sequence's start (the first IMU reading; the first frame comes 0.1 s later). The random
// choices (which frames drop, the jitter of each stamp) come from their own streams of the
// scene's seed, so turning a fault on leaves the noise of everything else unchanged.
//
// A dynamic object is not a fault of a sensor but of the world; it is a box with a `motion:`
// (docs/scene-format.md, boxes). A wrong initial calibration is `sensors.calibration.perturb_*`.

namespace pgdvio::sim {

struct FaultOptions {
  double frame_drop_prob = 0.0;      ///< probability that a frame is lost (never delivered), 0..1
  double drop_burst_start = -1.0;    ///< start of a burst in which every frame is lost, s (< 0: none)
  double drop_burst_duration = 0.0;  ///< length of that burst, s
  double imu_gap_start = -1.0;       ///< start of a stretch without IMU readings, s (< 0: none)
  double imu_gap_duration = 0.0;     ///< length of that stretch, s
  double depth_drop_prob = 0.0;      ///< probability that a frame comes without depth (every pixel 0), 0..1
  double depth_scale_error = 0.0;    ///< relative error of every depth value: measured × (1 + this)
  double timestamp_jitter = 0.0;     ///< frame stamps are off by a uniform error in ±this, s (the exposure is on time)
  double blackout_start = -1.0;      ///< start of a stretch of black frames without depth (lens covered), s (< 0: none)
  double blackout_duration = 0.0;    ///< length of that stretch, s
  double spin_start = -1.0;          ///< start of a fast yaw turn added to the motion, s (< 0: none)
  double spin_angle_deg = 360.0;     ///< angle of that turn, degrees
  double spin_rate_deg = 300.0;      ///< its peak yaw rate, deg/s (the turn takes 2 · angle / rate)

  template <class V> void visit(V& v) {
    v("frame_drop_prob", frame_drop_prob, "probability that a frame is lost, 0..1");
    v("drop_burst_start", drop_burst_start, "start of a burst of lost frames, s since the start (< 0: none)");
    v("drop_burst_duration", drop_burst_duration, "length of the burst of lost frames, s");
    v("imu_gap_start", imu_gap_start, "start of a stretch without IMU readings, s since the start (< 0: none)");
    v("imu_gap_duration", imu_gap_duration, "length of the stretch without IMU readings, s");
    v("depth_drop_prob", depth_drop_prob, "probability that a frame comes without depth, 0..1");
    v("depth_scale_error", depth_scale_error, "relative scale error of the depth: measured x (1 + this)");
    v("timestamp_jitter", timestamp_jitter, "frame stamps off by a uniform error within +-this, s");
    v("blackout_start", blackout_start, "start of a stretch of black frames without depth, s since the start (< 0: none)");
    v("blackout_duration", blackout_duration, "length of the stretch of black frames, s");
    v("spin_start", spin_start, "start of a fast yaw turn added to the motion, s since the start (< 0: none)");
    v("spin_angle_deg", spin_angle_deg, "angle of the fast turn, degrees");
    v("spin_rate_deg", spin_rate_deg, "peak yaw rate of the fast turn, deg/s");
  }

  /// Length of the fast turn, s: a raised-cosine rate profile peaking at spin_rate_deg.
  double spin_duration() const { return 2.0 * spin_angle_deg / spin_rate_deg; }
  /// Frame exposed t seconds after the start falls in the blackout.
  bool blacked_out(double t) const {
    return blackout_start >= 0.0 && t >= blackout_start && t < blackout_start + blackout_duration;
  }
};

}  // namespace pgdvio::sim
