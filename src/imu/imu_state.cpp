#include "pgdvio/imu/imu_state.hpp"

namespace pgdvio {

ImuState retract(const ImuState& x, const Vec15& dx) {
  ImuState out = x;
  // R_GtoI = Exp(−δθ) R̂_GtoI, i.e. R_ItoG = R̂_ItoG Exp(δθ) (docs/conventions.md).
  out.R_GtoI = exp_so3(-dx.segment<3>(ImuState::kTheta)) * x.R_GtoI;
  out.p_IinG += dx.segment<3>(ImuState::kPos);
  out.v_IinG += dx.segment<3>(ImuState::kVel);
  out.bg += dx.segment<3>(ImuState::kBg);
  out.ba += dx.segment<3>(ImuState::kBa);
  return out;
}

}  // namespace pgdvio
