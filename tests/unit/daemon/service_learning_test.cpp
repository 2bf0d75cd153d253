// Learning across repetitions of a named service trajectory, without a loop: the plans it prepares
// and what it learns from the snapshots it is shown (daemon/service_learning.hpp).
#include "daemon/service_learning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

DaemonConfig config(int repetitions) {
  return test::load_daemon_text(test::sim_config_text("service", {.delay_ticks = 1},
                                                      "learning: {repetitions: " + std::to_string(repetitions) + R"(}
service:
  socket_path: /tmp/unused.sock
  trajectories:
    - name: out
      joints: [{joint: elbow, moves: [{target_rad: 1.0, duration_s: 0.5, start_delay_s: 0.0}]}]
    - name: back
      joints: [{joint: elbow, moves: [{target_rad: 0.0, duration_s: 0.5, start_delay_s: 0.0}]}]
)",
                                                      std::string(test::kShoulder) + R"(  - name: elbow
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
)"),
                                "service-learning.yaml");
}

// A run of `out` from θ_d = elbow_from_rad, the shoulder holding: the plan the handler builds.
LoopPlan out_plan(const DaemonConfig& c, std::uint64_t id, double elbow_from_rad) {
  LoopPlan p;
  p.id = id;
  p.tables.emplace_back(hold_at(0.0), c.joints[0].model, c.control_period_s);
  TrajectorySpec spec = hold_at(elbow_from_rad);
  spec.moves = {MoveSpec{1.0, 0.5, 0.0, 0.1}};
  p.tables.emplace_back(spec, c.joints[1].model, c.control_period_s);
  return p;
}

LoopSnapshot at(const LoopPlan& p, std::size_t sample, ArmMode mode = ArmMode::tracking) {
  LoopSnapshot s;
  s.plan_id = p.id;
  s.plan_sample = sample;
  s.plan_samples = std::max(p.tables[0].size(), p.tables[1].size());
  s.mode = mode;
  return s;
}

// What the loop does: records an error for every sample of the elbow's table (a bump, as a model
// error gives), then the snapshot shows the end.
void run_to_end(ServiceLearning& learning, const LoopPlan& p, double error_scale_rad) {
  learning.update(at(p, 0));
  const std::size_t n = p.tables[1].size();
  for (std::size_t k = 0; k < n; ++k)
    p.errors->record(1, k, error_scale_rad * std::sin(3.14159 * static_cast<double>(k) / static_cast<double>(n)));
  learning.update(at(p, n / 2));
  learning.update(at(p, at(p, 0).plan_samples));
}

TEST(ServiceLearning, APlanOfANamedTrajectoryGetsTheNamedJointsCorrectionAndAnErrorRecord) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan p = out_plan(c, 1, 0.0);
  learning.prepare("out", p);
  ASSERT_EQ(p.learning.size(), 2u);
  EXPECT_EQ(p.learning[0], nullptr);  // the shoulder is not named: it holds, and learns nothing
  ASSERT_NE(p.learning[1], nullptr);
  EXPECT_EQ(p.learning[1]->ticks(), p.tables[1].size());
  EXPECT_EQ(p.learning[1]->correction_nm(100), 0.0);  // the first repetition has no correction
  ASSERT_NE(p.errors, nullptr);
  EXPECT_TRUE(p.errors->joint(0).empty());
  EXPECT_EQ(p.errors->joint(1).size(), p.tables[1].size());
  EXPECT_TRUE(std::isnan(p.errors->joint(1)[0]));  // not recorded yet
}

TEST(ServiceLearning, OffWithoutLearningAndForMovesThatAreNotNamed) {
  const DaemonConfig c = config(0);
  ServiceLearning off(c);
  LoopPlan p = out_plan(c, 1, 0.0);
  off.prepare("out", p);
  EXPECT_TRUE(p.learning.empty());
  EXPECT_EQ(p.errors, nullptr);
  EXPECT_EQ(off.status(), nullptr);
}

TEST(ServiceLearning, ACompletedRepetitionTeachesTheNextAndStatusListsItsEMax) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan first = out_plan(c, 1, 0.0);
  learning.prepare("out", first);
  learning.offered(1);
  run_to_end(learning, first, 0.01);
  const nlohmann::json s = learning.status();
  ASSERT_EQ(s.size(), 1u) << s.dump();
  EXPECT_EQ(s[0]["trajectory"], "out");
  EXPECT_EQ(s[0]["repetitions"], 1);
  EXPECT_EQ(s[0]["learning"], true);
  EXPECT_EQ(s[0]["joints"][0]["name"], "elbow");
  EXPECT_NEAR(s[0]["joints"][0]["e_max_rad"][0].get<double>(), 0.01, 1e-6);

  LoopPlan second = out_plan(c, 2, 0.0);
  learning.prepare("out", second);
  ASSERT_NE(second.learning[1], nullptr);
  // The correction is one learning step from the first run's record, with the elbow's model and
  // gains and the simulated drive's delay (sim.delay_ticks).
  const DaemonJoint& elbow = c.joints[1];
  IterativeLearning expected(c.learning, elbow.model, elbow.gains, first.tables[1], first.tables[1].size(),
                             c.control_period_s, 1);
  expected.learn(first.errors->joint(1));
  for (std::size_t k = 0; k < first.tables[1].size(); ++k)
    ASSERT_EQ(second.learning[1]->correction_nm(k), expected.correction_nm(k)) << "tick " << k;
  EXPECT_GT(std::abs(expected.correction_nm(first.tables[1].size() / 2)), 1e-2);
  EXPECT_NE(second.errors, first.errors);  // a record of its own
}

TEST(ServiceLearning, FromRepetitionKOnTheCorrectionStaysAsLearned) {
  const DaemonConfig c = config(2);
  ServiceLearning learning(c);
  double learned_nm = 0.0;
  for (std::uint64_t id = 1; id <= 3; ++id) {
    LoopPlan p = out_plan(c, id, 0.0);
    learning.prepare("out", p);
    learning.offered(id);
    const double correction_nm = p.learning[1]->correction_nm(p.tables[1].size() / 2);
    if (id == 2) learned_nm = correction_nm;
    if (id == 3) {
      EXPECT_EQ(correction_nm, learned_nm);  // repetition 2 (= K) taught nothing
    }
    run_to_end(learning, p, 0.01 / static_cast<double>(id));
  }
  const nlohmann::json s = learning.status();
  EXPECT_EQ(s[0]["repetitions"], 3);
  EXPECT_EQ(s[0]["learning"], false);
  EXPECT_EQ(s[0]["joints"][0]["e_max_rad"].size(), 2u);  // repetitions 1 … K
  EXPECT_NEAR(s[0]["joints"][0]["last_e_max_rad"].get<double>(), 0.01 / 3, 1e-6);
}

TEST(ServiceLearning, ARunFromElsewhereIsNotARepetition) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan first = out_plan(c, 1, 0.0);
  learning.prepare("out", first);
  learning.offered(1);
  run_to_end(learning, first, 0.01);
  LoopPlan elsewhere = out_plan(c, 2, 0.5);
  learning.prepare("out", elsewhere);
  EXPECT_TRUE(elsewhere.learning.empty());
  EXPECT_EQ(elsewhere.errors, nullptr);
}

TEST(ServiceLearning, ARunStoppedFaultedOrReplacedBeforeItsEndTeachesNothing) {
  const DaemonConfig c = config(3);
  for (const ArmMode how : {ArmMode::decelerating, ArmMode::halted}) {
    ServiceLearning learning(c);
    LoopPlan p = out_plan(c, 1, 0.0);
    learning.prepare("out", p);
    learning.offered(1);
    learning.update(at(p, 10));
    learning.update(at(p, 20, how));
    learning.update(at(p, at(p, 0).plan_samples));  // no longer the offered run: ignored
    EXPECT_EQ(learning.status(), nlohmann::json::array()) << to_string(how);
  }
  ServiceLearning learning(c);
  LoopPlan p = out_plan(c, 1, 0.0);
  learning.prepare("out", p);
  learning.offered(1);
  LoopSnapshot replaced = at(p, 10);
  replaced.plan_id = 2;
  learning.update(replaced);
  learning.update(at(p, at(p, 0).plan_samples));
  EXPECT_EQ(learning.status(), nlohmann::json::array());
}

TEST(ServiceLearning, APlanNotYetTakenIsWaitedFor) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan p = out_plan(c, 5, 0.0);
  learning.prepare("out", p);
  learning.offered(5);
  LoopSnapshot before = at(p, 900);  // the previous plan, near its end
  before.plan_id = 4;
  learning.update(before);
  run_to_end(learning, p, 0.01);
  EXPECT_EQ(learning.status()[0]["repetitions"], 1);
}

// The service handler learns in three steps, the middle one off its lock: until the lesson is
// committed the next repetition waits (awaiting), and the lesson changes nothing it does not own.
TEST(ServiceLearning, ALessonIsTakenLearnedOffTheLearnerAndCommitted) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan p = out_plan(c, 1, 0.0);
  learning.prepare("out", p);
  learning.offered(1);
  const std::size_t n = p.tables[1].size();
  for (std::size_t k = 0; k < n; ++k) p.errors->record(1, k, 1e-2);
  EXPECT_FALSE(learning.take_lesson(at(p, n / 2)));  // under way
  std::optional<ServiceLearning::Lesson> lesson = learning.take_lesson(at(p, at(p, 0).plan_samples));
  ASSERT_TRUE(lesson);
  EXPECT_TRUE(learning.awaiting("out"));                  // the next repetition waits for the commit
  EXPECT_EQ(learning.status(), nlohmann::json::array());  // nothing learned yet
  lesson->learn();
  EXPECT_EQ(learning.status(), nlohmann::json::array());  // learn() touches only the lesson
  learning.commit(std::move(*lesson));
  EXPECT_FALSE(learning.awaiting("out"));
  ASSERT_EQ(learning.status().size(), 1u);
  EXPECT_EQ(learning.status()[0]["repetitions"], 1);
  EXPECT_NEAR(learning.status()[0]["joints"][0]["last_e_max_rad"].get<double>(), 1e-2, 1e-12);
  // The next repetition carries the learned correction: not zero any more.
  LoopPlan next = out_plan(c, 2, 0.0);
  learning.prepare("out", next);
  ASSERT_NE(next.learning[1], nullptr);
  double largest_nm = 0.0;
  for (std::size_t k = 0; k < n; ++k) largest_nm = std::max(largest_nm, std::abs(next.learning[1]->correction_nm(k)));
  EXPECT_GT(largest_nm, 0.0);
}

// Runs of two trajectories queued back to back are both in flight: each is learned from in turn,
// and a run waits only for the run of its own trajectory before it. A stop that drops them both
// forgets them both.
TEST(ServiceLearning, RunsOfTwoTrajectoriesInFlightAreLearnedFromInTheOrderTheyRun) {
  const DaemonConfig c = config(3);
  ServiceLearning learning(c);
  LoopPlan out = out_plan(c, 1, 0.0), back = out_plan(c, 2, 0.0);  // the tables serve for both
  learning.prepare("out", out);
  learning.offered(1);
  learning.prepare("back", back);
  learning.offered(2);
  ASSERT_NE(back.errors, nullptr);
  EXPECT_TRUE(learning.awaiting("out"));
  EXPECT_TRUE(learning.awaiting("back"));
  const std::size_t n = out.tables[1].size();
  for (std::size_t k = 0; k < n; ++k) out.errors->record(1, k, 2e-2);
  EXPECT_FALSE(learning.take_lesson(at(out, n / 2)));                                 // under way
  std::optional<ServiceLearning::Lesson> lesson = learning.take_lesson(at(back, 0));  // out left at its end
  ASSERT_TRUE(lesson);
  lesson->learn();
  learning.commit(std::move(*lesson));
  EXPECT_FALSE(learning.awaiting("out"));  // its next repetition may be queued behind `back`
  EXPECT_TRUE(learning.awaiting("back"));
  EXPECT_FALSE(learning.take_lesson(at(back, n / 2)));
  for (std::size_t k = 0; k < n; ++k) back.errors->record(1, k, 1e-2);
  learning.update(at(back, at(back, 0).plan_samples));
  EXPECT_FALSE(learning.awaiting("back"));
  const nlohmann::json s = learning.status();
  ASSERT_EQ(s.size(), 2u) << s.dump();  // by name: back, out
  EXPECT_EQ(s[0]["trajectory"], "back");
  EXPECT_NEAR(s[0]["joints"][0]["last_e_max_rad"].get<double>(), 1e-2, 1e-12);
  EXPECT_EQ(s[1]["trajectory"], "out");
  EXPECT_NEAR(s[1]["joints"][0]["last_e_max_rad"].get<double>(), 2e-2, 1e-12);

  LoopPlan out2 = out_plan(c, 3, 0.0), back2 = out_plan(c, 4, 0.0);
  learning.prepare("out", out2);
  learning.offered(3);
  learning.prepare("back", back2);
  learning.offered(4);
  for (std::size_t k = 0; k < n / 2; ++k) out2.errors->record(1, k, 1e-3);
  LoopSnapshot stopped = at(out2, n / 2, ArmMode::decelerating);
  stopped.plan_id = 5;  // the stop's id: both plans left, `back` never taken
  EXPECT_FALSE(learning.take_lesson(stopped));
  EXPECT_FALSE(learning.awaiting("out"));
  EXPECT_FALSE(learning.awaiting("back"));
  EXPECT_EQ(learning.status()[1]["repetitions"], 1);
}

}  // namespace
}  // namespace jointd
