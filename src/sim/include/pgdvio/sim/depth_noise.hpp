#pragma once
// Structured-light / active-stereo depth noise after Nguyen, Izadi & Lovell (3DIMPVT 2012):
// axial σ_z(z, θ) = 0.0012 + 0.0019 (z − 0.4)² + 0.0001/√z · θ²/(π/2 − θ)²  (metres),
// lateral σ_L(θ) = base + 0.035 θ/(π/2 − θ)  (pixels), θ the incidence angle to the surface normal.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pgdvio::sim {

inline double axial_depth_sigma(double z, double theta) {
  const double g = std::min(theta, 1.5);  // keep the incidence term finite at grazing rays
  const double r = g / (0.5 * std::numbers::pi - g);
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4) + 0.0001 / std::sqrt(std::max(z, 1e-3)) * r * r;
}

inline double lateral_depth_sigma_px(double theta, double base_px) {
  const double g = std::min(theta, 1.5);
  return base_px + 0.035 * g / (0.5 * std::numbers::pi - g);
}

/// Rounds metres to the sensor's 1 mm resolution.
inline double quantize_mm(double z) { return std::round(z * 1000.0) / 1000.0; }

}  // namespace pgdvio::sim
