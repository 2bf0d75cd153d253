#pragma once
// jointd's supervisor as a state machine: the states of a run, the events that move it on, and
// the action the daemon's main thread performs on each transition — all of them in one table
// (the rows in supervisor.cpp; docs/design.md, "Around the loop"), and what the main thread does
// in each state while it waits. Pure values: no threads, no I/O, no allocation. Daemon
// (daemon/daemon.hpp) performs the actions and feeds the events;
// tests/unit/daemon/supervisor_test.cpp checks every row and whole runs.
//
//   setting_up ──configured/enable──► enabling ──enabled/start_loop──► running
//   running ──loop_faulted──► faulted (service) | retrying (oneshot, a retry left) | shutting_down
//   faulted ──fault_reset_asked/reset──► faulted ──reset_done/resume_loop──► running
//   retrying ──retry_done/resume_loop──► running;  retry_failed ──► shutting_down
//   any state ──stop_signal──► shutting_down
//
// The daemon takes SIGTERM/SIGINT where it waits (supervisor_wait): running, faulted, shutting_down. Set-up,
// enabling and a retry do not wait; a signal that comes then stays pending (blocked in every
// thread, block_stop_signals) and is taken by the next wait, in running. Their stop_signal rows
// keep the table total, so that a stop wins from every state.

#include <cstdint>
#include <span>

#include "config/daemon_mode.hpp"
#include "safety/exit_code.hpp"

namespace jointd {

enum class SupervisorState : std::uint8_t {
  setting_up,     ///< preparing what allocates or can fail; the drives are not enabled yet
  enabling,       ///< enabling the drives (service mode: and holding where they are)
  running,        ///< the loop ticks
  faulted,        ///< service mode: the loop halted on a fault, drives stopped; waiting for a fault-reset
  retrying,       ///< oneshot: fault reset, enable, resume from the measured position (faults.auto_retries)
  shutting_down,  ///< the run ends: once the loop has ended, the drives are stopped and the run reported
};

enum class SupervisorEvent : std::uint8_t {
  configured,         ///< set-up done: drives configured, the loop thread waiting, the socket bound
  start_failed,       ///< the set-up after the loop thread exists, or enabling, threw (exit 1)
  enabled,            ///< the drives are enabled (service mode: the hold is planned)
  loop_completed,     ///< the loop ended without a fault
  loop_faulted,       ///< the loop ended on a fault, the context's exit_code its code
  fault_reset_asked,  ///< service mode: an operator's fault-reset was accepted
  reset_done,         ///< the fault-reset enabled the drives again
  reset_failed,       ///< the fault-reset threw (logged)
  retry_done,         ///< the automatic retry enabled the drives again
  retry_failed,       ///< the automatic retry threw (logged)
  stop_signal,        ///< SIGTERM or SIGINT
};

enum class SupervisorAction : std::uint8_t {
  none,
  enable,         ///< activate the bus (service mode: hold the measured position), open the telemetry file
  start_loop,     ///< let the waiting loop thread run its first tick
  abandon_start,  ///< let the waiting loop thread end without running
  stop_loop,      ///< ask the running loop to stop (its stop_requested reaction)
  hold_faulted,   ///< report the fault (service handler, log, systemd) and wait for a fault-reset
  reset,          ///< deactivate, activate, hold the measured position; then reset_done or reset_failed
  retry,          ///< uses one retry: deactivate, activate, resume the trajectory from the measured
                  ///< position; then retry_done or retry_failed
  resume_loop,    ///< run the loop again on the tables the reset or retry handed it
};

/// What a transition may depend on besides the state and the event.
struct SupervisorContext {
  DaemonMode mode = DaemonMode::oneshot;
  std::uint32_t retries_left = 0;  ///< automatic retries not used yet (oneshot)
  ExitCode exit_code = kExitOk;    ///< loop_faulted: the fault's exit code (a stop asked for is kExitOk)
};

/// A row's condition on the context. The guards of one (state, event) are mutually exclusive.
enum class SupervisorGuard : std::uint8_t {
  always,
  service,           ///< mode service
  oneshot_retry,     ///< mode oneshot, a failure (exit code ≠ 0) and a retry left
  oneshot_no_retry,  ///< mode oneshot, and a stop asked for (exit code 0) or no retry left
};

struct SupervisorRow {
  SupervisorState state;
  SupervisorEvent event;
  SupervisorGuard guard;
  SupervisorState next;
  SupervisorAction action;
};

struct SupervisorTransition {
  SupervisorState next;
  SupervisorAction action;
  friend bool operator==(const SupervisorTransition&, const SupervisorTransition&) = default;
};

/// What the daemon's main thread does in a state while it waits there for SIGTERM/SIGINT and the
/// next event, one supervision period at a time (either flag: the state waits). Setting up,
/// enabling and retrying do not wait: each passes within one action.
struct SupervisorWait {
  bool loop_ticks = false;   ///< the loop runs: the service handler's pump, READY/STATUS, the loop's end
  bool loop_halted = false;  ///< halted on purpose: the loop's heartbeat beaten for the watchdog, the
                             ///< joints' feedback published, a fault-reset taken
  friend bool operator==(const SupervisorWait&, const SupervisorWait&) = default;
};

/// The transition table, one row per (state, event, guard).
std::span<const SupervisorRow> supervisor_table() noexcept;
/// The wait of each state (one row per state, in supervisor.cpp beside the transitions).
SupervisorWait supervisor_wait(SupervisorState state) noexcept;

bool holds(SupervisorGuard guard, const SupervisorContext& context) noexcept;

/// The row of the table for state and event whose guard holds; without one, the event changes
/// nothing: {state, none}.
SupervisorTransition next_transition(SupervisorState state, SupervisorEvent event,
                                     const SupervisorContext& context) noexcept;

/// One run's supervisor: its state and context, moved on by the table.
class Supervisor {
 public:
  Supervisor(DaemonMode mode, std::uint32_t retries) noexcept : context_{mode, retries, kExitOk} {}

  /// Takes an event (exit_code: loop_faulted's) and returns the action to perform now. The retry
  /// action uses one of the retries left.
  SupervisorAction on(SupervisorEvent event, ExitCode exit_code = kExitOk) noexcept;

  SupervisorState state() const noexcept { return state_; }
  std::uint32_t retries_left() const noexcept { return context_.retries_left; }

 private:
  SupervisorState state_ = SupervisorState::setting_up;
  SupervisorContext context_;
};

}  // namespace jointd
