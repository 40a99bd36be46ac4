#include "pgdvio/estimator/health_monitor.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "pgdvio/points/stage_clock.hpp"

namespace pgdvio {

CovarianceCheck check_covariance(const MatX& P) {
  CovarianceCheck c;
  if (!P.allFinite()) {
    c.finite = c.positive_definite = false;
    return c;
  }
  const Eigen::VectorXd d = P.diagonal();
  if (!(d.minCoeff() > 0.0)) {
    c.positive_diagonal = c.positive_definite = false;
    return c;
  }
  // The correlation matrix: the state mixes radians, metres, seconds and pixels, so P's own
  // condition number would measure the units; C's measures near-dependence of the errors.
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const MatX C = s.asDiagonal() * P * s.asDiagonal();
  c.asymmetry = (C - C.transpose()).cwiseAbs().maxCoeff();
  const Eigen::LLT<MatX> llt(0.5 * (C + C.transpose()));
  if (llt.info() != Eigen::Success) {
    c.positive_definite = false;
    return c;
  }
  const Eigen::VectorXd l = MatX(llt.matrixL()).diagonal();
  // For C = L Lᵀ, cond(C) >= (max L_ii / min L_ii)²: a cheap lower bound of the condition number.
  if (!(l.minCoeff() > 0.0)) c.positive_definite = false;
  else c.condition = std::pow(l.maxCoeff() / l.minCoeff(), 2);
  return c;
}

MatX without_block(const MatX& P, int offset, int size) {
  const int n = static_cast<int>(P.rows()), tail = n - offset - size;
  MatX out(n - size, n - size);
  out.topLeftCorner(offset, offset) = P.topLeftCorner(offset, offset);
  out.topRightCorner(offset, tail) = P.topRightCorner(offset, tail);
  out.bottomLeftCorner(tail, offset) = P.bottomLeftCorner(tail, offset);
  out.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  return out;
}

void HealthMonitor::mark(const std::string& kind, bool bad, double t, double value) {
  auto it = std::find_if(open_.begin(), open_.end(), [&](const auto& o) { return o.first == kind; });
  if (bad) {
    if (it != open_.end()) {
      if (it->second < records_.size()) records_[it->second].worst = std::max(records_[it->second].worst, value);
      return;
    }
    if (static_cast<int>(records_.size()) >= options_.max_records) {
      ++dropped_;
      open_.emplace_back(kind, records_.size() + 1);  // open, but not recorded
      return;
    }
    records_.push_back({kind, t, -1.0, value});
    open_.emplace_back(kind, records_.size() - 1);
  } else if (it != open_.end()) {
    if (it->second < records_.size()) records_[it->second].t_end = t;
    open_.erase(it);
  }
}

bool HealthMonitor::check(Timestamp t_ns, const MatX& P) {
  const double t = ns_to_seconds(t_ns);
  const double c0 = thread_cpu_ms();
  const CovarianceCheck c = check_covariance(P);
  check_ms_ += thread_cpu_ms() - c0;
  ++checks_;
  mark("covariance_nonfinite", !c.finite, t, 1.0);
  mark("covariance_nonpositive", c.finite && !c.positive_definite, t, c.positive_diagonal ? 1.0 : 0.0);
  mark("covariance_asymmetric", c.asymmetry > options_.max_asymmetry, t, c.asymmetry);
  mark("covariance_ill_conditioned", c.positive_definite && c.condition > options_.max_condition, t, c.condition);
  return c.finite && c.positive_definite;
}

void HealthMonitor::check_chi2(double t, const std::vector<double>& accepted, const std::vector<double>& rejected) {
  FrameChi2 f;
  for (double v : accepted) f.sum_accepted += v;
  f.accepted = static_cast<long>(accepted.size());
  f.rejected = static_cast<long>(rejected.size());
  window_.push_back(f);
  pooled_.sum_accepted += f.sum_accepted;
  pooled_.accepted += f.accepted;
  pooled_.rejected += f.rejected;
  while (static_cast<int>(window_.size()) > options_.chi2_window) {
    pooled_.sum_accepted -= window_.front().sum_accepted;
    pooled_.accepted -= window_.front().accepted;
    pooled_.rejected -= window_.front().rejected;
    window_.pop_front();
  }
  const long n = pooled_.accepted + pooled_.rejected;
  if (n < options_.chi2_min_count) return;  // too few to judge: leave the records as they are
  const double mean = pooled_.accepted > 0 ? pooled_.sum_accepted / static_cast<double>(pooled_.accepted) : 0.0;
  const double share = static_cast<double>(pooled_.rejected) / static_cast<double>(n);
  mark("chi2_high", mean > options_.max_chi2_per_dof, t, mean);
  mark("gate_rejections", share > options_.max_rejected_share, t, share);
}

void HealthMonitor::on_frame(Timestamp t, const std::vector<double>& chi2_accepted,
                             const std::vector<double>& chi2_rejected) {
  ++frames_;
  check_chi2(ns_to_seconds(t), chi2_accepted, chi2_rejected);
}

void HealthMonitor::reset(Timestamp t_ns) {
  const double t = ns_to_seconds(t_ns);
  for (const auto& o : open_)
    if (o.second < records_.size()) records_[o.second].t_end = t;
  open_.clear();
  window_.clear();
  pooled_ = FrameChi2{};
  frames_ = 0;
}

}  // namespace pgdvio
