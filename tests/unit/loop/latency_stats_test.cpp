#include "loop/latency_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

namespace jointd {
namespace {

using std::chrono::nanoseconds;
using namespace std::chrono_literals;

TEST(LatencyStats, EmptyReportsZero) {
  const LatencyStats stats(1us, 100);
  EXPECT_EQ(stats.count(), 0u);
  EXPECT_EQ(stats.max(), 0ns);
  EXPECT_EQ(stats.percentile(0.5), 0ns);
  EXPECT_EQ(stats.overflow_count(), 0u);
}

// 100 durations of k µs + 0.5 µs, k = 1..100, in 1 µs bins up to 200 µs. The nearest-rank p50 is
// the 50th smallest, 50.5 µs, in bin [50, 51) µs: reported 51 µs. p99: 99.5 µs → 100 µs.
// p100 would be bin [100, 101) µs, capped at the maximum of 100.5 µs.
TEST(LatencyStats, PercentilesAreUpperBinEdgesOfTheNearestRank) {
  LatencyStats stats(1us, 200);
  for (int k = 100; k >= 1; --k) stats.add(k * 1us + 500ns);
  EXPECT_EQ(stats.count(), 100u);
  EXPECT_EQ(stats.max(), 100us + 500ns);
  EXPECT_EQ(stats.percentile(0.5), 51us);
  EXPECT_EQ(stats.percentile(0.99), 100us);
  EXPECT_EQ(stats.percentile(1.0), 100us + 500ns);
  EXPECT_EQ(stats.percentile(0.01), 2us);
  // 0.07·100 is 7.000000000000001 in floating point; the rank is still 7 (7.5 µs → 8 µs).
  EXPECT_EQ(stats.percentile(0.07), 8us);
}

TEST(LatencyStats, BinEdgesBelongToTheUpperBin) {
  LatencyStats stats(10us, 10);
  stats.add(10us);  // bin [10, 20) µs
  stats.add(25us);
  EXPECT_EQ(stats.percentile(0.5), 20us);
}

TEST(LatencyStats, OverflowKeepsCountAndExactMaximum) {
  LatencyStats stats(1us, 10);  // bins cover [0, 10) µs
  for (const nanoseconds d : {1us, 2us, 3us, 4us, 5us}) stats.add(d);
  for (const nanoseconds d : {nanoseconds{20us}, nanoseconds{50'123}, nanoseconds{30us}}) stats.add(d);
  EXPECT_EQ(stats.count(), 8u);
  EXPECT_EQ(stats.overflow_count(), 3u);
  EXPECT_EQ(stats.max(), 50'123ns);
  EXPECT_EQ(stats.percentile(0.5), 5us);        // rank 4: 4 µs, bin [4, 5) µs
  EXPECT_EQ(stats.percentile(0.99), 50'123ns);  // rank 8: in the overflow bin
}

TEST(LatencyStats, NegativeDurationsCountAsZero) {
  LatencyStats stats(1us, 10);
  stats.add(-5us);
  EXPECT_EQ(stats.count(), 1u);
  EXPECT_EQ(stats.max(), 0ns);
  EXPECT_EQ(stats.percentile(1.0), 0ns);
}

TEST(LatencyStats, ClampsTheQuantile) {
  LatencyStats stats(1us, 10);
  stats.add(3500ns);
  stats.add(7500ns);
  EXPECT_EQ(stats.percentile(-1.0), stats.percentile(0.0));
  EXPECT_EQ(stats.percentile(0.0), 4us);
  EXPECT_EQ(stats.percentile(2.0), 7500ns);
}

TEST(LatencyStats, RejectsEmptyBinnings) {
  EXPECT_THROW(LatencyStats(0ns, 10), std::invalid_argument);
  EXPECT_THROW(LatencyStats(-1us, 10), std::invalid_argument);
  EXPECT_THROW(LatencyStats(1us, 0), std::invalid_argument);
}

// The contract against exact order statistics: never below, at most one bin above, never above
// the maximum.
TEST(LatencyStats, BoundsTheExactQuantileWithinOneBin) {
  std::mt19937 random(7);
  std::lognormal_distribution<double> latency_us(3.0, 0.8);
  LatencyStats stats(1us, 500);
  std::vector<nanoseconds> all;
  for (int i = 0; i < 10'000; ++i) {
    const nanoseconds d{static_cast<std::int64_t>(latency_us(random) * 1000.0)};
    stats.add(d);
    all.push_back(d);
  }
  std::sort(all.begin(), all.end());
  for (const std::size_t rank : {1u, 10u, 5000u, 9000u, 9900u, 9990u, 10'000u}) {
    const double q = static_cast<double>(rank) / 10'000.0;
    const nanoseconds exact = all[rank - 1];
    const nanoseconds reported = stats.percentile(q);
    EXPECT_GE(reported, exact) << "q " << q;
    EXPECT_LE(reported, std::max(all.back(), exact + 1us)) << "q " << q;
    if (exact < 500us) {
      EXPECT_LE(reported, exact + 1us) << "q " << q;
    }
  }
  EXPECT_EQ(stats.max(), all.back());
}

}  // namespace
}  // namespace jointd
