// Saturation, time-scaling and hold/delay compensation on the lock-step simulator (deterministic),
// with the configs as committed (config/compensated.yaml, config/saturation.yaml, config/delay.yaml).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "config/simulation_config.hpp"
#include "sim/simulator.hpp"

namespace jointd {
namespace {

std::map<std::string, JointResult> run_all(const std::string& path, ControllerMode mode) {
  std::map<std::string, JointResult> out;
  for (const SimRun& run : load_simulation_config(path))
    if (run.controller == mode) out[run.scenario] = simulate(run, false).joints[0];
  return out;
}

TEST(BeyondThePaper, CompensatedCombinedControllerTracksTo1e5RadWithOneTickOfDelay) {
  // 100× below the paper's combined rows (1.0e-3 rad at T = 1 s, 1.3e-3 rad at T = 0.5 s).
  const std::vector<SimRun> runs = load_simulation_config("config/compensated.yaml");
  ASSERT_EQ(runs.size(), 2u);
  for (const SimRun& run : runs) {
    EXPECT_EQ(run.delay_ticks, 1);
    EXPECT_EQ(run.controller, ControllerMode::combined);
    EXPECT_LE(simulate(run, false).joints[0].metrics.e_max_rad(), 1e-5) << run.scenario;
  }
}

TEST(BeyondThePaper, WithoutCompensationTheDelayCostsTrackingAndCompensationRemovesIt) {
  const auto r = run_all("config/delay.yaml", ControllerMode::combined);
  for (const char* T : {"T1", "T05"}) {
    const std::string s = T;
    const double paper0 = r.at("delay0-I10-" + s + "-paper").metrics.e_max_rad();
    const double paper1 = r.at("delay1-I10-" + s + "-paper").metrics.e_max_rad();
    const double comp1 = r.at("delay1-I10-" + s + "-comp").metrics.e_max_rad();
    EXPECT_GT(paper1, 2.0 * paper0) << s;  // the delay adds to the hold's lag
    EXPECT_LT(comp1, paper0 / 100.0) << s;
    // With an exact model the prediction is exact: delay 1 compensated equals delay 0 compensated.
    EXPECT_NEAR(comp1, r.at("delay0-I10-" + s + "-comp").metrics.e_max_rad(), 1e-9) << s;
  }
}

TEST(BeyondThePaper, SaturationDegradesTrackingOnlyWhenTheMoveNeedsMoreThanTheLimit) {
  const auto r = run_all("config/saturation.yaml", ControllerMode::combined);
  // T = 0.5 s needs 27.2 N·m: 30 N·m never saturates, and the run is the unlimited one exactly.
  EXPECT_EQ(r.at("sat-T05-30").saturated_ticks, 0u);
  EXPECT_EQ(r.at("sat-T05-30").metrics.e_max_rad(), r.at("sat-T05-none").metrics.e_max_rad());
  EXPECT_GT(r.at("sat-T05-30").peak_feedforward_nm, 25.0);
  double previous = r.at("sat-T05-30").metrics.e_max_rad();
  for (const char* s : {"sat-T05-10", "sat-T05-5"}) {
    EXPECT_GT(r.at(s).saturated_fraction(), 0.0) << s;
    EXPECT_GT(r.at(s).metrics.e_max_rad(), 100.0 * r.at("sat-T05-none").metrics.e_max_rad()) << s;
    EXPECT_GT(r.at(s).metrics.e_max_rad(), previous) << s;
    previous = r.at(s).metrics.e_max_rad();
  }
}

TEST(BeyondThePaper, TheLimiterBoundsEveryTorqueSent) {
  for (const SimRun& run : load_simulation_config("config/saturation.yaml")) {
    if (run.scenario != "sat-T05-5" || run.controller != ControllerMode::combined) continue;
    const SimResult res = simulate(run, true);
    std::size_t clipped = 0;
    for (const TickRecord& t : res.ticks) {
      EXPECT_LE(std::abs(t.joints[0].torque_nm), 5.0);
      if (std::abs(t.joints[0].command_nm) > 5.0) ++clipped;
    }
    EXPECT_EQ(clipped, res.joints[0].saturated_ticks);
    EXPECT_GT(clipped, 0u);
  }
}

TEST(BeyondThePaper, TimeScaledMovesFitTheLimitAndTrackLikeUnsaturatedOnes) {
  for (const SimRun& run : load_simulation_config("config/saturation.yaml")) {
    if (run.scenario.rfind("scaled-", 0) != 0) continue;
    const SimJoint& j = run.joints[0];
    EXPECT_EQ(j.feasibility.verdict, TorqueVerdict::scaled) << run.scenario;
    EXPECT_GT(j.trajectory.moves[0].duration_s, 0.5) << run.scenario;
    const JointResult r = simulate(run, false).joints[0];
    EXPECT_LE(r.peak_feedforward_nm, j.limits.max_torque_nm) << run.scenario;
    if (run.controller == ControllerMode::feedforward) {
      EXPECT_EQ(r.saturated_ticks, 0u) << run.scenario;
    }
    if (run.controller == ControllerMode::combined) {
      EXPECT_LT(r.metrics.e_max_rad(), 1e-3) << run.scenario;
      // Without a reserve the feedback's few mN·m on top of a feedforward at the limit saturate.
      if (j.trajectory.feedback_reserve_nm > 0.0) {
        EXPECT_EQ(r.saturated_ticks, 0u) << run.scenario;
      } else {
        EXPECT_GT(r.saturated_ticks, 0u) << run.scenario;
      }
    }
  }
}

TEST(BeyondThePaper, ARealLoopWithLimitDelayAndTimeScalingStillTracksTo1e5Rad) {
  const auto r = run_all("config/saturation.yaml", ControllerMode::combined);
  const JointResult& real = r.at("realloop-T05-10");
  EXPECT_LE(real.metrics.e_max_rad(), 1e-5);
  EXPECT_EQ(real.saturated_ticks, 0u);
  EXPECT_LE(real.peak_feedforward_nm, 9.5);
}

}  // namespace
}  // namespace jointd
