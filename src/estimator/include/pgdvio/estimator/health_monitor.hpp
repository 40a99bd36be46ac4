#pragma once
// The filter's check of itself (summary.json `health`): every `check_every` frames the
// covariance P must be finite, symmetric, have a positive diagonal, be positive definite and
// not near-singular; every frame the χ² statistics of the point measurements pooled over a
// window must look like a consistent filter's (mean χ²/dof ≈ 1, few gate rejections). A
// violation opens a degradation record with its time; the record closes when the check passes
// again. Nothing aborts: the estimator decides from the verdict whether tracking is lost and
// re-initializes (estimator.cpp).
#include <deque>
#include <string>
#include <vector>

#include "pgdvio/core/time.hpp"
#include "pgdvio/state/state.hpp"  // MatX

namespace pgdvio {

struct HealthOptions {
  int check_every = 30;             ///< frames between covariance checks (one Cholesky of the correlation matrix)
  double max_asymmetry = 1e-6;      ///< largest |C_ij − C_ji| of the correlation matrix C = D^-1/2 P D^-1/2
  double max_condition = 1e12;      ///< largest condition estimate of C ((max L_ii / min L_ii)², L its Cholesky factor)
  int chi2_window = 30;             ///< frames over which the point measurements' χ² are pooled
  int chi2_min_count = 40;          ///< measurements the window needs before it is judged
  double max_chi2_per_dof = 3.0;    ///< mean χ²/dof of the accepted measurements above which the filter is overconfident
  double max_rejected_share = 0.5;  ///< share of gate-rejected measurements above which the filter disagrees with its data
  double lost_after = 3.0;          ///< s without a visual update after which tracking counts as lost
  int max_records = 200;            ///< degradation records kept (later ones are only counted)
  /// While re-initializing, a still IMU window counts as still only if the dead-reckoned speed
  /// is below this, m/s: a constant-velocity drive reads like rest to the IMU, and a static start
  /// there (v = 0) put the re-initialized office drive 0.25 m off (Recovery test, seed 1).
  double reinit_max_still_speed = 0.1;

  template <class V>
  void visit(V& v) {
    v("check_every", check_every, "frames between covariance checks");
    v("max_asymmetry", max_asymmetry, "largest asymmetry of the correlation matrix");
    v("max_condition", max_condition, "largest condition estimate of the correlation matrix");
    v("chi2_window", chi2_window, "frames over which point chi2 statistics are pooled");
    v("chi2_min_count", chi2_min_count, "measurements the chi2 window needs before it is judged");
    v("max_chi2_per_dof", max_chi2_per_dof, "mean chi2/dof of accepted point measurements before a warning");
    v("max_rejected_share", max_rejected_share, "share of gate-rejected point measurements before a warning");
    v("lost_after", lost_after, "s without a visual update after which tracking is lost and re-initialized");
    v("reinit_max_still_speed", reinit_max_still_speed, "dead-reckoned speed above which a re-initialization is not static, m/s");
    v("max_records", max_records, "degradation records kept in the summary (the rest are counted)");
  }
};

/// One stretch of degraded health.
struct HealthRecord {
  std::string kind;      ///< covariance_nonfinite, covariance_nonpositive, covariance_asymmetric,
                         ///< covariance_ill_conditioned, chi2_high, gate_rejections
  double t_begin = 0.0;  ///< frame time it was first seen, s (camera clock)
  double t_end = -1.0;   ///< frame time the check passed again, s (−1: still open at the end)
  double worst = 0.0;    ///< the worst value of the checked quantity in the stretch
};

/// What one covariance check found.
struct CovarianceCheck {
  bool finite = true;
  bool positive_diagonal = true;
  bool positive_definite = true;
  double asymmetry = 0.0;  ///< max |C_ij − C_ji|
  double condition = 1.0;  ///< estimate from the Cholesky factor of C (a lower bound of cond(C))
};

/// Checks P (assumed square).
CovarianceCheck check_covariance(const MatX& P);

/// P without rows and columns [offset, offset + size).
MatX without_block(const MatX& P, int offset, int size);

class HealthMonitor {
 public:
  explicit HealthMonitor(const HealthOptions& options = {}) : options_(options) {}

  /// One processed frame at camera time t: the χ²/dof of its accepted and rejected point
  /// measurements.
  void on_frame(Timestamp t, const std::vector<double>& chi2_accepted, const std::vector<double>& chi2_rejected);
  /// A covariance check is due on the frame on_frame() last saw (every `check_every` frames).
  bool covariance_due() const { return options_.check_every > 0 && (frames_ - 1) % options_.check_every == 0; }
  /// Checks P at camera time t. Returns false when it is broken (not finite, or not positive
  /// definite): the state cannot go on. P must be free of exact dependencies the filter builds
  /// on purpose (the newest clone equals the IMU pose: leave it out, without_block()).
  bool check(Timestamp t, const MatX& P);

  /// Closes every open record at a re-initialization (the new state starts healthy).
  void reset(Timestamp t);

  const std::vector<HealthRecord>& records() const { return records_; }
  long records_dropped() const { return dropped_; }
  long covariance_checks() const { return checks_; }
  double covariance_check_ms() const { return check_ms_; }  ///< total CPU time of the checks
  const HealthOptions& options() const { return options_; }

 private:
  /// Opens (bad) or closes (!bad) the stretch of `kind`.
  void mark(const std::string& kind, bool bad, double t, double value);
  void check_chi2(double t, const std::vector<double>& accepted, const std::vector<double>& rejected);

  struct FrameChi2 {
    double sum_accepted = 0.0;
    long accepted = 0, rejected = 0;
  };
  HealthOptions options_;
  std::vector<HealthRecord> records_;
  std::vector<std::pair<std::string, std::size_t>> open_;  // kind -> index of its open record
  long dropped_ = 0;
  long frames_ = 0, checks_ = 0;
  double check_ms_ = 0.0;
  std::deque<FrameChi2> window_;
  FrameChi2 pooled_;
};

}  // namespace pgdvio
