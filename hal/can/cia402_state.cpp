#include "hal/can/cia402_state.hpp"

#include <array>

namespace jointd::can::cia402 {
namespace {

struct StatePattern {
  std::uint16_t mask;
  std::uint16_t value;
  PowerState state;
};

// The patterns are mutually exclusive, so their order does not matter.
constexpr std::array<StatePattern, 8> kPatterns{{
    {0x4F, 0x00, PowerState::not_ready_to_switch_on},
    {0x4F, 0x40, PowerState::switch_on_disabled},
    {0x6F, 0x21, PowerState::ready_to_switch_on},
    {0x6F, 0x23, PowerState::switched_on},
    {0x6F, 0x27, PowerState::operation_enabled},
    {0x6F, 0x07, PowerState::quick_stop_active},
    {0x4F, 0x0F, PowerState::fault_reaction_active},
    {0x4F, 0x08, PowerState::fault},
}};

}  // namespace

PowerState decode_power_state(std::uint16_t statusword) noexcept {
  for (const StatePattern& p : kPatterns) {
    if ((statusword & p.mask) == p.value) return p.state;
  }
  return PowerState::unknown;
}

std::string_view to_string(PowerState state) noexcept {
  switch (state) {
    case PowerState::not_ready_to_switch_on: return "not ready to switch on";
    case PowerState::switch_on_disabled: return "switch on disabled";
    case PowerState::ready_to_switch_on: return "ready to switch on";
    case PowerState::switched_on: return "switched on";
    case PowerState::operation_enabled: return "operation enabled";
    case PowerState::quick_stop_active: return "quick stop active";
    case PowerState::fault_reaction_active: return "fault reaction active";
    case PowerState::fault: return "fault";
    case PowerState::unknown: return "unknown";
  }
  return "invalid PowerState";
}

}  // namespace jointd::can::cia402
