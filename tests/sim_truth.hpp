#pragma once
// Shared by the filter tests that run on the simulator: the true IMU state at a time, as the
// filter's ImuState (rotation, position, velocity, biases).
#include "pgdvio/imu/imu_state.hpp"
#include "pgdvio/sim/simulation.hpp"

namespace pgdvio::testing {

inline ImuState true_imu_state(const sim::Simulation& sim, Timestamp t_imu) {
  const sim::ImuStateGt gt = sim.imu_state_at(t_imu);
  ImuState x;
  x.t = t_imu;
  x.R_GtoI = gt.R_ItoG.transpose();
  x.p_IinG = gt.p_IinG;
  x.v_IinG = gt.v_IinG;
  x.bg = gt.bg;
  x.ba = gt.ba;
  return x;
}

}  // namespace pgdvio::testing
