// The loop against a bus that misbehaves on purpose: slow ticks (overruns), bad I/O statuses,
// a stall that must silence the systemd watchdog.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <thread>

#include "loop/control_loop.hpp"
#include "loop/sd_notify.hpp"
#include "support/wait.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

// One joint at rest. From tick `slow_from` on, read() sleeps `slow_for` (a tick that cannot keep
// its period) and returns `status`. Records the stop halt() was given, and when.
class SlowBus final : public hal::JointBus {
 public:
  std::size_t joint_count() const noexcept override { return 1; }
  void configure() override {}
  void activate() override {}
  void deactivate() noexcept override {}
  hal::IoStatus read(MonotonicClock::time_point, JointArray<hal::JointFeedback>& fb) noexcept override {
    fb[0] = {};
    if (tick_++ >= slow_from) {
      std::this_thread::sleep_for(slow_for);
      fb[0].fresh = status != hal::IoStatus::feedback_late;
      return status;
    }
    fb[0].fresh = true;
    return hal::IoStatus::ok;
  }
  hal::IoStatus write(const JointArray<double>&) noexcept override { return hal::IoStatus::ok; }
  void halt(hal::DriveStop stop) noexcept override {
    halted = stop;
    halt_tick = tick_ - 1;  // the tick whose read() came last
    ++halts;
  }
  hal::IoFault io_fault() const noexcept override {
    return {status == hal::IoStatus::drive_fault ? FaultKind::drive_fault : FaultKind::feedback_lost, 0};
  }

  std::uint64_t slow_from = 1'000'000;
  std::chrono::nanoseconds slow_for{0};
  hal::IoStatus status = hal::IoStatus::ok;
  std::optional<hal::DriveStop> halted;  // the last stop halt() was given
  std::uint64_t halt_tick = 0;
  int halts = 0;

 private:
  std::uint64_t tick_ = 0;
};

struct Rig {
  // `overrun_reaction`: the overrun fault's reaction if not the default.
  Rig(std::size_t ticks, OverrunLimits limits, std::uint32_t max_bad_io_ticks = 0,
      std::optional<FaultReaction> overrun_reaction = std::nullopt) {
    // A trajectory of exactly `ticks` samples: it stays at 0 (a move would add its smoothing
    // filter's tail, trajectory/trajectory_table.hpp).
    const TrajectorySpec move{0.0, 30.0, {MoveSpec{0.0, 0.001 * static_cast<double>(ticks - 1), 0.0, 0.0}}};
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(move, PendulumParams{}, 0.001), Controller(ControllerMode::combined, {}),
                      JointLimits{}, PendulumParams{}});
    LoopSetup setup;
    setup.period = 1ms;
    setup.overrun = limits;
    setup.max_bad_io_ticks = max_bad_io_ticks;
    // A slow bus keeps slowing the ticks of a controlled stop: halt at once when asked.
    setup.faults.reactions[static_cast<std::size_t>(FaultKind::stop_requested)] = FaultReaction::quick_stop;
    if (overrun_reaction) setup.faults.reactions[static_cast<std::size_t>(FaultKind::overrun)] = *overrun_reaction;
    setup.faults.controlled_stop_s = 0.01;  // 10 ticks of ramp, at 3 ms each on a slow bus
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  SlowBus bus;
  SpscRing<TelemetrySample> telemetry{4096};
  SpscRing<LoopEvent> events{4096};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

TEST(ControlLoopFaults, ConsecutiveOverrunsTripThePolicyAndEndTheLoop) {
  Rig rig(1000, {3, 0, 1});
  rig.bus.slow_from = 20;
  rig.bus.slow_for = 3ms;  // every tick from 20 on takes three periods
  const LoopOutcome outcome = rig.loop->run(std::stop_token{});
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::overrun);
  EXPECT_EQ(outcome.exit_code(), kExitOverrunFault);
  const LoopStats& st = rig.loop->stats();
  EXPECT_GE(st.overruns, 3u);
  EXPECT_GE(st.missed_periods, st.overruns);  // skipped, not replayed
  EXPECT_LT(st.cycles, 40u);
  bool tripped = false;
  rig.events.drain([&](const LoopEvent& e) { tripped |= e.kind == LoopEventKind::overrun_fault; });
  EXPECT_TRUE(tripped);
  // The default reaction (docs/faults.md): a quick stop, in the tick that tripped the policy.
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.bus.halts, 1);
  EXPECT_EQ(rig.bus.halt_tick, outcome.fault->tick);
}

// Each configured reaction to an overrun reaches the drives: quick stop and disable at once, a
// controlled stop as a ramp and then disable.
struct OverrunReactionRow {
  FaultReaction reaction;
  hal::DriveStop stop;
  bool at_once;  // halted in the tick that tripped the policy, else after the ramp
};

class OverrunReactions : public ::testing::TestWithParam<OverrunReactionRow> {};

TEST_P(OverrunReactions, HaltTheDrivesWithTheConfiguredStop) {
  const OverrunReactionRow row = GetParam();
  Rig rig(1000, {3, 0, 1}, 0, row.reaction);
  rig.bus.slow_from = 20;
  rig.bus.slow_for = 3ms;
  const LoopOutcome outcome = rig.loop->run(std::stop_token{});
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::overrun);
  EXPECT_EQ(outcome.exit_code(), kExitOverrunFault);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, row.stop);
  EXPECT_EQ(rig.bus.halts, 1);
  if (row.at_once) {
    EXPECT_EQ(rig.bus.halt_tick, outcome.fault->tick);
  } else {
    EXPECT_GE(rig.bus.halt_tick, outcome.fault->tick + 10);  // the 10-tick ramp came first
  }
}

INSTANTIATE_TEST_SUITE_P(
    ControlLoopFaults, OverrunReactions,
    ::testing::Values(OverrunReactionRow{FaultReaction::quick_stop, hal::DriveStop::quick_stop, true},
                      OverrunReactionRow{FaultReaction::disable, hal::DriveStop::disable, true},
                      OverrunReactionRow{FaultReaction::controlled_stop, hal::DriveStop::disable, false}),
    [](const ::testing::TestParamInfo<OverrunReactionRow>& row) { return std::string(to_string(row.param.reaction)); });

TEST(ControlLoopFaults, SkippedPeriodsDelayTheTrajectoryInsteadOfJumpingIt) {
  Rig rig(60, {1'000'000, 0, 1});
  rig.bus.slow_from = 20;
  rig.bus.slow_for = 2500us;
  rig.loop->run(std::stop_token{});
  std::uint64_t expected = 0;
  rig.telemetry.drain([&](const TelemetrySample& s) { EXPECT_EQ(s.tick, expected++); });
  EXPECT_EQ(expected, 60u);  // every table sample was used, one per executed tick
  EXPECT_GT(rig.loop->stats().missed_periods, 0u);
}

TEST(ControlLoopFaults, BadIoStatusIsCountedFlaggedAndReportedOnce) {
  Rig rig(50, {1'000'000, 0, 1});
  rig.bus.slow_from = 10;
  rig.bus.status = hal::IoStatus::feedback_late;
  rig.loop->run(std::stop_token{});
  EXPECT_EQ(rig.loop->stats().io_problem_ticks, 40u);
  int changes = 0;
  rig.events.drain([&](const LoopEvent& e) {
    if (e.kind == LoopEventKind::io_status_changed) {
      ++changes;
      EXPECT_EQ(e.tick, 10u);
      EXPECT_EQ(e.value, static_cast<std::int64_t>(hal::IoStatus::feedback_late));
    }
  });
  EXPECT_EQ(changes, 1);
  std::uint32_t flagged = 0;
  rig.telemetry.drain([&](const TelemetrySample& s) { flagged += (s.status & kTickFeedbackLate) ? 1 : 0; });
  EXPECT_EQ(flagged, 40u);
}

TEST(ControlLoopFaults, ADriveFaultEndsTheLoopAtOnce) {
  Rig rig(200, {1'000'000, 0, 1}, 3);
  rig.bus.slow_from = 10;
  rig.bus.status = hal::IoStatus::drive_fault;
  const LoopOutcome outcome = rig.loop->run(std::stop_token{});
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::drive_fault);
  EXPECT_EQ(outcome.exit_code(), kExitDriveFault);
  EXPECT_EQ(rig.loop->stats().cycles, 11u);  // the tick that saw it is the last
}

TEST(ControlLoopFaults, LateFeedbackEndsTheLoopAfterTheConfiguredTicks) {
  Rig rig(200, {1'000'000, 0, 1}, 3);
  rig.bus.slow_from = 10;
  rig.bus.status = hal::IoStatus::feedback_late;
  const LoopOutcome outcome = rig.loop->run(std::stop_token{});
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::feedback_lost);
  EXPECT_EQ(outcome.exit_code(), kExitBusFault);
  EXPECT_EQ(rig.loop->stats().cycles, 13u);  // ticks 10, 11, 12 late: the third ends it
  bool reported = false;
  rig.events.drain([&](const LoopEvent& e) { reported |= e.kind == LoopEventKind::fault && e.tick == 12; });
  EXPECT_TRUE(reported);
}

TEST(ControlLoopFaults, AStalledLoopSilencesTheSystemdWatchdog) {
  // A real notify socket, as systemd has it.
  const std::string path = "/tmp/jointd-notify-" + std::to_string(::getpid());
  const int sock = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(sock, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  path.copy(addr.sun_path, sizeof addr.sun_path - 1);
  ::unlink(path.c_str());
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  const SystemdNotifier notifier = SystemdNotifier::from_environment();
  ::unsetenv("NOTIFY_SOCKET");

  Rig rig(2000, {1'000'000, 0, 1});
  rig.bus.slow_from = 300;  // tick 300 hangs for 1.5 s: a stalled loop
  rig.bus.slow_for = 1500ms;
  std::atomic<bool> stall_seen{false};
  std::vector<std::string> messages;
  {
    WatchdogSupervisor watchdog(notifier, rig.heartbeat, 100ms, [&] { stall_seen = true; });
    std::jthread rt([&](std::stop_token st) { rig.loop->run(st); });
    // Collect for 1 s from the stall's start: tick 300, once 300 ticks are done (not a fixed
    // sleep: on a loaded machine the loop may reach it late).
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 300; }));
    timeval tv{0, 100'000};
    ::setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[256];
    while (::recv(sock, buf, sizeof buf, MSG_DONTWAIT) > 0) {
    }  // what came before the stall
    const auto until = std::chrono::steady_clock::now() + 1000ms;
    while (std::chrono::steady_clock::now() < until) {
      const ssize_t n = ::recv(sock, buf, sizeof buf, 0);
      if (n > 0) messages.emplace_back(buf, static_cast<std::size_t>(n));
    }
    rt.request_stop();
  }
  ::close(sock);
  ::unlink(path.c_str());
  EXPECT_TRUE(stall_seen.load());
  // During the stall at most the one check that straddled its start may have passed.
  EXPECT_LE(std::count(messages.begin(), messages.end(), std::string("WATCHDOG=1")), 1);
}

}  // namespace
}  // namespace jointd
