#include "pgdvio/state/state.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

namespace {

constexpr int kImuDim = ImuState::kErrorSize;


/// The active variables of a compact Jacobian and the matching columns of H.
struct ActiveJacobian {
  std::vector<const Variable*> vars;
  MatX H;
};

ActiveJacobian select_active(const std::vector<const Variable*>& vars, const MatX& H) {
  int cols = 0;
  for (const Variable* v : vars) cols += v->size;
  PGDVIO_ASSERT(cols == H.cols());
  ActiveJacobian out;
  int active_cols = 0;
  for (const Variable* v : vars)
    if (v->active()) active_cols += v->size;
  out.H.resize(H.rows(), active_cols);
  int src = 0, dst = 0;
  for (const Variable* v : vars) {
    if (v->active()) {
      out.H.middleCols(dst, v->size) = H.middleCols(src, v->size);
      out.vars.push_back(v);
      dst += v->size;
    }
    src += v->size;
  }
  return out;
}

}  // namespace

State::State(const StateOptions& options, const SensorCalibration& calib)
    : options_(options),
      R_ItoC_(calib.R_ItoC),
      p_IinC_(calib.p_IinC),
      time_offset_(ns_to_seconds(calib.time_offset)),
      camera_(calib.camera),
      P_(MatX::Zero(kImuDim, kImuDim)) {
  init_calibration_covariance();
}

void State::init_calibration_covariance() {
  auto add = [this](Variable& var, const VecX& sigmas) {
    var.offset = append_block(var.size);
    P_.block(var.offset, var.offset, var.size, var.size) = sigmas.array().square().matrix().asDiagonal();
  };
  if (options_.estimate_extrinsics) {
    add(calib_vars_[0], VecX::Constant(3, options_.sigma_extrinsic_rot));
    add(calib_vars_[1], VecX::Constant(3, options_.sigma_extrinsic_pos));
  }
  if (options_.estimate_time_offset) add(calib_vars_[2], VecX::Constant(1, options_.sigma_time_offset));
  if (options_.estimate_intrinsics) {
    VecX s(CameraModel::kNumIntrinsics);
    // The distortion entries of λ (camera.hpp): k1 k2 p1 p2 k3 (radtan) or k1..k4 and an unused
    // slot (equidistant) whose Jacobian column is zero, so no update ever moves it.
    s << options_.sigma_focal, options_.sigma_focal, options_.sigma_center, options_.sigma_center,
        VecX::Constant(CameraModel::kNumIntrinsics - 4, options_.sigma_distortion);
    add(calib_vars_[3], s);
  }
  if (options_.estimate_depth_scale) add(calib_vars_[4], VecX::Constant(1, options_.sigma_depth_scale));
}

const Clone* State::clone_at(Timestamp t) const {
  auto it = clones_.find(t);
  return it == clones_.end() ? nullptr : &it->second;
}
const SlamPoint* State::point(long id) const {
  auto it = points_.find(id);
  return it == points_.end() ? nullptr : &it->second;
}
const PlaneLandmark* State::plane(long id) const {
  auto it = planes_.find(id);
  return it == planes_.end() ? nullptr : &it->second;
}

std::optional<Timestamp> State::oldest_clone() const {
  if (clones_.empty()) return std::nullopt;
  return clones_.begin()->first;
}

MatX State::covariance_of(const std::vector<const Variable*>& vars) const {
  std::vector<const Variable*> active;
  int n = 0;
  for (const Variable* v : vars)
    if (v->active()) {
      active.push_back(v);
      n += v->size;
    }
  MatX out(n, n);
  int r = 0;
  for (const Variable* a : active) {
    int c = 0;
    for (const Variable* b : active) {
      out.block(r, c, a->size, b->size) = P_.block(a->offset, b->offset, a->size, b->size);
      c += b->size;
    }
    r += a->size;
  }
  return out;
}

void State::set_imu_covariance(const Mat15& P_imu) {
  P_.topRows(kImuDim).setZero();
  P_.leftCols(kImuDim).setZero();
  P_.topLeftCorner(kImuDim, kImuDim) = 0.5 * (P_imu + P_imu.transpose());
}

int State::append_block(int size) {
  const int n = dim();
  P_.conservativeResize(n + size, n + size);
  P_.rightCols(size).setZero();
  P_.bottomRows(size).setZero();
  return n;
}

void State::remove_block(int offset, int size) {
  const int n = dim();
  const int tail = n - offset - size;
  MatX Pn(n - size, n - size);
  Pn.topLeftCorner(offset, offset) = P_.topLeftCorner(offset, offset);
  Pn.topRightCorner(offset, tail) = P_.topRightCorner(offset, tail);
  Pn.bottomLeftCorner(tail, offset) = P_.bottomLeftCorner(tail, offset);
  Pn.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  P_ = std::move(Pn);
  for (Variable* v : all_vars())
    if (v->offset > offset) v->offset -= size;
}

std::vector<Variable*> State::all_vars() {
  std::vector<Variable*> out;
  for (Variable& v : imu_vars_) out.push_back(&v);
  for (Variable& v : calib_vars_) out.push_back(&v);
  for (auto& [t, c] : clones_) out.push_back(&c.var);
  for (auto& [id, p] : points_) out.push_back(&p.var);
  for (auto& [id, p] : planes_) out.push_back(&p.var);
  return out;
}

Mat15 fej_transition(const ImuState& lin, const ImuState& cur) {
  Mat15 M = Mat15::Identity();
  const Mat3 R_ItoG_lin = lin.R_GtoI.transpose();
  M.block<3, 3>(ImuState::kTheta, ImuState::kTheta) = cur.R_GtoI * R_ItoG_lin;
  M.block<3, 3>(ImuState::kPos, ImuState::kTheta) = -skew(cur.p_IinG - lin.p_IinG) * R_ItoG_lin;
  M.block<3, 3>(ImuState::kVel, ImuState::kTheta) = -skew(cur.v_IinG - lin.v_IinG) * R_ItoG_lin;
  return M;
}

void State::propagate(const ImuState& imu_new, const Mat15& Phi_cur, const Mat15& Q) {
  // Without FEJ imu_lin_ is the current state and M = I.
  const Mat15 Phi = options_.first_estimate_jacobians ? Mat15(Phi_cur * fej_transition(imu_lin_, imu_)) : Phi_cur;
  const int n = dim();
  const int rest = n - kImuDim;
  // Only the IMU block moves; every other block is constant over the interval.
  const Mat15 P_II = P_.topLeftCorner(kImuDim, kImuDim);
  P_.topLeftCorner(kImuDim, kImuDim) = Phi * P_II * Phi.transpose() + Q;
  if (rest > 0) {
    P_.topRightCorner(kImuDim, rest) = (Phi * P_.topRightCorner(kImuDim, rest)).eval();
    P_.bottomLeftCorner(rest, kImuDim) = P_.topRightCorner(kImuDim, rest).transpose();
  }
  const Mat15 blk = P_.topLeftCorner(kImuDim, kImuDim);
  P_.topLeftCorner(kImuDim, kImuDim) = 0.5 * (blk + blk.transpose());
  imu_ = imu_lin_ = imu_new;
}

const Clone& State::clone(Timestamp t_cam, const std::optional<Vec6>& d_pose_d_td) {
  PGDVIO_ASSERT(clones_.find(t_cam) == clones_.end());
  const int n = dim();
  const Variable& pose = imu_pose_var();
  const Variable& td = time_offset_var();
  // J P over the old columns, with J = [I on the IMU pose, d_pose_d_td on t_d].
  MatX JP = P_.middleRows(pose.offset, 6);
  const bool with_td = d_pose_d_td.has_value() && td.active();
  if (with_td) JP += *d_pose_d_td * P_.row(td.offset);
  Eigen::Matrix<double, 6, 6> JPJt = JP.middleCols(pose.offset, 6);
  if (with_td) JPJt += JP.col(td.offset) * d_pose_d_td->transpose();
  const int o = append_block(6);
  P_.block(o, 0, 6, n) = JP;
  P_.block(0, o, n, 6) = JP.transpose();
  P_.block(o, o, 6, 6) = 0.5 * (JPJt + JPJt.transpose());

  Clone c;
  c.t = t_cam;
  c.R_GtoI = imu_.R_GtoI;
  c.p_IinG = imu_.p_IinG;
  // The IMU's linearization point: its yaw direction is the one the copied covariance carries.
  c.R_GtoI_lin = imu_lin_.R_GtoI;
  c.p_IinG_lin = imu_lin_.p_IinG;
  c.var.offset = o;
  return clones_.emplace(t_cam, c).first->second;
}

MatX State::PHt(const std::vector<const Variable*>& vars, const MatX& H) const {
  MatX out = MatX::Zero(dim(), H.rows());
  int c = 0;
  for (const Variable* v : vars) {
    out.noalias() += P_.middleCols(v->offset, v->size) * H.middleCols(c, v->size).transpose();
    c += v->size;
  }
  return out;
}

MatX State::HPHt(const std::vector<const Variable*>& vars, const MatX& H, const MatX& PHt_full) const {
  MatX out = MatX::Zero(H.rows(), H.rows());
  int c = 0;
  for (const Variable* v : vars) {
    out.noalias() += H.middleCols(c, v->size) * PHt_full.middleRows(v->offset, v->size);
    c += v->size;
  }
  return out;
}

void State::update(const std::vector<const Variable*>& vars, const MatX& H, const VecX& r,
                   const MatX& R) {
  PGDVIO_ASSERT(H.rows() == r.size() && R.rows() == r.size() && R.cols() == r.size());
  const ActiveJacobian a = select_active(vars, H);
  if (a.vars.empty() || r.size() == 0) return;
  const MatX PHt_ = PHt(a.vars, a.H);
  MatX S = HPHt(a.vars, a.H, PHt_) + R;
  S = 0.5 * (S + S.transpose()).eval();
  const Eigen::LLT<MatX> llt(S);
  PGDVIO_ASSERT(llt.info() == Eigen::Success);
  // With S = L Lᵀ and W = P Hᵀ L⁻ᵀ: K = W L⁻¹, δx = W (L⁻¹ r) and P ← P − K S Kᵀ = P − W Wᵀ.
  // The downdate is a symmetric rank-m update: only the lower triangle is computed (half the
  // flops of the full product over the whole covariance), then mirrored, so P stays exactly
  // symmetric.
  const MatX Wt = llt.matrixL().solve(PHt_.transpose());
  const VecX dx = Wt.transpose() * llt.matrixL().solve(r);
  P_.selfadjointView<Eigen::Lower>().rankUpdate(Wt.transpose(), -1.0);
  P_.triangularView<Eigen::StrictlyUpper>() = P_.transpose();
  apply_correction(dx);
}

void State::update(const std::vector<const Variable*>& vars, const MatX& H, const VecX& r,
                   double sigma2) {
  update(vars, H, r, MatX(sigma2 * MatX::Identity(r.size(), r.size())));
}

UpdateResult State::chi2_test(const std::vector<const Variable*>& vars, const MatX& H,
                              const VecX& r, const MatX& R, double multiplier) const {
  const ActiveJacobian a = select_active(vars, H);
  MatX S = R;
  if (!a.vars.empty()) S += HPHt(a.vars, a.H, PHt(a.vars, a.H));
  UpdateResult res;
  res.dof = static_cast<int>(r.size());
  res.chi2 = r.dot(S.llt().solve(r));
  res.threshold = multiplier * chi2_quantile95(res.dof);
  res.accepted = res.chi2 <= res.threshold;
  return res;
}

UpdateResult State::add_landmark(Variable& var, Vec3& mean,
                                 const std::vector<const Variable*>& vars, const MatX& H_x,
                                 const MatX& H_f, const VecX& r, double sigma2, double multiplier) {
  const int m = static_cast<int>(r.size());
  const int k = var.size;
  PGDVIO_ASSERT(H_f.cols() == k && H_f.rows() == m && H_x.rows() == m);
  UpdateResult result;
  if (m < k) return result;
  const ActiveJacobian a = select_active(vars, H_x);
  // Rotate the rows so that only the first k depend on the landmark; the noise stays σ² I.
  const Eigen::HouseholderQR<MatX> qr(H_f);
  const MatX Qt = qr.householderQ().transpose();
  const MatX Hf1 = (Qt * H_f).topRows(k).triangularView<Eigen::Upper>();
  const MatX Hx_rot = Qt * a.H;
  const VecX r_rot = Qt * r;
  const double scale = Hf1.diagonal().cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || Hf1.diagonal().cwiseAbs().minCoeff() < 1e-9 * scale) return result;

  const int m2 = m - k;
  if (m2 > 0) {
    result = chi2_test(a.vars, Hx_rot.bottomRows(m2), r_rot.tail(m2),
                       sigma2 * MatX::Identity(m2, m2), multiplier);
    if (!result.accepted) return result;
  }
  // Invertible part: δf = H_f1⁻¹ (r1 − H_x1 δx − n) gives the mean shift, the cross-covariance
  // −H_f1⁻¹ H_x1 P and the block H_f1⁻¹ (H_x1 P H_x1ᵀ + σ² I) H_f1⁻ᵀ.
  const MatX Hf1_inv = Hf1.inverse();
  const MatX Hx1 = Hx_rot.topRows(k);
  const MatX PHt1 = a.vars.empty() ? MatX::Zero(dim(), k) : PHt(a.vars, Hx1);
  const MatX HPHt1 = a.vars.empty() ? MatX::Zero(k, k) : HPHt(a.vars, Hx1, PHt1);
  const MatX cross = -Hf1_inv * PHt1.transpose();  // k × n
  const MatX Pff = Hf1_inv * (HPHt1 + sigma2 * MatX::Identity(k, k)) * Hf1_inv.transpose();
  const int n = dim();
  const int o = append_block(k);
  P_.block(o, 0, k, n) = cross;
  P_.block(0, o, n, k) = cross.transpose();
  P_.block(o, o, k, k) = 0.5 * (Pff + Pff.transpose());
  var.offset = o;
  mean += Hf1_inv * r_rot.head(k);
  result.accepted = true;
  // The landmark-free rows update everything, the new landmark through its cross terms.
  if (m2 > 0 && !a.vars.empty()) update(a.vars, Hx_rot.bottomRows(m2), r_rot.tail(m2), sigma2);
  return result;
}

UpdateResult State::add_point(long id, const Vec3& p_FinG, const std::vector<const Variable*>& vars,
                              const MatX& H_x, const MatX& H_f, const VecX& r, double sigma2,
                              double multiplier, const std::optional<Vec3>& p_FinG_lin) {
  // In the map (inactive) before the update inside add_landmark, so the correction reaches it.
  auto [it, ok] = points_.emplace(id, SlamPoint{id, p_FinG, {Variable::Kind::kPoint, 3}, p_FinG_lin.value_or(p_FinG)});
  PGDVIO_ASSERT(ok);
  const UpdateResult res =
      add_landmark(it->second.var, it->second.p_FinG, vars, H_x, H_f, r, sigma2, multiplier);
  if (!res.accepted) points_.erase(it);
  else if (!options_.first_estimate_jacobians) it->second.p_FinG_lin = it->second.p_FinG;
  return res;
}

UpdateResult State::add_plane(long id, const Vec3& Pi_G, const std::vector<const Variable*>& vars,
                              const MatX& H_x, const MatX& H_f, const VecX& r, double sigma2,
                              double multiplier, const std::optional<Vec3>& Pi_G_lin) {
  auto [it, ok] = planes_.emplace(id, PlaneLandmark{id, Pi_G, {Variable::Kind::kPlane, 3}, Pi_G_lin.value_or(Pi_G)});
  PGDVIO_ASSERT(ok);
  const UpdateResult res =
      add_landmark(it->second.var, it->second.Pi_G, vars, H_x, H_f, r, sigma2, multiplier);
  if (!res.accepted) planes_.erase(it);
  else if (!options_.first_estimate_jacobians) it->second.Pi_G_lin = it->second.Pi_G;
  return res;
}

void State::marginalize_clone(Timestamp t_cam) {
  auto it = clones_.find(t_cam);
  PGDVIO_ASSERT(it != clones_.end());
  const Variable v = it->second.var;
  clones_.erase(it);
  remove_block(v.offset, v.size);
}

void State::add_noise(const Variable& var, double variance) {
  PGDVIO_ASSERT(var.active() && variance >= 0.0);
  P_.block(var.offset, var.offset, var.size, var.size).diagonal().array() += variance;
}

void State::marginalize_point(long id) {
  auto it = points_.find(id);
  PGDVIO_ASSERT(it != points_.end());
  const Variable v = it->second.var;
  points_.erase(it);
  remove_block(v.offset, v.size);
}

void State::marginalize_plane(long id) {
  auto it = planes_.find(id);
  PGDVIO_ASSERT(it != planes_.end());
  const Variable v = it->second.var;
  planes_.erase(it);
  remove_block(v.offset, v.size);
}

void State::apply_correction(const VecX& dx) {
  PGDVIO_ASSERT(dx.size() == dim());
  auto rot = [&](Mat3& R_AtoB, const Variable& v) {
    R_AtoB = exp_so3(-dx.segment<3>(v.offset)) * R_AtoB;
  };
  const Variable& pose = imu_pose_var();
  rot(imu_.R_GtoI, pose);
  imu_.p_IinG += dx.segment<3>(pose.offset + 3);
  imu_.v_IinG += dx.segment<3>(imu_vel_var().offset);
  imu_.bg += dx.segment<3>(imu_bg_var().offset);
  imu_.ba += dx.segment<3>(imu_ba_var().offset);
  if (extrinsic_rot_var().active()) rot(R_ItoC_, extrinsic_rot_var());
  if (extrinsic_pos_var().active()) p_IinC_ += dx.segment<3>(extrinsic_pos_var().offset);
  if (time_offset_var().active()) time_offset_ += dx(time_offset_var().offset);
  if (intrinsics_var().active())
    camera_.set_intrinsics(camera_.intrinsics() +
                           dx.segment<CameraModel::kNumIntrinsics>(intrinsics_var().offset));
  if (depth_scale_var().active()) depth_scale_ += dx(depth_scale_var().offset);
  for (auto& [t, c] : clones_) {
    rot(c.R_GtoI, c.var);
    c.p_IinG += dx.segment<3>(c.var.offset + 3);
  }
  for (auto& [id, p] : points_)
    if (p.var.active()) p.p_FinG += dx.segment<3>(p.var.offset);
  for (auto& [id, p] : planes_)
    if (p.var.active()) p.Pi_G += dx.segment<3>(p.var.offset);
  if (!options_.first_estimate_jacobians) {
    // Jacobians at the latest values.
    imu_lin_ = imu_;
    for (auto& [t, c] : clones_) {
      c.R_GtoI_lin = c.R_GtoI;
      c.p_IinG_lin = c.p_IinG;
    }
    for (auto& [id, p] : points_) p.p_FinG_lin = p.p_FinG;
    for (auto& [id, p] : planes_) p.Pi_G_lin = p.Pi_G;
  }
}

Vec3 transform_plane(const Mat3& R, const Vec3& t, const Vec3& Pi, Mat3* J) {
  // With u = R Π: Π' = n'(d + n'ᵀt) = u (1 + s), s = uᵀt / uᵀu (the same closest point whatever
  // the sign of d'); dΠ'/du = (1 + s) I + u (ds/du)ᵀ, ds/du = t / uᵀu − 2 (uᵀt) u / (uᵀu)².
  const Vec3 u = R * Pi;
  const double uu = u.squaredNorm();
  PGDVIO_ASSERT(uu > 0.0);
  const double ut = u.dot(t), s = ut / uu;
  if (J) *J = ((1.0 + s) * Mat3::Identity() + u * (t / uu - 2.0 * ut / (uu * uu) * u).transpose()) * R;
  return (1.0 + s) * u;
}

void State::transform_rigid(const Mat3& R_T, const Vec3& t_T, const std::vector<long>& planes) {
  // Error-state Jacobian of x ↦ T ∘ x, block diagonal; identity for whatever T leaves alone.
  MatX J = MatX::Identity(dim(), dim());
  auto pose = [&](Mat3& R_GtoI, Vec3& p_IinG) {
    R_GtoI = R_GtoI * R_T.transpose();  // R_ItoG ← R_T R_ItoG: a right perturbation is unchanged
    p_IinG = R_T * p_IinG + t_T;
  };
  pose(imu_.R_GtoI, imu_.p_IinG);
  imu_.v_IinG = R_T * imu_.v_IinG;
  pose(imu_lin_.R_GtoI, imu_lin_.p_IinG);
  imu_lin_.v_IinG = R_T * imu_lin_.v_IinG;
  J.block<3, 3>(imu_pose_var().offset + 3, imu_pose_var().offset + 3) = R_T;
  J.block<3, 3>(imu_vel_var().offset, imu_vel_var().offset) = R_T;
  for (auto& [t, c] : clones_) {
    pose(c.R_GtoI, c.p_IinG);
    pose(c.R_GtoI_lin, c.p_IinG_lin);
    J.block<3, 3>(c.var.offset + 3, c.var.offset + 3) = R_T;
  }
  for (auto& [id, p] : points_) {
    p.p_FinG = R_T * p.p_FinG + t_T;
    p.p_FinG_lin = R_T * p.p_FinG_lin + t_T;
    if (p.var.active()) J.block<3, 3>(p.var.offset, p.var.offset) = R_T;
  }
  for (long id : planes) {
    const auto it = planes_.find(id);
    PGDVIO_ASSERT(it != planes_.end());
    PlaneLandmark& p = it->second;
    Mat3 Jp;
    p.Pi_G = transform_plane(R_T, t_T, p.Pi_G, &Jp);
    p.Pi_G_lin = transform_plane(R_T, t_T, p.Pi_G_lin, nullptr);
    if (p.var.active()) J.block<3, 3>(p.var.offset, p.var.offset) = Jp;
  }
  P_ = J * P_ * J.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

double State::chi2_quantile95(int dof) {
  PGDVIO_ASSERT(dof > 0);
  constexpr int kTable = 512;
  // Immutable after its one-time construction (thread-safe static init).
  static const std::array<double, kTable> table = [] {
    std::array<double, kTable> t{};
    for (int i = 1; i < kTable; ++i)
      t[i] = boost::math::quantile(boost::math::chi_squared(i), 0.95);
    return t;
  }();
  if (dof < kTable) return table[dof];
  return boost::math::quantile(boost::math::chi_squared(dof), 0.95);
}

}  // namespace pgdvio
