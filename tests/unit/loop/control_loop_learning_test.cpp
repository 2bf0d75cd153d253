// Service mode with learning: a plan's correction table is added to the feedforward through the
// control step, the loop records the plan's error sample by sample in the plan's PlanErrors
// (loop/plan_errors.hpp), telemetry shows the correction, and none of it allocates on the loop thread.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "loop/loop_rig.hpp"
#include "support/alloc_counter.hpp"
#include "support/wait.hpp"

namespace jointd {
namespace {

using test::Rig;

TEST(PlanErrors, RecordsWithinItsRoomOnlyAndReadsNaNWhereNothingWasRecorded) {
  PlanErrors e({3, 0});
  e.record(0, 1, 0.25);
  e.record(0, 3, 1.0);  // beyond the room: ignored
  e.record(1, 0, 1.0);  // joint 1 is not recorded
  e.record(2, 0, 1.0);  // no joint 2
  ASSERT_EQ(e.joint(0).size(), 3u);
  EXPECT_TRUE(std::isnan(e.joint(0)[0]));
  EXPECT_EQ(e.joint(0)[1], 0.25);
  EXPECT_TRUE(std::isnan(e.joint(0)[2]));
  EXPECT_TRUE(e.joint(1).empty());
  EXPECT_TRUE(e.joint(2).empty());
}

TEST(ServiceModeLearning, ThePlansCorrectionIsAddedAndItsErrorsRecordedWithoutAllocating) {
  Rig rig({}, {}, {}, true);
  const PendulumParams model{};
  auto plan = std::make_unique<LoopPlan>();
  plan->id = 1;
  plan->tables.emplace_back(TrajectorySpec{0.0, 30.0, {MoveSpec{0.5, 0.5, 0.0, 0.1}}}, model, 0.001);
  const std::size_t n = plan->tables[0].size();
  LearningSettings s;
  s.repetitions = 2;
  auto learning = std::make_shared<IterativeLearning>(s, model, PdGains{}, plan->tables[0], n, 0.001, 0);
  learning->learn(std::vector<double>(n, 1e-3));  // a correction that is not zero
  plan->learning.push_back(learning);
  auto errors = std::make_shared<PlanErrors>(std::vector<std::size_t>{n});
  plan->errors = errors;
  ASSERT_TRUE(rig.loop->offer(plan));  // taken at the first tick

  std::stop_source stop;
  std::jthread other([&] {
    EXPECT_TRUE(test::eventually([&] {
      const LoopSnapshot now = rig.loop->snapshot();
      return now.plan_id == 1 && now.plan_sample >= now.plan_samples;
    }));
    stop.request_stop();
  });
  test::start_counting_allocations();
  rig.loop->run(stop.get_token());
  const test::AllocationCounts counts = test::stop_counting_allocations();
  other.join();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);

  std::size_t seen = 0;
  rig.telemetry.drain([&](const TelemetrySample& t) {
    const TelemetryJoint& q = t.joints[0];
    if (t.plan_id != 1) {
      EXPECT_FALSE(q.learning) << "tick " << t.tick;  // the configured trajectory
      return;
    }
    if (t.plan_sample >= n) {  // the hold beyond the table: nothing to add
      EXPECT_EQ(q.learning_nm, 0.0) << "tick " << t.tick;
      return;
    }
    ++seen;
    EXPECT_TRUE(q.learning);
    EXPECT_EQ(q.adaptation, 0);
    EXPECT_EQ(q.learning_nm, learning->correction_nm(t.plan_sample));
    EXPECT_EQ(errors->joint(0)[t.plan_sample], q.step.position_rad - q.step.desired_rad) << "sample " << t.plan_sample;
  });
  EXPECT_EQ(seen, n);
  EXPECT_GT(std::abs(learning->correction_nm(n / 2)), 1e-3);
  for (std::size_t k = 0; k < n; ++k) ASSERT_TRUE(std::isfinite(errors->joint(0)[k])) << "sample " << k;
}

}  // namespace
}  // namespace jointd
