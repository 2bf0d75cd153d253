#pragma once
// jointctl's logic, apart from its main: parse the command line, talk to jointd's control
// socket (service/control_client.hpp), print the reply for a person or, with --json, as it came.
//
// Exit codes: 0 the daemon answered ok; 1 it answered ok:false (its message on stderr);
// 2 the command line is wrong; 3 jointd cannot be reached (not running, permission denied,
// no reply, connection lost). One thread; not real-time.

#include <atomic>
#include <cstddef>
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

namespace jointd::ctl {

enum ExitCode : int { kExitOk = 0, kExitRefused = 1, kExitUsage = 2, kExitUnreachable = 3 };

/// A status reply's fault for a person, its kind and joint once: the daemon's message alone when
/// it already starts with the kind (as "following_error" or "emergency stop"), else
/// "KIND on JOINT: MESSAGE". "none" for no fault.
std::string fault_text(const nlohmann::json& fault);

/// `line` cut to fit `columns` terminal columns (counted in UTF-8 characters, one kept free),
/// ending in '~' when cut: watch's line never wraps.
std::string fit_to_width(const std::string& line, std::size_t columns);

/// `jointctl drives`: a status reply's drives (daemon/drive_report.hpp), a line of state and a line
/// of the master's counters and latency each; "none" with the sim backend. With --json it prints
/// the reply's `drives` field alone (an array, `[]` with the sim backend).
void print_drives(std::ostream& out, const nlohmann::json& status);

/// Runs one jointctl invocation. `--socket` may come before or after the command; without it,
/// $JOINTD_SOCKET, else /run/jointd/control.sock. `--joint` takes an index or a joint name (the
/// names the daemon's status lists); --to and --in are checked here (finite, in range) before
/// anything is sent. On a terminal, `watch` rewrites one line; elsewhere it prints
/// a line per refresh. `interrupted` ends `watch` (main sets it on SIGINT/SIGTERM).
int run_jointctl(int argc, const char* const* argv, std::ostream& out, std::ostream& err, bool out_is_terminal,
                 const std::atomic<bool>& interrupted);

}  // namespace jointd::ctl
