// What jointd is doing (daemon/daemon_state.hpp): every state from the facts that make it, which
// fact wins when several hold, and the snapshot's part through a move's end and a fault.

#include "daemon/daemon_state.hpp"

#include <gtest/gtest.h>

#include "loop/telemetry.hpp"

namespace jointd {
namespace {

using D = DaemonState;
using M = ArmMode;
using S = SupervisorState;

DaemonFacts running(M mode = M::tracking) {
  DaemonFacts f;
  f.supervisor = S::running;
  f.mode = mode;
  return f;
}

TEST(DaemonState, EveryStateHasItsName) {
  EXPECT_EQ(to_string(D::starting), "starting");
  EXPECT_EQ(to_string(D::holding), "holding");
  EXPECT_EQ(to_string(D::moving), "moving");
  EXPECT_EQ(to_string(D::stopping), "stopping");
  EXPECT_EQ(to_string(D::faulted), "faulted");
  EXPECT_EQ(to_string(D::resetting), "resetting");
}

TEST(DaemonState, TheSupervisorsPhasesOutsideRunning) {
  DaemonFacts f;
  for (const S s : {S::setting_up, S::enabling}) {
    f.supervisor = s;
    EXPECT_EQ(daemon_state(f), D::starting);
  }
  f.supervisor = S::retrying;  // oneshot's automatic reset
  EXPECT_EQ(daemon_state(f), D::resetting);
  f.supervisor = S::shutting_down;  // whatever the loop does meanwhile: it is being stopped
  for (const M m : {M::tracking, M::controlled_stop, M::halted}) {
    f.mode = m;
    EXPECT_EQ(daemon_state(f), D::stopping);
  }
}

TEST(DaemonState, FaultedUntilAResetIsAskedForThenResettingUntilTheLoopRunsAgain) {
  DaemonFacts f;
  f.supervisor = S::faulted;
  f.fault = true;
  EXPECT_EQ(daemon_state(f), D::faulted);
  f.move = true;  // nothing the handler holds makes it more than faulted
  f.stop_pending = true;
  EXPECT_EQ(daemon_state(f), D::faulted);
  f.reset_asked = true;
  EXPECT_EQ(daemon_state(f), D::resetting);
  f.reset_asked = false;  // done: resumed, the supervisor not yet told
  f.resumed = true;
  EXPECT_EQ(daemon_state(f), D::resetting);
  f.supervisor = S::running;  // told; the loop has not ticked yet, the old fault still in its snapshot
  EXPECT_EQ(daemon_state(f), D::resetting);
  f = running(M::holding);  // it ticked: the reset's hold
  EXPECT_EQ(daemon_state(f), D::holding);
}

TEST(DaemonState, RunningTheFactsInOrderOfPrecedence) {
  EXPECT_EQ(daemon_state(running(M::tracking)), D::holding);  // the hold at a plan's end
  DaemonFacts f = running();
  f.move = true;
  EXPECT_EQ(daemon_state(f), D::moving);
  f.stop_pending = true;  // asked for, not yet taken by the loop: already stopping
  EXPECT_EQ(daemon_state(f), D::stopping);
  f = running(M::decelerating);
  EXPECT_EQ(daemon_state(f), D::stopping);
  f = running(M::holding);  // a stop request's rest: holding, as after a move
  EXPECT_EQ(daemon_state(f), D::holding);
  f.move = true;  // a move accepted after the stop
  EXPECT_EQ(daemon_state(f), D::moving);
  f = running(M::halted);  // halted on a fault the supervisor has not taken yet
  f.fault = true;
  f.move = true;
  EXPECT_EQ(daemon_state(f), D::faulted);
  f = running(M::tracking);  // an estop accepted, the loop not yet halted
  f.fault = true;
  EXPECT_EQ(daemon_state(f), D::faulted);
  f.mode = M::controlled_stop;  // a fault's controlled stop: stopping, shown with its fault
  EXPECT_EQ(daemon_state(f), D::stopping);
  f.reset_asked = true;  // a reset of that fault asked for during it
  EXPECT_EQ(daemon_state(f), D::resetting);
}

LoopSnapshot snapshot(M mode, std::uint64_t sample, std::uint64_t samples, std::optional<FaultKind> fault = {}) {
  LoopSnapshot s;
  s.mode = mode;
  s.plan_sample = sample;
  s.plan_samples = samples;
  s.fault = encode_optional(fault);
  return s;
}

TEST(DaemonState, TheSnapshotAloneThroughAMovesEndAndAFault) {
  // oneshot: the configured trajectory is the move; its hold after the end is holding.
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::ramp_in, 0, 100))), D::moving);
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::tracking, 99, 100))), D::moving);
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::tracking, 100, 100))), D::holding);
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::tracking, 250, 100))), D::holding);
  // A following error's controlled stop, then its halt before the supervisor takes it.
  const auto fe = FaultKind::following_error;
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::controlled_stop, 3, 80, fe))), D::stopping);
  EXPECT_EQ(daemon_state(snapshot_facts(S::running, snapshot(M::halted, 81, 80, fe))), D::faulted);
  EXPECT_EQ(daemon_state(snapshot_facts(S::faulted, snapshot(M::halted, 81, 80, fe))), D::faulted);
  // A requested stop (SIGTERM) is no fault.
  const DaemonFacts asked = snapshot_facts(S::running, snapshot(M::halted, 0, 0, FaultKind::stop_requested));
  EXPECT_FALSE(asked.fault);
  EXPECT_EQ(daemon_state(asked), D::holding);
}

}  // namespace
}  // namespace jointd
