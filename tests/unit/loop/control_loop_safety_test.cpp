// Every row of the fault table (docs/faults.md) against the loop: a real pendulum behind a bus
// that misbehaves on cue. Each test asserts the detection tick, the reaction (halt or controlled
// stop), the torque sent, and the exit code.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "loop/loop_rig.hpp"

namespace jointd {
namespace {

using test::Rig;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expect_fault(const LoopOutcome& o, FaultKind kind, std::uint64_t tick, ExitCode exit) {
  ASSERT_TRUE(o.fault) << "no fault, expected " << to_string(kind);
  EXPECT_EQ(o.fault->kind, kind) << to_string(o.fault->kind);
  EXPECT_EQ(o.fault->tick, tick);
  EXPECT_EQ(o.exit_code(), exit);
}

// A drive-side fault: the bus reports it at tick 200 and the loop halts in that very tick.
struct DriveFaultRow {
  FaultKind detail;
  hal::IoStatus status;
  std::uint32_t bound_ticks;  // detection: ticks from the first bad status to the fault, inclusive
  hal::DriveStop stop;
  ExitCode exit;
};

class BusAndDriveFaults : public ::testing::TestWithParam<DriveFaultRow> {};

TEST_P(BusAndDriveFaults, AreDetectedWithinTheirBoundAndHaltTheDrivesInThatTick) {
  const DriveFaultRow row = GetParam();
  Rig rig;
  rig.bus.from = 200;
  rig.bus.status = row.status;
  rig.bus.detail = row.detail;
  const LoopOutcome o = rig.run();
  const std::uint64_t detected = 200 + row.bound_ticks - 1;
  expect_fault(o, row.detail, detected, row.exit);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, row.stop);
  EXPECT_EQ(rig.bus.halt_tick, detected);  // instead of that tick's write
  EXPECT_EQ(rig.bus.writes_after_halt, 0);
  EXPECT_EQ(rig.loop->stats().cycles, detected + 1);
}

INSTANTIATE_TEST_SUITE_P(FaultTable, BusAndDriveFaults,
                         ::testing::Values(DriveFaultRow{FaultKind::drive_fault, hal::IoStatus::drive_fault, 1,
                                                         hal::DriveStop::disable, kExitDriveFault},
                                           DriveFaultRow{FaultKind::drive_left_operation, hal::IoStatus::drive_fault, 1,
                                                         hal::DriveStop::disable, kExitDriveFault},
                                           DriveFaultRow{FaultKind::drive_not_following, hal::IoStatus::drive_fault, 1,
                                                         hal::DriveStop::quick_stop, kExitDriveFault},
                                           DriveFaultRow{FaultKind::heartbeat_lost, hal::IoStatus::drive_fault, 1,
                                                         hal::DriveStop::quick_stop, kExitBusFault},
                                           DriveFaultRow{FaultKind::feedback_lost, hal::IoStatus::feedback_late, 3,
                                                         hal::DriveStop::quick_stop, kExitBusFault},
                                           DriveFaultRow{FaultKind::bus_off, hal::IoStatus::bus_error, 3,
                                                         hal::DriveStop::quick_stop, kExitBusFault},
                                           DriveFaultRow{FaultKind::bus_error_passive, hal::IoStatus::bus_error, 3,
                                                         hal::DriveStop::quick_stop, kExitBusFault},
                                           DriveFaultRow{FaultKind::controller_overflow, hal::IoStatus::bus_error, 3,
                                                         hal::DriveStop::quick_stop, kExitBusFault},
                                           DriveFaultRow{FaultKind::tx_queue_full, hal::IoStatus::send_failed, 3,
                                                         hal::DriveStop::quick_stop, kExitBusFault}),
                         [](const ::testing::TestParamInfo<DriveFaultRow>& row) {
                           return std::string(to_string(row.param.detail));
                         });

TEST(FaultTable, FailedSendsCountLikeBadReads) {
  Rig rig;
  rig.bus.from = 200;
  rig.bus.write_status = hal::IoStatus::send_failed;
  rig.bus.detail = FaultKind::tx_queue_full;
  // A failed write is seen by the next tick's verdict: writes of ticks 200, 201, 202 fail.
  const LoopOutcome o = rig.run();
  ASSERT_TRUE(o.fault);
  EXPECT_EQ(o.fault->kind, FaultKind::tx_queue_full);
}

TEST(FaultTable, StaleFeedbackUnderTorqueIsAFault) {
  FaultSettings f;
  f.stale_feedback_ticks = 20;
  f.stale_feedback_min_torque_nm = 0.1;
  Rig rig({}, f);
  rig.bus.from = 300;  // mid-move: torque is applied, the position must change
  rig.bus.freeze = true;
  const LoopOutcome o = rig.run();
  // Tick 300 is the first repeat of tick 299's values: 20 frozen ticks end at 319.
  expect_fault(o, FaultKind::feedback_stale, 319, kExitBusFault);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
}

TEST(FaultTable, StaleFeedbackIsNotCheckedWhenOff) {
  Rig rig;
  rig.bus.from = 1400;  // the final hold: frozen values are what a joint at rest gives
  rig.bus.freeze = true;
  EXPECT_TRUE(rig.run().completed());
}

TEST(FaultTable, AFollowingErrorGetsAControlledStopThatHoldsTheMeasuredJointAtRest) {
  JointLimits l;
  l.max_following_error_rad = 0.05;
  Rig rig(l);
  rig.bus.from = 400;
  rig.bus.position_offset_rad = 0.2;  // the encoder slips: the joint seems 0.2 rad ahead
  const LoopOutcome o = rig.run();
  expect_fault(o, FaultKind::following_error, 400, kExitLimitFault);
  EXPECT_EQ(o.fault->reaction, FaultReaction::controlled_stop);
  // A deceleration from the measured state (0.2 rad off θ_d: the PD's push towards θ_d goes in
  // the first tick of the stop), held at rest, then disable.
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);
  EXPECT_GT(rig.bus.halt_tick, 400u + 100u + 100u);  // at least the 0.1 s deceleration and 0.1 s at rest
  EXPECT_EQ(rig.bus.writes_after_halt, 0);
  // Then no jump: the stop starts with θ̈_d = 0, so the feedforward loses the move's I·θ̈_d
  // (about 1 N·m here) over its first ticks; a torque-rate limit spreads that further.
  EXPECT_LT(rig.max_step_from(402), 1.5);
  // At rest, the last torque is the one that holds the real joint (0.2 rad behind the measured
  // position) against gravity.
  std::vector<JointState> at = rig.loop->last_states();
  EXPECT_LE(std::abs(at[0].velocity_rad_s), 0.01);
  EXPECT_NEAR(rig.bus.torques.back(), std::sin(at[0].position_rad - 0.2), 0.01);
}

TEST(FaultTable, PositionAndVelocityLimits) {
  {
    JointLimits l;
    l.max_position_rad = 0.5;
    Rig rig(l);
    const LoopOutcome o = rig.run();
    ASSERT_TRUE(o.fault);
    EXPECT_EQ(o.fault->kind, FaultKind::position_limit);
    // Past the limit at 1.5 rad/s, it cannot come to rest inside it: the controlled stop
    // escalates to a quick stop (ControlledStop.ThatCannotComeToRestInsideASoftLimit...).
    EXPECT_EQ(o.fault->reaction, FaultReaction::quick_stop);
    EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
    EXPECT_EQ(o.exit_code(), kExitLimitFault);
    // Detected at the first tick past the limit.
    const std::vector<JointState> at = rig.loop->last_states();
    EXPECT_GT(at[0].position_rad, 0.5);
  }
  {
    JointLimits l;
    l.max_velocity_rad_s = 1.0;  // the move peaks near 2 rad/s
    Rig rig(l);
    const LoopOutcome o = rig.run();
    ASSERT_TRUE(o.fault);
    EXPECT_EQ(o.fault->kind, FaultKind::velocity_limit);
    EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
    EXPECT_EQ(o.exit_code(), kExitLimitFault);
  }
}

TEST(FaultTable, ANonFiniteCommandIsNeverSent) {
  PendulumParams broken;
  broken.inertia_kgm2 = kNaN;  // a model that poisons the feedforward
  Rig rig({}, {}, broken);
  const LoopOutcome o = rig.run();
  expect_fault(o, FaultKind::command_not_finite, 0, kExitLimitFault);
  for (double u : rig.bus.torques) EXPECT_TRUE(std::isfinite(u));
}

TEST(FaultTable, AStopRequestStopsHoldsAndExitsZero) {
  Rig rig;
  std::stop_source stop;
  stop.request_stop();
  const LoopOutcome o = rig.run(stop.get_token());
  expect_fault(o, FaultKind::stop_requested, 0, kExitOk);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);
  EXPECT_EQ(rig.bus.halt_tick, 200u);  // the 0.1 s deceleration, then 0.1 s at rest
}

TEST(FaultTable, ABusFaultDuringAControlledStopHaltsAtOnceAndIsTheRunsFault) {
  Rig rig;
  std::stop_source stop;
  stop.request_stop();
  rig.bus.from = 30;  // mid-ramp
  rig.bus.status = hal::IoStatus::drive_fault;
  rig.bus.detail = FaultKind::drive_fault;
  const LoopOutcome o = rig.run(stop.get_token());
  expect_fault(o, FaultKind::drive_fault, 30, kExitDriveFault);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);
  EXPECT_EQ(rig.bus.halt_tick, 30u);
}

TEST(FaultTable, TheConfiguredReactionIsTheOneTaken) {
  FaultSettings f;
  f.reactions[static_cast<std::size_t>(FaultKind::stop_requested)] = FaultReaction::quick_stop;
  Rig rig({}, f);
  std::stop_source stop;
  stop.request_stop();
  rig.run(stop.get_token());
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.bus.halt_tick, 0u);
}

TEST(FaultTable, TheEndOfTheTrajectoryHaltsWithAQuickStop) {
  Rig rig;
  EXPECT_TRUE(rig.run().completed());
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.bus.writes_after_halt, 0);
}

TEST(Limits, SaturationIsCountedAndFlaggedButNoFault) {
  JointLimits l;
  l.max_torque_nm = 5.0;  // the 1 s move needs about 7 N·m at its peak
  Rig rig(l);
  EXPECT_TRUE(rig.run().completed());
  for (double u : rig.bus.torques) EXPECT_LE(std::abs(u), 5.0);
  EXPECT_GT(rig.loop->stats().saturated_ticks, 0u);
  std::uint64_t flagged = 0;
  rig.telemetry.drain([&](const TelemetrySample& s) {
    if (s.joints[0].step.limit_flags & kTorqueSaturated) {
      ++flagged;
      EXPECT_GT(std::abs(s.joints[0].step.command_nm), 5.0);
      EXPECT_EQ(std::abs(s.joints[0].step.torque_nm), 5.0);
    }
  });
  EXPECT_EQ(flagged, rig.loop->stats().saturated_ticks);
}

TEST(Recovery, AResumedRunStartsAtTheMeasuredPositionWithoutAStepInTorque) {
  Rig rig;
  rig.bus.from = 400;
  rig.bus.until = 401;  // one drive fault, cleared by the fault reset
  rig.bus.status = hal::IoStatus::drive_fault;
  rig.bus.detail = FaultKind::drive_fault;
  ASSERT_TRUE(rig.run().fault);
  EXPECT_GT(rig.loop->last_states()[0].position_rad, 0.1);  // mid-move
  rig.bus.activate();
  JointArray<hal::JointFeedback> now(1);
  rig.bus.read({}, now);
  const TrajectorySpec move{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.0, 0.5}}};
  std::vector<TrajectoryTable> tables;
  tables.emplace_back(
      resume_from(move, 0.001 * static_cast<double>(rig.loop->last_sample()), now[0].state.position_rad),
      PendulumParams{}, 0.001);
  const std::size_t before = rig.bus.torques.size();
  rig.loop->resume(std::move(tables));
  rig.telemetry.drain([](const TelemetrySample&) {});
  EXPECT_TRUE(rig.run().completed());
  // The first resumed torque is near zero (what the disabled drive applied), and grows in steps.
  EXPECT_LT(std::abs(rig.bus.torques[before]), 0.1);
  EXPECT_LT(rig.max_step_from(before + 1), 0.1);
  // θ_d starts where the joint is now, and the move still reaches its target.
  const std::optional<TelemetrySample> first = rig.telemetry.try_pop();
  ASSERT_TRUE(first);
  EXPECT_DOUBLE_EQ(first->joints[0].step.desired_rad, first->joints[0].step.position_rad);
  EXPECT_NEAR(rig.loop->last_states()[0].position_rad, 1.0, 1e-2);
}

}  // namespace
}  // namespace jointd
