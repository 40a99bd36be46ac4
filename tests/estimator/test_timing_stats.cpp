// The streaming timing statistic behind summary.json: exact mean / min / max, quantiles within
// the stated bin resolution of the exact sorted-rank quantile, fixed memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pgdvio/estimator/timing_stats.hpp"

namespace pgdvio {
namespace {

/// The definition the histogram reproduces: sort everything, take index round(p * (n - 1)).
double exact_quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

// Largest relative error of a bin's geometric centre for a value inside the bin.
const double kResolution = std::sqrt(1.0 + TimingHistogram::kRelativeWidth) - 1.0;

TEST(TimingHistogram, EmptyIsZero) {
  TimingHistogram h;
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.mean(), 0.0);
  EXPECT_EQ(h.quantile(0.5), 0.0);
  EXPECT_EQ(h.max(), 0.0);
}

TEST(TimingHistogram, MeanMinMaxAreExact) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> d(std::log(5.0), 0.6);
  TimingHistogram h;
  double sum = 0.0, lo = 1e300, hi = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = d(rng);
    h.add(x);
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_EQ(h.count(), 20000);
  EXPECT_EQ(h.mean(), sum / 20000.0);  // same additions in the same order: bit-exact
  EXPECT_EQ(h.min(), lo);
  EXPECT_EQ(h.max(), hi);
  EXPECT_EQ(h.quantile(0.0), lo);
  EXPECT_EQ(h.quantile(1.0), hi);
}

TEST(TimingHistogram, MeanOfDyadicValuesIsExact) {
  TimingHistogram h;
  for (int k = 1; k <= 1000; ++k) h.add(0.25 * k);  // sum 125125 exactly representable
  EXPECT_EQ(h.mean(), 125.125);
}

TEST(TimingHistogram, QuantilesWithinBinResolutionOnLogNormalTimes) {
  // Frame-time-like: median 5 ms, heavy right tail.
  std::mt19937 rng(42);
  std::lognormal_distribution<double> d(std::log(5.0), 0.8);
  std::vector<double> v(100000);
  TimingHistogram h;
  for (double& x : v) h.add(x = d(rng));
  for (double p : {0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999}) {
    const double e = exact_quantile(v, p);
    EXPECT_LE(std::abs(h.quantile(p) - e), kResolution * e * (1 + 1e-9)) << "p = " << p;
  }
}

TEST(TimingHistogram, QuantilesOfUniformSpreadOverDecades) {
  // Uniform in log over 1 µs .. 10 s: every part of the bin range is exercised.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(std::log(1e-3), std::log(1e4));
  std::vector<double> v(50000);
  TimingHistogram h;
  for (double& x : v) h.add(x = std::exp(u(rng)));
  for (int i = 1; i < 100; ++i) {
    const double p = i / 100.0, e = exact_quantile(v, p);
    EXPECT_LE(std::abs(h.quantile(p) - e), kResolution * e * (1 + 1e-9)) << "p = " << p;
  }
}

TEST(TimingHistogram, OutOfRangeValues) {
  TimingHistogram h;
  for (int i = 0; i < 10; ++i) h.add(0.0);      // below kMinMs: answered within kMinMs
  for (int i = 0; i < 10; ++i) h.add(-1.0);     // negative counts as 0
  for (int i = 0; i < 10; ++i) h.add(2e5);      // above kMaxMs: the exact max
  h.add(3e5);
  EXPECT_EQ(h.count(), 31);
  EXPECT_EQ(h.min(), 0.0);
  EXPECT_LE(h.quantile(0.3), TimingHistogram::kMinMs);
  EXPECT_EQ(h.quantile(0.9), 3e5);
  EXPECT_EQ(h.max(), 3e5);
  EXPECT_EQ(h.mean(), (10 * 2e5 + 3e5) / 31.0);
}

TEST(TimingHistogram, MemoryDoesNotGrowWithCount) {
  TimingHistogram h;
  const size_t bins = h.bins();
  // Enough bins for 0.5 % resolution over nine decades, and no more than a few thousand.
  EXPECT_GT(bins, 2000u);
  EXPECT_LT(bins, 2200u);
  for (int i = 0; i < 1000000; ++i) h.add(1e-3 * (i % 100000 + 1));
  EXPECT_EQ(h.bins(), bins);
  EXPECT_EQ(h.count(), 1000000);
}

TEST(TimingHistogram, MergeEqualsAddingEverything) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> d(std::log(2.0), 1.0);
  TimingHistogram a, b, all;
  for (int i = 0; i < 5000; ++i) {
    const double x = d(rng);
    (i % 3 ? a : b).add(x);
    all.add(x);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.min(), all.min());
  EXPECT_EQ(a.max(), all.max());
  EXPECT_NEAR(a.mean(), all.mean(), 1e-12 * all.mean());
  for (double p : {0.01, 0.5, 0.9, 0.99}) EXPECT_EQ(a.quantile(p), all.quantile(p));
}

TEST(TimingStats, AddsEveryStageAndKeepsTheLastFrame) {
  TimingStats s;
  s.add({1.0, 2.0, 3.0, 4.0, 10.0});
  s.add({2.0, 4.0, 6.0, 8.0, 20.0});
  EXPECT_EQ(s.frames(), 2);
  EXPECT_EQ(s.propagation.mean(), 1.5);
  EXPECT_EQ(s.tracking.mean(), 3.0);
  EXPECT_EQ(s.update.mean(), 4.5);
  EXPECT_EQ(s.marginalization.mean(), 6.0);
  EXPECT_EQ(s.total.max(), 20.0);
  EXPECT_EQ(s.last.total, 20.0);
  FrameTimings t;
  t.planes = 7.0;
  s.add(t);
  EXPECT_EQ(s.planes.max(), 7.0);
  EXPECT_EQ(s.planes.count(), 3);
}

}  // namespace
}  // namespace pgdvio
