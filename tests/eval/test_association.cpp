#include <gtest/gtest.h>

#include "pgdvio/eval/association.hpp"

namespace pgdvio {
namespace {

// Quarter seconds keep every difference exact in binary floating point.
constexpr Timestamp kQ = 250'000'000;

TEST(Association, NearestWithinMaxDtInclusive) {
  const std::vector<Timestamp> gt = {0, 4 * kQ, 8 * kQ, 12 * kQ, 16 * kQ, 20 * kQ};
  const std::vector<Timestamp> est = {1 * kQ, 7 * kQ, 18 * kQ + 1, 30 * kQ};
  const auto pairs = associate_stamps(gt, est, 0.25);
  // est is shorter: each estimate stamp looks for its nearest ground truth. 18q + 1 ns is
  // 2q - 1 ns from 20q, too far; 30q has nothing near.
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].gt, 0u);
  EXPECT_EQ(pairs[0].est, 0u);
  EXPECT_EQ(pairs[1].gt, 2u);
  EXPECT_EQ(pairs[1].est, 1u);
}

TEST(Association, BoundaryAndTies) {
  const std::vector<Timestamp> gt = {0, 4 * kQ, 8 * kQ};
  // 2q is exactly between 0 and 4q: the earlier stamp wins; 9q is exactly max_dt away.
  const std::vector<Timestamp> est = {2 * kQ, 9 * kQ};
  const auto pairs = associate_stamps(gt, est, 0.5);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].gt, 0u);
  EXPECT_EQ(pairs[1].gt, 2u);
  ASSERT_EQ(associate_stamps(gt, est, 0.25).size(), 1u);
  EXPECT_EQ(associate_stamps(gt, est, 0.25)[0].est, 1u);
}

TEST(Association, SearchesFromTheShorterTrajectory) {
  // Ground truth is shorter: each of its stamps takes the nearest estimate, and one estimate
  // can serve two ground-truth poses.
  const std::vector<Timestamp> gt = {4 * kQ, 6 * kQ};
  const std::vector<Timestamp> est = {0, 5 * kQ, 20 * kQ};
  const auto pairs = associate_stamps(gt, est, 0.5);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].est, 1u);
  EXPECT_EQ(pairs[1].est, 1u);
  EXPECT_EQ(pairs[0].gt, 0u);
  EXPECT_EQ(pairs[1].gt, 1u);
}

TEST(Association, EmptyInputs) {
  EXPECT_TRUE(associate_stamps({}, {1, 2}, 0.01).empty());
  EXPECT_TRUE(associate_stamps({1, 2}, {}, 0.01).empty());
}

TEST(Association, SecondsAreTheParsedDecimal) {
  EXPECT_EQ(stamp_to_seconds_exact(1311868164363181000LL), 1311868164.363181);
  EXPECT_EQ(stamp_to_seconds_exact(1429843360791LL), 1429.843360791);
  EXPECT_EQ(stamp_to_seconds_exact(-1500000000LL), -1.5);
}

}  // namespace
}  // namespace pgdvio
