// The covariance and χ² checks of the health monitor on matrices and statistics with a known
// answer.
#include <gtest/gtest.h>

#include <cmath>

#include "pgdvio/estimator/health_monitor.hpp"

namespace pgdvio {
namespace {

MatX spd(int n) {
  MatX A = MatX::Random(n, n);
  return A * A.transpose() + MatX::Identity(n, n);
}

TEST(CovarianceCheck, AcceptsAWellConditionedCovariance) {
  const CovarianceCheck c = check_covariance(spd(40));
  EXPECT_TRUE(c.finite);
  EXPECT_TRUE(c.positive_diagonal);
  EXPECT_TRUE(c.positive_definite);
  EXPECT_LT(c.asymmetry, 1e-12);
  EXPECT_LT(c.condition, 1e6);
}

TEST(CovarianceCheck, FindsEachKindOfDamage) {
  MatX P = spd(10);
  P(3, 4) = NAN;
  EXPECT_FALSE(check_covariance(P).finite);
  P = spd(10);
  P(5, 5) = -1e-3;
  EXPECT_FALSE(check_covariance(P).positive_diagonal);
  EXPECT_FALSE(check_covariance(P).positive_definite);
  P = spd(10);
  P(2, 7) += 1e-3 * std::sqrt(P(2, 2) * P(7, 7));  // correlation off by 1e-3 on one side
  EXPECT_NEAR(check_covariance(P).asymmetry, 1e-3, 1e-9);
  // Correlation 1 − 1e-14 between two errors: near-singular whatever the units.
  P = MatX::Identity(4, 4);
  P(0, 0) = 1e-6;
  P(1, 1) = 1e4;
  P(0, 1) = P(1, 0) = (1.0 - 1e-14) * std::sqrt(P(0, 0) * P(1, 1));
  const CovarianceCheck c = check_covariance(P);
  EXPECT_TRUE(!c.positive_definite || c.condition > 1e12) << c.condition;
  // Units alone do not make it ill-conditioned.
  MatX D = MatX::Zero(3, 3);
  D.diagonal() << 1e-12, 1.0, 1e8;
  EXPECT_NEAR(check_covariance(D).condition, 1.0, 1e-12);
}

TEST(CovarianceCheck, WithoutBlockLeavesTheRest) {
  MatX P(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) P(i, j) = 10 * i + j;
  const MatX Q = without_block(P, 1, 2);
  ASSERT_EQ(Q.rows(), 2);
  EXPECT_EQ(Q(0, 0), 0);
  EXPECT_EQ(Q(0, 1), 3);
  EXPECT_EQ(Q(1, 0), 30);
  EXPECT_EQ(Q(1, 1), 33);
}

TEST(HealthMonitor, OpensAndClosesAChi2RecordWithTimes) {
  HealthOptions o;
  o.chi2_window = 10;
  o.chi2_min_count = 20;
  HealthMonitor m(o);
  const std::vector<double> good(5, 1.0), bad(5, 6.0), none;
  Timestamp t = seconds_to_ns(1.0);
  const Timestamp dt = seconds_to_ns(0.1);
  for (int k = 0; k < 20; ++k, t += dt) m.on_frame(t, good, none);
  EXPECT_TRUE(m.records().empty());
  for (int k = 0; k < 20; ++k, t += dt) m.on_frame(t, bad, none);
  ASSERT_EQ(m.records().size(), 1u);
  EXPECT_EQ(m.records()[0].kind, "chi2_high");
  // The window mean passes 3 when 5 of its 10 frames are bad ((5·6 + 5·1)/10 = 3.5; 4 give 3.0).
  EXPECT_NEAR(m.records()[0].t_begin, 1.0 + 2.0 + 0.4, 1e-9);
  EXPECT_LT(m.records()[0].t_end, 0.0);  // still open
  EXPECT_NEAR(m.records()[0].worst, 6.0, 1e-9);
  for (int k = 0; k < 20; ++k, t += dt) m.on_frame(t, good, none);
  EXPECT_GT(m.records()[0].t_end, m.records()[0].t_begin);
  // Rejections: all measurements gated.
  for (int k = 0; k < 20; ++k, t += dt) m.on_frame(t, none, good);
  ASSERT_EQ(m.records().size(), 2u);
  EXPECT_EQ(m.records()[1].kind, "gate_rejections");
}

TEST(HealthMonitor, ABrokenCovarianceStopsTheStateAndIsRecorded) {
  HealthOptions o;
  o.check_every = 5;
  HealthMonitor m(o);
  MatX P = spd(6);
  m.on_frame(seconds_to_ns(1.0), {}, {});
  ASSERT_TRUE(m.covariance_due());  // the first frame is checked
  EXPECT_TRUE(m.check(seconds_to_ns(1.0), P));
  P(1, 1) = NAN;
  for (int k = 1; k < 5; ++k) {
    m.on_frame(seconds_to_ns(1.0 + 0.1 * k), {}, {});
    EXPECT_FALSE(m.covariance_due());
  }
  m.on_frame(seconds_to_ns(1.5), {}, {});
  ASSERT_TRUE(m.covariance_due());
  EXPECT_FALSE(m.check(seconds_to_ns(1.5), P));
  ASSERT_EQ(m.records().size(), 1u);
  EXPECT_EQ(m.records()[0].kind, "covariance_nonfinite");
  EXPECT_NEAR(m.records()[0].t_begin, 1.5, 1e-9);
  EXPECT_EQ(m.covariance_checks(), 2);
  m.reset(seconds_to_ns(1.6));
  EXPECT_NEAR(m.records()[0].t_end, 1.6, 1e-9);
}

}  // namespace
}  // namespace pgdvio
