#include "hal/can/cia402_state.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <ostream>

namespace jointd::can::cia402 {

inline void PrintTo(PowerState state, std::ostream* os) { *os << to_string(state); }

namespace {

struct Row {
  std::uint16_t mask;
  std::uint16_t value;
  PowerState state;
};

// docs/design.md's table, written out again here so that the test checks the code against it.
constexpr Row kTable[] = {
    {0x4F, 0x00, PowerState::not_ready_to_switch_on}, {0x4F, 0x40, PowerState::switch_on_disabled},
    {0x6F, 0x21, PowerState::ready_to_switch_on},     {0x6F, 0x23, PowerState::switched_on},
    {0x6F, 0x27, PowerState::operation_enabled},      {0x6F, 0x07, PowerState::quick_stop_active},
    {0x4F, 0x0F, PowerState::fault_reaction_active},  {0x4F, 0x08, PowerState::fault},
};

TEST(PowerState, TypicalStatuswords) {
  // As drives send them, with voltage enabled (bit 4), remote (bit 9) and the like set.
  EXPECT_EQ(decode_power_state(0x0000), PowerState::not_ready_to_switch_on);
  EXPECT_EQ(decode_power_state(0x0250), PowerState::switch_on_disabled);
  EXPECT_EQ(decode_power_state(0x0231), PowerState::ready_to_switch_on);
  EXPECT_EQ(decode_power_state(0x0233), PowerState::switched_on);
  EXPECT_EQ(decode_power_state(0x0237), PowerState::operation_enabled);
  EXPECT_EQ(decode_power_state(0x0217), PowerState::quick_stop_active);
  EXPECT_EQ(decode_power_state(0x021F), PowerState::fault_reaction_active);
  EXPECT_EQ(decode_power_state(0x0218), PowerState::fault);
}

TEST(PowerState, EveryStatuswordMatchingARowDecodesToThatRow) {
  // All 65536 statuswords: the don't-care bits never change the state, and no two rows overlap.
  for (std::uint32_t sw = 0; sw <= 0xFFFF; ++sw) {
    const auto word = static_cast<std::uint16_t>(sw);
    PowerState expected = PowerState::unknown;
    for (const Row& row : kTable) {
      if ((word & row.mask) == row.value) expected = row.state;
    }
    ASSERT_EQ(decode_power_state(word), expected) << "statusword 0x" << std::hex << sw;
  }
}

TEST(PowerState, UnmatchedStatuswordIsUnknown) {
  EXPECT_EQ(decode_power_state(0x0001), PowerState::unknown);
  EXPECT_EQ(decode_power_state(0x0048), PowerState::unknown);
  EXPECT_EQ(to_string(PowerState::unknown), "unknown");
}

TEST(PowerState, Names) {
  EXPECT_EQ(to_string(PowerState::operation_enabled), "operation enabled");
  EXPECT_EQ(to_string(PowerState::switch_on_disabled), "switch on disabled");
  EXPECT_EQ(to_string(PowerState::fault_reaction_active), "fault reaction active");
}

TEST(Controlword, Commands) {
  EXPECT_EQ(controlword::kShutdown, 0x06);
  EXPECT_EQ(controlword::kSwitchOn, 0x07);
  EXPECT_EQ(controlword::kEnableOperation, 0x0F);
  EXPECT_EQ(controlword::kDisableVoltage, 0x00);
  EXPECT_EQ(controlword::kQuickStop, 0x02);
  EXPECT_EQ(controlword::kFaultReset, 0x80);
}

}  // namespace
}  // namespace jointd::can::cia402
