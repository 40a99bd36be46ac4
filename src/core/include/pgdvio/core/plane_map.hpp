#pragma once
// The plane map of a run: every plane landmark the filter held, with its estimate and the outline
// of what was seen of it, in {G}. Filled by the plane stage, written by io (planes.json/.ply).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace pgdvio {

struct MapPlane {
  long id = 0;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  ///< unit normal, {G}; n·x = d on the plane
  double d = 0.0;                                ///< m, ≥ 0
  Eigen::Matrix3d cov_Pi = Eigen::Matrix3d::Zero();  ///< covariance of Π = n d, m² (at the last estimate)
  double area = 0.0;        ///< largest area seen in one frame, m²
  int observations = 0;     ///< frames whose planes updated or initialized it
  bool in_state = true;     ///< false: marginalized (its last estimate)
  /// ≥ 0: a ghost of plane `merged_into` found by drift suppression (Sec. III-F), merged into it
  /// (the drifting landmark into an older one in the state, or a marginalized reference into the
  /// landmark that now holds it); -1: none.
  long merged_into = -1;
  /// Angular spread of its observed normals in {G} about their mean, degrees: acos of their mean
  /// resultant length. Noise for a plane; a fit to a curved surface (a facet of a cylinder)
  /// turns with the viewpoint and spreads by degrees.
  double normal_spread_deg = 0.0;
  /// Convex outline of everything seen of the plane, on the plane, counter-clockwise about n, {G}.
  std::vector<Eigen::Vector3d> outline;
};

/// acos(|Σ n| / N) of N unit normals whose sum is `sum_n`, degrees (MapPlane::normal_spread_deg);
/// 0 below two. The mean resultant length R̄ = |Σ n| / N is cos of the spread: for small angles
/// 1 − R̄ ≈ σ²/2, σ the rms angle about the mean.
inline double normal_spread_deg(const Eigen::Vector3d& sum_n, int count) {
  if (count < 2) return 0.0;
  const double r = std::min(1.0, sum_n.norm() / count);
  return std::acos(r) * 180.0 / M_PI;
}

}  // namespace pgdvio
