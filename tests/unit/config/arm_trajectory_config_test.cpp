// arm_moves and waypoints in jointd's oneshot config and in jointsim's scenarios.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "config/simulation_config.hpp"
#include "support/config_error_of.hpp"
#include "support/daemon_config_text.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string arm_config(const std::string& trajectory, const std::string& elbow_limits = "{max_torque_nm: 50}") {
  return "controller: combined\ncontrol_period_s: 0.001\nbackend: sim\n"
         "joints:\n"
         "  - name: shoulder\n"
         "    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
         "  - name: elbow\n"
         "    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
         "    limits: " +
         elbow_limits + "\n" + trajectory;
}

const std::string kWaypoints =
    "waypoints:\n"
    "  - {t_s: 0, positions_rad: [0, 0]}\n"
    "  - {t_s: 1, positions_rad: [1.0, 0.5]}\n"
    "  - {t_s: 2.5, positions_rad: [0.5, 0.5], velocities_rad_s: [0, 0]}\n";

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "arm.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "arm.yaml"); }

TEST(ArmMovesConfig, EveryJointMovesWithOneTiming) {
  const DaemonConfig c = load(arm_config("arm_moves:\n  - {to_rad: [1.0, -0.5], duration_s: 2.0, dwell_s: 0.5}\n"));
  ASSERT_EQ(c.joints.size(), 2u);
  for (const DaemonJoint& j : c.joints) {
    ASSERT_EQ(j.trajectory.moves.size(), 1u);
    EXPECT_EQ(j.trajectory.moves[0].duration_s, 2.0);
    EXPECT_EQ(j.trajectory.moves[0].start_delay_s, 1.0);  // the paper's t1 = T/2
    EXPECT_EQ(j.trajectory.moves[0].dwell_s, 0.5);
    EXPECT_EQ(j.trajectory.initial_position_rad, 0.0);
  }
  EXPECT_EQ(c.joints[1].trajectory.moves[0].target_rad, -0.5);
  EXPECT_EQ(c.total_ticks(), trajectory_ticks(c.joints[0].trajectory, 0.001));
}

TEST(ArmMovesConfig, AWrongNumberOfTargetsIsNamed) {
  EXPECT_THAT(error_of(arm_config("arm_moves:\n  - {to_rad: [1.0], duration_s: 2.0}\n")),
              HasSubstr("arm_moves[0].to_rad: 1 value(s); allowed: 2 (one per joint)"));
}

TEST(ArmMovesConfig, ATooFastMoveNamesTheMoveTheJointAndTheLimit) {
  const std::string e = error_of(
      arm_config("arm_moves:\n  - {to_rad: [0.1, 0.1], duration_s: 1.0}\n  - {to_rad: [1.0, 1.5], duration_s: 0.2}\n",
                 "{max_torque_nm: 20}"));
  EXPECT_THAT(e, HasSubstr("arm.yaml:16:5: arm_moves[1]: joint elbow: the arm's inverse dynamics needs"));
  EXPECT_THAT(e, HasSubstr("above limits.max_torque_nm 20; allowed:"));
}

TEST(WaypointsConfig, EachJointFollowsTheQuinticPath) {
  const DaemonConfig c = load(arm_config(kWaypoints));
  ASSERT_EQ(c.joints[1].trajectory.knots.size(), 3u);
  EXPECT_EQ(c.joints[0].trajectory.knots[1].motion.position_rad, 1.0);
  EXPECT_EQ(c.total_ticks(), 2501u);
  EXPECT_GT(c.joints[0].feasibility.needed_nm, 0.0);
}

TEST(WaypointsConfig, ALimitNamesTheWaypointTheJointAndTheValue) {
  EXPECT_THAT(error_of(arm_config(kWaypoints, "{max_position_rad: 0.4}")),
              HasSubstr("arm.yaml:16:5: waypoints[1]: waypoint 1 (t_s 1): joint elbow: positions_rad[1] 0.5 is above "
                        "limits.max_position_rad 0.4"));
  EXPECT_THAT(error_of(arm_config(kWaypoints, "{max_velocity_rad_s: 0.5}")),
              HasSubstr("waypoints[0]: between waypoint 0 (t_s 0) and 1 (t_s 1): joint elbow: |θ̇_d| reaches"));
}

TEST(WaypointsConfig, BadInputIsNamed) {
  EXPECT_THAT(error_of(arm_config("waypoints:\n  - {t_s: 0, positions_rad: [0, 0]}\n"
                                  "  - {t_s: 0.5, positions_rad: [0, 0, 1]}\n")),
              HasSubstr("waypoints[1].positions_rad: 3 value(s); allowed: 2 (one per joint)"));
  EXPECT_THAT(error_of(arm_config("waypoints:\n  - {t_s: 0, positions_rad: [0, 0]}\n"
                                  "  - {t_s: 1.0, positions_rad: [0, 0]}\n  - {t_s: 0.5, positions_rad: [0, 0]}\n")),
              HasSubstr("waypoints[2]: waypoint 2 (t_s 0.5): t_s is not at least one control period"));
  EXPECT_THAT(error_of(arm_config("waypoints:\n  - {t_s: 0.2, positions_rad: [0, 0]}\n"
                                  "  - {t_s: 1.0, positions_rad: [0, 0]}\n")),
              HasSubstr("the first waypoint's t_s is 0.2; allowed: 0"));
  EXPECT_THAT(error_of(arm_config("waypoints:\n  - {t_s: 0, positions_rad: [0, .nan]}\n"
                                  "  - {t_s: 1.0, positions_rad: [0, 0]}\n")),
              HasSubstr("waypoints[0].positions_rad[1]:"));
  EXPECT_THAT(error_of(arm_config(kWaypoints + "arm_moves:\n  - {to_rad: [1.0, 1.0], duration_s: 1}\n")),
              HasSubstr("waypoints: a config has arm_moves or waypoints, not both"));
}

TEST(WaypointsConfig, AJointsOwnTrajectoryBesideThemIsRefused) {
  const std::string text = arm_config(kWaypoints);
  const std::string with_own = text.substr(0, text.find("  - name: elbow")) +
                               "    trajectory: {moves: [{target_rad: 1, duration_s: 1}]}\n" +
                               text.substr(text.find("  - name: elbow"));
  EXPECT_THAT(error_of(with_own), HasSubstr("joints[0].trajectory: the arm's trajectory is the config's waypoints"));
}

TEST(WaypointsConfig, AreOnlyForOneshotRuns) {
  EXPECT_THAT(error_of("mode: service\n" + arm_config(kWaypoints)), HasSubstr("waypoints: only for mode: oneshot"));
}

TEST(WaypointsConfig, AJointsimScenarioReadsThem) {
  const std::string scenario =
      "scenarios:\n"
      "  - name: arm\n"
      "    controllers: [combined]\n"
      "    joints:\n"
      "      - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "        plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "        gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
      "    waypoints:\n"
      "      - {t_s: 0, positions_rad: [0]}\n"
      "      - {t_s: 1, positions_rad: [0.5]}\n";
  test::TempFile f("scenario.yaml", scenario);
  const std::vector<SimRun> runs = load_simulation_config(f.path());
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].joints[0].trajectory.knots.size(), 2u);
  test::TempFile bad("bad.yaml", scenario + "    arm_moves: [{to_rad: [1, 2], duration_s: 1}]\n");
  EXPECT_THAT(test::config_error_of([&] { load_simulation_config(bad.path()); }),
              HasSubstr("waypoints: a config has arm_moves or waypoints, not both"));
}

}  // namespace
}  // namespace jointd
