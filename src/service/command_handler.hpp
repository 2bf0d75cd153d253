#pragma once
// The seam between the control socket and whatever runs the joints (the daemon in service
// mode; a fake in tests). One method per command, each called on the control server's thread,
// one at a time, never concurrently. A method returns the reply's payload (a JSON object whose
// fields join "id" and "ok": true) or a ProtocolError (rejected, not_permitted, busy, ...).
//
// Contract for implementations: return promptly and never block on the real-time loop — read
// its state from atomics or a snapshot it publishes, and hand commands to it through a
// wait-free ring; the reply says what was accepted, not what has happened since. Not called on
// the RT thread; may allocate. An exception escaping a method becomes an `internal` error reply.
//
// The payload fields of each command are specified in docs/operating.md ("Replies").

#include <variant>

#include <nlohmann/json.hpp>

#include "service/protocol.hpp"

namespace jointd::service {

using CommandResult = std::variant<nlohmann::json, ProtocolError>;

class CommandHandler {
 public:
  virtual ~CommandHandler() = default;

  /// state, fault, joints, move, loop (docs/operating.md).
  virtual CommandResult status() = 0;
  /// Validates against the joint count, limits and torque feasibility, then starts or queues the
  /// move per move_while_moving; a refused move during a move is `busy`.
  virtual CommandResult move(const MoveCommand& move) = 0;
  /// A controlled stop, then hold where the joints came to rest.
  virtual CommandResult stop() = 0;
  /// The configured fault reaction, at once.
  virtual CommandResult estop() = 0;
  /// Clears a fault that is no longer present; not_permitted when there is none or it persists.
  virtual CommandResult fault_reset() = 0;
  /// The summary fields of --summary-json, as of now.
  virtual CommandResult stats() = 0;
  /// Checks the waypoints as a config's (every limit, the torque through the arm's model), then
  /// starts or queues the path like a move.
  virtual CommandResult trajectory(const TrajectoryCommand& trajectory) = 0;
};

/// Calls the handler's method for `command`; its exceptions become `internal` errors.
CommandResult dispatch(CommandHandler& handler, const Command& command);

}  // namespace jointd::service
