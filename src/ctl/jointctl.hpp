#pragma once
// jointctl's logic, apart from its main: parse the command line, talk to jointd's control
// socket (service/control_client.hpp), print the reply for a person or, with --json, as it came.
//
// Exit codes: 0 the daemon answered ok; 1 it answered ok:false (its message on stderr);
// 2 the command line is wrong; 3 jointd cannot be reached (not running, permission denied,
// no reply, connection lost). One thread; not real-time.

#include <atomic>
#include <iosfwd>

namespace jointd::ctl {

enum ExitCode : int { kExitOk = 0, kExitRefused = 1, kExitUsage = 2, kExitUnreachable = 3 };

/// Runs one jointctl invocation. On a terminal, `watch` rewrites one line; elsewhere it prints
/// a line per refresh. `interrupted` ends `watch` (main sets it on SIGINT/SIGTERM).
int run_jointctl(int argc, const char* const* argv, std::ostream& out, std::ostream& err, bool out_is_terminal,
                 const std::atomic<bool>& interrupted);

}  // namespace jointd::ctl
