#pragma once
// The CiA 402 power state machine as the master sees it: the state a statusword (0x6041) reports
// and the controlword (0x6040) commands that move between states. Real-time safe.
//
// Enable sequence from switch on disabled, each step after the statusword confirms the previous
// one: shutdown → ready to switch on, switch on → switched on, enable operation → operation
// enabled. Fault reset acts on the rising edge of bit 7: send a controlword without bit 7 first.

#include <cstdint>
#include <string_view>

namespace jointd::can::cia402 {

enum class PowerState : std::uint8_t {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
  unknown,  ///< the statusword matches none of the states (a drive bug or a corrupted frame)
};

/// The state for which `statusword & mask == value` (masks 0x4F and 0x6F, CiA 402 table).
PowerState decode_power_state(std::uint16_t statusword) noexcept;

std::string_view to_string(PowerState state) noexcept;

namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x06;
inline constexpr std::uint16_t kSwitchOn = 0x07;
inline constexpr std::uint16_t kEnableOperation = 0x0F;
inline constexpr std::uint16_t kDisableVoltage = 0x00;
inline constexpr std::uint16_t kQuickStop = 0x02;
inline constexpr std::uint16_t kFaultReset = 0x80;
}  // namespace controlword

}  // namespace jointd::can::cia402
