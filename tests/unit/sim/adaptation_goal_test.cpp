// The goal, on config/adaptive.yaml as committed: under the paper's true 20 % inertia error
// (plant I = 1.2, model 1.0), T = 0.5 s, 1 kHz and one tick of command delay, the paper's combined
// controller misses by ~5e-2 rad; adaptation and learning bring E_max to ≤ 1e-3 rad.

#include <gtest/gtest.h>

#include <map>

#include "config/simulation_config.hpp"
#include "sim/learning_run.hpp"

namespace jointd {
namespace {

std::map<std::string, SimRun> runs() {
  std::map<std::string, SimRun> out;
  for (const SimRun& r : load_simulation_config("config/adaptive.yaml")) out[r.scenario] = r;
  return out;
}

TEST(AdaptationGoal, TheConfigIsTheIssuesCase) {
  for (const auto& [name, run] : runs()) {
    EXPECT_EQ(run.controller, ControllerMode::combined) << name;
    EXPECT_DOUBLE_EQ(run.control_period_s, 0.001) << name;
    EXPECT_EQ(run.delay_ticks, 1) << name;
    ASSERT_EQ(run.joints.size(), 1u);
    EXPECT_DOUBLE_EQ(run.joints[0].plant.inertia_kgm2, 1.2) << name;
    EXPECT_DOUBLE_EQ(run.joints[0].model.inertia_kgm2, 1.0) << name;
    EXPECT_DOUBLE_EQ(run.joints[0].trajectory.moves.at(0).duration_s, 0.5) << name;
  }
}

TEST(AdaptationGoal, TheUnadaptedCombinedControllerMissesByFiftyTimesTheGoal) {
  const SimResult r = simulate_run(runs().at("baseline"), false);
  EXPECT_GT(r.joints[0].metrics.e_max_rad(), 5e-2);
}

TEST(AdaptationGoal, AdaptiveFeedforwardTracksWithin1e3RadFromTheFirstMove) {
  const SimRun run = runs().at("adaptive");
  ASSERT_TRUE(run.adaptation.enabled);
  const SimResult r = simulate_run(run, true);
  EXPECT_LE(r.joints[0].metrics.e_max_rad(), 1e-3);
  EXPECT_FALSE(r.joints[0].fell_back);
  EXPECT_NEAR(r.joints[0].final_estimate.inertia_kgm2, 1.2, 1e-3);
  EXPECT_NEAR(r.joints[0].final_estimate.damping_nms, 1.0, 1e-2);
  EXPECT_NEAR(r.joints[0].final_estimate.gravity_torque_nm, 1.0, 1e-2);
}

TEST(AdaptationGoal, LearningTracksWithin1e3RadAfterItsRepetitions) {
  const SimRun run = runs().at("learning");
  ASSERT_TRUE(run.learning.enabled());
  const SimResult r = simulate_run(run, false);
  const std::vector<double>& e = r.joints[0].repetition_e_max_rad;
  ASSERT_EQ(e.size(), static_cast<std::size_t>(run.learning.repetitions));
  // The first repetition has no correction yet: it is the baseline.
  EXPECT_DOUBLE_EQ(e.front(), simulate_run(runs().at("baseline"), false).joints[0].metrics.e_max_rad());
  EXPECT_LT(e[1], 0.2 * e[0]);
  EXPECT_LT(e[2], 0.2 * e[1]);
  EXPECT_LE(e.back(), 1e-3);
  EXPECT_DOUBLE_EQ(r.joints[0].metrics.e_max_rad(), e.back());  // the run reported is the last one
}

}  // namespace
}  // namespace jointd
