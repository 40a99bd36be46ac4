#pragma once
// The IMU part of the filter state, Eq. (2): orientation, position, velocity and the two biases.
// Error state (docs/conventions.md), in this order, 15 entries:
//   [δθ (3), δp (3), δv (3), δbg (3), δba (3)],  R_GtoI = Exp(−δθ) · R̂_GtoI, the rest additive.
#include <Eigen/Core>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/core/time.hpp"

namespace pgdvio {

struct ImuState {
  Timestamp t = 0;                           ///< time of this state on the IMU clock, ns
  Mat3 R_GtoI = Mat3::Identity();            ///< rotation {G} -> {I}
  Vec3 p_IinG = Vec3::Zero();                ///< position of {I} in {G}, m
  Vec3 v_IinG = Vec3::Zero();                ///< velocity of {I} in {G}, m/s
  Vec3 bg = Vec3::Zero();                    ///< gyroscope bias, rad/s
  Vec3 ba = Vec3::Zero();                    ///< accelerometer bias, m/s²

  static constexpr int kErrorSize = 15;
  /// Offsets of the blocks inside the 15-entry IMU error state.
  static constexpr int kTheta = 0, kPos = 3, kVel = 6, kBg = 9, kBa = 12;

  Mat3 R_ItoG() const { return R_GtoI.transpose(); }
};

using Mat15 = Eigen::Matrix<double, ImuState::kErrorSize, ImuState::kErrorSize>;
using Vec15 = Eigen::Matrix<double, ImuState::kErrorSize, 1>;

/// The retraction of the IMU error state: x ⊞ δx with the convention above.
ImuState retract(const ImuState& x, const Vec15& dx);

/// The inverse of retract: the δx with retract(x, δx) == y (rotation part via log).
Vec15 local(const ImuState& x, const ImuState& y);

}  // namespace pgdvio
