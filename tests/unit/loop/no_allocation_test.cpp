// The real-time paths of the loop's building blocks, measured with the allocation counter: after
// construction, they neither allocate nor free. The CAN backend's tick too, over several buses.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "can/simulated_bus.hpp"
#include "hal/can/cia402_arm.hpp"
#include "hal/sim/sim_bus.hpp"
#include "loop/control_loop.hpp"
#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/spsc_ring.hpp"
#include "model/urdf_arm.hpp"
#include "support/alloc_counter.hpp"
#include "trajectory/arm_tables.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using test::AllocationCounts;
using test::start_counting_allocations;
using test::stop_counting_allocations;

struct TelemetryRecord {
  std::uint64_t tick;
  std::array<double, 8> torque_nm;
};

TEST(NoAllocation, SpscRingPushPopAndDrain) {
  SpscRing<TelemetryRecord> ring(64);
  std::uint64_t sum = 0;
  start_counting_allocations();
  for (std::uint64_t i = 0; i < 1000; ++i) {  // many times around, and full at times
    (void)ring.try_push(TelemetryRecord{i, {}});
    (void)ring.try_push(TelemetryRecord{i, {}});
    if (const auto record = ring.try_pop()) sum += record->tick;
  }
  ring.drain([&](const TelemetryRecord& record) { sum += record.tick; });
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_GT(sum, 0u);
}

TEST(NoAllocation, LatencyStatsAdd) {
  LatencyStats stats(1us, 1000);
  start_counting_allocations();
  for (int i = 0; i < 5000; ++i) stats.add(i * 1us);  // into the bins and the overflow bin
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_EQ(stats.count(), 5000u);
}

TEST(NoAllocation, OverrunPolicyRecord) {
  OverrunPolicy policy({.max_consecutive = 5, .max_in_window = 100, .window_ticks = 1024});
  start_counting_allocations();
  for (int i = 0; i < 5000; ++i) policy.record(i % 7 == 0);
  policy.reset();
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
}

// Nothing allocated per tick whatever the number of buses. Two buses of three
// simulated drives each (in their own threads, which the counter does not see), joints
// interleaved across them.
TEST(NoAllocation, ArmOfTwoBusesReadWriteAndHalt) {
  using namespace std::chrono_literals;
  can::test::SimulatedBus left(3), right(3);
  std::vector<std::unique_ptr<can::Cia402Bus>> buses;
  buses.push_back(std::make_unique<can::Cia402Bus>(left.setup, left.master_socket("left")));
  buses.push_back(std::make_unique<can::Cia402Bus>(right.setup, right.master_socket("right")));
  can::Cia402Arm arm(std::move(buses), {0, 1, 0, 1, 0, 1});
  arm.configure();
  arm.activate();
  JointArray<hal::JointFeedback> feedback(6);
  JointArray<double> torque_nm(6);
  for (double& t : torque_nm) t = 0.5;
  int ok = 0;
  start_counting_allocations();
  for (int k = 0; k < 200; ++k) {
    ok += arm.read(hal::Clock::now() + 20ms, feedback) == hal::IoStatus::ok ? 1 : 0;
    arm.write(torque_nm);
  }
  arm.halt(hal::DriveStop::quick_stop);
  (void)arm.io_fault();
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_GE(ok, 150);  // the ticks ran against answering drives (a shared machine may make a few late)
  EXPECT_EQ(arm.sync_skew().samples(), 200u);
  // For docs/performance.md: --gtest_output=xml shows them.
  RecordProperty("sync_skew_max_ns", static_cast<int>(arm.sync_skew().max().count()));
  RecordProperty("sync_skew_mean_ns", static_cast<int>(arm.sync_skew().mean().count()));
}

// The loop's run on the in-process plant with the paper's 20 % inertia error and one tick of delay,
// through the control step's hook: adaptation (LoopSetup::adaptation) or learning (LoopJoint::learning).
struct HookedLoop {
  explicit HookedLoop(const LoopSetup& loop_setup, std::shared_ptr<const IterativeLearning> learning = nullptr)
      : bus({{PendulumParams{1.2, 1.0, 1.0}, 0.0}}, 0.001, 1, 2) {
    bus.configure();
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(kMove, PendulumParams{}, 0.001), Controller(ControllerMode::combined, {}),
                      JointLimits{}, PendulumParams{}, std::move(learning)});
    LoopSetup s = loop_setup;
    s.overrun = {0, 0, 1};  // judged: allocations, not this machine's timing
    s.on_complete = OnComplete::quick_stop;
    loop.emplace(bus, std::move(joints), s, telemetry, events, heartbeat);
  }
  inline static const TrajectorySpec kMove{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.1, 0.2}}};
  hal::SimBus bus;
  SpscRing<TelemetrySample> telemetry{4096};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

// Runs `loop` to its end on this thread, counting allocations: none made, none freed.
LoopOutcome run_without_allocating(ControlLoop& loop) {
  start_counting_allocations();
  const LoopOutcome outcome = loop.run(std::stop_token{});
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  return outcome;
}

// The two-link arm of config/two-link.urdf as plant (in-process, coupled, one tick of delay) and
// model (tables and, in a stop, the feedforward, the arm's inverse dynamics every tick on the
// loop's clone): the shoulder 1.0 rad and the elbow 0.5 rad in 1 s, then `dwell_s` at rest; PD
// 100 / 20 on both.
struct CoupledArmLoop {
  CoupledArmLoop(double dwell_s, const JointLimits& limits, const HoldCompensation& compensation)
      : arm(std::make_shared<const UrdfArm>(UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "tool"))),
        bus({{PendulumParams{}, 0.0, "shoulder"}, {PendulumParams{}, 0.0, "elbow"}}, 0.001, 1, 2, {}, arm) {
    bus.configure();
    const std::vector<TrajectorySpec> specs{{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.0, dwell_s}}},
                                            {0.0, 30.0, {MoveSpec{0.5, 1.0, 0.0, dwell_s}}}};
    std::unique_ptr<ArmDynamics> model = arm->clone();
    std::vector<TrajectoryTable> tables = build_arm_tables(specs, *model, 0.001, compensation);
    std::vector<LoopJoint> joints;
    for (std::size_t j = 0; j < 2; ++j)
      joints.push_back({std::move(tables[j]), Controller(ControllerMode::combined, {100.0, 20.0}, compensation.enabled),
                        limits, PendulumParams{}});
    LoopSetup setup;
    setup.overrun = {0, 0, 1};
    setup.arm = arm;
    setup.compensation = compensation;
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  std::shared_ptr<const UrdfArm> arm;
  hal::SimBus bus;
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

TEST(NoAllocation, TheLoopsControlledStop) {
  // The plant's inertia twice the model's: the following error trips mid-move, and the controlled
  // stop (planned in the tick, tracked to rest, held, disabled) runs on the RT thread.
  hal::SimBus bus({{PendulumParams{2.0, 1.0, 1.0}, 0.0}}, 0.001, 0, 2);
  bus.configure();
  JointLimits limits;
  limits.max_torque_nm = 20.0;
  limits.max_torque_rate_nm_s = 10'000.0;
  limits.max_following_error_rad = 0.02;
  std::vector<LoopJoint> joints;
  joints.push_back({TrajectoryTable(HookedLoop::kMove, PendulumParams{}, 0.001),
                    Controller(ControllerMode::combined, {}), limits, PendulumParams{}});
  LoopSetup setup;
  setup.overrun = {0, 0, 1};
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  ControlLoop loop(bus, std::move(joints), setup, telemetry, events, heartbeat);
  const LoopOutcome outcome = run_without_allocating(loop);
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::controlled_stop);
}

TEST(NoAllocation, TheLoopsControlledStopOnACoupledArm) {
  // A tight following-error bound trips mid-move, and the controlled stop runs on the RT thread.
  JointLimits limits;
  limits.max_torque_nm = 60.0;
  limits.max_following_error_rad = 2e-4;
  CoupledArmLoop rig(0.5, limits, {});
  const LoopOutcome outcome = run_without_allocating(*rig.loop);
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::controlled_stop);
}

TEST(NoAllocation, TheLoopsCompensatedTickOnACoupledArm) {
  // The delay's compensation: every tick predicts the whole arm over the torque in flight
  // (control/arm_predictor.hpp) on the RT thread, then the run ends with a quick stop.
  CoupledArmLoop rig(0.2, JointLimits{}, {true, 1});
  EXPECT_TRUE(run_without_allocating(*rig.loop).completed());
}

TEST(NoAllocation, TheLoopsTickWithAdaptiveFeedforward) {
  LoopSetup setup;
  setup.adaptation.settings.enabled = true;
  setup.adaptation.settings.min_params = {0.5, 0.0, 0.0};
  setup.adaptation.settings.max_params = {2.0, 3.0, 3.0};
  setup.adaptation.delay_ticks = 1;
  HookedLoop rig(setup);
  const LoopOutcome outcome = run_without_allocating(*rig.loop);
  EXPECT_TRUE(outcome.completed());
  ASSERT_NE(rig.loop->adaptive(0), nullptr);
  EXPECT_GT(rig.loop->adaptive(0)->estimate().inertia_kgm2, 1.05);  // it did adapt, towards 1.2
}

TEST(NoAllocation, TheLoopsTickWithALearningCorrection) {
  const TrajectoryTable table(HookedLoop::kMove, PendulumParams{}, 0.001);
  auto learning = std::make_shared<IterativeLearning>(LearningSettings{.repetitions = 2}, PendulumParams{}, PdGains{},
                                                      table, table.size(), 0.001, 1);
  std::vector<double> error_rad(table.size(), 0.0);
  for (std::size_t k = 100; k < 600; ++k) error_rad[k] = -1e-3;  // a lag to learn from: c ≠ 0
  learning->learn(error_rad);
  ASSERT_NE(learning->correction_nm(300), 0.0);
  HookedLoop rig(LoopSetup{}, learning);
  const LoopOutcome outcome = run_without_allocating(*rig.loop);
  EXPECT_TRUE(outcome.completed());
  // The correction reached the command: tick 300's feedforward is the table's plus c[300].
  bool seen = false;
  rig.telemetry.drain([&](const TelemetrySample& s) {
    if (s.tick != 300) return;
    seen = true;
    EXPECT_NE(s.joints[0].step.feedforward_nm, table.at(300).feedforward_nm);
    EXPECT_NEAR(s.joints[0].step.feedforward_nm, table.at(300).feedforward_nm + learning->correction_nm(300), 1e-12);
  });
  EXPECT_TRUE(seen);
}

}  // namespace
}  // namespace jointd
