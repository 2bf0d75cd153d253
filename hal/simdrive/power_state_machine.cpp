#include "hal/simdrive/power_state_machine.hpp"

namespace jointd::simdrive {
namespace {

enum class Command : std::uint8_t { disable_voltage, quick_stop, shutdown, switch_on, enable_operation };

constexpr std::uint16_t kSwitchOnBit = 1u << 0;
constexpr std::uint16_t kEnableVoltageBit = 1u << 1;
constexpr std::uint16_t kQuickStopBit = 1u << 2;  // active low
constexpr std::uint16_t kEnableOperationBit = 1u << 3;
constexpr std::uint16_t kFaultResetBit = 1u << 7;

Command decode_command(std::uint16_t cw) noexcept {
  if ((cw & kEnableVoltageBit) == 0) return Command::disable_voltage;
  if ((cw & kQuickStopBit) == 0) return Command::quick_stop;
  if ((cw & kSwitchOnBit) == 0) return Command::shutdown;
  if ((cw & kEnableOperationBit) == 0) return Command::switch_on;
  return Command::enable_operation;
}

}  // namespace

void PowerStateMachine::reset() noexcept {
  state_ = PowerState::not_ready_to_switch_on;
  last_controlword_ = 0;
  enable_refused_ = false;
}

void PowerStateMachine::finish_initialisation(bool fault_present) noexcept {
  if (state_ != PowerState::not_ready_to_switch_on) return;
  state_ = fault_present ? PowerState::fault_reaction_active : PowerState::switch_on_disabled;
}

void PowerStateMachine::on_controlword(std::uint16_t controlword, bool cst_selected,
                                       bool fault_reset_allowed) noexcept {
  const bool fault_reset_edge = (controlword & kFaultResetBit) != 0 && (last_controlword_ & kFaultResetBit) == 0;
  last_controlword_ = controlword;
  enable_refused_ = false;

  const Command command = decode_command(controlword);
  const auto enable_if_cst = [&] {
    if (cst_selected) {
      state_ = PowerState::operation_enabled;
    } else {
      state_ = PowerState::switched_on;
      enable_refused_ = true;
    }
  };

  switch (state_) {
    case PowerState::not_ready_to_switch_on:
    case PowerState::fault_reaction_active:
    case PowerState::unknown: break;  // no command leaves these states
    case PowerState::fault:
      if (fault_reset_edge && fault_reset_allowed) state_ = PowerState::switch_on_disabled;
      break;
    case PowerState::switch_on_disabled:
      if (command == Command::shutdown) state_ = PowerState::ready_to_switch_on;
      break;
    case PowerState::ready_to_switch_on:
      switch (command) {
        case Command::disable_voltage:
        case Command::quick_stop: state_ = PowerState::switch_on_disabled; break;
        case Command::shutdown: break;
        case Command::switch_on: state_ = PowerState::switched_on; break;
        case Command::enable_operation: enable_if_cst(); break;
      }
      break;
    case PowerState::switched_on:
      switch (command) {
        case Command::disable_voltage:
        case Command::quick_stop: state_ = PowerState::switch_on_disabled; break;
        case Command::shutdown: state_ = PowerState::ready_to_switch_on; break;
        case Command::switch_on: break;
        case Command::enable_operation: enable_if_cst(); break;
      }
      break;
    case PowerState::operation_enabled:
      switch (command) {
        case Command::disable_voltage: state_ = PowerState::switch_on_disabled; break;
        case Command::quick_stop: state_ = PowerState::quick_stop_active; break;
        case Command::shutdown: state_ = PowerState::ready_to_switch_on; break;
        case Command::switch_on: state_ = PowerState::switched_on; break;
        case Command::enable_operation: break;
      }
      break;
    case PowerState::quick_stop_active:
      // Options 0..4: only disable voltage cuts the stop short. 5..8: transition 16 re-enables.
      if (command == Command::disable_voltage) state_ = PowerState::switch_on_disabled;
      if (command == Command::enable_operation && stays_in_quick_stop_) {
        state_ = PowerState::operation_enabled;
      }
      break;
  }
}

void PowerStateMachine::raise_fault() noexcept {
  if (state_ == PowerState::fault || state_ == PowerState::fault_reaction_active) return;
  state_ = PowerState::fault_reaction_active;
  enable_refused_ = false;
}

void PowerStateMachine::quick_stop() noexcept {
  if (state_ == PowerState::operation_enabled) state_ = PowerState::quick_stop_active;
}

void PowerStateMachine::disable_voltage() noexcept {
  switch (state_) {
    case PowerState::ready_to_switch_on:
    case PowerState::switched_on:
    case PowerState::operation_enabled:
    case PowerState::quick_stop_active: state_ = PowerState::switch_on_disabled; break;
    default: break;
  }
}

void PowerStateMachine::complete_transition() noexcept {
  if (state_ == PowerState::quick_stop_active && !stays_in_quick_stop_) {
    state_ = PowerState::switch_on_disabled;
  }
  if (state_ == PowerState::fault_reaction_active) state_ = PowerState::fault;
}

std::uint16_t PowerStateMachine::statusword() const noexcept {
  using namespace statusword;
  std::uint16_t bits = 0;
  switch (state_) {
    case PowerState::not_ready_to_switch_on:
    case PowerState::unknown: return 0;
    case PowerState::switch_on_disabled: bits = kSwitchOnDisabled | kQuickStop; break;
    case PowerState::ready_to_switch_on: bits = kReadyToSwitchOn | kQuickStop; break;
    case PowerState::switched_on: bits = kReadyToSwitchOn | kSwitchedOn | kQuickStop; break;
    case PowerState::operation_enabled: bits = kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kQuickStop; break;
    case PowerState::quick_stop_active: bits = kReadyToSwitchOn | kSwitchedOn | kOperationEnabled; break;
    case PowerState::fault_reaction_active:
      bits = kReadyToSwitchOn | kSwitchedOn | kOperationEnabled | kFault | kQuickStop;
      break;
    case PowerState::fault: bits = kFault | kQuickStop; break;
  }
  if (enable_refused_) bits |= kWarning;
  return static_cast<std::uint16_t>(bits | kVoltageEnabled | kRemote);
}

}  // namespace jointd::simdrive
