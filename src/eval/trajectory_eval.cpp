#include "pgdvio/eval/trajectory_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pgdvio {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// The associated poses, side by side.
struct Paired {
  std::vector<Timestamp> stamps;  // ground-truth clock
  std::vector<Vec3> gt_p, est_p;
  std::vector<Mat3> gt_R, est_R;  // body to world
};

Paired gather_pairs(const Trajectory& gt, const Trajectory& est, const std::vector<PosePair>& pairs) {
  Paired p;
  for (const PosePair& pp : pairs) {
    p.stamps.push_back(gt.stamps[pp.gt]);
    p.gt_p.push_back(gt.p_BinW[pp.gt]);
    p.est_p.push_back(est.p_BinW[pp.est]);
    p.gt_R.push_back(quat_to_rot(gt.q_BtoW[pp.gt]));
    p.est_R.push_back(quat_to_rot(est.q_BtoW[pp.est]));
  }
  return p;
}

/// Half-open index ranges of the pairs to fit on and to evaluate.
struct Ranges {
  std::size_t fit_begin = 0, fit_end = 0, eval_begin = 0, eval_end = 0;
};

/// Segments protocol: the first ground-truth gap splits the pairs into "before" (fit) and
/// "after" (evaluate). Returns a failure text when there is no such gap.
std::string split_at_gap(const Trajectory& gt, const Paired& p, double gap_s, Ranges& r) {
  const Timestamp gap = seconds_to_ns(gap_s);
  std::size_t k = 1;
  while (k < gt.size() && gt.stamps[k] - gt.stamps[k - 1] <= gap) ++k;
  if (k >= gt.size()) return fmt::format("segments: ground truth has no gap longer than {} s", gap_s);
  const Timestamp before = gt.stamps[k - 1];
  const Timestamp after = gt.stamps[k];
  std::size_t i = 0;
  while (i < p.stamps.size() && p.stamps[i] <= before) ++i;
  r.fit_begin = 0;
  r.fit_end = i;
  while (i < p.stamps.size() && p.stamps[i] < after) ++i;
  r.eval_begin = i;
  r.eval_end = p.stamps.size();
  if (r.fit_end == 0) return "segments: no associated poses before the ground-truth gap";
  if (r.eval_begin == r.eval_end) return "segments: no associated poses after the ground-truth gap";
  return {};
}

std::optional<Similarity3> fit_alignment(const std::string& align, const Paired& p, std::size_t b,
                                         std::size_t e) {
  const std::vector<Vec3> src(p.est_p.begin() + b, p.est_p.begin() + e);
  const std::vector<Vec3> dst(p.gt_p.begin() + b, p.gt_p.begin() + e);
  if (align == "se3") return umeyama_alignment(src, dst, false);
  if (align == "sim3") return umeyama_alignment(src, dst, true);
  if (align == "posyaw") return posyaw_alignment(src, dst);
  Similarity3 T;
  if (align == "origin") {
    // Moves the first fitted estimate pose exactly onto its ground truth (evo's align_origin).
    T.R = p.gt_R[b] * p.est_R[b].transpose();
    T.t = p.gt_p[b] - T.R * p.est_p[b];
  }
  return T;
}

double rotation_angle_deg(const Mat3& R) { return log_so3(R).norm() * kRadToDeg; }

/// RPE over pose pairs (i, i+K), i stepping by K: the error of the estimated relative motion
/// against the true one, E = (Q_i^-1 Q_i+K)^-1 (P_i^-1 P_i+K), as evo's RPE defines it.
void relative_errors(const Paired& p, const std::vector<Vec3>& est_p, const std::vector<Mat3>& est_R,
                     std::size_t b, std::size_t e, std::size_t k, TrajectoryEvalResult& out) {
  std::vector<double> et, er;
  for (std::size_t i = b; k > 0 && i + k < e; i += k) {
    const std::size_t j = i + k;
    const Mat3 Rq = p.gt_R[i].transpose() * p.gt_R[j];
    const Vec3 tq = p.gt_R[i].transpose() * (p.gt_p[j] - p.gt_p[i]);
    const Mat3 Rp = est_R[i].transpose() * est_R[j];
    const Vec3 tp = est_R[i].transpose() * (est_p[j] - est_p[i]);
    et.push_back((Rq.transpose() * (tp - tq)).norm());
    er.push_back(rotation_angle_deg(Rq.transpose() * Rp));
  }
  out.rpe_translation = compute_error_stats(std::move(et));
  out.rpe_rotation_deg = compute_error_stats(std::move(er));
}

/// The rotation R minimizing Σ ‖R_gt,i − R R_est,i‖_F over [b, e): the projection of
/// Σ R_gt,i R_est,iᵀ onto SO(3) (chordal L2 mean).
Mat3 orientation_alignment(const Paired& p, std::size_t b, std::size_t e) {
  Mat3 M = Mat3::Zero();
  for (std::size_t i = b; i < e; ++i) M += p.gt_R[i] * p.est_R[i].transpose();
  return orthonormalize(M);
}

/// Distances of the true positions in [b, e) from their mean.
std::vector<double> standing_still_errors(const Paired& p, std::size_t b, std::size_t e) {
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = b; i < e; ++i) mean += p.gt_p[i];
  mean /= static_cast<double>(e - b);
  std::vector<double> d;
  for (std::size_t i = b; i < e; ++i) d.push_back((p.gt_p[i] - mean).norm());
  return d;
}

TrajectoryEvalOutcome fail(std::string why) { return {std::nullopt, std::move(why)}; }

bool known_alignment(const std::string& a) {
  return a == "se3" || a == "sim3" || a == "posyaw" || a == "origin" || a == "none";
}

}  // namespace

TrajectoryEvalOutcome evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                          const TrajectoryEvalOptions& opt) {
  if (!known_alignment(opt.align)) return fail("unknown alignment '" + opt.align + "'");
  if (opt.align_first < 0 || opt.rpe_delta < 1 || !(opt.max_dt >= 0)) return fail("invalid options");
  const auto pairs = associate_stamps(gt.stamps, est.stamps, opt.max_dt);
  if (pairs.empty()) return fail(fmt::format("no poses associated within {} s", opt.max_dt));
  const Paired p = gather_pairs(gt, est, pairs);

  Ranges r{0, p.stamps.size(), 0, p.stamps.size()};
  if (opt.segments) {
    if (std::string why = split_at_gap(gt, p, opt.segment_gap, r); !why.empty()) return fail(why);
  }
  if (opt.align_first > 0) r.fit_end = std::min(r.fit_end, r.fit_begin + std::size_t(opt.align_first));
  const auto T = fit_alignment(opt.align, p, r.fit_begin, r.fit_end);
  if (!T) return fail(fmt::format("{} alignment is degenerate on {} poses (collinear or too few)", opt.align,
                                  r.fit_end - r.fit_begin));

  TrajectoryEvalResult res;
  res.pairs = p.stamps.size();
  res.aligned_on = r.fit_end - r.fit_begin;
  res.evaluated = r.eval_end - r.eval_begin;
  res.alignment = *T;
  res.stamps = p.stamps;
  res.gt_positions = p.gt_p;
  std::vector<Mat3> est_R(p.est_R.size());
  res.est_positions_aligned.resize(p.est_p.size());
  res.translation_errors.assign(p.stamps.size(), std::numeric_limits<double>::quiet_NaN());
  res.rotation_errors_deg.assign(p.stamps.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> et, er;
  for (std::size_t i = 0; i < p.stamps.size(); ++i) {
    res.est_positions_aligned[i] = T->apply(p.est_p[i]);
    est_R[i] = T->R * p.est_R[i];
    if (i < r.eval_begin || i >= r.eval_end) continue;
    res.translation_errors[i] = (res.est_positions_aligned[i] - p.gt_p[i]).norm();
    et.push_back(res.translation_errors[i]);
    res.rotation_errors_deg[i] = rotation_angle_deg(p.gt_R[i].transpose() * est_R[i]);
    er.push_back(res.rotation_errors_deg[i]);
  }
  res.translation = compute_error_stats(std::move(et));
  res.rotation_deg = compute_error_stats(std::move(er));
  const Mat3 R_orient = orientation_alignment(p, r.fit_begin, r.fit_end);
  std::vector<double> era;
  for (std::size_t i = r.eval_begin; i < r.eval_end; ++i)
    era.push_back(rotation_angle_deg(p.gt_R[i].transpose() * R_orient * p.est_R[i]));
  res.rotation_aligned_deg = compute_error_stats(std::move(era));
  res.standing_still = compute_error_stats(standing_still_errors(p, r.eval_begin, r.eval_end));
  relative_errors(p, res.est_positions_aligned, est_R, r.eval_begin, r.eval_end,
                  static_cast<std::size_t>(opt.rpe_delta), res);
  return {std::move(res), {}};
}

}  // namespace pgdvio
