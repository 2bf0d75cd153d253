// The arm model's runs: the URDF pendulum reproduces the paper's tables, the two-link arm's figures.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "config/simulation_config.hpp"
#include "sim/learning_run.hpp"
#include "sim/simulator.hpp"

namespace jointd {
namespace {

TEST(ArmRuns, ThePendulumAsAUrdfGivesThePapersTablesInEveryRun) {
  const std::vector<SimRun> urdf = load_simulation_config("config/paper-urdf.yaml");
  const std::vector<SimRun> paper = load_simulation_config("config/paper.yaml");
  ASSERT_EQ(urdf.size(), paper.size());
  for (std::size_t i = 0; i < paper.size(); ++i) {
    ASSERT_EQ(urdf[i].scenario, paper[i].scenario);
    ASSERT_EQ(urdf[i].controller, paper[i].controller);
    ASSERT_TRUE(urdf[i].arm_model);
    const SimResult a = simulate(urdf[i], false), b = simulate(paper[i], false);
    const TrackingMetrics &ma = a.joints.at(0).metrics, &mb = b.joints.at(0).metrics;
    EXPECT_EQ(ma.count(), mb.count());
    EXPECT_NEAR(ma.e_max_rad(), mb.e_max_rad(), 1e-9) << paper[i].scenario << " " << to_string(paper[i].controller);
    EXPECT_NEAR(ma.rmse_rad(), mb.rmse_rad(), 1e-9) << paper[i].scenario << " " << to_string(paper[i].controller);
    EXPECT_NEAR(a.joints[0].peak_feedforward_nm, b.joints[0].peak_feedforward_nm, 1e-9) << paper[i].scenario;
  }
}

TEST(ArmRuns, TwoLinkRunsThreeSecondsAndTheArmsFeedforwardBeatsEachJointsPendulum) {
  std::map<std::string, SimResult> r;
  for (const SimRun& run : load_simulation_config("config/two-link.yaml"))
    r[run.scenario + "/" + std::string(to_string(run.controller))] = simulate(run, false);
  ASSERT_EQ(r.size(), 4u);
  for (const auto& [name, result] : r) EXPECT_EQ(result.joints.at(0).metrics.count(), 3001u) << name;
  for (std::size_t j = 0; j < 2; ++j) {
    const double fb = r["two-link/feedback"].joints[j].metrics.e_max_rad();
    const double ff = r["two-link/feedforward"].joints[j].metrics.e_max_rad();
    const double both = r["two-link/combined"].joints[j].metrics.e_max_rad();
    const double pendulums = r["two-link-pendulums/combined"].joints[j].metrics.e_max_rad();
    EXPECT_LT(both, ff) << j;
    EXPECT_LT(ff, fb) << j;
    EXPECT_LT(10.0 * both, pendulums) << j;  // the coupling is most of the error a model per joint leaves
  }
}

TEST(ArmRuns, TwoLinkCompensationAtDelayOneAndTwoBeatsTheUncompensatedCombinedController) {
  // The compensated feedback acts on the whole arm's prediction (control/arm_predictor.hpp): with
  // a predictor per joint on its pendulum stand-in, the elbow's error was 3.4e-3 rad at delay 1,
  // worse than uncompensated (1.4e-4).
  SimRun base;
  for (const SimRun& run : load_simulation_config("config/two-link.yaml"))
    if (run.scenario == "two-link" && run.controller == ControllerMode::combined) base = run;
  ASSERT_TRUE(base.arm_model);
  for (int delay : {1, 2}) {
    SimRun plain = base, compensated = base;
    plain.delay_ticks = compensated.delay_ticks = delay;
    compensated.compensation = {true, delay};
    const SimResult a = simulate(plain, false), b = simulate(compensated, false);
    for (std::size_t j = 0; j < 2; ++j) {
      const double without = a.joints.at(j).metrics.e_max_rad(), with = b.joints.at(j).metrics.e_max_rad();
      EXPECT_LT(100.0 * with, without) << "delay " << delay << " joint " << j;
      EXPECT_LT(with, 2e-6) << "delay " << delay << " joint " << j;
    }
  }
}

// A controlled stop of the two-link arm from its fastest point, the elbow's torque limit low: the
// shoulder's deceleration asks the elbow for M_21·q̈_1, which a stop planned per joint (each
// joint's pendulum stand-in) does not see; the arm's own M(q) and g(q) (arm_stop_decelerations)
// keep every joint's command within its limit (measured: the elbow asks at most 1.93 N·m of its 3;
// planned per joint it asked more than 3).
TEST(ArmRuns, TwoLinkControlledStopFromItsFastestPointStaysWithinEveryJointsLimitAndEndsAtRest) {
  SimRun run;
  for (const SimRun& r : load_simulation_config("config/two-link.yaml"))
    if (r.scenario == "two-link" && r.controller == ControllerMode::combined) run = r;
  ASSERT_TRUE(run.arm_model);
  const double limits_nm[2] = {60.0, 3.0};
  for (std::size_t j = 0; j < 2; ++j) run.joints[j].limits.max_torque_nm = limits_nm[j];
  run.faults.controlled_stop_s = 0.1;
  run.faults.reactions[static_cast<std::size_t>(FaultKind::stop_requested)] = FaultReaction::controlled_stop;

  const SimResult free_run = simulate(run, true);
  std::size_t fastest = 0;
  for (std::size_t k = 0; k < free_run.ticks.size(); ++k)
    if (std::abs(free_run.ticks[k].joints[0].velocity_rad_s) >
        std::abs(free_run.ticks[fastest].joints[0].velocity_rad_s))
      fastest = k;
  ASSERT_GT(fastest, 0u);
  for (std::size_t k = 0; k <= fastest; ++k)
    for (std::size_t j = 0; j < 2; ++j) ASSERT_LE(std::abs(free_run.ticks[k].joints[j].command_nm), limits_nm[j]) << k;

  run.requests = {{fastest, SimRequest::Kind::stop_signal}};
  const SimResult r = simulate(run, true);
  ASSERT_TRUE(r.fault);
  EXPECT_EQ(r.fault->kind, FaultKind::stop_requested);
  EXPECT_EQ(r.fault->reaction, FaultReaction::controlled_stop);
  ASSERT_GT(r.ticks.size(), fastest + 100);
  const double start_speed[2] = {std::abs(r.ticks[fastest].joints[0].velocity_rad_s),
                                 std::abs(r.ticks[fastest].joints[1].velocity_rad_s)};
  for (std::size_t k = fastest; k < r.ticks.size(); ++k)
    for (std::size_t j = 0; j < 2; ++j) {
      const StepOutput& t = r.ticks[k].joints[j];
      EXPECT_LE(std::abs(t.command_nm), limits_nm[j]) << "joint " << j << " at " << r.ticks[k].time_s << " s";
      EXPECT_LE(std::abs(t.velocity_rad_s), start_speed[j] + 1e-3) << "joint " << j << " at " << r.ticks[k].time_s;
    }
  // Disabled at rest (|θ̇| ≤ 0.01 rad/s for the last 0.1 s), not after the 2 s the stop waits at most.
  for (std::size_t k = r.ticks.size() - 100; k < r.ticks.size(); ++k)
    for (std::size_t j = 0; j < 2; ++j) EXPECT_LE(std::abs(r.ticks[k].joints[j].velocity_rad_s), 0.01) << k;
  EXPECT_LT(r.duration_s, r.ticks[fastest].time_s + 2.0);
}

}  // namespace
}  // namespace jointd
