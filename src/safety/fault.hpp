#pragma once
// Every reason jointd stops a motion and the reactions it can take. One table (the rows in
// safety/fault.cpp) maps a fault to its default reaction; docs/faults.md lists them all with their
// detection bounds. Pure values: real-time safe. The process exit codes are the programs', not the
// HAL's: safety/exit_code.hpp.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace jointd {

enum class FaultKind : std::uint8_t {
  stop_requested,        ///< SIGTERM / SIGINT: asked for, not a failure
  emergency_stop,        ///< an operator's estop command: asked for, at once
  feedback_lost,         ///< a drive's answers to SYNC missing beyond can.max_missed_syncs / the window bound
  feedback_stale,        ///< feedback frozen while torque is applied (stale_feedback_ticks)
  drive_fault,           ///< statusword fault bit (fault, or fault reaction active)
  drive_left_operation,  ///< a drive left operation enabled without being asked
  drive_not_following,   ///< statusword bit 12 fell in operation enabled: the drive ignores the target torque
  heartbeat_lost,        ///< no heartbeat within the consumer time, or one that is not operational
  bus_off,               ///< the CAN controller went bus-off
  bus_error_passive,     ///< the CAN controller is error-passive
  tx_queue_full,         ///< commands could not be queued for max_bad_io_ticks ticks
  controller_overflow,   ///< the CAN controller or socket lost received frames
  overrun,               ///< the overrun policy tripped
  position_limit,        ///< θ outside the soft limits
  velocity_limit,        ///< |θ̇| above the limit
  following_error,       ///< |θ − θ_d| above the limit
  command_not_finite,    ///< the controller produced NaN or infinity
  drive_rebooted,        ///< a configured drive sent a boot-up during the run: it lost its power state and mapping
};
inline constexpr std::size_t kFaultKindCount = 18;

enum class FaultReaction : std::uint8_t {
  quick_stop,       ///< the drive brakes on its own quick-stop ramp (controlword 0x02)
  disable,          ///< torque off at once (controlword 0x00, disable voltage)
  controlled_stop,  ///< jointd decelerates the joint to rest, holds it, then disables (or holds on)
};
/// The reactions' names, indexed by FaultReaction: the config's faults.reactions and the logs.
inline constexpr std::array<std::string_view, 3> kFaultReactionNames{"quick_stop", "disable", "controlled_stop"};

std::string_view to_string(FaultKind kind) noexcept;
std::string_view to_string(FaultReaction reaction) noexcept;
std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept;
std::optional<FaultReaction> fault_reaction_from_string(std::string_view name) noexcept;

/// False for faults where jointd can no longer command torque (the bus or the drive is the
/// problem): only the drive's own reactions (quick stop, disable) are possible there.
bool allows_controlled_stop(FaultKind kind) noexcept;
/// The reaction a fault gets unless the config says otherwise (docs/faults.md).
FaultReaction default_reaction(FaultKind kind) noexcept;

/// What a controlled stop does once the joint is at rest (faults.after_controlled_stop).
enum class AfterControlledStop : std::uint8_t {
  disable,  ///< hold the gravity torque briefly, then disable the drives
  hold,     ///< keep holding until a stop request (SIGTERM) or a fault that halts
};

/// The fault table of one run: a reaction per fault, and how the reactions behave.
struct FaultSettings {
  std::array<FaultReaction, kFaultKindCount> reactions{};  ///< indexed by FaultKind
  double controlled_stop_s = 0.5;                          ///< a controlled stop's shortest deceleration, s
  AfterControlledStop after_controlled_stop = AfterControlledStop::disable;
  double max_enable_velocity_rad_s = 0.05;    ///< hal::EnableGuard: no joint is enabled faster; ≤ 0: off
  double max_enable_wait_s = 2.0;             ///< hal::EnableGuard: how long enabling waits for that
  std::uint32_t stale_feedback_ticks = 0;     ///< identical feedback this many ticks is stale; 0: off
  double stale_feedback_min_torque_nm = 0.5;  ///< ... while |u| is at least this
  std::uint32_t auto_retries = 0;             ///< fault reset and resume this many times, then exit

  FaultSettings() noexcept {
    for (std::size_t i = 0; i < kFaultKindCount; ++i) reactions[i] = default_reaction(static_cast<FaultKind>(i));
  }
  FaultReaction reaction(FaultKind kind) const noexcept { return reactions[static_cast<std::size_t>(kind)]; }
};

}  // namespace jointd
