// Fixed-bin timing histograms: quantiles to the bin, exact extremes, overflow.
#include "steadyhand/devices/haptic/timing_histogram.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(TimingHistogram, QuantilesAreTheCentresOfTheRankedBins) {
  TimingHistogram h;                                 // 1 µs bins up to 5 ms
  for (int i = 1; i <= 100; ++i) h.add(i * 10'000);  // 10 µs … 1000 µs
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.min_ns(), 10'000);
  EXPECT_EQ(h.max_ns(), 1'000'000);
  EXPECT_DOUBLE_EQ(h.quantile_ns(0.5), 500'500.0);  // 50th value 500 µs, bin [500, 501) µs
  EXPECT_DOUBLE_EQ(h.quantile_ns(0.99), 990'500.0);
  EXPECT_DOUBLE_EQ(h.quantile_ns(1.0), 1'000'000.0);  // clamped to the exact max
  EXPECT_DOUBLE_EQ(h.mean_ns(), 505'000.0);
}

TEST(TimingHistogram, ValuesBeyondTheLimitGoToOverflowAndReportTheExactMax) {
  TimingHistogram h;
  for (int i = 0; i < 98; ++i) h.add(1'000'000);
  h.add(7'000'000);
  h.add(9'000'000);
  EXPECT_EQ(h.overflow(), 2u);
  EXPECT_DOUBLE_EQ(h.quantile_ns(0.99), 9'000'000.0);
  EXPECT_DOUBLE_EQ(h.quantile_ns(0.5), 1'000'500.0);  // bin [1000, 1001) µs
  h.add(-5);                                          // counted as 0
  EXPECT_EQ(h.min_ns(), 0);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_DOUBLE_EQ(h.quantile_ns(0.5), 0.0);
}

}  // namespace
}  // namespace sh
