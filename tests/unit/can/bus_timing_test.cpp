#include "hal/can/bus_timing.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace jointd::can {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::vector<DriveSetup> drives_with(std::size_t n, PdoMapping (*mapping)(NodeId)) {
  std::vector<DriveSetup> drives(n);
  for (std::size_t k = 0; k < n; ++k) {
    drives[k].node = *NodeId::from(static_cast<int>(k + 1));
    drives[k].mapping = mapping(drives[k].node);
  }
  return drives;
}

BusTimingReport check(std::span<const DriveSetup> drives, std::chrono::nanoseconds period = 1ms,
                      double bitrate_bit_s = 1e6, std::uint8_t sync_counter_overflow = 0) {
  return check_bus_timing("can0", drives, period, bitrate_bit_s, sync_counter_overflow, 200us);
}

// docs/design.md's default mapping, by hand: SYNC 55; per drive RPDO1 (4 bytes) 95, TPDO1 (8)
// 135, TPDO2 (5) 105 = 335 bits.
TEST(CycleBits, DefaultMappingIs335BitsPerDrivePlusTheSync) {
  const auto one = drives_with(1, default_mapping);
  const CycleBits b = cycle_bits(one, 0);
  EXPECT_EQ(b.sync, 55u);
  EXPECT_EQ(b.tpdos, 135u + 105u);
  EXPECT_EQ(b.rpdos, 95u);
  EXPECT_EQ(b.event_driven_pdos, 0u);
  EXPECT_EQ(b.total(), 55u + 335u);
  EXPECT_EQ(cycle_bits(drives_with(3, default_mapping), 0).total(), 55u + 3 * 335u);
  EXPECT_EQ(cycle_bits(one, 3).sync, 65u);  // SYNC with its 1-byte counter
}

// The compact mapping, by hand: RPDO1 (2 bytes) 75, TPDO1 (8) 135 = 210 synchronous bits; the
// event-driven RPDO2 and TPDO2 are counted apart.
TEST(CycleBits, CompactMappingIs210SynchronousBitsPerDrive) {
  const CycleBits b = cycle_bits(drives_with(3, compact_mapping), 0);
  EXPECT_EQ(b.sync, 55u);
  EXPECT_EQ(b.tpdos, 3 * 135u);
  EXPECT_EQ(b.rpdos, 3 * 75u);
  EXPECT_EQ(b.event_driven_pdos, 6u);
  EXPECT_EQ(b.total(), 685u);
}

TEST(CyclicBusLoad, CountsATpdoOfTypeNOnOneCycleInN) {
  auto drives = drives_with(1, default_mapping);
  // SYNC 55 + RPDO1 95 + TPDO1 135 + TPDO2 105 = 390 bits per cycle at 1 kHz, 1 Mbit/s.
  EXPECT_NEAR(cyclic_bus_load(drives, 1000.0, 1e6), 0.390, 1e-12);
  drives = drives_with(3, default_mapping);
  EXPECT_NEAR(cyclic_bus_load(drives, 1000.0, 1e6), (55 + 3 * 335) / 1000.0, 1e-12);
  EXPECT_NEAR(cyclic_bus_load(drives, 1000.0, 1e6, 3), (65 + 3 * 335) / 1000.0, 1e-12);  // SYNC with a counter
  drives.resize(1);
  drives[0].mapping.tpdos[1].transmission_type = 2;  // TPDO2 on every second SYNC
  EXPECT_NEAR(cyclic_bus_load(drives, 1000.0, 1e6), (55 + 95 + 135 + 105 / 2.0) / 1000.0, 1e-12);
  drives[0].mapping.tpdos[1].transmission_type = kTransmissionEventProfile;  // on change: not counted
  EXPECT_NEAR(cyclic_bus_load(drives, 1000.0, 1e6), (55 + 95 + 135) / 1000.0, 1e-12);
  EXPECT_NEAR(cyclic_bus_load(drives, 500.0, 500e3), (55 + 95 + 135) / 1000.0, 1e-12);
}

TEST(CycleFeedbackBusTime, IsSyncAndEverySynchronousTpdoAtTheBitrate) {
  auto drives = drives_with(1, default_mapping);
  EXPECT_EQ(cycle_feedback_bus_time(drives, 1e6), 295us);  // 55 + 135 + 105
  EXPECT_EQ(cycle_feedback_bus_time(drives, 500e3), 590us);
  EXPECT_EQ(cycle_feedback_bus_time(drives, 1e6, 240), 305us);
  // A TPDO of type 2 is due on every second SYNC: the worst cycle has it.
  drives[0].mapping.tpdos[1].transmission_type = 2;
  EXPECT_EQ(cycle_feedback_bus_time(drives, 1e6), 295us);
  EXPECT_EQ(cycle_feedback_bus_time(drives, 3e6), 98334ns);  // 295 bits / 3 Mbit/s, rounded up
}

// docs/design.md: two joints with the default mapping are 72 % of a 1 Mbit/s bus at 1 kHz (a
// warning), three 106 % (refused).
TEST(CheckBusTiming, DefaultMappingWarnsForTwoJointsAndRefusesThree) {
  const auto one = drives_with(1, default_mapping);
  const BusTimingReport r1 = check(one);
  EXPECT_EQ(r1.timing.verdict, BusTimingVerdict::ok);
  EXPECT_NEAR(r1.timing.cycle_fraction, 0.390, 1e-12);
  EXPECT_FALSE(r1.warning);
  EXPECT_FALSE(r1.refusal);
  EXPECT_EQ(r1.summary,
            "bus can0: 1 drive at 1000 Hz, 1 Mbit/s: cycle 390 bits = 39 % of the period (SYNC 55, TPDOs 240, "
            "RPDOs 95), average load 39 %; latency chain 0.64 ms of the 1 ms period (drive latency 0.2 ms, "
            "compute 0.05 ms)");

  const auto two = drives_with(2, default_mapping);
  const BusTimingReport r2 = check(two);
  EXPECT_EQ(r2.timing.verdict, BusTimingVerdict::warning);
  EXPECT_NEAR(r2.timing.cycle_fraction, 0.725, 1e-12);
  // 55 + 2 × 240 = 535 µs, + 200 µs + 50 µs + 2 × 95 µs = 975 µs.
  EXPECT_EQ(r2.timing.latency_chain, 975us);
  ASSERT_TRUE(r2.warning);
  EXPECT_FALSE(r2.refusal);
  EXPECT_THAT(*r2.warning, HasSubstr("cycle 725 bits = 72.5 % of the period"));
  EXPECT_THAT(*r2.warning, HasSubstr("above 70 %"));
  EXPECT_THAT(*r2.warning, HasSubstr("drive.mapping: compact"));

  const auto three = drives_with(3, default_mapping);
  const BusTimingReport r3 = check(three);
  EXPECT_EQ(r3.timing.verdict, BusTimingVerdict::refused);
  EXPECT_NEAR(r3.timing.cycle_fraction, 1.060, 1e-12);
  EXPECT_EQ(r3.timing.latency_chain, 55us + 720us + 200us + 50us + 285us);
  EXPECT_FALSE(r3.warning);
  ASSERT_TRUE(r3.refusal);
  EXPECT_EQ(*r3.refusal,
            "bus can0: 3 drives at 1000 Hz, 1 Mbit/s: cycle 1060 bits = 106 % of the period (SYNC 55, TPDOs 720, "
            "RPDOs 285), average load 106 %; latency chain 1.31 ms > the 1 ms period (drive latency 0.2 ms, "
            "compute 0.05 ms); refused (the cycle's frames need more than the period and the last RPDO would "
            "reach the drives after the next SYNC): put some joints on another bus (can.buses), use the compact "
            "mapping (drive.mapping: compact, docs/drives.md) or a longer control_period_s");
}

TEST(CheckBusTiming, CompactMappingFitsThreeJointsUnder70Percent) {
  const auto three = drives_with(3, compact_mapping);
  const BusTimingReport r = check(three);
  EXPECT_EQ(r.timing.verdict, BusTimingVerdict::ok);
  EXPECT_NEAR(r.timing.cycle_fraction, 0.685, 1e-12);
  EXPECT_NEAR(r.timing.average_load, 0.685, 1e-12);
  EXPECT_EQ(r.timing.latency_chain, 55us + 405us + 200us + 50us + 225us);
  EXPECT_FALSE(r.warning);
  EXPECT_FALSE(r.refusal);
  EXPECT_THAT(r.summary, HasSubstr("cycle 685 bits = 68.5 % of the period (SYNC 55, TPDOs 405, RPDOs 225)"));
  EXPECT_THAT(r.summary, HasSubstr("latency chain 0.935 ms of the 1 ms period"));
  EXPECT_THAT(r.summary, HasSubstr("6 event-driven PDO(s) sent on change, not counted"));
  // Four are 895 bits, 89.5 %, and their chain is 55 + 540 + 200 + 50 + 300 µs = 1.145 ms: refused.
  const BusTimingReport four = check(drives_with(4, compact_mapping));
  EXPECT_EQ(four.timing.verdict, BusTimingVerdict::refused);
  EXPECT_EQ(four.timing.latency_chain, 1145us);
}

// The bus time fits but the chain does not: a slow drive.
TEST(CheckBusTiming, RefusesALatencyChainLongerThanThePeriodOnItsOwn) {
  const auto one = drives_with(1, default_mapping);
  const BusTimingReport r = check_bus_timing("can1", one, 1ms, 1e6, 0, 700us);
  EXPECT_EQ(r.timing.verdict, BusTimingVerdict::refused);
  EXPECT_EQ(r.timing.latency_chain, 295us + 700us + 50us + 95us);
  ASSERT_TRUE(r.refusal);
  EXPECT_THAT(*r.refusal, HasSubstr("bus can1: 1 drive"));
  EXPECT_THAT(*r.refusal, HasSubstr("latency chain 1.14 ms > the 1 ms period"));
  EXPECT_THAT(*r.refusal, HasSubstr("refused (the last RPDO would reach the drives after the next SYNC)"));
  // The compute allowance is the caller's to change.
  EXPECT_EQ(check_bus_timing("can1", one, 1ms, 1e6, 0, 200us, 0ns).timing.latency_chain, 590us);
}

TEST(CheckBusTiming, ALongerPeriodMakesThreeDefaultDrivesFitAndASlowerBusMakesOneNot) {
  const auto three = drives_with(3, default_mapping);
  const BusTimingReport slow = check(three, 2ms);
  EXPECT_EQ(slow.timing.verdict, BusTimingVerdict::ok);
  EXPECT_NEAR(slow.timing.cycle_fraction, 0.530, 1e-12);
  EXPECT_THAT(slow.summary, HasSubstr("3 drives at 500 Hz, 1 Mbit/s: cycle 1060 bits = 53 % of the period"));
  const BusTimingReport low_rate = check(drives_with(1, default_mapping), 1ms, 500e3);
  // 390 bits at 500 kbit/s: 78 % of the period, a warning by itself; but the chain is 590 µs of
  // SYNC and TPDOs + 200 + 50 + 190 µs of RPDO = 1.03 ms.
  EXPECT_EQ(low_rate.timing.verdict, BusTimingVerdict::refused);
  EXPECT_THAT(low_rate.summary, HasSubstr("1 drive at 1000 Hz, 500 kbit/s: cycle 390 bits = 78 % of the period"));
  EXPECT_THAT(low_rate.summary, HasSubstr("latency chain 1.03 ms > the 1 ms period"));
}

// docs/drives.md's table of both mappings at 1 kHz on 1 Mbit/s (drive latency 200 µs), printed
// here so that the docs' figures are the code's: `can_tests --gtest_filter=BusTimingTable.*`.
TEST(BusTimingTable, IsDocsDrivesTable) {
  struct Row {
    const char* mapping;
    PdoMapping (*make)(NodeId);
    std::size_t joints;
    unsigned bits;
    std::chrono::microseconds chain;
    BusTimingVerdict verdict;
  };
  const Row rows[] = {
      {"default", default_mapping, 1, 390, 640us, BusTimingVerdict::ok},
      {"default", default_mapping, 2, 725, 975us, BusTimingVerdict::warning},
      {"default", default_mapping, 3, 1060, 1310us, BusTimingVerdict::refused},
      {"default", default_mapping, 6, 2065, 2315us, BusTimingVerdict::refused},
      {"compact", compact_mapping, 1, 265, 515us, BusTimingVerdict::ok},
      {"compact", compact_mapping, 2, 475, 725us, BusTimingVerdict::ok},
      {"compact", compact_mapping, 3, 685, 935us, BusTimingVerdict::ok},
      {"compact", compact_mapping, 6, 1315, 1565us, BusTimingVerdict::refused},
  };
  constexpr const char* kVerdict[] = {"ok", "warning", "refused"};
  std::printf(
      "| mapping | joints | bits per cycle | bus time | latency chain | verdict |\n|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const auto drives = drives_with(row.joints, row.make);
    const BusTiming t = check(drives).timing;
    std::printf("| %s | %zu | %u | %.1f %% | %.3f ms | %s |\n", row.mapping, row.joints, t.bits.total(),
                100.0 * t.cycle_fraction, 1e-6 * static_cast<double>(t.latency_chain.count()),
                kVerdict[static_cast<int>(t.verdict)]);
    EXPECT_EQ(t.bits.total(), row.bits) << row.mapping << " " << row.joints;
    EXPECT_EQ(t.latency_chain, row.chain) << row.mapping << " " << row.joints;
    EXPECT_EQ(t.verdict, row.verdict) << row.mapping << " " << row.joints;
  }
}

}  // namespace
}  // namespace jointd::can
