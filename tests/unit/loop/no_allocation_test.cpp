// The real-time paths of the loop's building blocks, measured with the allocation counter: after
// construction, they neither allocate nor free.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>

#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/spsc_ring.hpp"
#include "support/alloc_counter.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using testing::AllocationCounts;
using testing::start_counting_allocations;
using testing::stop_counting_allocations;

struct TelemetryRecord {
  std::uint64_t tick;
  std::array<double, 8> torque_nm;
};

TEST(NoAllocation, SpscRingPushPopAndDrain) {
  SpscRing<TelemetryRecord> ring(64);
  std::uint64_t sum = 0;
  start_counting_allocations();
  for (std::uint64_t i = 0; i < 1000; ++i) {  // many times around, and full at times
    (void)ring.try_push(TelemetryRecord{i, {}});
    (void)ring.try_push(TelemetryRecord{i, {}});
    if (const auto record = ring.try_pop()) sum += record->tick;
  }
  ring.drain([&](const TelemetryRecord& record) { sum += record.tick; });
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_GT(sum, 0u);
}

TEST(NoAllocation, LatencyStatsAdd) {
  LatencyStats stats(1us, 1000);
  start_counting_allocations();
  for (int i = 0; i < 5000; ++i) stats.add(i * 1us);  // into the bins and the overflow bin
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_EQ(stats.count(), 5000u);
}

TEST(NoAllocation, OverrunPolicyRecord) {
  OverrunPolicy policy({.max_consecutive = 5, .max_in_window = 100, .window_ticks = 1024});
  start_counting_allocations();
  for (int i = 0; i < 5000; ++i) policy.record(i % 7 == 0);
  policy.reset();
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
}

}  // namespace
}  // namespace jointd
