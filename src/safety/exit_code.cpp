#include "safety/exit_code.hpp"

namespace jointd {

// No default: a new FaultKind without an exit code is a -Wswitch warning (an error with JOINTD_WERROR).
ExitCode exit_code(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::stop_requested:
    case FaultKind::emergency_stop: return kExitOk;
    case FaultKind::feedback_lost:
    case FaultKind::feedback_stale:
    case FaultKind::heartbeat_lost:
    case FaultKind::bus_off:
    case FaultKind::bus_error_passive:
    case FaultKind::tx_queue_full:
    case FaultKind::controller_overflow: return kExitBusFault;
    case FaultKind::drive_fault:
    case FaultKind::drive_left_operation:
    case FaultKind::drive_not_following:
    case FaultKind::drive_rebooted: return kExitDriveFault;
    case FaultKind::overrun: return kExitOverrunFault;
    case FaultKind::position_limit:
    case FaultKind::velocity_limit:
    case FaultKind::following_error:
    case FaultKind::command_not_finite: return kExitLimitFault;
  }
  return kExitStartupFailure;  // not a FaultKind: unreachable
}

}  // namespace jointd
