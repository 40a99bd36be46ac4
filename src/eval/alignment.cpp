#include "pgdvio/eval/alignment.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

namespace pgdvio {
namespace {

Vec3 mean_of(const std::vector<Vec3>& v) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& x : v) m += x;
  return m / static_cast<double>(v.size());
}

}  // namespace

std::optional<Similarity3> umeyama_alignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                                             bool with_scale) {
  if (src.empty() || src.size() != dst.size()) return std::nullopt;
  const double n = static_cast<double>(src.size());
  const Vec3 mu_src = mean_of(src);
  const Vec3 mu_dst = mean_of(dst);
  // Umeyama Eqs. (36)-(38): variance of src and the cross-covariance dst x src^T.
  double var_src = 0;
  Mat3 cov = Mat3::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Vec3 a = src[i] - mu_src;
    var_src += a.squaredNorm();
    cov += (dst[i] - mu_dst) * a.transpose();
  }
  var_src /= n;
  cov /= n;
  const Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 d = svd.singularValues();
  const double eps = std::numeric_limits<double>::epsilon();
  const int rank = (d.array() > eps * std::max(1.0, d(0))).count();
  if (rank < 2) return std::nullopt;  // Collinear points leave a rotation free.
  // Eq. (39): flip the smallest axis when U V^T would be a reflection.
  Vec3 sdiag = Vec3::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) sdiag(2) = -1;
  Similarity3 T;
  T.R = svd.matrixU() * sdiag.asDiagonal() * svd.matrixV().transpose();
  if (with_scale) {
    if (!(var_src > 0)) return std::nullopt;
    T.s = d.dot(sdiag) / var_src;  // Eq. (42)
  }
  T.t = mu_dst - T.s * (T.R * mu_src);  // Eq. (41)
  return T;
}

std::optional<Similarity3> posyaw_alignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst) {
  if (src.empty() || src.size() != dst.size()) return std::nullopt;
  const Vec3 mu_src = mean_of(src);
  const Vec3 mu_dst = mean_of(dst);
  // Maximise sum_i y_i · Rz(yaw) x_i over the centred points: the objective is
  // cos(yaw)·sum(x·y)_xy + sin(yaw)·sum(x × y)_z, so the optimum is their atan2.
  double c = 0, s = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Vec3 x = src[i] - mu_src;
    const Vec3 y = dst[i] - mu_dst;
    c += x.x() * y.x() + x.y() * y.y();
    s += x.x() * y.y() - x.y() * y.x();
  }
  const double yaw = std::atan2(s, c);
  Similarity3 T;
  T.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.t = mu_dst - T.R * mu_src;
  return T;
}

}  // namespace pgdvio
