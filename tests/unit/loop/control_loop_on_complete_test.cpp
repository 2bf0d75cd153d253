// The end of a trajectory as LoopSetup::on_complete chooses it: the oneshot end
// quick-stopped the drives, and an arm without brakes falls.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "loop/loop_rig.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

// One joint, the paper's pendulum, a 1 rad move in 0.2 s without dwell (its table runs the
// smoothing filter's tail out), then on_complete.
struct EndRig {
  explicit EndRig(OnComplete on_complete) {
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(kMove, PendulumParams{}, 0.001),
                      Controller(ControllerMode::combined, {}),
                      {},
                      PendulumParams{}});
    table_size = joints[0].table.size();
    LoopSetup setup;
    setup.period = 1ms;
    setup.overrun = {0, 0, 1};
    setup.faults.controlled_stop_s = 0.1;
    setup.on_complete = on_complete;
    bus.torques.reserve(20'000);
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  static constexpr double kTarget = 1.0;
  inline static const TrajectorySpec kMove{0.0, 30.0, {MoveSpec{kTarget, 0.2, 0.0, 0.0}}};
  test::FaultyBus bus;
  SpscRing<TelemetrySample> telemetry{4096};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
  std::size_t table_size = 0;
};

TEST(OnComplete, QuickStopHaltsAtTheEndOfTheTable) {
  EndRig rig(OnComplete::quick_stop);
  const LoopOutcome outcome = rig.loop->run({});
  EXPECT_TRUE(outcome.completed());
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.loop->stats().cycles, rig.table_size);
}

TEST(OnComplete, ControlledStopHoldsAtRestThenDisablesAndIsNoFault) {
  EndRig rig(OnComplete::controlled_stop);
  const LoopOutcome outcome = rig.loop->run({});
  EXPECT_TRUE(outcome.completed());
  EXPECT_EQ(outcome.exit_code(), kExitOk);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);
  // After the last sample, at rest: the 0.1 s stop's deceleration (none to make), 0.1 s at rest.
  EXPECT_EQ(rig.loop->stats().cycles, rig.table_size + 100 + 100);
  // Near the target (the fast move leaves the PD some mrad to correct), the torque ends at the
  // gravity-holding torque there, without a jump.
  EXPECT_NEAR(rig.bus.torques.back(), std::sin(EndRig::kTarget), 0.05);
  double step = 0.0;
  for (std::size_t i = rig.table_size - 5; i < rig.bus.torques.size(); ++i)
    step = std::max(step, std::abs(rig.bus.torques[i] - rig.bus.torques[i - 1]));
  EXPECT_LT(step, 1e-3);
}

TEST(OnComplete, HoldKeepsTheJointAtTheTargetUntilAStopRequest) {
  EndRig rig(OnComplete::hold);
  std::stop_source stop;
  LoopOutcome outcome;
  std::jthread loop_thread([&] { outcome = rig.loop->run(stop.get_token()); });
  const std::uint64_t hold_until = rig.table_size + 1000;  // a second past the end of the table
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  while (rig.loop->cycles() < hold_until && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(1ms);
  stop.request_stop();
  loop_thread.join();
  ASSERT_GE(rig.loop->stats().cycles, hold_until) << "the loop ended by itself or was too slow";
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::stop_requested);  // what ended it: the request, not the table
  EXPECT_GE(outcome.fault->tick, hold_until);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);  // stop_requested's controlled stop
  // During the hold: the model's static torque at the target (the plant is the model) plus what
  // the PD still corrects of the fast move's few mrad of error, which decays: the joint does not sag.
  for (std::size_t k = rig.table_size; k < hold_until; ++k)
    ASSERT_NEAR(rig.bus.torques[k], std::sin(EndRig::kTarget), 0.1) << "tick " << k;
  std::optional<TelemetrySample> hold_begins, hold_ends;
  rig.telemetry.drain([&](const TelemetrySample& s) {
    if (s.tick == rig.table_size) hold_begins = s;
    if (s.tick == hold_until - 1) hold_ends = s;
  });
  ASSERT_TRUE(hold_begins && hold_ends);
  for (const TelemetrySample* s : {&*hold_begins, &*hold_ends}) {
    EXPECT_EQ(s->joints[0].step.desired_rad, EndRig::kTarget);
    EXPECT_NEAR(s->joints[0].step.feedforward_nm, std::sin(EndRig::kTarget), 1e-12);  // static: no inertia term
  }
  const double error_begins = std::abs(hold_begins->joints[0].step.position_rad - EndRig::kTarget);
  const double error_ends = std::abs(hold_ends->joints[0].step.position_rad - EndRig::kTarget);
  EXPECT_LT(error_ends, 0.5 * error_begins + 1e-6);
  EXPECT_LT(error_ends, 5e-3);
}

}  // namespace
}  // namespace jointd
