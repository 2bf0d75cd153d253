#include "config/arm_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "config/simulation_config.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string urdf(const char* name) { return std::filesystem::absolute(std::string("config/") + name).string(); }

// A jointsim scenario on the two-link arm; `arm_extra` goes into arm:, `elbow_extra` into the elbow's map.
std::string two_link(const std::string& arm_extra = "", const std::string& elbow_extra = "",
                     const std::string& scenario_extra = "") {
  return "scenarios:\n"
         "  - name: s\n"
         "    controllers: [combined]\n" +
         scenario_extra + "    arm: {urdf: " + urdf("two-link.urdf") + ", base_link: base_link, tip_link: tool" +
         arm_extra +
         "}\n"
         "    joints:\n"
         "      - name: shoulder\n"
         "        gains: {kp_nm_per_rad: 100, kd_nms_per_rad: 20}\n"
         "        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, start_delay_s: 0.0}]}\n"
         "      - name: elbow\n"
         "        gains: {kp_nm_per_rad: 50, kd_nms_per_rad: 10}\n"
         "        trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0, start_delay_s: 0.0}]}\n" +
         elbow_extra;
}

std::vector<SimRun> load(const std::string& text) {
  test::TempFile f("arm.yaml", text);
  return load_simulation_config(f.path());
}

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ArmConfig, TheUrdfsLimitsAreTheDefaultsOfLimits) {
  const SimRun run = load(two_link()).at(0);
  ASSERT_EQ(run.joints.size(), 2u);
  EXPECT_EQ(run.joints[0].limits.max_torque_nm, 60.0);
  EXPECT_EQ(run.joints[1].limits.max_torque_nm, 30.0);
  EXPECT_EQ(run.joints[1].limits.max_velocity_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(run.joints[1].limits.min_position_rad, -3.141592653589793);
  EXPECT_TRUE(run.arm_model);
  EXPECT_TRUE(run.arm_plant);
}

TEST(ArmConfig, ALimitWithinTheUrdfsIsKept) {
  const SimRun run = load(two_link("", "        limits: {max_torque_nm: 25.0, max_velocity_rad_s: 2.0}\n")).at(0);
  EXPECT_EQ(run.joints[1].limits.max_torque_nm, 25.0);
  EXPECT_EQ(run.joints[1].limits.max_velocity_rad_s, 2.0);
}

TEST(ArmConfig, ALimitBeyondTheUrdfsIsRefusedNamingBoth) {
  EXPECT_THAT(error_of(two_link("", "        limits: {max_velocity_rad_s: 6.0}\n")),
              HasSubstr("joints[1].limits.max_velocity_rad_s: 6 is beyond the URDF's <limit velocity> 5 for joint "
                        "'elbow'; allowed: at most 5"));
  EXPECT_THAT(error_of(two_link("", "        limits: {min_position_rad: -4.0}\n")),
              HasSubstr("min_position_rad: -4 is beyond the URDF's <limit lower> -3.14159"));
}

TEST(ArmConfig, JointsNeedTheUrdfsNamesInChainOrder) {
  std::string swapped = two_link();
  swapped.replace(swapped.find("name: shoulder"), 14, "name: elbow");
  EXPECT_THAT(error_of(swapped), HasSubstr("joints[0].name: joint 'elbow' is driven joint 1 of the chain base_link → "
                                           "tool of"));
  std::string unknown = two_link();
  unknown.replace(unknown.find("name: elbow"), 11, "name: wrist");
  EXPECT_THAT(error_of(unknown), HasSubstr("joint 'wrist' is not a joint of"));
  EXPECT_THAT(error_of(unknown), HasSubstr("joint 1 here is 'elbow'"));
  std::string no_name = two_link();
  no_name.replace(no_name.find("- name: shoulder\n        "), 25, "- ");
  EXPECT_THAT(error_of(no_name), HasSubstr("joints[0]: missing required key 'name'"));
}

TEST(ArmConfig, AJointOnlyInTheConfigOrOnlyInTheUrdfIsAnError) {
  std::string one = two_link();
  one.erase(one.find("      - name: elbow"));
  EXPECT_THAT(error_of(one), HasSubstr("joints: lists 1 joint(s) but the chain base_link → tool of"));
  EXPECT_THAT(error_of(one), HasSubstr("no entry for 'elbow'"));
  const std::string extra = two_link() +
                            "      - name: tool_joint\n"
                            "        gains: {kp_nm_per_rad: 1, kd_nms_per_rad: 1}\n"
                            "        trajectory: {moves: [{target_rad: 0.1, duration_s: 1.0}]}\n";
  EXPECT_THAT(error_of(extra), HasSubstr("joint 'tool_joint' is a fixed joint of"));
  EXPECT_THAT(error_of(extra), HasSubstr("the URDF has only 2 driven joint(s)"));
}

TEST(ArmConfig, AJointHasNoPendulumOfItsOwn) {
  EXPECT_THAT(error_of(two_link("", "        plant: {inertia_kgm2: 1, damping_nms: 1, gravity_torque_nm: 1}\n")),
              HasSubstr("joints[1].plant: with arm: the joint's dynamics are the URDF's"));
}

TEST(ArmConfig, AdaptationIsRefusedAndSaysWhy) {
  EXPECT_THAT(error_of(two_link("", "", "    adaptation: {enabled: true}\n")),
              HasSubstr("adaptation: adaptation fits the pendulum's three parameters"));
}

TEST(ArmConfig, TimeScalingAndAnOverLimitMoveAreRefused) {
  std::string scaled = two_link();
  scaled.replace(scaled.find("trajectory: {moves: [{target_rad: 0.5"), 13,
                 "trajectory: {torque_limit_policy: time_scale, ");
  EXPECT_THAT(error_of(scaled), HasSubstr("torque_limit_policy: time_scale slows a joint's moves down on its own"));
  EXPECT_THAT(error_of(two_link("", "        limits: {max_torque_nm: 1.0}\n")),
              HasSubstr("joints[1].limits.max_torque_nm: the trajectory needs"));
}

TEST(ArmConfig, AUrdfThatCannotBeReadIsAnErrorAtArmUrdf) {
  std::string missing = two_link();
  missing.replace(missing.find("two-link.urdf"), 13, "nope.urdf");
  EXPECT_THAT(error_of(missing), HasSubstr("arm.urdf: "));
  EXPECT_THAT(error_of(two_link(", plant_urdf: " + urdf("pendulum.urdf"))), HasSubstr("arm.plant_urdf: "));
}

TEST(ArmConfig, ThePendulumUrdfsStandInIsThePendulum) {
  const std::vector<SimRun> runs = load_simulation_config("config/paper-urdf.yaml");
  const PendulumParams& p = runs.at(0).joints.at(0).model;
  EXPECT_NEAR(p.inertia_kgm2, 1.0, 1e-12);
  EXPECT_NEAR(p.damping_nms, 1.0, 1e-12);
  EXPECT_NEAR(p.gravity_torque_nm, 1.0, 1e-12);
}

TEST(ArmConfig, ControllerModelPendulumsGivesTheControllerEachJointsPendulum) {
  const SimRun run = load(two_link(", controller_model: pendulums")).at(0);
  EXPECT_FALSE(run.arm_model);
  EXPECT_TRUE(run.arm_plant);
  // The shoulder's pendulum: M_11(0) = I1 + m1·0.25² + I2 + m2·0.7² and mgl_e = (2·0.25 + 1·0.7)·9.81.
  EXPECT_NEAR(run.joints[0].model.inertia_kgm2, 0.05 + 2.0 * 0.0625 + 0.02 + 0.49, 1e-12);
  EXPECT_NEAR(run.joints[0].model.gravity_torque_nm, 1.2 * 9.81, 1e-12);
  EXPECT_NEAR(run.joints[1].model.inertia_kgm2, 0.02 + 0.04, 1e-12);
  EXPECT_NEAR(run.joints[1].model.gravity_torque_nm, 0.2 * 9.81, 1e-12);
  EXPECT_EQ(run.joints[1].model.damping_nms, 0.5);
}

TEST(ArmConfig, JointdReadsArmToo) {
  const DaemonConfig c = load_daemon_config("config/two-link-sim.yaml");
  EXPECT_TRUE(c.arm_model);
  EXPECT_TRUE(c.arm_plant);
  EXPECT_EQ(c.joints.at(0).limits.max_torque_nm, 60.0);
  EXPECT_EQ(c.total_ticks(), 3001u);
}

}  // namespace
}  // namespace jointd
