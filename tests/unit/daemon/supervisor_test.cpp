// The supervisor's transition table (daemon/supervisor.hpp), without threads: each row as it is
// meant to be, the events no row takes, and whole runs of jointd as sequences of events.

#include "daemon/supervisor.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace jointd {
namespace {

using A = SupervisorAction;
using E = SupervisorEvent;
using G = SupervisorGuard;
using S = SupervisorState;

constexpr S kStates[] = {S::setting_up, S::enabling, S::running, S::faulted, S::retrying, S::shutting_down};
constexpr E kEvents[] = {E::configured,   E::start_failed,      E::enabled,    E::loop_completed,
                         E::loop_faulted, E::fault_reset_asked, E::reset_done, E::reset_failed,
                         E::retry_done,   E::retry_failed,      E::stop_signal};

// The table as the design says it (written out here, not read from the table).
const std::vector<SupervisorRow> kExpected = {
    {S::setting_up, E::configured, G::always, S::enabling, A::enable},
    {S::setting_up, E::start_failed, G::always, S::shutting_down, A::abandon_start},
    {S::setting_up, E::stop_signal, G::always, S::shutting_down, A::abandon_start},
    {S::enabling, E::enabled, G::always, S::running, A::start_loop},
    {S::enabling, E::start_failed, G::always, S::shutting_down, A::abandon_start},
    {S::enabling, E::stop_signal, G::always, S::shutting_down, A::abandon_start},
    {S::running, E::loop_completed, G::always, S::shutting_down, A::none},
    {S::running, E::loop_faulted, G::service, S::faulted, A::hold_faulted},
    {S::running, E::loop_faulted, G::oneshot_retry, S::retrying, A::retry},
    {S::running, E::loop_faulted, G::oneshot_no_retry, S::shutting_down, A::none},
    {S::running, E::stop_signal, G::always, S::shutting_down, A::stop_loop},
    {S::faulted, E::fault_reset_asked, G::always, S::faulted, A::reset},
    {S::faulted, E::reset_done, G::always, S::running, A::resume_loop},
    {S::faulted, E::reset_failed, G::always, S::faulted, A::none},
    {S::faulted, E::stop_signal, G::always, S::shutting_down, A::none},
    {S::retrying, E::retry_done, G::always, S::running, A::resume_loop},
    {S::retrying, E::retry_failed, G::always, S::shutting_down, A::none},
    {S::retrying, E::stop_signal, G::always, S::shutting_down, A::none},
    {S::shutting_down, E::loop_completed, G::always, S::shutting_down, A::none},
    {S::shutting_down, E::loop_faulted, G::always, S::shutting_down, A::none},
    {S::shutting_down, E::stop_signal, G::always, S::shutting_down, A::stop_loop},
};

// Contexts that cover every guard both ways: each mode, retries 0 and 1, a stop and a failure.
std::vector<SupervisorContext> contexts() {
  std::vector<SupervisorContext> all;
  for (DaemonMode mode : {DaemonMode::oneshot, DaemonMode::service})
    for (std::uint32_t retries : {0u, 1u})
      for (ExitCode code : {kExitOk, kExitDriveFault}) all.push_back({mode, retries, code});
  return all;
}

bool same(const SupervisorRow& a, const SupervisorRow& b) {
  return a.state == b.state && a.event == b.event && a.guard == b.guard && a.next == b.next && a.action == b.action;
}

// The main thread waits where signals are taken: running and shutting down with the loop ticking,
// faulted with it halted; the other states pass within one action.
TEST(SupervisorTable, EachStateWaitsAsDesigned) {
  using W = SupervisorWait;
  EXPECT_EQ(supervisor_wait(SupervisorState::setting_up), (W{false, false}));
  EXPECT_EQ(supervisor_wait(SupervisorState::enabling), (W{false, false}));
  EXPECT_EQ(supervisor_wait(SupervisorState::running), (W{true, false}));
  EXPECT_EQ(supervisor_wait(SupervisorState::faulted), (W{false, true}));
  EXPECT_EQ(supervisor_wait(SupervisorState::retrying), (W{false, false}));
  EXPECT_EQ(supervisor_wait(SupervisorState::shutting_down), (W{true, false}));
}

TEST(SupervisorTable, HasExactlyTheDesignedRows) {
  const auto table = supervisor_table();
  ASSERT_EQ(table.size(), kExpected.size());
  for (const SupervisorRow& want : kExpected) {
    int found = 0;
    for (const SupervisorRow& row : table) found += same(row, want) ? 1 : 0;
    EXPECT_EQ(found, 1) << "state " << int(want.state) << ", event " << int(want.event) << ", guard "
                        << int(want.guard);
  }
}

TEST(SupervisorTable, EveryRowIsTakenWhereItsGuardHolds) {
  for (const SupervisorRow& row : kExpected)
    for (const SupervisorContext& c : contexts()) {
      if (!holds(row.guard, c)) continue;
      EXPECT_EQ(next_transition(row.state, row.event, c), (SupervisorTransition{row.next, row.action}))
          << "state " << int(row.state) << ", event " << int(row.event) << ", guard " << int(row.guard);
    }
}

TEST(SupervisorTable, TheGuardsOfOneStateAndEventAreExclusiveAndComplete) {
  // A faulted loop in running is always answered: exactly one of its rows holds in every context.
  for (const SupervisorContext& c : contexts()) {
    int holding = 0;
    for (const SupervisorRow& row : supervisor_table())
      if (row.state == S::running && row.event == E::loop_faulted && holds(row.guard, c)) ++holding;
    EXPECT_EQ(holding, 1) << "mode " << int(c.mode) << ", retries " << c.retries_left << ", exit " << c.exit_code;
  }
}

TEST(SupervisorTable, TheGuardsDecideOnModeRetriesAndExitCode) {
  EXPECT_TRUE(holds(G::service, {DaemonMode::service, 0, kExitOk}));
  EXPECT_FALSE(holds(G::service, {DaemonMode::oneshot, 1, kExitDriveFault}));
  EXPECT_TRUE(holds(G::oneshot_retry, {DaemonMode::oneshot, 1, kExitDriveFault}));
  EXPECT_FALSE(holds(G::oneshot_retry, {DaemonMode::oneshot, 0, kExitDriveFault}));  // none left
  EXPECT_FALSE(holds(G::oneshot_retry, {DaemonMode::oneshot, 1, kExitOk}));          // a stop asked for
  EXPECT_FALSE(holds(G::oneshot_retry, {DaemonMode::service, 1, kExitDriveFault}));
  EXPECT_TRUE(holds(G::oneshot_no_retry, {DaemonMode::oneshot, 0, kExitLimitFault}));
  EXPECT_TRUE(holds(G::oneshot_no_retry, {DaemonMode::oneshot, 3, kExitOk}));
  EXPECT_FALSE(holds(G::oneshot_no_retry, {DaemonMode::service, 0, kExitLimitFault}));
}

TEST(SupervisorTable, AnEventNoRowTakesChangesNothing) {
  int without_row = 0;
  for (S state : kStates)
    for (E event : kEvents) {
      bool has_row = false;
      for (const SupervisorRow& row : kExpected) has_row = has_row || (row.state == state && row.event == event);
      if (has_row) continue;
      ++without_row;
      for (const SupervisorContext& c : contexts())
        EXPECT_EQ(next_transition(state, event, c), (SupervisorTransition{state, A::none}))
            << "state " << int(state) << ", event " << int(event);
    }
  EXPECT_GT(without_row, 0);
}

TEST(SupervisorTable, AStopSignalEndsInShuttingDownFromEveryState) {
  for (S state : kStates)
    for (const SupervisorContext& c : contexts())
      EXPECT_EQ(next_transition(state, E::stop_signal, c).next, S::shutting_down) << "state " << int(state);
}

// A run: the events fed in order, and the actions the supervisor asked for.
std::vector<A> feed(Supervisor& s, const std::vector<std::pair<E, ExitCode>>& events) {
  std::vector<A> actions;
  for (const auto& [event, code] : events) actions.push_back(s.on(event, code));
  return actions;
}

TEST(SupervisorRun, OneshotCompletes) {
  Supervisor s(DaemonMode::oneshot, 0);
  EXPECT_EQ(s.state(), S::setting_up);
  EXPECT_EQ(feed(s, {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::loop_completed, kExitOk}}),
            (std::vector<A>{A::enable, A::start_loop, A::none}));
  EXPECT_EQ(s.state(), S::shutting_down);
}

TEST(SupervisorRun, OneshotFaultsTwiceRetriesTwiceThenCompletes) {
  Supervisor s(DaemonMode::oneshot, 2);
  feed(s, {{E::configured, kExitOk}, {E::enabled, kExitOk}});
  EXPECT_EQ(s.on(E::loop_faulted, kExitDriveFault), A::retry);
  EXPECT_EQ(s.state(), S::retrying);
  EXPECT_EQ(s.retries_left(), 1u);
  EXPECT_EQ(s.on(E::retry_done), A::resume_loop);
  EXPECT_EQ(s.state(), S::running);
  EXPECT_EQ(s.on(E::loop_faulted, kExitBusFault), A::retry);
  EXPECT_EQ(s.retries_left(), 0u);
  EXPECT_EQ(s.on(E::retry_done), A::resume_loop);
  EXPECT_EQ(s.on(E::loop_completed), A::none);
  EXPECT_EQ(s.state(), S::shutting_down);
}

TEST(SupervisorRun, OneshotWithoutRetriesLeftEndsOnTheFault) {
  Supervisor s(DaemonMode::oneshot, 1);
  feed(s,
       {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::loop_faulted, kExitDriveFault}, {E::retry_done, kExitOk}});
  EXPECT_EQ(s.on(E::loop_faulted, kExitDriveFault), A::none);
  EXPECT_EQ(s.state(), S::shutting_down);
  EXPECT_EQ(s.retries_left(), 0u);
}

TEST(SupervisorRun, AFailedRetryEndsTheRun) {
  Supervisor s(DaemonMode::oneshot, 3);
  feed(s, {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::loop_faulted, kExitLimitFault}});
  EXPECT_EQ(s.on(E::retry_failed), A::none);
  EXPECT_EQ(s.state(), S::shutting_down);
  EXPECT_EQ(s.retries_left(), 2u);
}

TEST(SupervisorRun, AStopAskedForIsNeverRetried) {
  Supervisor s(DaemonMode::oneshot, 3);
  feed(s, {{E::configured, kExitOk}, {E::enabled, kExitOk}});
  EXPECT_EQ(s.on(E::loop_faulted, kExitOk), A::none);
  EXPECT_EQ(s.state(), S::shutting_down);
  EXPECT_EQ(s.retries_left(), 3u);
}

TEST(SupervisorRun, ServiceFaultIsResetAndRunsAgain) {
  Supervisor s(DaemonMode::service, 0);
  feed(s, {{E::configured, kExitOk}, {E::enabled, kExitOk}});
  EXPECT_EQ(s.on(E::loop_faulted, kExitLimitFault), A::hold_faulted);
  EXPECT_EQ(s.state(), S::faulted);
  EXPECT_EQ(s.on(E::fault_reset_asked), A::reset);
  EXPECT_EQ(s.state(), S::faulted);
  EXPECT_EQ(s.on(E::reset_done), A::resume_loop);
  EXPECT_EQ(s.state(), S::running);
  // An estop (exit code 0) halts in service mode too: it waits for its reset.
  EXPECT_EQ(s.on(E::loop_faulted, kExitOk), A::hold_faulted);
  EXPECT_EQ(s.state(), S::faulted);
}

TEST(SupervisorRun, ServiceResetThatFailsStaysFaultedAndMayBeAskedAgain) {
  Supervisor s(DaemonMode::service, 2);
  feed(s, {{E::configured, kExitOk},
           {E::enabled, kExitOk},
           {E::loop_faulted, kExitDriveFault},
           {E::fault_reset_asked, kExitOk}});
  EXPECT_EQ(s.on(E::reset_failed), A::none);
  EXPECT_EQ(s.state(), S::faulted);
  EXPECT_EQ(s.on(E::fault_reset_asked), A::reset);
  EXPECT_EQ(s.on(E::reset_done), A::resume_loop);
  EXPECT_EQ(s.state(), S::running);
  EXPECT_EQ(s.retries_left(), 2u);  // service mode does not use automatic retries
}

TEST(SupervisorRun, AStartThatThrowsReleasesTheLoopThreadFromSetUpAndFromEnabling) {
  Supervisor in_setup(DaemonMode::service, 0);
  EXPECT_EQ(in_setup.on(E::start_failed), A::abandon_start);
  EXPECT_EQ(in_setup.state(), S::shutting_down);
  Supervisor in_enable(DaemonMode::oneshot, 0);
  EXPECT_EQ(feed(in_enable, {{E::configured, kExitOk}, {E::start_failed, kExitOk}}),
            (std::vector<A>{A::enable, A::abandon_start}));
  EXPECT_EQ(in_enable.state(), S::shutting_down);
}

TEST(SupervisorRun, SigtermInEveryStateEndsInShuttingDown) {
  // Each state reached by its own run, then SIGTERM; the loop ends after the stop where it ran.
  struct Case {
    DaemonMode mode;
    std::vector<std::pair<E, ExitCode>> to_reach;
    S reached;
    A on_stop;
  };
  const std::vector<Case> cases = {
      {DaemonMode::oneshot, {}, S::setting_up, A::abandon_start},
      {DaemonMode::oneshot, {{E::configured, kExitOk}}, S::enabling, A::abandon_start},
      {DaemonMode::oneshot, {{E::configured, kExitOk}, {E::enabled, kExitOk}}, S::running, A::stop_loop},
      {DaemonMode::service,
       {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::loop_faulted, kExitDriveFault}},
       S::faulted,
       A::none},
      {DaemonMode::oneshot,
       {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::loop_faulted, kExitDriveFault}},
       S::retrying,
       A::none},
      {DaemonMode::oneshot,
       {{E::configured, kExitOk}, {E::enabled, kExitOk}, {E::stop_signal, kExitOk}},
       S::shutting_down,
       A::stop_loop},
  };
  for (const Case& c : cases) {
    Supervisor s(c.mode, 1);
    feed(s, c.to_reach);
    ASSERT_EQ(s.state(), c.reached);
    EXPECT_EQ(s.on(E::stop_signal), c.on_stop) << "state " << int(c.reached);
    EXPECT_EQ(s.state(), S::shutting_down) << "state " << int(c.reached);
    // The loop's end after the stop (its stop_requested outcome, or a fault met on the way) is no
    // reason to retry or to wait for a reset.
    EXPECT_EQ(s.on(E::loop_faulted, kExitDriveFault), A::none);
    EXPECT_EQ(s.on(E::loop_completed), A::none);
    EXPECT_EQ(s.state(), S::shutting_down);
  }
}

}  // namespace
}  // namespace jointd
