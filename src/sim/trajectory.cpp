#include "pgdvio/sim/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pgdvio/core/so3.hpp"

namespace pgdvio::sim {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;

/// An elementary rotation about one axis with its first and second derivatives w.r.t. time.
struct RotDerivs {
  Mat3 R, dR, ddR;
};

/// Rotation about `axis` (0 x, 1 y, 2 z) by angle a with rates da, dda.
RotDerivs elementary(int axis, double a, double da, double dda) {
  const double c = std::cos(a), s = std::sin(a);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the rotated plane (i, j)
  Mat3 R = Mat3::Zero(), D1 = Mat3::Zero(), D2 = Mat3::Zero();
  R(axis, axis) = 1.0;
  R(i, i) = c; R(i, j) = -s; R(j, i) = s; R(j, j) = c;
  D1(i, i) = -s; D1(i, j) = -c; D1(j, i) = c; D1(j, j) = -s;   // dR/da
  D2(i, i) = -c; D2(i, j) = s; D2(j, i) = -s; D2(j, j) = -c;   // d²R/da²
  return {R, D1 * da, D2 * da * da + D1 * dda};
}

Vec3 vee(const Mat3& S) { return Vec3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) * 0.5; }

/// Hamilton product of quaternions stored (x, y, z, w).
Vec4 qmul(const Vec4& a, const Vec4& b) {
  const Vec3 av = a.head<3>(), bv = b.head<3>();
  Vec4 r;
  r.head<3>() = a.w() * bv + b.w() * av + av.cross(bv);
  r.w() = a.w() * b.w() - av.dot(bv);
  return r;
}
Vec4 qconj(const Vec4& q) { return Vec4(-q.x(), -q.y(), -q.z(), q.w()); }

}  // namespace

Mat3 R_CtoB() {
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

Trajectory Trajectory::from_euler(UniformBSpline<3> p_BinG, UniformBSpline<3> ypr, Timestamp t0) {
  Trajectory t;
  t.pos_ = std::move(p_BinG);
  t.ypr_ = std::move(ypr);
  t.t0_ = t0;
  return t;
}

Trajectory Trajectory::from_quaternion(UniformBSpline<3> p_CinG, UniformBSpline<4> q_CtoG, Timestamp t0) {
  Trajectory t;
  t.quaternion_ = true;
  t.pos_ = std::move(p_CinG);
  t.quat_ = std::move(q_CtoG);
  t.t0_ = t0;
  return t;
}

CameraMotion Trajectory::camera(double t) const {
  CameraMotion m;
  m.p_CinG = pos_.eval(t, &m.v_CinG, &m.a_CinG);
  if (!quaternion_) {
    Vec3 d1, d2;
    const Vec3 a = ypr_.eval(t, &d1, &d2);
    const RotDerivs z = elementary(2, a(0), d1(0), d2(0));
    const RotDerivs y = elementary(1, a(1), d1(1), d2(1));
    const RotDerivs x = elementary(0, a(2), d1(2), d2(2));
    const Mat3 R = z.R * y.R * x.R;
    const Mat3 dR = z.dR * y.R * x.R + z.R * y.dR * x.R + z.R * y.R * x.dR;
    const Mat3 ddR = z.ddR * y.R * x.R + z.R * y.ddR * x.R + z.R * y.R * x.ddR +
                     2.0 * (z.dR * y.dR * x.R + z.dR * y.R * x.dR + z.R * y.dR * x.dR);
    // Body rates: [w]x = R^T dR, and the skew part of R^T ddR is [alpha]x.
    const Vec3 w_B = vee(R.transpose() * dR);
    const Vec3 alpha_B = vee(R.transpose() * ddR);
    const Mat3 M = R_CtoB();
    m.R_CtoG = R * M;
    m.w_C = M.transpose() * w_B;
    m.alpha_C = M.transpose() * alpha_B;
    return m;
  }
  Vec4 dq, ddq;
  const Vec4 q = quat_.eval(t, &dq, &ddq);
  const double s = q.norm(), qd = q.dot(dq);
  const Vec4 n = q / s;
  const Vec4 dn = dq / s - q * qd / (s * s * s);
  const Vec4 ddn = ddq / s - 2.0 * dq * qd / (s * s * s) - q * (dq.dot(dq) + q.dot(ddq)) / (s * s * s) +
                   3.0 * q * qd * qd / std::pow(s, 5);
  // Body-frame rates of a unit quaternion: w = 2 vec(n* ⊗ dn), alpha = 2 vec(n* ⊗ ddn).
  m.R_CtoG = Eigen::Quaterniond(n.w(), n.x(), n.y(), n.z()).toRotationMatrix();
  m.w_C = 2.0 * qmul(qconj(n), dn).head<3>();
  m.alpha_C = 2.0 * qmul(qconj(n), ddn).head<3>();
  return m;
}

ImuKinematics Trajectory::imu(double t, const Mat3& R_ItoC, const Vec3& p_IinC, double gravity) const {
  const CameraMotion c = camera(t);
  ImuKinematics k;
  const Vec3& w = c.w_C;
  k.R_ItoG = c.R_CtoG * R_ItoC;
  k.p_IinG = c.p_CinG + c.R_CtoG * p_IinC;
  // The IMU sits at a lever arm p_IinC on the rigid camera body.
  k.v_IinG = c.v_CinG + c.R_CtoG * w.cross(p_IinC);
  k.a_IinG = c.a_CinG + c.R_CtoG * (c.alpha_C.cross(p_IinC) + w.cross(w.cross(p_IinC)));
  k.gyro = R_ItoC.transpose() * w;
  k.accel = k.R_ItoG.transpose() * (k.a_IinG + Vec3(0.0, 0.0, gravity));
  return k;
}

double Trajectory::path_length_between(double a, double b) const {
  a = std::max(a, 0.0);
  b = std::min(b, duration());
  double len = 0.0;
  const double step = 0.01;
  for (double t = a; t < b; t += step) {
    const double h = std::min(step, b - t);
    Vec3 v;
    pos_.eval(t + 0.5 * h, &v);
    len += v.norm() * h;
  }
  return len;
}

}  // namespace pgdvio::sim
