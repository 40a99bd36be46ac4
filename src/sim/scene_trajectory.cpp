// Turns a scene's waypoint list into a smooth, physically plausible trajectory.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgdvio/sim/trajectory.hpp"

namespace pgdvio::sim {

namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kControlDt = 0.05;    // s between spline control points
constexpr double kPathStep = 0.01;     // m between samples of the dense path
constexpr double kDeg = std::numbers::pi / 180.0;

/// The waypoints repeated `loops` times (a closed list is not doubled at the seam).
std::vector<Vec3> looped_waypoints(const TrajectorySpec& spec) {
  const auto& w = spec.waypoints;
  const bool closed = (w.front() - w.back()).norm() < 1e-6;
  std::vector<Vec3> out(w.begin(), w.end());
  for (int l = 1; l < spec.loops; ++l) {
    if (!closed) out.push_back(w.front());
    out.insert(out.end(), w.begin() + 1, w.end());
  }
  std::vector<Vec3> dedup;
  for (const Vec3& p : out)
    if (dedup.empty() || (p - dedup.back()).norm() > 1e-6) dedup.push_back(p);
  return dedup;
}

void append_line(std::vector<Vec3>& pts, const Vec3& a, const Vec3& b) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kPathStep)));
  for (int i = 1; i <= n; ++i) pts.push_back(a + (b - a) * (static_cast<double>(i) / n));
}

/// Polyline with every corner replaced by a quadratic Bézier tangent to both legs.
std::vector<Vec3> rounded_path(const std::vector<Vec3>& w, double radius) {
  std::vector<Vec3> pts{w.front()};
  Vec3 cursor = w.front();
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const Vec3 a = (w[i] - w[i - 1]).normalized(), b = (w[i + 1] - w[i]).normalized();
    const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    double l = radius * std::tan(0.5 * std::min(angle, 2.8));
    l = std::min({l, 0.45 * (w[i] - w[i - 1]).norm(), 0.45 * (w[i + 1] - w[i]).norm()});
    const Vec3 entry = w[i] - a * l, exit = w[i] + b * l;
    append_line(pts, cursor, entry);
    const int n = std::max(2, static_cast<int>(std::ceil(2.0 * l / kPathStep)));
    for (int k = 1; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      pts.push_back((1 - u) * (1 - u) * entry + 2 * u * (1 - u) * w[i] + u * u * exit);
    }
    cursor = exit;
  }
  append_line(pts, cursor, w.back());
  return pts;
}

/// Dense path with arc length, unwrapped heading and the speed profile.
struct DensePath {
  std::vector<Vec3> p;
  std::vector<double> s, heading, v, t;  // m, rad, m/s, s since the motion starts
};

void compute_heading(DensePath& d) {
  const std::size_t n = d.p.size();
  d.heading.assign(n, 0.0);
  double prev = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t a = j + 1 < n ? j : j - 1;
    const Vec3 dir = d.p[a + 1] - d.p[a];
    double h = dir.head<2>().norm() > 1e-9 ? std::atan2(dir.y(), dir.x()) : prev;
    if (j > 0) h = prev + std::remainder(h - prev, 2.0 * std::numbers::pi);
    d.heading[j] = prev = h;
  }
}

void compute_speed(DensePath& d, const TrajectorySpec& spec) {
  const std::size_t n = d.p.size();
  const int win = 8;  // samples each side: curvature is taken as the largest nearby
  d.v.assign(n, spec.speed);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t a = j >= 1 ? j - 1 : 0, b = std::min(n - 1, j + 1);
    const double k = std::abs(d.heading[b] - d.heading[a]) / std::max(1e-9, d.s[b] - d.s[a]);
    for (std::size_t q = j >= win ? j - win : 0; q < std::min(n, j + win + 1); ++q)
      d.v[q] = std::min(d.v[q], spec.max_yaw_rate / std::max(k, 1e-9));
  }
  d.v.front() = d.v.back() = 0.0;
  for (std::size_t j = 1; j < n; ++j)
    d.v[j] = std::min(d.v[j], std::sqrt(d.v[j - 1] * d.v[j - 1] + 2.0 * spec.max_accel * (d.s[j] - d.s[j - 1])));
  for (std::size_t j = n - 1; j-- > 0;)
    d.v[j] = std::min(d.v[j], std::sqrt(d.v[j + 1] * d.v[j + 1] + 2.0 * spec.max_accel * (d.s[j + 1] - d.s[j])));
  d.t.assign(n, 0.0);
  for (std::size_t j = 1; j < n; ++j)
    d.t[j] = d.t[j - 1] + (d.s[j] - d.s[j - 1]) / std::max(1e-3, 0.5 * (d.v[j] + d.v[j - 1]));
}

DensePath make_dense_path(const TrajectorySpec& spec) {
  DensePath d;
  d.p = rounded_path(looped_waypoints(spec), spec.corner_radius);
  d.s.assign(d.p.size(), 0.0);
  for (std::size_t j = 1; j < d.p.size(); ++j) d.s[j] = d.s[j - 1] + (d.p[j] - d.p[j - 1]).norm();
  compute_heading(d);
  compute_speed(d, spec);
  return d;
}

/// Samples the dense path at motion time tm: position, heading and speed.
struct PathSample {
  Vec3 p;
  double heading, v;
};

PathSample sample(const DensePath& d, double tm) {
  if (tm <= 0.0) return {d.p.front(), d.heading.front(), 0.0};
  if (tm >= d.t.back()) return {d.p.back(), d.heading.back(), 0.0};
  const std::size_t j = std::upper_bound(d.t.begin(), d.t.end(), tm) - d.t.begin();
  const double u = (tm - d.t[j - 1]) / std::max(1e-12, d.t[j] - d.t[j - 1]);
  return {d.p[j - 1] + u * (d.p[j] - d.p[j - 1]), d.heading[j - 1] + u * (d.heading[j] - d.heading[j - 1]),
          d.v[j - 1] + u * (d.v[j] - d.v[j - 1])};
}

/// Handheld walking: vertical bob at the step frequency, lateral sway and roll at half of it.
void add_walking(const PathSample& ps, double tm, double e, std::normal_distribution<double>& n01,
                 std::mt19937_64& rng, Vec3& p, Vec3& ypr) {
  const double step_hz = 1.8, two_pi = 2.0 * std::numbers::pi;
  const Vec3 lateral(-std::sin(ps.heading), std::cos(ps.heading), 0.0);
  p.z() += e * 0.012 * std::sin(two_pi * step_hz * tm);
  p += lateral * (e * 0.01 * std::sin(two_pi * 0.5 * step_hz * tm));
  ypr(2) += e * 1.5 * kDeg * std::sin(two_pi * 0.5 * step_hz * tm + 0.5);
  ypr(1) += e * 1.0 * kDeg * std::sin(two_pi * step_hz * tm + 1.0);
  p += e * 0.001 * Vec3(n01(rng), n01(rng), n01(rng));
  ypr += e * 0.1 * kDeg * Vec3(n01(rng), n01(rng), n01(rng));
}

/// faults.spin: a yaw turn by spin_angle_deg with the raised-cosine rate A/D (1 − cos 2πu),
/// u = (τ − start)/D, whose peak is 2A/D = spin_rate_deg; its integral is the offset.
double spin_yaw(const FaultOptions& f, double tau) {
  if (f.spin_start < 0.0) return 0.0;
  const double D = f.spin_duration(), u = std::clamp((tau - f.spin_start) / D, 0.0, 1.0);
  return f.spin_angle_deg * kDeg * (u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi));
}

}  // namespace

Vec3 scene_start_position(const Scene& scene) { return scene.trajectory.waypoints.front(); }

Trajectory make_scene_trajectory(const Scene& scene, const Vec3& origin_shift, Timestamp t0,
                                 std::mt19937_64& rng) {
  const TrajectorySpec& spec = scene.trajectory;
  const DensePath d = make_dense_path(spec);
  const double total = spec.start_still + d.t.back() + spec.end_still;
  const int n = static_cast<int>(std::ceil(total / kControlDt)) + 3;
  std::vector<Vec3> pos(n), ypr(n);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const double tau = (k - 1) * kControlDt;          // control point k is centred here
    const double tm = tau - spec.start_still;         // time since the motion started
    const PathSample ps = sample(d, tm);
    const double e = ps.v / spec.speed;               // motion envelope: 0 at rest
    Vec3 p = ps.p - origin_shift;
    Vec3 a(ps.heading, spec.pitch_deg * kDeg, 0.0);
    a(0) += spin_yaw(scene.faults, tau);
    a(0) += e * spec.look_around_deg * kDeg * std::sin(2.0 * std::numbers::pi * tm / spec.look_around_period);
    if (spec.kind == TrajectoryKind::kHandheld) {
      add_walking(ps, tm, e, n01, rng, p, a);
    } else {
      // Wheels on a floor: sub-millimetre bumps and small roll/pitch vibration.
      p.z() += e * 0.0005 * n01(rng);
      a(1) += e * 0.1 * kDeg * n01(rng);
      a(2) += e * 0.1 * kDeg * n01(rng);
    }
    pos[k] = p;
    ypr[k] = a;
  }
  return Trajectory::from_euler(UniformBSpline<3>(pos, 0.0, kControlDt), UniformBSpline<3>(ypr, 0.0, kControlDt), t0);
}

}  // namespace pgdvio::sim
