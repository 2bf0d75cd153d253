// The arm's tick (loop/arm_tick.hpp) without a clock or a bus: its transition table row by row,
// then the tick itself on the in-process pendulum, tick by tick — each path through the table.

#include "loop/arm_tick.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "model/lockstep_plant.hpp"

namespace jointd {
namespace {

using A = ArmAction;
using E = ArmEvent;
using G = ArmGuard;
using M = ArmMode;

constexpr M kModes[] = {M::ramp_in, M::tracking, M::decelerating, M::holding, M::controlled_stop, M::halted};
constexpr E kEvents[] = {E::run_started, E::resumed,     E::ramp_done, E::plan_taken,   E::stop_asked,
                         E::decelerated, E::table_ended, E::fault,     E::stop_outside, E::at_rest};

// The table as the design says it (written out here, not read from the table).
const std::vector<ArmRow> kExpected = {
    {M::halted, E::run_started, G::always, M::tracking, A::none},
    {M::halted, E::resumed, G::always, M::ramp_in, A::none},
    {M::ramp_in, E::ramp_done, G::always, M::tracking, A::none},
    {M::ramp_in, E::table_ended, G::complete_with_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::ramp_in, E::table_ended, G::complete_with_quick_stop, M::halted, A::halt_quick_stop},
    {M::ramp_in, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::ramp_in, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    {M::tracking, E::plan_taken, G::always, M::tracking, A::start_plan},
    {M::tracking, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    {M::tracking, E::table_ended, G::complete_with_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::tracking, E::table_ended, G::complete_with_quick_stop, M::halted, A::halt_quick_stop},
    {M::tracking, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::tracking, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    {M::decelerating, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    {M::decelerating, E::decelerated, G::always, M::holding, A::none},
    {M::decelerating, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::decelerating, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    {M::holding, E::plan_taken, G::always, M::tracking, A::start_plan},
    {M::holding, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    {M::holding, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    {M::holding, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    {M::controlled_stop, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::none},
    {M::controlled_stop, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    {M::controlled_stop, E::stop_outside, G::always, M::halted, A::halt_quick_stop},
    {M::controlled_stop, E::at_rest, G::always, M::halted, A::halt_disable},
};

std::vector<ArmContext> contexts() {
  std::vector<ArmContext> all;
  for (OnComplete c : {OnComplete::hold, OnComplete::controlled_stop, OnComplete::quick_stop})
    for (FaultReaction r : {FaultReaction::quick_stop, FaultReaction::disable, FaultReaction::controlled_stop})
      all.push_back({c, r});
  return all;
}

bool same(const ArmRow& a, const ArmRow& b) {
  return a.mode == b.mode && a.event == b.event && a.guard == b.guard && a.next == b.next && a.action == b.action;
}

TEST(ArmTickTable, HasExactlyTheDesignedRows) {
  const auto table = arm_table();
  ASSERT_EQ(table.size(), kExpected.size());
  for (const ArmRow& want : kExpected) {
    int found = 0;
    for (const ArmRow& row : table) found += same(row, want) ? 1 : 0;
    EXPECT_EQ(found, 1) << to_string(want.mode) << ", event " << int(want.event) << ", guard " << int(want.guard);
  }
}

TEST(ArmTickTable, EveryRowIsTakenWhereItsGuardHolds) {
  for (const ArmRow& row : kExpected)
    for (const ArmContext& c : contexts()) {
      if (!holds(row.guard, c)) continue;
      EXPECT_EQ(next_transition(row.mode, row.event, c), (ArmTransition{row.next, row.action}))
          << to_string(row.mode) << ", event " << int(row.event) << ", guard " << int(row.guard);
    }
}

TEST(ArmTickTable, AnEventNoRowTakesChangesNothing) {
  int without_row = 0;
  for (M mode : kModes)
    for (E event : kEvents)
      for (const ArmContext& c : contexts()) {
        bool has_row = false;
        for (const ArmRow& row : kExpected)
          has_row = has_row || (row.mode == mode && row.event == event && holds(row.guard, c));
        if (has_row) continue;
        ++without_row;
        EXPECT_EQ(next_transition(mode, event, c), (ArmTransition{mode, A::none}))
            << to_string(mode) << ", event " << int(event);
      }
  EXPECT_GT(without_row, 0);
}

TEST(ArmTickTable, EveryMovingModeAnswersEveryFaultAndHaltedAnswersNone) {
  for (M mode : kModes)
    for (const ArmContext& c : contexts()) {
      const ArmTransition t = next_transition(mode, E::fault, c);
      if (mode == M::halted) {
        EXPECT_EQ(t, (ArmTransition{M::halted, A::none}));
        continue;
      }
      EXPECT_EQ(t.next, c.reaction == FaultReaction::controlled_stop ? M::controlled_stop : M::halted)
          << to_string(mode);
    }
}

TEST(ArmTickTable, OnCompleteHoldHasNoRow) {
  for (M mode : {M::ramp_in, M::tracking})
    EXPECT_EQ(next_transition(mode, E::table_ended, {OnComplete::hold, FaultReaction::quick_stop}),
              (ArmTransition{mode, A::none}));
}

TEST(ArmTickTable, RampInAndTrackingFollowATableTheOthersDoNot) {
  for (M mode : {M::ramp_in, M::tracking}) EXPECT_TRUE(follows_table(mode)) << to_string(mode);
  for (M mode : {M::decelerating, M::holding, M::controlled_stop, M::halted})
    EXPECT_FALSE(follows_table(mode)) << to_string(mode);
}

// The tick on the paper's pendulum, lock-step: one joint, a 1 rad move in 1 s after 0.1 s.
constexpr double kPeriod_s = 0.001;

TrajectorySpec move(double target_rad = 1.0, double initial_rad = 0.0) {
  return {initial_rad, 30.0, {MoveSpec{target_rad, 1.0, 0.1, 0.0}}};
}

struct Arm {
  explicit Arm(LoopSetup s = {}, JointLimits limits = {}, PendulumParams plant_params = {},
               TrajectorySpec spec = move())
      : setup(with_defaults(s)),
        plant(plant_params, {spec.initial_position_rad, 0.0}, kPeriod_s, 0, 4),
        arm(joints(spec, limits), setup) {}

  static LoopSetup with_defaults(LoopSetup s) {
    s.period = std::chrono::microseconds(1000);
    s.faults.controlled_stop_s = 0.1;
    return s;
  }
  static std::vector<LoopJoint> joints(const TrajectorySpec& spec, const JointLimits& limits) {
    std::vector<LoopJoint> j;
    j.push_back({TrajectoryTable(spec, PendulumParams{}, kPeriod_s), Controller(ControllerMode::combined, {}), limits,
                 PendulumParams{}});
    return j;
  }
  // One tick: the plant's state in, the torque out to the plant (unless halted instead).
  const ArmTickOutput& tick() {
    arm.feedback()[0] = {plant.state(), 0.0, true};
    const ArmTickOutput& out = arm.tick(in);
    if (out.write) plant.step(out.torque_nm[0]);
    in.emergency_stop = false;
    return out;
  }
  // Ticks until the run ends (at most `limit`): the last output.
  ArmTickOutput run(std::size_t limit = 100'000) {
    for (std::size_t k = 0; k < limit; ++k) {
      const ArmTickOutput& out = tick();
      if (out.end) return out;
    }
    return arm.tick(in);
  }
  std::unique_ptr<LoopPlan> plan(std::uint64_t id, double target_rad) const {
    auto p = std::make_unique<LoopPlan>();
    p->id = id;
    p->tables.emplace_back(move(target_rad, arm.snapshot(true).joints[0].desired_rad), PendulumParams{}, kPeriod_s);
    return p;
  }

  LoopSetup setup;
  LockstepPlant plant;
  ArmTick arm;
  ArmTickInput in;
};

bool has_event(const ArmTickOutput& out, LoopEventKind kind) {
  for (std::size_t i = 0; i < out.event_count; ++i)
    if (out.events[i].kind == kind) return true;
  return false;
}

TEST(ArmTickRun, StartsTrackingTheTableAndCompletesWithAQuickStopAfterItsLastSampleAndHold) {
  LoopSetup s;
  s.hold_ticks = 50;
  Arm a(s);
  EXPECT_EQ(a.arm.mode(), M::halted);
  a.arm.start_run();
  EXPECT_EQ(a.arm.mode(), M::tracking);
  const ArmTickOutput& first = a.tick();
  EXPECT_TRUE(has_event(first, LoopEventKind::started));
  const ArmTickOutput last = a.run();
  EXPECT_EQ(a.arm.ticks(), a.arm.joint(0).table.size() + 50);
  EXPECT_TRUE(last.write);  // the last sample's torque, then the quick stop
  EXPECT_EQ(last.halt, hal::DriveStop::quick_stop);
  EXPECT_EQ(a.arm.mode(), M::halted);
  EXPECT_FALSE(a.arm.fault());
}

TEST(ArmTickRun, OnCompleteHoldKeepsTrackingTheLastSample) {
  LoopSetup s;
  s.on_complete = OnComplete::hold;
  Arm a(s);
  a.arm.start_run();
  for (std::size_t k = 0; k < a.arm.joint(0).table.size() + 500; ++k) ASSERT_FALSE(a.tick().end);
  EXPECT_EQ(a.arm.mode(), M::tracking);
  EXPECT_NEAR(a.arm.snapshot(true).joints[0].desired_rad, 1.0, 1e-9);
}

TEST(ArmTickRun, OnCompleteControlledStopComesToRestThenDisablesAfterItsTorques) {
  LoopSetup s;
  s.on_complete = OnComplete::controlled_stop;
  Arm a(s);
  a.arm.start_run();
  while (a.arm.mode() == M::tracking) a.tick();
  EXPECT_EQ(a.arm.mode(), M::controlled_stop);
  const ArmTickOutput last = a.run();
  EXPECT_TRUE(last.write);
  EXPECT_EQ(last.halt, hal::DriveStop::disable);
  EXPECT_FALSE(a.arm.fault());  // not a fault: the run completed
  EXPECT_NEAR(a.plant.state().position_rad, 1.0, 0.01);
}

TEST(ArmTickRun, AFollowingErrorStopsFromTheMeasuredStateAndIsTheRunsFault) {
  JointLimits limits;
  limits.max_following_error_rad = 0.01;
  Arm a({}, limits, PendulumParams{1.5, 1.0, 1.0});  // the plant is heavier than the model
  a.arm.start_run();
  std::uint64_t fault_tick = 0;
  while (a.arm.mode() == M::tracking) {
    fault_tick = a.arm.ticks();
    const ArmTickOutput& out = a.tick();
    if (a.arm.mode() == M::controlled_stop) {
      EXPECT_TRUE(has_event(out, LoopEventKind::fault));
      EXPECT_TRUE(out.write);  // a controlled stop sends torque
      EXPECT_TRUE(out.sample.fault != 0);
    }
  }
  ASSERT_TRUE(a.arm.fault());
  EXPECT_EQ(*a.arm.fault(), (DetectedFault{FaultKind::following_error, 0, fault_tick, FaultReaction::controlled_stop}));
  const ArmTickOutput last = a.run();
  EXPECT_EQ(last.halt, hal::DriveStop::disable);
  EXPECT_LT(std::abs(a.plant.state().velocity_rad_s), 0.01);
}

TEST(ArmTickRun, AFaultWhoseReactionHaltsReplacesTheTicksTorques) {
  LoopSetup s;
  s.faults.reactions[static_cast<std::size_t>(FaultKind::following_error)] = FaultReaction::disable;
  JointLimits limits;
  limits.max_following_error_rad = 0.01;
  Arm a(s, limits, PendulumParams{1.5, 1.0, 1.0});
  a.arm.start_run();
  const ArmTickOutput last = a.run();
  EXPECT_FALSE(last.write);
  EXPECT_EQ(last.halt, hal::DriveStop::disable);
  ASSERT_TRUE(a.arm.fault());
  EXPECT_EQ(a.arm.fault()->reaction, FaultReaction::disable);
}

TEST(ArmTickRun, AControlledStopThatCannotRestInsideTheSoftLimitsEscalatesToAQuickStop) {
  JointLimits limits;
  limits.max_torque_nm = 3.0;     // a slow deceleration (1 rad/s²) ...
  limits.max_position_rad = 0.6;  // ... and the move passes this limit: a position_limit fault
  Arm a({}, limits);
  a.arm.start_run();
  const ArmTickOutput last = a.run();
  EXPECT_TRUE(has_event(last, LoopEventKind::stop_escalated));
  EXPECT_EQ(last.halt, hal::DriveStop::quick_stop);
  EXPECT_FALSE(last.write);
  ASSERT_TRUE(a.arm.fault());
  EXPECT_EQ(a.arm.fault()->kind, FaultKind::position_limit);
  EXPECT_EQ(a.arm.fault()->reaction, FaultReaction::quick_stop);
}

TEST(ArmTickRun, AStopRequestDeceleratesThenHoldsWithoutEnd) {
  Arm a;
  a.arm.start_run();
  for (int k = 0; k < 500; ++k) a.tick();
  a.in.stop_id = 7;
  a.tick();
  EXPECT_EQ(a.arm.mode(), M::decelerating);
  EXPECT_EQ(a.arm.snapshot(true).plan_id, 7u);
  const double at_request_rad = a.arm.snapshot(true).joints[0].desired_rad;
  while (a.arm.mode() == M::decelerating) a.tick();
  EXPECT_EQ(a.arm.mode(), M::holding);
  a.tick();  // the first tick that tracks the rest position
  const double rest = a.arm.snapshot(true).joints[0].desired_rad;
  EXPECT_GT(rest, at_request_rad);                            // it was moving up: it comes to rest beyond
  for (int k = 0; k < 3000; ++k) ASSERT_FALSE(a.tick().end);  // past the table's end: still holding
  EXPECT_EQ(a.arm.mode(), M::holding);
  EXPECT_DOUBLE_EQ(a.arm.snapshot(true).joints[0].desired_rad, rest);
  a.in.stop_signal = true;  // SIGTERM: a controlled stop from the hold, then the disable
  const ArmTickOutput last = a.run();
  EXPECT_EQ(last.halt, hal::DriveStop::disable);
  EXPECT_EQ(a.arm.fault()->kind, FaultKind::stop_requested);
}

TEST(ArmTickRun, AQueuedPlanStartsInTheTickAfterThePlanBeforeItsLastSample) {
  LoopSetup s;
  s.service = true;
  s.queued_plans = 2;
  Arm a(s, {}, {}, TrajectorySpec{0.0, 30.0, {}});  // service mode starts on a hold
  a.arm.start_run();
  std::unique_ptr<LoopPlan> first = a.plan(1, 0.5);
  const std::size_t first_samples = first->tables[0].size();
  ASSERT_TRUE(a.arm.offer(first));
  std::size_t k = 0;
  while (a.tick().sample.plan_id != 1) ASSERT_LT(++k, 10u);
  EXPECT_EQ(a.arm.snapshot(true).plan_sample, 1u);  // its sample 0 was this tick's
  std::unique_ptr<LoopPlan> second = a.plan(2, 0.2);
  ASSERT_TRUE(a.arm.offer(second));
  std::size_t ones = 1;
  std::uint64_t after = 0;
  while ((after = a.tick().sample.plan_id) == 1) ASSERT_LE(++ones, first_samples);
  // Plan 1 from its sample 0 to its last, then plan 2 at once: no tick between them.
  EXPECT_EQ(ones, first_samples);
  EXPECT_EQ(after, 2u);
  EXPECT_EQ(a.arm.mode(), M::tracking);
}

TEST(ArmTickRun, ResumeRampsTheTorqueInAndTakesNoRequestMeanwhile) {
  Arm a;
  a.arm.start_run();
  a.in.emergency_stop = true;
  const ArmTickOutput halted = a.run();
  EXPECT_EQ(halted.halt, hal::DriveStop::quick_stop);
  EXPECT_EQ(a.arm.fault()->kind, FaultKind::emergency_stop);
  std::vector<TrajectoryTable> tables;
  tables.emplace_back(move(), PendulumParams{}, kPeriod_s);
  a.arm.resume(std::move(tables), 0);
  EXPECT_EQ(a.arm.mode(), M::ramp_in);
  a.arm.start_run();
  EXPECT_EQ(a.arm.mode(), M::ramp_in);
  EXPECT_FALSE(a.arm.fault());
  a.in.stop_id = 3;  // waits for the ramp: 100 ticks (faults.controlled_stop_s)
  for (int k = 1; k < 100; ++k) {
    a.tick();
    ASSERT_EQ(a.arm.mode(), M::ramp_in) << "tick " << k;
  }
  a.tick();
  EXPECT_EQ(a.arm.mode(), M::tracking);
  a.tick();
  EXPECT_EQ(a.arm.mode(), M::decelerating);
}

TEST(ArmTickRun, AnEmergencyStopDuringAControlledStopHaltsAtOnce) {
  LoopSetup s;
  s.on_complete = OnComplete::controlled_stop;
  Arm a(s);
  a.arm.start_run();
  while (a.arm.mode() == M::tracking) a.tick();
  a.tick();
  a.in.emergency_stop = true;
  const ArmTickOutput& out = a.tick();
  EXPECT_TRUE(out.end);
  EXPECT_FALSE(out.write);
  EXPECT_EQ(out.halt, hal::DriveStop::quick_stop);
  EXPECT_EQ(a.arm.fault()->kind, FaultKind::emergency_stop);
}

}  // namespace
}  // namespace jointd
