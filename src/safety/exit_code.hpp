#pragma once
// jointd's process exit codes (README.md, docs/faults.md) and the one a run that ended on each
// fault returns. The programs' and the loop's, not the HAL's: the exported package
// (find_package(jointd)) carries the fault kinds (safety/fault.hpp) but not these. Pure values:
// real-time safe.

#include "safety/fault.hpp"

namespace jointd {

enum ExitCode : int {
  kExitOk = 0,              ///< the trajectory completed, or a stop was asked for (SIGTERM/SIGINT)
  kExitStartupFailure = 1,  ///< something could not be set up; nothing moved
  kExitConfigError = 2,     ///< the config file is invalid; nothing started
  kExitOverrunFault = 3,    ///< the loop could not keep its rate; the joints were stopped
  kExitDriveFault =
      4,  ///< a drive reported a fault, left operation enabled, stopped following or rebooted; the joints were stopped
  kExitBusFault = 5,    ///< feedback, bus or heartbeat trouble for too long; the joints were stopped
  kExitLimitFault = 6,  ///< a position, velocity or following-error limit, or a non-finite command
};

/// The exit code a run that ended with this fault returns.
ExitCode exit_code(FaultKind kind) noexcept;

}  // namespace jointd
