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

Vec15 local(const ImuState& x, const ImuState& y) {
  Vec15 d;
  // Exp(−δθ) = R_GtoI(y) R_GtoI(x)ᵀ.
  d.segment<3>(ImuState::kTheta) = -log_so3(y.R_GtoI * x.R_GtoI.transpose());
  d.segment<3>(ImuState::kPos) = y.p_IinG - x.p_IinG;
  d.segment<3>(ImuState::kVel) = y.v_IinG - x.v_IinG;
  d.segment<3>(ImuState::kBg) = y.bg - x.bg;
  d.segment<3>(ImuState::kBa) = y.ba - x.ba;
  return d;
}

}  // namespace pgdvio
