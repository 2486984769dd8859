#include <gtest/gtest.h>

#include "seamtrack/runtime/histogram.hpp"

using namespace seamtrack::runtime;

TEST(Histogram, BinsAreContiguousAndMonotonic) {
  int last = -1;
  for (std::int64_t ns = 0; ns < 100000; ++ns) {
    const int b = LatencyHistogram::bin_of(ns);
    ASSERT_GE(b, last);
    ASSERT_LE(b, last + 1);
    last = b;
  }
}

TEST(Histogram, QuantilesWithinFourPercent) {
  LatencyHistogram h;
  for (std::int64_t i = 1; i <= 10000; ++i) h.record(i * 1000);  // 1 us .. 10 ms uniform
  const auto s = h.summary();
  EXPECT_EQ(s.count, 10000u);
  EXPECT_NEAR(s.p50_ns, 5.0e6, 0.04 * 5.0e6);
  EXPECT_NEAR(s.p99_ns, 9.9e6, 0.04 * 9.9e6);
  EXPECT_DOUBLE_EQ(s.max_ns, 1.0e7);
  EXPECT_DOUBLE_EQ(s.min_ns, 1000);
  EXPECT_NEAR(s.mean_ns, 5.0005e6, 1);
  h.reset();
  EXPECT_EQ(h.summary().count, 0u);
  EXPECT_EQ(h.quantile(0.5), 0);
}
