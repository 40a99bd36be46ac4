#include "pgdvio/imu/propagator.hpp"

#include <Eigen/Geometry>
#include <iterator>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

namespace {

using Mat15x12 = Eigen::Matrix<double, 15, 12>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

/// The RK4 state: orientation R_ItoG as a Hamilton quaternion (unnormalized inside the stages),
/// position, velocity and, when asked for, Φ and Q.
struct Rk4State {
  Eigen::Vector4d q;  // (w, x, y, z) of R_ItoG
  Vec3 p, v;
  Mat15 Phi, Q;

  Rk4State axpy(double h, const Rk4State& d, bool cov) const {
    Rk4State o;
    o.q = q + h * d.q;
    o.p = p + h * d.p;
    o.v = v + h * d.v;
    if (cov) {
      o.Phi = Phi + h * d.Phi;
      o.Q = Q + h * d.Q;
    }
    return o;
  }
};

Mat3 rot_of(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
}

/// Time derivative of the RK4 state for bias-corrected readings w_hat, a_hat (in {I}).
Rk4State derivative(const Rk4State& y, const Vec3& w_hat, const Vec3& a_hat, const Vec3& g_G,
                    const Mat12* Qc, bool cov) {
  Rk4State d;
  const Mat3 R = rot_of(y.q);
  // q̇ = ½ q ⊗ (0, ω) for the Hamilton quaternion of R_ItoG.
  const Eigen::Quaterniond qq(y.q(0), y.q(1), y.q(2), y.q(3));
  const Eigen::Quaterniond qd = qq * Eigen::Quaterniond(0.0, w_hat.x(), w_hat.y(), w_hat.z());
  d.q << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z();
  d.p = y.v;
  d.v = R * a_hat + g_G;
  if (!cov) return d;
  // Error dynamics F and noise input G (header comment).
  Mat15 F = Mat15::Zero();
  F.block<3, 3>(ImuState::kTheta, ImuState::kTheta) = -skew(w_hat);
  F.block<3, 3>(ImuState::kTheta, ImuState::kBg) = -Mat3::Identity();
  F.block<3, 3>(ImuState::kPos, ImuState::kVel) = Mat3::Identity();
  F.block<3, 3>(ImuState::kVel, ImuState::kTheta) = -R * skew(a_hat);
  F.block<3, 3>(ImuState::kVel, ImuState::kBa) = -R;
  Mat15x12 G = Mat15x12::Zero();
  G.block<3, 3>(ImuState::kTheta, 0) = -Mat3::Identity();
  G.block<3, 3>(ImuState::kVel, 3) = -R;
  G.block<3, 3>(ImuState::kBg, 6) = Mat3::Identity();
  G.block<3, 3>(ImuState::kBa, 9) = Mat3::Identity();
  d.Phi.noalias() = F * y.Phi;
  const Mat15 FQ = F * y.Q;
  d.Q = FQ + FQ.transpose() + G * (*Qc) * G.transpose();
  return d;
}

Mat12 continuous_noise(const ImuNoise& n) {
  Mat12 Qc = Mat12::Zero();
  Qc.block<3, 3>(0, 0).diagonal().setConstant(n.gyro_noise * n.gyro_noise);
  Qc.block<3, 3>(3, 3).diagonal().setConstant(n.accel_noise * n.accel_noise);
  Qc.block<3, 3>(6, 6).diagonal().setConstant(n.gyro_walk * n.gyro_walk);
  Qc.block<3, 3>(9, 9).diagonal().setConstant(n.accel_walk * n.accel_walk);
  return Qc;
}

ImuSample lerp(const ImuSample& a, const ImuSample& b, Timestamp t) {
  ImuSample s;
  s.t = t;
  if (b.t == a.t) {
    s.gyro = b.gyro;
    s.accel = b.accel;
    return s;
  }
  const double u = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  s.gyro = (1.0 - u) * a.gyro + u * b.gyro;
  s.accel = (1.0 - u) * a.accel + u * b.accel;
  return s;
}

}  // namespace

Propagator::Propagator(const ImuNoise& noise, double gravity) : noise_(noise), gravity_(gravity) {}

void Propagator::feed(const ImuSample& s) {
  PGDVIO_ASSERT(buffer_.empty() || s.t > buffer_.back().t);
  buffer_.push_back(s);
}

std::optional<Timestamp> Propagator::newest() const {
  if (buffer_.empty()) return std::nullopt;
  return buffer_.back().t;
}

void Propagator::discard_before(Timestamp t) {
  while (buffer_.size() >= 2 && buffer_[1].t <= t) buffer_.pop_front();
}

std::optional<ImuSample> Propagator::interpolate(Timestamp t) const {
  if (buffer_.empty() || t < buffer_.front().t || t > buffer_.back().t) return std::nullopt;
  auto it = std::lower_bound(buffer_.begin(), buffer_.end(), t,
                             [](const ImuSample& s, Timestamp tt) { return s.t < tt; });
  if (it->t == t || it == buffer_.begin()) return lerp(*it, *it, t);
  return lerp(*std::prev(it), *it, t);
}

std::optional<std::vector<ImuSample>> Propagator::readings_between(Timestamp t0, Timestamp t1) const {
  const auto r0 = interpolate(t0);
  const auto r1 = interpolate(t1);
  if (!r0 || !r1 || t1 < t0) return std::nullopt;
  std::vector<ImuSample> out{*r0};
  for (const ImuSample& s : buffer_)
    if (s.t > t0 && s.t < t1) out.push_back(s);
  if (t1 > t0) out.push_back(*r1);
  return out;
}

ImuState Propagator::rk4_step(const ImuState& x, const ImuSample& a, const ImuSample& b, double g,
                              const ImuNoise* noise, Mat15* Phi, Mat15* Q) {
  const bool cov = Phi != nullptr && Q != nullptr && noise != nullptr;
  const double h = ns_to_seconds(b.t - a.t);
  const Vec3 g_G(0.0, 0.0, -g);
  const Eigen::Quaterniond q0(x.R_ItoG());
  Rk4State y0{Eigen::Vector4d(q0.w(), q0.x(), q0.y(), q0.z()), x.p_IinG, x.v_IinG,
              Mat15::Identity(), Mat15::Zero()};
  const Mat12 Qc = cov ? continuous_noise(*noise) : Mat12::Zero();
  const Vec3 w0 = a.gyro - x.bg, w1 = b.gyro - x.bg, wm = 0.5 * (w0 + w1);
  const Vec3 a0 = a.accel - x.ba, a1 = b.accel - x.ba, am = 0.5 * (a0 + a1);
  const Rk4State k1 = derivative(y0, w0, a0, g_G, &Qc, cov);
  const Rk4State k2 = derivative(y0.axpy(0.5 * h, k1, cov), wm, am, g_G, &Qc, cov);
  const Rk4State k3 = derivative(y0.axpy(0.5 * h, k2, cov), wm, am, g_G, &Qc, cov);
  const Rk4State k4 = derivative(y0.axpy(h, k3, cov), w1, a1, g_G, &Qc, cov);
  auto combine = [h](const auto& v0, const auto& d1, const auto& d2, const auto& d3, const auto& d4) {
    return (v0 + (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4)).eval();
  };
  ImuState out = x;
  out.t = b.t;
  const Eigen::Vector4d q1 = combine(y0.q, k1.q, k2.q, k3.q, k4.q);
  out.R_GtoI = rot_of(q1).transpose();
  out.p_IinG = combine(y0.p, k1.p, k2.p, k3.p, k4.p);
  out.v_IinG = combine(y0.v, k1.v, k2.v, k3.v, k4.v);
  if (cov) {
    *Phi = combine(y0.Phi, k1.Phi, k2.Phi, k3.Phi, k4.Phi);
    const Mat15 Qs = combine(y0.Q, k1.Q, k2.Q, k3.Q, k4.Q);
    *Q = 0.5 * (Qs + Qs.transpose());
  }
  return out;
}

std::optional<Propagation> Propagator::propagate(const ImuState& x, Timestamp t_end) const {
  const auto readings = readings_between(x.t, t_end);
  if (!readings) return std::nullopt;
  Propagation out;
  out.x = x;
  for (size_t i = 1; i < readings->size(); ++i) {
    Mat15 Phi_k, Q_k;
    out.x = rk4_step(out.x, (*readings)[i - 1], (*readings)[i], gravity_, &noise_, &Phi_k, &Q_k);
    out.Phi = Phi_k * out.Phi;
    out.Q = Phi_k * out.Q * Phi_k.transpose() + Q_k;
  }
  out.Q = 0.5 * (out.Q + out.Q.transpose()).eval();
  out.x.t = t_end;
  out.omega = readings->back().gyro - out.x.bg;
  out.accel = readings->back().accel - out.x.ba;
  return out;
}

std::optional<ImuState> Propagator::predict(const ImuState& x, Timestamp t_end) const {
  const auto readings = readings_between(x.t, t_end);
  if (!readings) return std::nullopt;
  ImuState out = x;
  for (size_t i = 1; i < readings->size(); ++i)
    out = rk4_step(out, (*readings)[i - 1], (*readings)[i], gravity_, nullptr, nullptr, nullptr);
  out.t = t_end;
  return out;
}

}  // namespace pgdvio
