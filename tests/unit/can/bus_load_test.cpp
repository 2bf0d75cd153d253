#include "hal/can/bus_load.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "hal/can/pdo_map.hpp"

namespace jointd::can {
namespace {

TEST(BusLoad, WorstCaseFrameBits) {
  EXPECT_EQ(frame_bits_worst_case(0), 55u);
  EXPECT_EQ(frame_bits_worst_case(4), 95u);
  EXPECT_EQ(frame_bits_worst_case(8), 135u);  // 135 µs at 1 Mbit/s
}

// docs/design.md's default mapping: RPDO1 4, TPDO1 8, TPDO2 5 data bytes.
const NodeId kNode1 = *NodeId::from(1);
const std::uint8_t kRpdo1Dlc = default_rpdo1(kNode1).dlc();
const std::uint8_t kTpdo1Dlc = default_tpdo1(kNode1).dlc();
const std::uint8_t kTpdo2Dlc = default_tpdo2(kNode1).dlc();

TEST(BusLoad, OneJointAt2500HzIsAboutTheWholeBus) {
  // SYNC + RPDO1 + TPDO1 + TPDO2 = 55 + 95 + 135 + 105 = 390 bits.
  const std::array<std::uint8_t, 4> cycle{0, kRpdo1Dlc, kTpdo1Dlc, kTpdo2Dlc};
  EXPECT_EQ(cycle_bits_worst_case(cycle), 390u);
  EXPECT_DOUBLE_EQ(bus_load_fraction(cycle, 2500.0, 1e6), 0.975);
}

TEST(BusLoad, TwoJointsAt1kHzShareOneSync) {
  // 55 + 2 · 335 = 725 bits per cycle: 72.5 % worst case at 1 Mbit/s.
  const std::array<std::uint8_t, 7> cycle{0, kRpdo1Dlc, kTpdo1Dlc, kTpdo2Dlc, kRpdo1Dlc, kTpdo1Dlc, kTpdo2Dlc};
  EXPECT_DOUBLE_EQ(bus_load_fraction(cycle, 1000.0, 1e6), 0.725);
}

TEST(BusLoad, ScalesWithRateAndBitrate) {
  const std::array<std::uint8_t, 1> one_full_frame{8};
  EXPECT_DOUBLE_EQ(bus_load_fraction(one_full_frame, 1000.0, 500e3), 0.27);
  EXPECT_DOUBLE_EQ(bus_load_fraction(one_full_frame, 0.0, 1e6), 0.0);
  EXPECT_DOUBLE_EQ(bus_load_fraction({}, 1000.0, 1e6), 0.0);
}

}  // namespace
}  // namespace jointd::can
