#pragma once
// The control socket's protocol (docs/operating.md): one JSON object per line each way.
//   request  {"id": N, "cmd": "status" | "move" | "stop" | "estop" | "fault-reset" | "stats" | "trajectory", ...}
//   reply    {"id": N, "ok": true, ...payload}  or  {"id": N, "ok": false, "error": CODE, "message": TEXT}
// The reply echoes the request's id; a reply that answers no request (the line could not be
// read, the server closes the connection) has "id": null.
//
// Pure functions of their input: no I/O, no state, any thread. Not real-time (they allocate).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/joint_array.hpp"             // kMaxJoints
#include "trajectory/trajectory_bounds.hpp"  // kMaxAngleRad, kMaxDurationS
#include "trajectory/waypoint_path.hpp"
#include "util/identifier.hpp"  // is_valid_trajectory_name

namespace jointd::service {

/// The longest request line, without its '\n'. Longer lines are refused (line_too_long) before
/// any parsing. 256 KiB: a trajectory of some 2000 waypoints of six joints.
inline constexpr std::size_t kMaxRequestBytes = 256 * 1024;
/// The deepest nesting of arrays and objects a request may have (a trajectory has 4 levels);
/// deeper lines are refused (bad_json) before parsing, which bounds every recursion over the JSON.
inline constexpr std::size_t kMaxRequestDepth = 16;
/// The most waypoints of one trajectory command.
inline constexpr std::size_t kMaxWaypoints = 10000;
/// Request ids are non-negative integers a double represents exactly (2^53 − 1), so that
/// clients in languages whose numbers are doubles can match replies.
inline constexpr std::uint64_t kMaxRequestId = (std::uint64_t{1} << 53) - 1;
/// The longest inline move, as for a configured move.
inline constexpr double kMaxMoveDurationS = kMaxDurationS;

enum class ErrorCode {
  bad_json,          ///< the line is not a JSON object
  bad_field,         ///< a field is missing, of the wrong type, out of range, or unknown
  unknown_command,   ///< "cmd" names no command
  line_too_long,     ///< the line exceeds kMaxRequestBytes; the connection is closed
  busy,              ///< the rate limit, or a move during a move (move_while_moving: refuse)
  rejected,          ///< the command is well-formed but its content is refused (limits, torque)
  not_permitted,     ///< not in the current state (e.g. a move while faulted)
  too_many_clients,  ///< max_clients are connected; the connection is closed
  idle_timeout,      ///< no request for idle_timeout_s; the connection is closed
  internal,          ///< the daemon failed to answer; a bug
};

std::string_view to_string(ErrorCode code) noexcept;
std::optional<ErrorCode> error_code_from_string(std::string_view name) noexcept;

struct ProtocolError {
  ErrorCode code = ErrorCode::internal;
  std::string message;  ///< names the bad field and what is allowed
};

struct StatusCommand {};
struct StopCommand {};
struct EstopCommand {};
struct FaultResetCommand {};
struct StatsCommand {};

/// One joint of an inline move: reach target_rad in duration_s from wherever the joint is.
struct JointMove {
  std::size_t joint = 0;    ///< index into the daemon's joints, < kMaxJoints
  double target_rad = 0.0;  ///< |target_rad| ≤ kMaxAngleRad
  double duration_s = 1.0;  ///< (0, kMaxMoveDurationS]
};

/// Either a named trajectory of the config, or inline moves of distinct joints (the others hold).
/// The parser checks form and absolute bounds; the handler checks the joint count, limits and
/// torque feasibility.
struct MoveCommand {
  std::string trajectory;         ///< empty: inline
  std::vector<JointMove> joints;  ///< empty: named
};

/// Timed waypoints of some joints, as a planner sends a JointTrajectory (MoveIt's joint_names and
/// points). The parser checks form and types only; the handler checks the path as a config's
/// waypoints are (control/arm_path_check.hpp check_waypoints), the joints not named holding.
struct TrajectoryCommand {
  std::vector<std::string> joint_names;  ///< distinct; empty: every joint, in the config's order
  std::vector<Waypoint> waypoints;       ///< 2 to kMaxWaypoints; positions (and velocities) per named joint
};

using Command = std::variant<StatusCommand, MoveCommand, StopCommand, EstopCommand, FaultResetCommand, StatsCommand,
                             TrajectoryCommand>;

/// The command names, in the order of Command's alternatives.
std::vector<std::string> command_names();

using RequestId = std::optional<std::uint64_t>;

struct ParsedRequest {
  RequestId id;  ///< the id to echo; nullopt when the line has none that is valid
  std::variant<Command, ProtocolError> body;
};

/// Parses and validates one request line (without its '\n'). Never throws.
ParsedRequest parse_request(std::string_view line) noexcept;

/// The reply lines, each ending in '\n'. `payload` must be a JSON object (or null: no fields);
/// its id/ok/error/message keys are overwritten. Strings that are not UTF-8 are replaced, not
/// thrown on. Throw only std::bad_alloc.
std::string ok_reply(RequestId id, const nlohmann::json& payload);
std::string error_reply(RequestId id, const ProtocolError& error);

/// Request lines (with '\n'), as a client sends them.
std::string request_line(std::uint64_t id, const Command& command);

}  // namespace jointd::service
