#include "daemon/daemon_state.hpp"

#include "loop/telemetry.hpp"

namespace jointd {

std::string_view to_string(DaemonState state) noexcept {
  switch (state) {
    case DaemonState::starting: return "starting";
    case DaemonState::holding: return "holding";
    case DaemonState::moving: return "moving";
    case DaemonState::stopping: return "stopping";
    case DaemonState::faulted: return "faulted";
    case DaemonState::resetting: return "resetting";
  }
  return "?";
}

DaemonState daemon_state(const DaemonFacts& f) noexcept {
  using S = SupervisorState;
  switch (f.supervisor) {
    case S::setting_up:
    case S::enabling: return DaemonState::starting;
    case S::retrying: return DaemonState::resetting;
    case S::shutting_down: return DaemonState::stopping;
    // Halted: until a reset is asked for, and from then on until the loop runs again.
    case S::faulted: return f.reset_asked || f.resumed ? DaemonState::resetting : DaemonState::faulted;
    case S::running: break;
  }
  // Running: the loop ticks, or runs its first tick after a reset, or has halted on a fault the
  // supervisor has not taken yet (within one supervision period).
  if (f.reset_asked || f.resumed) return DaemonState::resetting;
  if (f.mode == ArmMode::controlled_stop) return DaemonState::stopping;  // a fault's, shown with its fault
  if (f.fault) return DaemonState::faulted;
  if (f.stop_pending || f.mode == ArmMode::decelerating) return DaemonState::stopping;
  if (f.move) return DaemonState::moving;
  return DaemonState::holding;
}

DaemonFacts snapshot_facts(SupervisorState supervisor, const LoopSnapshot& now) noexcept {
  DaemonFacts f;
  f.supervisor = supervisor;
  f.mode = now.mode;
  const std::optional<FaultKind> fault = decode_optional<FaultKind>(now.fault);
  f.fault = fault && *fault != FaultKind::stop_requested;
  f.move = (now.mode == ArmMode::ramp_in || now.mode == ArmMode::tracking) && now.plan_sample < now.plan_samples;
  return f;
}

}  // namespace jointd
