// jointd's config for the end of a trajectory (on_complete) and the load-time check of
// the whole table against the soft limits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string config_with(const std::string& top, const std::string& limits, const std::string& trajectory) {
  return "controller: combined\ncontrol_period_s: 0.001\nbackend: sim\n" + top +
         "joints:\n"
         "  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n" +
         (limits.empty() ? "" : "    limits: " + limits + "\n") + "    trajectory:\n" + trajectory;
}

const std::string kOneMove = "      moves:\n        - {target_rad: 1.0, duration_s: 1.0}\n";

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "end.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "end.yaml"); }

TEST(OnCompleteConfig, DefaultsToHoldingTheTarget) {
  EXPECT_EQ(load(config_with("", "", kOneMove)).on_complete, OnComplete::hold);
}

TEST(OnCompleteConfig, ReadsEachChoice) {
  EXPECT_EQ(load(config_with("on_complete: hold\n", "", kOneMove)).on_complete, OnComplete::hold);
  EXPECT_EQ(load(config_with("on_complete: controlled_stop\n", "", kOneMove)).on_complete, OnComplete::controlled_stop);
  EXPECT_EQ(load(config_with("on_complete: quick_stop\n", "", kOneMove)).on_complete, OnComplete::quick_stop);
}

TEST(OnCompleteConfig, AnUnknownChoiceNamesTheAllowedOnes) {
  const std::string e = error_of(config_with("on_complete: brake\n", "", kOneMove));
  EXPECT_THAT(e, HasSubstr("end.yaml:4:14: on_complete:"));
  EXPECT_THAT(e, HasSubstr("hold, controlled_stop, quick_stop"));
}

TEST(OnCompleteConfig, IsOnlyForOneshotRuns) {
  const std::string service =
      "controller: combined\ncontrol_period_s: 0.001\nbackend: sim\nmode: service\non_complete: hold\n"
      "joints:\n  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n";
  EXPECT_THAT(error_of(service), HasSubstr("end.yaml:5:1: on_complete: only for mode: oneshot"));
}

TEST(TrajectoryLimitsConfig, ATargetBeyondTheSoftLimitIsRefusedAtItsMove) {
  // The case: valid for --check-config, then position_limit at tick 1292, exit 6.
  const std::string e =
      error_of(config_with("", "{max_position_rad: 1.5}",
                           "      moves:\n        - {target_rad: 0.5, duration_s: 0.5, dwell_s: 0.2}\n"
                           "        - {target_rad: 1.6, duration_s: 1.0}\n"));
  EXPECT_THAT(e, HasSubstr("end.yaml:12:12: joints[0].trajectory.moves[1].target_rad:"));
  EXPECT_THAT(e, HasSubstr("above limits.max_position_rad 1.5"));
  EXPECT_THAT(e, HasSubstr("position_limit"));
  EXPECT_THAT(e, HasSubstr("allowed: positions within [-inf, 1.5]"));
}

TEST(TrajectoryLimitsConfig, BelowTheLowerLimitToo) {
  const std::string e = error_of(config_with("", "{min_position_rad: -0.5, max_position_rad: 1.5}",
                                             "      moves:\n        - {target_rad: -0.6, duration_s: 1.0}\n"));
  EXPECT_THAT(e, HasSubstr("moves[0].target_rad:"));
  EXPECT_THAT(e, HasSubstr("below limits.min_position_rad -0.5"));
}

TEST(TrajectoryLimitsConfig, AStartOutsideTheLimitsIsRefusedAtTheInitialPosition) {
  const std::string e = error_of(config_with("", "{min_position_rad: -0.5, max_position_rad: 1.5}",
                                             "      initial_position_rad: 1.7\n" + kOneMove));
  EXPECT_THAT(e, HasSubstr("end.yaml:10:7: joints[0].trajectory.initial_position_rad:"));
}

TEST(TrajectoryLimitsConfig, AMoveFasterThanTheVelocityLimitIsRefusedAtItsDuration) {
  // 1 rad in 1 s peaks at 2 rad/s (before the filter smooths it a little).
  const std::string e = error_of(config_with("", "{max_velocity_rad_s: 1.5}", kOneMove));
  EXPECT_THAT(e, HasSubstr("moves[0].duration_s:"));
  EXPECT_THAT(e, HasSubstr("above limits.max_velocity_rad_s 1.5"));
  EXPECT_THAT(e, HasSubstr("allowed: a longer duration_s"));
}

TEST(TrajectoryLimitsConfig, ATrajectoryWithinItsLimitsIsAccepted) {
  const DaemonConfig c =
      load(config_with("", "{min_position_rad: -0.5, max_position_rad: 1.5, max_velocity_rad_s: 2.5}", kOneMove));
  EXPECT_EQ(c.joints[0].limits.max_position_rad, 1.5);
  // Exactly at the limit is within it (the filter never overshoots the target).
  EXPECT_NO_THROW(load(config_with("", "{max_position_rad: 1.0}", kOneMove)));
}

TEST(TrajectoryLimitsConfig, PositionsAreCheckedBeforeTorque) {
  // 2.5 rad beyond a 2 rad limit with a 20 N·m torque limit the move cannot keep: the limit is the
  // mistake, not the torque.
  const std::string e = error_of(config_with("", "{max_torque_nm: 20.0, min_position_rad: -2.0, max_position_rad: 2.0}",
                                             "      initial_position_rad: 2.5\n      moves:\n"
                                             "        - {target_rad: -1.0, duration_s: 0.3}\n"));
  EXPECT_THAT(e, HasSubstr("joints[0].trajectory.initial_position_rad: the initial position 2.5 rad is above "
                           "limits.max_position_rad 2"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("N·m")));
}

TEST(TrajectoryLimitsConfig, ATargetBeyondTwoPiHintsAtDegreesInTheTorqueMessageToo) {
  const std::string e =
      error_of(config_with("", "{max_torque_nm: 20.0}", "      moves:\n        - {target_rad: 45, duration_s: 1.0}\n"));
  EXPECT_THAT(e, HasSubstr("limits.max_torque_nm: the trajectory needs"));
  EXPECT_THAT(e, HasSubstr("(moves[0].target_rad 45 is more than 2π: degrees by mistake? 45° is 0.785398 rad)"));
  // Within ±2π: no hint.
  EXPECT_THAT(error_of(config_with("", "{max_torque_nm: 2.0}", kOneMove)), ::testing::Not(HasSubstr("degrees")));
}

}  // namespace
}  // namespace jointd
