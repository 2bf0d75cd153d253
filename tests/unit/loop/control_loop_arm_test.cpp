// The loop on a two-bus arm (hal/can/cia402_arm.hpp) against simulated drives on socketpairs: a
// fault on one bus stops the joints of every bus, and the fault is the arm's joint.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "can/simulated_bus.hpp"
#include "hal/can/cia402_arm.hpp"
#include "loop/control_loop.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

TEST(ControlLoopOnAnArm, ADriveFaultOnOneBusStopsTheJointsOfEveryBus) {
  simdrive::FaultPlan fault;
  fault.drive_faults.push_back({0.2, 0x2310});                          // at the 200th SYNC (lock-step)
  can::test::SimulatedBus left(2), right(2, fault, /*faulty_node=*/2);  // right node 2: joint 3
  left.setup.name = "left";
  right.setup.name = "right";
  // A shared machine starves the drives' thread now and then: missed answers are not what this
  // test is about (the loop's freshness bounds have their own tests), only the drive's fault ends it.
  for (can::Cia402BusSetup* s : {&left.setup, &right.setup}) {
    s->max_missed_syncs = 1000;
    s->max_missed_in_window = 1000;
  }
  std::vector<std::unique_ptr<can::Cia402Bus>> buses;
  buses.push_back(std::make_unique<can::Cia402Bus>(left.setup, left.master_socket("left")));
  buses.push_back(std::make_unique<can::Cia402Bus>(right.setup, right.master_socket("right")));
  can::Cia402Arm arm(std::move(buses), {0, 1, 0, 1});
  arm.configure();

  const PendulumParams model;
  const TrajectorySpec move{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.0, 0.5}}};
  std::vector<LoopJoint> joints;
  for (int j = 0; j < 4; ++j)
    joints.push_back(
        {TrajectoryTable(move, model, 0.001), Controller(ControllerMode::combined, {}), JointLimits{}, model});
  LoopSetup setup;
  setup.period = 1ms;
  setup.feedback_budget = arm.feedback_budget() + 2ms;  // a shared machine: the drives' thread may be slow
  setup.overrun = {0, 0, 1};
  setup.max_bad_io_ticks = 50;  // only the drive fault ends this run
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  ControlLoop loop(arm, std::move(joints), setup, telemetry, events, heartbeat);
  // Enabled last, as jointd does: the drives' SYNC watchdog (0.1 s) must not see a gap before the loop.
  arm.activate();
  const LoopOutcome outcome = loop.run(std::stop_token{});

  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::drive_fault)
      << to_string(outcome.fault->kind) << " on joint " << outcome.fault->joint;
  EXPECT_EQ(outcome.fault->joint, 3u);
  EXPECT_EQ(arm.where(outcome.fault->joint).bus_name, "right");
  EXPECT_EQ(arm.where(outcome.fault->joint).node.value(), 2);
  // The halt reached both buses: the drives apply it at the next SYNC and show it in their answer
  // to the one after (a synchronous RPDO, docs/design.md's timing).
  JointArray<hal::JointFeedback> fb(4);
  for (int k = 0; k < 3; ++k) arm.read(hal::Clock::now() + 20ms, fb);
  for (std::size_t j = 0; j < 4; ++j)
    EXPECT_NE(arm.status(j).power_state, can::cia402::PowerState::operation_enabled) << "joint " << j;
}

}  // namespace
}  // namespace jointd
