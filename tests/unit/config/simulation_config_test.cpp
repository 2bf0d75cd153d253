#include "config/simulation_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>

#include "config/config_error.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

const std::string kGood = R"(scenarios:
  - name: s
    controllers: [feedback, combined]
    delay_ticks: 1
    joints:
      - plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
        model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
        gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}
        trajectory:
          moves: [{target_rad: 1.0, duration_s: 0.5}]
)";

std::string error_of(const std::string& yaml) {
  test::TempFile f("sim.yaml", yaml);
  return test::config_error_of([&] { load_simulation_config(f.path()); });
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(SimulationConfig, ExpandsScenariosIntoOneRunPerController) {
  test::TempFile f("sim.yaml", kGood);
  const auto runs = load_simulation_config(f.path());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].controller, ControllerMode::feedback);
  EXPECT_EQ(runs[1].controller, ControllerMode::combined);
  EXPECT_EQ(runs[1].delay_ticks, 1);
  EXPECT_DOUBLE_EQ(runs[0].control_period_s, 0.001);  // default
  EXPECT_DOUBLE_EQ(runs[0].joints[0].plant.inertia_kgm2, 1.2);
  EXPECT_DOUBLE_EQ(runs[0].joints[0].trajectory.moves[0].start_delay_s, 0.25);  // t1 = T/2
  EXPECT_DOUBLE_EQ(runs[0].joints[0].trajectory.filter_cutoff_hz, 30.0);
}

TEST(SimulationConfig, TheCommittedPaperConfigLoads) {
  EXPECT_EQ(load_simulation_config("config/paper.yaml").size(), 18u);
}

TEST(SimulationConfig, EachClassOfErrorNamesTheKeyAndLine) {
  EXPECT_THAT(error_of(replaced(kGood, "delay_ticks: 1", "delay_tick: 1")),
              HasSubstr("sim.yaml:4:5: scenarios[0].delay_tick: unknown key 'delay_tick'"));
  EXPECT_THAT(error_of(replaced(kGood, "        gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n", "")),
              HasSubstr("sim.yaml:6:9: scenarios[0].joints[0]: missing required key 'gains'"));
  EXPECT_THAT(error_of(replaced(kGood, "damping_nms: 1.0, gravity_torque_nm: 1.0}\n        gains",
                                "damping_nms: soft, gravity_torque_nm: 1.0}\n        gains")),
              HasSubstr("sim.yaml:7:49: scenarios[0].joints[0].model.damping_nms: expected a number, got 'soft'"));
  EXPECT_THAT(error_of(replaced(kGood, "inertia_kgm2: 1.2", "inertia_kgm2: -1.2")),
              HasSubstr("sim.yaml:6:31: scenarios[0].joints[0].plant.inertia_kgm2: value '-1.2' is out of range; "
                        "allowed: a finite number > 0"));
  EXPECT_THAT(error_of(replaced(kGood, "target_rad: 1.0", "target_rad: .nan")),
              HasSubstr("scenarios[0].joints[0].trajectory.moves[0].target_rad: value '.nan' is out of range"));
  EXPECT_THAT(error_of(replaced(kGood, "delay_ticks: 1", "delay_ticks: 99")),
              HasSubstr("scenarios[0].delay_ticks: value '99' is out of range; allowed: an integer in [0, 15]"));
  EXPECT_THAT(error_of(replaced(kGood, "[feedback, combined]", "[feedback, pid]")),
              HasSubstr("scenarios[0].controllers[1]: value 'pid' is not allowed; allowed: one of feedback, "
                        "feedforward, combined"));
  EXPECT_THAT(error_of(replaced(kGood, "duration_s: 0.5", "duration_s: 0.0001")),
              HasSubstr("moves[0].duration_s: value '0.0001' is out of range"));
  EXPECT_THAT(error_of(replaced(kGood, "moves: [{target_rad: 1.0, duration_s: 0.5}]", "moves: []")),
              HasSubstr("trajectory.moves: a trajectory needs at least one move"));
  EXPECT_THAT(error_of("scenarios: []\n"), HasSubstr("scenarios: list at least one scenario"));
}

TEST(SimulationConfig, RejectsDuplicateScenarioNames) {
  const std::string twice = kGood + kGood.substr(kGood.find("  - name"));
  EXPECT_THAT(error_of(twice), HasSubstr("scenarios[1].name: duplicate scenario name 's'"));
}

TEST(SimulationConfig, ReadsLimitsAndCompensation) {
  std::string yaml =
      replaced(kGood, "        trajectory:\n", "        limits: {max_torque_nm: 40}\n        trajectory:\n");
  yaml = replaced(yaml, "    delay_ticks: 1\n", "    delay_ticks: 1\n    compensation: {}\n");
  test::TempFile f("sim.yaml", yaml);
  const auto runs = load_simulation_config(f.path());
  EXPECT_DOUBLE_EQ(runs[0].joints[0].limits.max_torque_nm, 40.0);
  EXPECT_TRUE(runs[0].compensation.enabled);
  EXPECT_EQ(runs[0].compensation.delay_ticks, 1);  // the scenario's delay by default
  EXPECT_EQ(runs[0].joints[0].feasibility.verdict, TorqueVerdict::fits);
  test::TempFile plain("plain.yaml", kGood);
  EXPECT_FALSE(load_simulation_config(plain.path())[0].compensation.enabled);
  EXPECT_FALSE(std::isfinite(load_simulation_config(plain.path())[0].joints[0].limits.max_torque_nm));
}

TEST(SimulationConfig, RefusesATrajectoryThatNeedsMoreTorqueThanTheLimit) {
  const std::string yaml =
      replaced(kGood, "        trajectory:\n", "        limits: {max_torque_nm: 10}\n        trajectory:\n");
  const std::string e = error_of(yaml);
  EXPECT_THAT(e, HasSubstr("sim.yaml:9:18: scenarios[0].joints[0].limits.max_torque_nm: the trajectory needs 27.2"));
  EXPECT_THAT(e, HasSubstr("but 10 N·m are allowed"));
  EXPECT_THAT(e, HasSubstr("torque_limit_policy: time_scale"));
}

TEST(SimulationConfig, TimeScalesWhenAsked) {
  std::string yaml =
      replaced(kGood, "        trajectory:\n", "        limits: {max_torque_nm: 10}\n        trajectory:\n");
  yaml = replaced(yaml, "          moves:", "          torque_limit_policy: time_scale\n          moves:");
  test::TempFile f("sim.yaml", yaml);
  const auto runs = load_simulation_config(f.path());
  EXPECT_EQ(runs[0].joints[0].feasibility.verdict, TorqueVerdict::scaled);
  EXPECT_GT(runs[0].joints[0].trajectory.moves[0].duration_s, 0.8);
  EXPECT_LT(runs[0].joints[0].trajectory.moves[0].duration_s, 0.9);
  EXPECT_THAT(
      error_of(replaced(yaml, "time_scale", "slow_down")),
      HasSubstr("torque_limit_policy: value 'slow_down' is not allowed; allowed: one of refuse, time_scale, saturate"));
}

}  // namespace
}  // namespace jointd
