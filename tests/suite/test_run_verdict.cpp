// The paper's failure rule at its edges: under 50 % of the sequence, or drift over 10 m.
#include <gtest/gtest.h>

#include <cmath>

#include "pgdvio/suite/run_verdict.hpp"

namespace pgdvio::suite {
namespace {

TEST(RunVerdict, PaperRuleAtItsThresholds) {
  const EvaluationSpec spec;  // 50 %, 10 m
  EXPECT_FALSE(judge_run(spec, {0.5, 10.0, 1.0}).failed);
  EXPECT_FALSE(judge_run(spec, {1.0, 0.1, 0.05}).failed);
  const RunVerdict short_run = judge_run(spec, {0.499, 0.1, 0.05});
  EXPECT_TRUE(short_run.failed);
  EXPECT_EQ(short_run.reason, "incomplete: the estimate covers 49.9 % of the sequence (needs 50 %)");
  EXPECT_EQ(judge_run(spec, {0.39, 0.1, 0.05}).reason,
            "incomplete: the estimate covers 39.0 % of the sequence (needs 50 %)");
  const RunVerdict drift = judge_run(spec, {1.0, 10.01, 4.0});
  EXPECT_TRUE(drift.failed);
  EXPECT_EQ(drift.reason, "drift: largest position error 10.01 m (allowed 10.00 m)");
  EXPECT_TRUE(judge_run(spec, {1.0, NAN, NAN}).failed);
  EvaluationSpec strict;
  strict.max_drift_m = 1.0;
  strict.min_completeness = 0.9;
  EXPECT_TRUE(judge_run(strict, {0.95, 1.5, 0.5}).failed);
  EXPECT_TRUE(judge_run(strict, {0.85, 0.5, 0.1}).failed);
  EXPECT_FALSE(judge_run(strict, {0.95, 0.5, 0.1}).failed);
}

}  // namespace
}  // namespace pgdvio::suite
