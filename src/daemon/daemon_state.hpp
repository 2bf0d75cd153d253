#pragma once
// The one answer to "what is jointd doing?": what `status` says (state), what systemd's STATUS=
// line starts with, and what decides which commands the service handler takes. A pure function of
// the three things that know a part of it, so that none of them repeats another's logic:
//   - the supervisor (daemon/supervisor.hpp): the run's phase — running, faulted, resetting
//     (retrying), shutting down;
//   - the loop's snapshot (LoopSnapshot: the tick's ArmMode, its fault): what the arm does now;
//   - requests the service handler accepted that neither has taken yet: a fault-reset, an estop,
//     a stop, moves offered or waiting.
// tests/unit/daemon/daemon_state_test.cpp checks each state and the transitions between them.

#include <cstdint>
#include <string_view>

#include "daemon/supervisor.hpp"
#include "loop/arm_tick.hpp"

namespace jointd {

enum class DaemonState : std::uint8_t {
  starting,   ///< setting up or enabling: the loop has not run yet (the socket does not answer yet)
  holding,    ///< the loop holds the joints: no move under way, queued, or waiting
  moving,     ///< a move under way, or accepted and not yet started
  stopping,   ///< a stop request's deceleration, a fault's controlled stop, or jointd shutting down
  faulted,    ///< a fault halted (or is halting) the drives; a fault-reset goes on
  resetting,  ///< a fault-reset (or oneshot's automatic retry) accepted, until the loop runs again after it
};

std::string_view to_string(DaemonState state) noexcept;

/// What the state is computed from (DaemonState's header comment).
struct DaemonFacts {
  SupervisorState supervisor = SupervisorState::setting_up;
  ArmMode mode = ArmMode::halted;  ///< the snapshot's (halted: the loop does not tick)
  bool fault = false;  ///< a fault of this run, not a requested stop: the loop's, handed over, or an estop accepted
  bool reset_asked = false;   ///< a fault-reset accepted and not yet done or failed
  bool resumed = false;       ///< the reset is done; the loop has not ticked since
  bool stop_pending = false;  ///< a stop request the loop has not taken yet
  bool move = false;          ///< a move followed to its end, offered to the loop, or waiting to be
};

DaemonState daemon_state(const DaemonFacts& facts) noexcept;

/// The facts the supervisor and the snapshot give alone (oneshot mode: no requests): the fault
/// the snapshot shows (not a requested stop), and as the move the trajectory being followed.
DaemonFacts snapshot_facts(SupervisorState supervisor, const LoopSnapshot& now) noexcept;

}  // namespace jointd
