#pragma once
// IMU propagation (Sec. III-B): the mean by RK4 of the continuous kinematics
//   Ṙ_ItoG = R_ItoG [ω_m − b_g]×,  ṗ = v,  v̇ = R_ItoG (a_m − b_a) + g,  ḃ_g = ḃ_a = 0,
// with the readings linearly interpolated inside each sample interval and to the end times, and
// the error-state transition Φ and noise Q integrated along the same RK4 stages, so Φ is the
// derivative of the mean propagation itself (up to the integrator's O(h⁵) error), not a
// separate first-order approximation. Noise from the continuous-time densities of ImuNoise.
//
// Error state and retraction: ImuState (R_GtoI = Exp(−δθ) R̂_GtoI, i.e. a body-frame rotation
// error), so δθ̇ = −[ω̂]× δθ − δb_g − n_g and δv̇ = −R̂_ItoG [â]× δθ − R̂_ItoG (δb_a + n_a).
#include <deque>
#include <optional>
#include <vector>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/imu/imu_state.hpp"

namespace pgdvio {

/// The outcome of propagating an ImuState from its time to a target time.
struct Propagation {
  ImuState x;            ///< the propagated mean
  Mat15 Phi = Mat15::Identity();  ///< error-state transition
  Mat15 Q = Mat15::Zero();        ///< accumulated discrete noise covariance
  Vec3 omega = Vec3::Zero();      ///< bias-corrected angular rate in {I} at the end, rad/s
  Vec3 accel = Vec3::Zero();      ///< bias-corrected specific force in {I} at the end, m/s²
};

class Propagator {
 public:
  Propagator(const ImuNoise& noise, double gravity);

  /// Buffers one reading. Readings must come in increasing time.
  void feed(const ImuSample& s);
  /// Time of the newest buffered reading (nullopt if none).
  std::optional<Timestamp> newest() const;
  /// The buffered readings (oldest first).
  const std::deque<ImuSample>& buffer() const { return buffer_; }
  /// Drops readings no longer needed to propagate from `t` (keeps the one at or before t).
  void discard_before(Timestamp t);

  /// Mean, Φ and Q from x.t to t_end (IMU clock). nullopt if the buffer does not cover
  /// [x.t, t_end] or t_end < x.t.
  std::optional<Propagation> propagate(const ImuState& x, Timestamp t_end) const;
  /// Mean only (no covariance): the fast high-rate pose output.
  std::optional<ImuState> predict(const ImuState& x, Timestamp t_end) const;

  /// The reading at time t, linearly interpolated (nullopt outside the buffer).
  std::optional<ImuSample> interpolate(Timestamp t) const;
  /// The readings from t0 to t1: interpolated at both ends, the buffer's own in between (nullopt
  /// where the buffer does not cover [t0, t1]).
  std::optional<std::vector<ImuSample>> readings_between(Timestamp t0, Timestamp t1) const;

  /// Mean and Φ over one interval of length dt with readings varying linearly from a to b.
  /// Exposed for tests. Φ, Q are skipped when the pointers are null.
  static ImuState rk4_step(const ImuState& x, const ImuSample& a, const ImuSample& b, double g,
                           const ImuNoise* noise, Mat15* Phi, Mat15* Q);

 private:
  ImuNoise noise_;
  double gravity_;
  std::deque<ImuSample> buffer_;
};

}  // namespace pgdvio
