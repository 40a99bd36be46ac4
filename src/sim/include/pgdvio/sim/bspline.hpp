#pragma once
// Uniform cubic B-spline in R^N with analytic first and second derivatives. C² everywhere, so
// an IMU synthesised from it reads exact derivatives of the ground-truth motion.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "pgdvio/core/assert.hpp"

namespace pgdvio::sim {

template <int N>
class UniformBSpline {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  UniformBSpline() = default;
  /// Control point k is centred at time t0 + (k - 1) dt; the curve is defined on
  /// [t0, t0 + (n - 3) dt] and held constant (zero derivatives) outside.
  UniformBSpline(std::vector<Vec> control, double t0, double dt)
      : ctrl_(std::move(control)), t0_(t0), dt_(dt) {
    PGDVIO_ASSERT(ctrl_.size() >= 4 && dt_ > 0.0);
  }

  double t_begin() const { return t0_; }
  double t_end() const { return t0_ + static_cast<double>(ctrl_.size() - 3) * dt_; }
  double dt() const { return dt_; }
  const std::vector<Vec>& control() const { return ctrl_; }

  /// Value at t; optional first (per second) and second (per second²) derivatives.
  Vec eval(double t, Vec* d1 = nullptr, Vec* d2 = nullptr) const {
    const int segments = static_cast<int>(ctrl_.size()) - 3;
    double s = (t - t0_) / dt_;
    bool outside = false;
    if (s < 0.0) { s = 0.0; outside = true; }
    if (s > segments) { s = segments; outside = true; }
    int i = std::min(static_cast<int>(std::floor(s)), segments - 1);
    const double u = s - i, u2 = u * u, u3 = u2 * u, v = 1.0 - u;
    const double b[4] = {v * v * v / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0,
                         (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0};
    Vec p = Vec::Zero();
    for (int j = 0; j < 4; ++j) p += b[j] * ctrl_[i + j];
    if (d1) {
      const double db[4] = {-0.5 * v * v, 0.5 * (3.0 * u2 - 4.0 * u), 0.5 * (-3.0 * u2 + 2.0 * u + 1.0), 0.5 * u2};
      d1->setZero();
      if (!outside)
        for (int j = 0; j < 4; ++j) *d1 += (db[j] / dt_) * ctrl_[i + j];
    }
    if (d2) {
      const double ddb[4] = {v, 3.0 * u - 2.0, 1.0 - 3.0 * u, u};
      d2->setZero();
      if (!outside)
        for (int j = 0; j < 4; ++j) *d2 += (ddb[j] / (dt_ * dt_)) * ctrl_[i + j];
    }
    return p;
  }

 private:
  std::vector<Vec> ctrl_;
  double t0_ = 0.0;
  double dt_ = 1.0;
};

}  // namespace pgdvio::sim
