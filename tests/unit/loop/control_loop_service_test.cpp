// Service mode: the loop holds the end of its trajectory instead of completing, takes offered
// plans at a tick boundary without a step in θ_d, frees them off the RT thread, and stops at once
// on an emergency stop.
#include <gtest/gtest.h>

#include <thread>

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
  EXPECT_FALSE(plan);  // taken over by the loop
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
      EXPECT_NEAR(s.joints[0].desired_rad, *last_desired, 3.3e-3);
    }
    last_desired = s.joints[0].desired_rad;
    position_rad = s.joints[0].position_rad;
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
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 300; }));
    stop.request_stop();
  });
  test::start_counting_allocations();
  rig.loop->run(stop.get_token());
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);  // the replaced plan is freed by the next offer, not here
}

}  // namespace
}  // namespace jointd
