#pragma once
// jointd's run, from a validated config to the exit code: prepare everything that allocates or
// can fail, start the RT loop, supervise it (signals, systemd notify and watchdog, telemetry),
// stop the joints safely, report. The main thread must have blocked SIGTERM and SIGINT before
// any thread was started (block_stop_signals), so that only it receives them.

#include <time.h>

#include <chrono>
#include <string>

#include "config/daemon_config.hpp"
#include "safety/exit_code.hpp"

namespace jointd {

struct DaemonOptions {
  std::string summary_json_path;  ///< empty: no JSON summary file
};

/// Blocks SIGTERM and SIGINT in the calling thread (and every thread it starts later).
void block_stop_signals();

/// Runs the whole daemon; logs through spdlog, prints the summary on stdout. Throws
/// std::exception on start-up failures (before anything moves). Once the loop has run, the exit
/// code is the run's: a summary that cannot be written is logged as an error, never thrown (it
/// would turn a fault's code into 1, "nothing moved"). The telemetry file is opened only once the
/// drives are enabled (an earlier file is kept as PATH.1, loop/telemetry_writer.hpp).
int run_daemon(const DaemonConfig& config, const DaemonOptions& options);

/// A duration as a timespec for the system calls that take one, normalised (0 ≤ tv_nsec < 10⁹,
/// else EINVAL). duration ≥ 0.
timespec to_timespec(std::chrono::nanoseconds duration) noexcept;

}  // namespace jointd
