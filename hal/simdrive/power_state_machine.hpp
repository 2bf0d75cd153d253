#pragma once
// The CiA 402 power drive system state machine as a drive runs it: controlword 0x6040 commands
// in, state and statusword 0x6041 out. Pure and deterministic (no time, no I/O); noexcept and
// real-time safe. The drive around it decides when commands are evaluated and when the
// transitional states end.
//
// Transitions (CiA 402 numbering), commands decoded from controlword bits 0..3 as CiA 402's
// command table does (bit 1 = 0: disable voltage; else bit 2 = 0: quick stop; else bit 0 = 0:
// shutdown; else bit 3 = 0: switch on / disable operation; else enable operation):
//
//   not ready to switch on → switch on disabled      finish_initialisation()           (1)
//   switch on disabled → ready to switch on          shutdown                           (2)
//   ready to switch on → switched on                 switch on; enable operation        (3)
//   switched on → operation enabled                  enable operation, CST selected     (4)
//   operation enabled → switched on                  disable operation (0x07)           (5)
//   switched on / op enabled → ready to switch on    shutdown                           (6, 8)
//   ready / switched on / op enabled → switch on disabled   disable voltage             (7, 9, 10)
//   ready / switched on → switch on disabled         quick stop                         (7, 10)
//   operation enabled → quick stop active            quick stop                         (11)
//   quick stop active → switch on disabled           complete_transition(); disable voltage (12)
//   any → fault reaction active                      raise_fault()                      (13)
//   fault reaction active → fault                    complete_transition()              (14)
//   fault → switch on disabled                       rising edge of bit 7, if allowed   (15)
//
// Enable operation from ready to switch on runs 3 then 4. Enabling while modes of operation is
// not CST is refused: the drive stays in (or goes only as far as) switched on and sets the
// warning bit until another command arrives. Quick stop active ends as the quick stop option
// code 0x605A says (set_quick_stop_option): options 0..4 complete_transition() to switch on
// disabled (when is the drive's decision: at once, after its ramp), and only disable voltage cuts
// the stop short; options 5..8 stay in quick stop active, where enable operation returns to
// operation enabled (transition 16) and disable voltage leaves to switch on disabled.
//
// Statusword: bits 0..3, 5, 6 per CiA 402's state table (docs/design.md's mask/value pairs); bit 5
// (quick stop, active low) is 1 in every initialised state but quick stop active; bit 4 (voltage
// enabled) and bit 9 (remote) are 1 in every initialised state (the simulated DC link is always
// charged, the drive is always controlled over CAN); bit 7 warning as above. Not ready to switch
// on reports 0x0000. So: switch on disabled 0x0270, ready 0x0231, switched on 0x0233, operation
// enabled 0x0237, quick stop active 0x0217, fault reaction active 0x023F, fault 0x0238.

#include <cstdint>

#include "hal/can/cia402_state.hpp"

namespace jointd::simdrive {

using can::cia402::PowerState;

class PowerStateMachine {
 public:
  /// Back to not ready to switch on, forgetting the last controlword (power-up, reset node).
  void reset() noexcept;
  /// Transition 1, or straight into the fault reaction when a fault is still present.
  void finish_initialisation(bool fault_present) noexcept;

  /// Evaluates one controlword (the state machine is level-triggered except for fault reset).
  /// cst_selected: modes of operation is 10. fault_reset_allowed: false makes the drive stay in
  /// fault (fault injection "refuse to leave fault").
  void on_controlword(std::uint16_t controlword, bool cst_selected, bool fault_reset_allowed) noexcept;

  /// Transition 13 from any state but fault reaction active and fault.
  void raise_fault() noexcept;
  /// Transition 11 (for the drive's own reactions: communication loss, NMT leaving operational).
  /// No effect outside operation enabled.
  void quick_stop() noexcept;
  /// Ends a transitional state: quick stop active → switch on disabled (12) unless the quick stop
  /// option stays in quick stop active, fault reaction active → fault (14). No effect otherwise.
  void complete_transition() noexcept;
  /// Disable voltage as the drive's own reaction (0x6007 = 2): ready to switch on, switched on,
  /// operation enabled and quick stop active → switch on disabled. No effect in other states.
  void disable_voltage() noexcept;
  /// 0x605A: options 5..8 stay in quick stop active after the stop.
  void set_quick_stop_option(std::int16_t option) noexcept { stays_in_quick_stop_ = option >= 5; }
  bool stays_in_quick_stop() const noexcept { return stays_in_quick_stop_; }

  PowerState state() const noexcept { return state_; }
  bool in_transition() const noexcept {
    return state_ == PowerState::quick_stop_active || state_ == PowerState::fault_reaction_active;
  }
  /// A transitional state that complete_transition() ends (not a quick stop that stays).
  bool transition_pending() const noexcept {
    return state_ == PowerState::fault_reaction_active ||
           (state_ == PowerState::quick_stop_active && !stays_in_quick_stop_);
  }
  /// The only state in which the drive applies torque.
  bool operation_enabled() const noexcept { return state_ == PowerState::operation_enabled; }
  std::uint16_t statusword() const noexcept;

 private:
  PowerState state_ = PowerState::not_ready_to_switch_on;
  std::uint16_t last_controlword_ = 0;  // for the rising edge of fault reset
  bool enable_refused_ = false;
  bool stays_in_quick_stop_ = false;
};

namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kFault = 1u << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kQuickStop = 1u << 5;  ///< active low
inline constexpr std::uint16_t kSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kInternalLimitActive = 1u << 11;
inline constexpr std::uint16_t kFollowsCommand = 1u << 12;  ///< CST: drive follows the command
}  // namespace statusword

}  // namespace jointd::simdrive
