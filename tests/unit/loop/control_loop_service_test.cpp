// Service mode: the loop holds the end of its trajectory instead of completing, takes offered
// plans at a tick boundary without a step in θ_d, frees them off the RT thread, stops a move by
// decelerating its desired trajectory from where it is, publishes consistent snapshots and
// statistics while it runs, and stops at once on an emergency stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

#include "hal/sim/sim_bus.hpp"
#include "loop/loop_rig.hpp"
#include "support/alloc_counter.hpp"
#include "support/wait.hpp"

namespace jointd {
namespace {

using test::Rig;

// A move of the rig's joint from θ_d to target, with a dwell for the smoothing filter to settle
// (the loop holds the table's last sample: it must be at rest).
std::unique_ptr<LoopPlan> move_plan(std::uint64_t id, double from_rad, double to_rad) {
  auto plan = std::make_unique<LoopPlan>();
  plan->id = id;
  plan->tables.emplace_back(TrajectorySpec{from_rad, 30.0, {MoveSpec{to_rad, 0.5, 0.0, 0.1}}}, PendulumParams{}, 0.001);
  return plan;
}

// Runs the rig's loop on a thread; stops it (SIGTERM's path) at the end of the scope.
struct Running {
  explicit Running(Rig& r) : rig(r), thread([this](std::stop_token st) { outcome = rig.loop->run(st); }) {}
  void wait_ticks(std::uint64_t n) {
    const std::uint64_t until = rig.loop->cycles() + n;
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= until; }))
        << "the loop stopped at cycle " << rig.loop->cycles() << ", before " << until;
  }
  Rig& rig;
  LoopOutcome outcome;
  std::jthread thread;
};

TEST(ServiceMode, HoldsTheEndOfTheTrajectoryUntilStopped) {
  Rig rig({}, {}, {}, true);
  {
    Running run(rig);
    run.wait_ticks(2000);  // the 1.5 s trajectory is over
    EXPECT_FALSE(rig.bus.halted);
    run.thread.request_stop();
    run.thread.join();
    ASSERT_TRUE(run.outcome.fault);
    EXPECT_EQ(run.outcome.fault->kind, FaultKind::stop_requested);
  }
  EXPECT_NEAR(rig.loop->last_states()[0].position_rad, 1.0, 1e-3);
}

TEST(ServiceMode, RefusesASecondOfferUntilTheFirstIsTaken) {
  Rig rig({}, {}, {}, true);  // not running: nothing takes the first
  std::unique_ptr<LoopPlan> a = move_plan(1, 0.0, 0.5), b = move_plan(2, 0.0, 0.3);
  EXPECT_TRUE(rig.loop->offer(a));
  EXPECT_FALSE(rig.loop->offer(b));
  EXPECT_TRUE(b);  // still the caller's
}

TEST(ServiceMode, TakesOfferedPlansAtATickBoundaryAndFollowsThem) {
  Rig rig({}, {}, {}, true);
  Running run(rig);
  run.wait_ticks(1600);  // holding at 1.0 rad
  std::unique_ptr<LoopPlan> plan = move_plan(7, 1.0, 0.2);
  ASSERT_TRUE(rig.loop->offer(plan));
  EXPECT_FALSE(plan);   // taken over by the loop
  run.wait_ticks(800);  // that move is done: holding at 0.2 rad
  std::unique_ptr<LoopPlan> second = move_plan(8, 0.2, 0.0);
  ASSERT_TRUE(rig.loop->offer(second));
  run.wait_ticks(800);
  run.thread.request_stop();
  run.thread.join();
  // Telemetry: the plan ids follow 0 → 7 → 8, each from its sample 0, θ_d without a jump (its
  // fastest change in these moves is 3.2 rad/s, 3.2e-3 rad a tick).
  std::uint64_t id = 0;
  std::optional<double> last_desired;
  double position_rad = 1.0;
  std::vector<std::uint64_t> ids{0};
  rig.telemetry.drain([&](const TelemetrySample& s) {
    if (s.stopping) return;
    if (s.plan_id != id) {
      EXPECT_EQ(s.plan_sample, 0u);
      id = s.plan_id;
      ids.push_back(id);
    }
    if (last_desired) {
      EXPECT_NEAR(s.joints[0].step.desired_rad, *last_desired, 3.3e-3);
    }
    last_desired = s.joints[0].step.desired_rad;
    position_rad = s.joints[0].step.position_rad;
  });
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{0, 7, 8}));
  EXPECT_NEAR(position_rad, 0.0, 1e-3);  // where the second move ended
}

TEST(ServiceMode, AnEmergencyStopHaltsAtTheNextTick) {
  Rig rig({}, {}, {}, true);
  Running run(rig);
  run.wait_ticks(700);  // mid-move
  rig.loop->emergency_stop();
  run.thread.join();
  ASSERT_TRUE(run.outcome.fault);
  EXPECT_EQ(run.outcome.fault->kind, FaultKind::emergency_stop);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.bus.halt_tick, run.outcome.fault->tick);
  EXPECT_EQ(run.outcome.exit_code(), kExitOk);
}

TEST(ServiceMode, TakingAPlanAllocatesNothingOnTheLoopThread) {
  Rig rig({}, {}, {}, true);
  std::unique_ptr<LoopPlan> plan = move_plan(1, 0.0, 0.5);
  ASSERT_TRUE(rig.loop->offer(plan));
  std::stop_source stop;
  std::jthread other([&] {  // a second plan replaces the first: the loop must not free it
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 100; }));
    std::unique_ptr<LoopPlan> next = move_plan(2, 0.5, 0.0);
    EXPECT_TRUE(test::eventually([&] { return rig.loop->offer(next); }));
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 200; }));
    rig.loop->stop_motion(3);  // the deceleration is computed on the loop thread: no allocation either
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 300; }));
    stop.request_stop();
  });
  test::start_counting_allocations();
  rig.loop->run(stop.get_token());
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);  // the replaced plan is freed by the next offer, not here
}

// A service loop on the matched in-process plant, holding at 0 rad, with room for `queued` plans.
struct QueueRig {
  explicit QueueRig(std::size_t queued) {
    bus.configure();
    setup.period = std::chrono::milliseconds(1);
    setup.overrun = {0, 0, 1};
    setup.faults.controlled_stop_s = 0.1;
    setup.service = true;
    setup.queued_plans = queued;
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(hold_at(0.0), PendulumParams{}, 0.001), Controller(ControllerMode::combined, {}),
                      JointLimits{}, PendulumParams{}});
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  std::vector<TelemetrySample> samples() {
    std::vector<TelemetrySample> out;
    telemetry.drain([&](const TelemetrySample& t) { out.push_back(t); });
    return out;
  }
  hal::SimBus bus{{{PendulumParams{}, 0.0}}, 0.001, 0, 2};
  LoopSetup setup;
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

void wait_for_ticks(ControlLoop& loop, std::uint64_t n) {
  const std::uint64_t until = loop.cycles() + n;
  EXPECT_TRUE(test::eventually([&] { return loop.cycles() >= until; })) << "stopped at " << loop.cycles();
}

// Queued plans follow each other without a gap: each starts in the tick after the one that
// followed the last sample of the plan before it, from where that one ends (θ_d continues).
TEST(ServiceModeQueue, QueuedPlansStartInTheTickThePlanBeforeThemEnds) {
  QueueRig rig(4);
  {
    std::jthread thread([&](std::stop_token st) { rig.loop->run(st); });
    wait_for_ticks(*rig.loop, 50);
    std::unique_ptr<LoopPlan> a = move_plan(1, 0.0, 0.5), b = move_plan(2, 0.5, 0.2), c = move_plan(3, 0.2, 0.0);
    ASSERT_TRUE(rig.loop->offer(a));
    ASSERT_TRUE(rig.loop->offer(b));  // queued behind a, taken when a ends
    ASSERT_TRUE(rig.loop->offer(c));
    wait_for_ticks(*rig.loop, 2200);
  }
  const std::vector<TelemetrySample> s = rig.samples();
  std::vector<std::uint64_t> ids{s.front().plan_id};
  std::vector<std::int64_t> gaps_ticks;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (s[k].stopping) break;  // the stop request at the end of the scope
    EXPECT_EQ(s[k].tick, s[k - 1].tick + 1);
    EXPECT_NEAR(s[k].joints[0].step.desired_rad, s[k - 1].joints[0].step.desired_rad, 3.3e-3)
        << "θ_d steps at tick " << s[k].tick;
    if (s[k].plan_id == s[k - 1].plan_id) continue;
    ids.push_back(s[k].plan_id);
    EXPECT_EQ(s[k].plan_sample, 0u);
    if (s[k - 1].plan_id == 0) continue;  // the hold before the first plan: taken at once
    // Ticks between the previous plan's last sample and this plan's first: 0 is no gap.
    gaps_ticks.push_back(static_cast<std::int64_t>(s[k - 1].plan_samples) - 1 -
                         static_cast<std::int64_t>(s[k - 1].plan_sample));
    EXPECT_NEAR(s[k].joints[0].step.desired_rad, s[k - 1].joints[0].step.desired_rad, 1e-9);  // from where it ended
  }
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{0, 1, 2, 3}));
  EXPECT_EQ(gaps_ticks, (std::vector<std::int64_t>{0, 0}));
  std::cout << "ticks between queued plans: " << ::testing::PrintToString(gaps_ticks) << "\n";
  EXPECT_NEAR(s.back().joints[0].step.position_rad, 0.0, 1e-3);  // where the last one ends
}

// A stop drops the plans queued before it: the joint decelerates and stays at rest.
TEST(ServiceModeQueue, AStopDropsThePlansQueuedBeforeIt) {
  QueueRig rig(4);
  {
    std::jthread thread([&](std::stop_token st) { rig.loop->run(st); });
    std::unique_ptr<LoopPlan> a = move_plan(1, 0.0, 0.5), b = move_plan(2, 0.5, 0.0);
    ASSERT_TRUE(rig.loop->offer(a));
    ASSERT_TRUE(rig.loop->offer(b));
    wait_for_ticks(*rig.loop, 300);  // a under way
    rig.loop->stop_motion(3);
    wait_for_ticks(*rig.loop, 1500);  // b would have run by now
    const LoopSnapshot snap = rig.loop->snapshot();
    EXPECT_EQ(snap.plan_id, 3u);
    EXPECT_EQ(snap.mode, ArmMode::holding);
    // Offered after the stop: taken at rest.
    std::unique_ptr<LoopPlan> d = move_plan(4, snap.joints[0].desired_rad, 0.0);
    ASSERT_TRUE(rig.loop->offer(d));
    wait_for_ticks(*rig.loop, 5);
    EXPECT_EQ(rig.loop->snapshot().plan_id, 4u);
  }
  for (const TelemetrySample& t : rig.samples()) EXPECT_NE(t.plan_id, 2u) << "a dropped plan ran at tick " << t.tick;
}

// A stop decelerates θ_d from the state the loop is following at the tick that
// takes it — no step back to an older θ_d, no jump in θ̇_d or θ̈_d — and holds at rest with the
// model's static torque.
TEST(ServiceMode, AStopDeceleratesTheDesiredTrajectoryFromWhereItIsWithoutAStep) {
  Rig rig({}, {}, {}, true);
  {
    Running run(rig);
    run.wait_ticks(450);  // mid-move: θ̇_d near its peak of 2 rad/s
    rig.loop->stop_motion(9);
    run.wait_ticks(600);
    run.thread.request_stop();
    run.thread.join();
  }
  std::vector<TelemetrySample> s;
  rig.telemetry.drain([&](const TelemetrySample& x) {
    if (!x.stopping) s.push_back(x);
  });
  std::size_t k0 = 0;
  while (k0 < s.size() && s[k0].plan_id != 9) ++k0;
  ASSERT_GT(k0, 400u);
  ASSERT_LT(k0 + 200, s.size());
  auto d = [&](std::size_t k) { return s[k].joints[0].step.desired_rad; };
  // The velocity at the stop, from θ_d itself: the deceleration starts from it.
  const double v0_rad_tick = d(k0 - 1) - d(k0 - 2);
  EXPECT_GT(v0_rad_tick, 1.5e-3);
  for (std::size_t k = 2; k < s.size(); ++k) {
    // One tick moves θ_d by θ̇_d·Δt ≤ 2e-3 rad; its second difference is θ̈_d·Δt², and the stop
    // needs at most 1.5·v0/T = 30 rad/s² (T = 0.1 s, the rig's controlled_stop_s).
    EXPECT_LE(std::abs(d(k) - d(k - 1)), 2.1e-3) << "θ_d steps at tick " << k;
    EXPECT_LE(std::abs(d(k) - 2 * d(k - 1) + d(k - 2)), 3.5e-5) << "θ̇_d steps at tick " << k;
    if (k > k0) {
      EXPECT_GE(d(k), d(k - 1)) << "θ_d goes backwards at tick " << k;
    }
  }
  // At rest: θ_d constant, the feedforward the static torque mgl_e·sin θ_d, the joint there.
  const TelemetrySample& last = s.back();
  EXPECT_EQ(last.plan_sample, last.plan_samples);
  EXPECT_DOUBLE_EQ(d(s.size() - 1), d(s.size() - 100));
  EXPECT_NEAR(last.joints[0].step.feedforward_nm, std::sin(last.joints[0].step.desired_rad), 1e-12);
  EXPECT_NEAR(last.joints[0].step.position_rad, last.joints[0].step.desired_rad, 1e-3);
  // θ0 + T·(v0/2 + T·a0/12), with θ̇_d and θ̈_d at the stop from θ_d's differences.
  const double a0_rad_s2 = (d(k0) - 2 * d(k0 - 1) + d(k0 - 2)) / 1e-6;
  const double v0_rad_s = (d(k0) - d(k0 - 1)) / 1e-3 + a0_rad_s2 * 0.5e-3;
  EXPECT_NEAR(d(s.size() - 1), d(k0) + 0.1 * (v0_rad_s / 2 + 0.1 * a0_rad_s2 / 12), 2e-4);
}

TEST(ServiceMode, TheSnapshotShowsAStopDeceleratingThenStoppedThenANewPlan) {
  Rig rig({}, {}, {}, true);
  Running run(rig);
  run.wait_ticks(450);
  rig.loop->stop_motion(9);
  LoopSnapshot snap;
  for (int i = 0; i < 1000 && (snap = rig.loop->snapshot()).plan_id != 9; ++i) run.wait_ticks(1);
  ASSERT_EQ(snap.plan_id, 9u);
  EXPECT_EQ(snap.mode, ArmMode::decelerating);
  EXPECT_EQ(snap.plan_samples, 100u);  // T = 0.1 s
  run.wait_ticks(150);
  snap = rig.loop->snapshot();
  EXPECT_EQ(snap.mode, ArmMode::holding);
  EXPECT_EQ(snap.plan_sample, snap.plan_samples);
  const double rest_rad = snap.joints[0].desired_rad;
  std::unique_ptr<LoopPlan> next = move_plan(10, rest_rad, 0.0);
  ASSERT_TRUE(rig.loop->offer(next));
  run.wait_ticks(5);
  snap = rig.loop->snapshot();
  EXPECT_EQ(snap.plan_id, 10u);
  EXPECT_TRUE(follows_table(snap.mode)) << to_string(snap.mode);
  EXPECT_NEAR(snap.joints[0].desired_rad, rest_rad, 1e-6);  // the plan starts where the stop rests
}

// The statistics a reader gets while the loop runs are whole ticks: every
// counter and distribution agrees on how many ticks there were.
TEST(ServiceMode, StatisticsReadWhileTheLoopRunsAreConsistent) {
  Rig rig({}, {}, {}, true);
  Running run(rig);
  run.wait_ticks(10);
  std::uint64_t last_cycles = 0;
  for (int i = 0; i < 200; ++i) {
    rig.loop->read_stats([&](const LoopStats& st) {
      EXPECT_EQ(st.wake_latency.count(), st.cycles);
      EXPECT_EQ(st.compute.count(), st.cycles);
      EXPECT_EQ(st.tracking[0].count(), st.cycles);
      EXPECT_GE(st.cycles, last_cycles);
      last_cycles = st.cycles;
    });
    const LoopSnapshot snap = rig.loop->snapshot();
    EXPECT_TRUE(follows_table(snap.mode)) << to_string(snap.mode);
    EXPECT_EQ(snap.joint_count, 1u);
    run.wait_ticks(1);
  }
  EXPECT_GE(last_cycles, 200u);
}

TEST(ServiceMode, AfterAHaltTheSnapshotSaysSoAndMonitorKeepsThePositionLive) {
  Rig rig({}, {}, {}, true);
  {
    Running run(rig);
    run.wait_ticks(450);  // moving at ~2 rad/s
    rig.loop->emergency_stop();
    run.thread.join();
  }
  const LoopSnapshot at_halt = rig.loop->snapshot();
  EXPECT_EQ(at_halt.mode, ArmMode::halted);
  EXPECT_EQ(decode_optional<FaultKind>(at_halt.fault), FaultKind::emergency_stop);
  // The joint moves on while the drives are off (here: the bus reports it 0.25 rad further).
  rig.bus.from = 0;
  rig.bus.position_offset_rad = 0.25;
  rig.loop->monitor();
  const LoopSnapshot later = rig.loop->snapshot();
  EXPECT_EQ(later.mode, ArmMode::halted);
  EXPECT_EQ(later.cycles, at_halt.cycles);  // the loop does not tick
  EXPECT_NEAR(later.joints[0].position_rad, at_halt.joints[0].position_rad + 0.25, 1e-2);
  EXPECT_EQ(later.joints[0].torque_nm, 0.0);
  EXPECT_EQ(rig.loop->stats().cycles, at_halt.cycles);
}

// Adaptation across plans: each plan's table starts at k = 0, and the estimator restarts its
// window there (control/adaptive_feedforward.hpp), keeping its estimate. The plant's inertia is
// 1.2, the model's 1.0: over two moves, out (stopped by stop_motion() while fast, so that a stop
// profile's ticks, without the hook, lie between the plans) and back, the estimate converges to
// 1.2 and never falls back.
TEST(ServiceModeAdaptation, TheEstimateCarriesOverFromPlanToPlanAndConverges) {
  const PendulumParams model{1.0, 1.0, 1.0}, plant{1.2, 1.0, 1.0};
  hal::SimBus bus({{plant, 0.0}}, 0.001, 1, 10);
  bus.configure();
  LoopSetup setup;
  setup.period = std::chrono::milliseconds(1);
  setup.overrun = {0, 0, 1};
  setup.service = true;
  setup.adaptation.settings.enabled = true;
  setup.adaptation.settings.min_params = {0.5, 0.0, 0.0};
  setup.adaptation.settings.max_params = {2.0, 3.0, 3.0};
  setup.adaptation.delay_ticks = 1;
  std::vector<LoopJoint> joints;
  joints.push_back({TrajectoryTable(hold_at(0.0), model, 0.001), Controller(ControllerMode::combined, {10.0, 10.0}),
                    JointLimits{}, model});
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  ControlLoop loop(bus, std::move(joints), setup, telemetry, events, heartbeat);
  auto plan = [&](std::uint64_t id, double from_rad, double to_rad) {
    auto p = std::make_unique<LoopPlan>();
    p->id = id;
    p->tables.emplace_back(TrajectorySpec{from_rad, 30.0, {MoveSpec{to_rad, 0.5, 0.0, 0.5}}}, model, 0.001);
    return p;
  };
  {
    std::jthread thread([&](std::stop_token st) { loop.run(st); });
    auto wait_ticks = [&](std::uint64_t n) {
      const std::uint64_t until = loop.cycles() + n;
      ASSERT_TRUE(test::eventually([&] { return loop.cycles() >= until; }));
    };
    wait_ticks(100);
    std::unique_ptr<LoopPlan> out = plan(1, 0.0, 1.0);
    ASSERT_TRUE(loop.offer(out));
    wait_ticks(400);  // 0.4 s into the 0.5 s move
    loop.stop_motion(100);
    wait_ticks(900);  // decelerated, held at rest
    std::unique_ptr<LoopPlan> back = plan(2, loop.snapshot().joints[0].position_rad, 0.0);
    ASSERT_TRUE(loop.offer(back));
    wait_ticks(1300);
  }
  std::vector<TelemetrySample> ticks;
  telemetry.drain([&](const TelemetrySample& t) { ticks.push_back(t); });
  ASSERT_GT(ticks.size(), 2500u);
  // The estimate at the end of each plan, and how far from 1.2 it strays during the second.
  double end_of_first = 0.0, end_of_second = 0.0, worst_in_second = 0.0;
  std::size_t second_ticks = 0;
  for (const TelemetrySample& t : ticks) {
    const TelemetryJoint& j = t.joints[0];
    ASSERT_EQ(decode_optional<AdaptationState>(j.adaptation), AdaptationState::adapting)
        << "fell back at tick " << t.tick;
    ASSERT_TRUE(std::isfinite(j.step.estimate.inertia_kgm2));
    if (t.plan_id == 1) end_of_first = j.step.estimate.inertia_kgm2;
    if (t.plan_id == 2) {
      end_of_second = j.step.estimate.inertia_kgm2;
      worst_in_second = std::max(worst_in_second, std::abs(j.step.estimate.inertia_kgm2 - 1.2));
      ++second_ticks;
    }
  }
  ASSERT_GT(second_ticks, 1000u);
  EXPECT_NEAR(end_of_first, 1.2, 0.01 * 1.2);
  EXPECT_NEAR(end_of_second, 1.2, 0.005 * 1.2);
  EXPECT_LE(worst_in_second, std::abs(end_of_first - 1.2) + 0.005);  // the second plan starts from the estimate
  std::cout << "inertia estimate: end of plan 1 " << end_of_first << ", of plan 2 " << end_of_second
            << ", worst in plan 2 |I - 1.2| " << worst_in_second << "\n";
}

}  // namespace
}  // namespace jointd
