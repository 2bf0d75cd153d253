#include "daemon/supervisor.hpp"

#include <array>

namespace jointd {

namespace {

using A = SupervisorAction;
using E = SupervisorEvent;
using G = SupervisorGuard;
using S = SupervisorState;

// The supervisor, whole. A stop wins from every state; once shutting down, the loop's end (after
// the stop: its stop_requested outcome, or a fault met on the way) is neither retried nor held.
constexpr std::array kTable = {
    //           state             event                guard                next              action
    SupervisorRow{S::setting_up, E::configured, G::always, S::enabling, A::enable},
    SupervisorRow{S::setting_up, E::start_failed, G::always, S::shutting_down, A::abandon_start},
    SupervisorRow{S::setting_up, E::stop_signal, G::always, S::shutting_down, A::abandon_start},
    SupervisorRow{S::enabling, E::enabled, G::always, S::running, A::start_loop},
    SupervisorRow{S::enabling, E::start_failed, G::always, S::shutting_down, A::abandon_start},
    SupervisorRow{S::enabling, E::stop_signal, G::always, S::shutting_down, A::abandon_start},
    SupervisorRow{S::running, E::loop_completed, G::always, S::shutting_down, A::none},
    SupervisorRow{S::running, E::loop_faulted, G::service, S::faulted, A::hold_faulted},
    SupervisorRow{S::running, E::loop_faulted, G::oneshot_retry, S::retrying, A::retry},
    SupervisorRow{S::running, E::loop_faulted, G::oneshot_no_retry, S::shutting_down, A::none},
    SupervisorRow{S::running, E::stop_signal, G::always, S::shutting_down, A::stop_loop},
    SupervisorRow{S::faulted, E::fault_reset_asked, G::always, S::faulted, A::reset},
    SupervisorRow{S::faulted, E::reset_done, G::always, S::running, A::resume_loop},
    SupervisorRow{S::faulted, E::reset_failed, G::always, S::faulted, A::none},
    SupervisorRow{S::faulted, E::stop_signal, G::always, S::shutting_down, A::none},
    SupervisorRow{S::retrying, E::retry_done, G::always, S::running, A::resume_loop},
    SupervisorRow{S::retrying, E::retry_failed, G::always, S::shutting_down, A::none},
    SupervisorRow{S::retrying, E::stop_signal, G::always, S::shutting_down, A::none},
    SupervisorRow{S::shutting_down, E::loop_completed, G::always, S::shutting_down, A::none},
    SupervisorRow{S::shutting_down, E::loop_faulted, G::always, S::shutting_down, A::none},
    SupervisorRow{S::shutting_down, E::stop_signal, G::always, S::shutting_down, A::stop_loop},
};

// The waits, one row per state, in the enum's order.
constexpr std::array kWaits = {
    //            loop_ticks  loop_halted
    SupervisorWait{false, false},  // setting_up
    SupervisorWait{false, false},  // enabling
    SupervisorWait{true, false},   // running
    SupervisorWait{false, true},   // faulted
    SupervisorWait{false, false},  // retrying
    SupervisorWait{true, false},   // shutting_down: until the loop has ended
};
static_assert(kWaits.size() == static_cast<std::size_t>(S::shutting_down) + 1);

}  // namespace

std::span<const SupervisorRow> supervisor_table() noexcept { return kTable; }

SupervisorWait supervisor_wait(SupervisorState state) noexcept { return kWaits[static_cast<std::size_t>(state)]; }

bool holds(SupervisorGuard guard, const SupervisorContext& c) noexcept {
  const bool oneshot = c.mode == DaemonMode::oneshot;
  // A stop asked for (SIGTERM, estop) ends with kExitOk: retrying it would undo it.
  const bool retry = c.exit_code != kExitOk && c.retries_left > 0;
  switch (guard) {
    case G::always: return true;
    case G::service: return !oneshot;
    case G::oneshot_retry: return oneshot && retry;
    case G::oneshot_no_retry: return oneshot && !retry;
  }
  return false;
}

SupervisorTransition next_transition(SupervisorState state, SupervisorEvent event,
                                     const SupervisorContext& context) noexcept {
  for (const SupervisorRow& row : kTable)
    if (row.state == state && row.event == event && holds(row.guard, context)) return {row.next, row.action};
  return {state, A::none};
}

SupervisorAction Supervisor::on(SupervisorEvent event, ExitCode exit_code) noexcept {
  context_.exit_code = exit_code;
  const SupervisorTransition t = next_transition(state_, event, context_);
  state_ = t.next;
  if (t.action == A::retry) --context_.retries_left;
  return t.action;
}

}  // namespace jointd
