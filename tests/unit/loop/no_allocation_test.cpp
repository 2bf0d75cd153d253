// The real-time paths of the loop's building blocks, measured with the allocation counter: after
// construction, they neither allocate nor free. The CAN backend's tick too, over several buses.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "can/simulated_bus.hpp"
#include "hal/can/cia402_arm.hpp"
#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/spsc_ring.hpp"
#include "support/alloc_counter.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using test::AllocationCounts;
using test::start_counting_allocations;
using test::stop_counting_allocations;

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

// Issue 13: nothing allocated per tick whatever the number of buses. Two buses of three
// simulated drives each (in their own threads, which the counter does not see), joints
// interleaved across them.
TEST(NoAllocation, ArmOfTwoBusesReadWriteAndHalt) {
  using namespace std::chrono_literals;
  can::test::SimulatedBus left(3), right(3);
  std::vector<std::unique_ptr<can::Cia402Bus>> buses;
  buses.push_back(std::make_unique<can::Cia402Bus>(left.setup, left.master_socket("left")));
  buses.push_back(std::make_unique<can::Cia402Bus>(right.setup, right.master_socket("right")));
  can::Cia402Arm arm(std::move(buses), {0, 1, 0, 1, 0, 1});
  arm.configure();
  arm.activate();
  JointArray<hal::JointFeedback> feedback(6);
  JointArray<double> torque_nm(6);
  for (double& t : torque_nm) t = 0.5;
  int ok = 0;
  start_counting_allocations();
  for (int k = 0; k < 200; ++k) {
    ok += arm.read(hal::Clock::now() + 20ms, feedback) == hal::IoStatus::ok ? 1 : 0;
    arm.write(torque_nm);
  }
  arm.halt(hal::DriveStop::quick_stop);
  (void)arm.io_fault();
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_GE(ok, 150);  // the ticks ran against answering drives (a shared machine may make a few late)
  EXPECT_EQ(arm.sync_skew().samples(), 200u);
  // For docs/performance.md: --gtest_output=xml shows them.
  RecordProperty("sync_skew_max_ns", static_cast<int>(arm.sync_skew().max().count()));
  RecordProperty("sync_skew_mean_ns", static_cast<int>(arm.sync_skew().mean().count()));
}

}  // namespace
}  // namespace jointd
