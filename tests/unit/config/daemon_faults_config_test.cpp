// The limits and faults blocks of jointd's config: defaults, overrides, and each error class.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string config_with(const std::string& joint_extra, const std::string& top_extra = "",
                        const std::string& backend = "sim") {
  std::string s = "controller: combined\ncontrol_period_s: 0.001\nbackend: " + backend + "\n";
  if (backend == "can") s += "can: {interface: vcan0}\n";
  s += top_extra;
  s += "joints:\n  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n";
  if (backend == "sim")
    s += "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n";
  else
    s += "    drive: {node_id: 1, increments_per_revolution: 4096}\n";
  s += "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n";
  s += "    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}\n";
  s += joint_extra;
  return s;
}

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "faults.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "faults.yaml"); }

TEST(LimitsConfig, AbsentLimitsAreOff) {
  const DaemonConfig c = load(config_with(""));
  EXPECT_EQ(c.joints[0].limits.max_torque_nm, JointLimits::kOff);
  EXPECT_EQ(c.joints[0].limits.min_position_rad, -JointLimits::kOff);
}

TEST(LimitsConfig, ReadsEveryLimit) {
  const DaemonConfig c = load(config_with(
      "    limits: {max_torque_nm: 12, max_torque_rate_nm_s: 500, min_position_rad: -0.5, max_position_rad: 1.5,"
      " max_velocity_rad_s: 3, max_following_error_rad: 0.1}\n"));
  const JointLimits& l = c.joints[0].limits;
  EXPECT_EQ(l.max_torque_nm, 12.0);
  EXPECT_EQ(l.max_torque_rate_nm_s, 500.0);
  EXPECT_EQ(l.min_position_rad, -0.5);
  EXPECT_EQ(l.max_position_rad, 1.5);
  EXPECT_EQ(l.max_velocity_rad_s, 3.0);
  EXPECT_EQ(l.max_following_error_rad, 0.1);
}

TEST(LimitsConfig, RejectsBadLimitsNamingTheKey) {
  EXPECT_THAT(error_of(config_with("    limits: {max_torque_nm: -1}\n")), HasSubstr("joints[0].limits.max_torque_nm"));
  EXPECT_THAT(error_of(config_with("    limits: {min_position_rad: 1, max_position_rad: 0.5}\n")),
              HasSubstr("must be above min_position_rad"));
  EXPECT_THAT(error_of(config_with("    limits: {max_torq_nm: 5}\n")), HasSubstr("max_torq_nm"));
  EXPECT_THAT(error_of(config_with("    limits: {max_velocity_rad_s: .nan}\n")), HasSubstr("max_velocity_rad_s"));
}

TEST(LimitsConfig, ARealDriveNeedsATorqueLimit) {
  EXPECT_THAT(error_of(config_with("", "", "can")), HasSubstr("needs limits.max_torque_nm"));
  EXPECT_EQ(load(config_with("    limits: {max_torque_nm: 8}\n", "", "can")).joints[0].limits.max_torque_nm, 8.0);
}

TEST(FaultsConfig, OverridesReactionsAndKeepsTheOtherDefaults) {
  const DaemonConfig c = load(config_with("",
                                          "faults: {controlled_stop_s: 0.2, auto_retries: 2, stale_feedback_ticks: 50,"
                                          " reactions: {following_error: quick_stop, stop_requested: disable}}\n"));
  EXPECT_EQ(c.faults.reaction(FaultKind::following_error), FaultReaction::quick_stop);
  EXPECT_EQ(c.faults.reaction(FaultKind::stop_requested), FaultReaction::disable);
  EXPECT_EQ(c.faults.reaction(FaultKind::drive_fault), FaultReaction::disable);
  EXPECT_EQ(c.faults.reaction(FaultKind::position_limit), FaultReaction::controlled_stop);
  EXPECT_EQ(c.faults.controlled_stop_s, 0.2);
  EXPECT_EQ(c.faults.auto_retries, 2u);
  EXPECT_EQ(c.faults.stale_feedback_ticks, 50u);
}

TEST(FaultsConfig, RefusesAControlledStopWhereTheBusIsGone) {
  const std::string e = error_of(config_with("", "faults: {reactions: {feedback_lost: controlled_stop}}\n"));
  EXPECT_THAT(e, HasSubstr("faults.reactions.feedback_lost"));
  EXPECT_THAT(e, HasSubstr("use quick_stop or disable"));
}

TEST(FaultsConfig, RejectsUnknownFaultsAndReactions) {
  EXPECT_THAT(error_of(config_with("", "faults: {reactions: {folowing_error: quick_stop}}\n")),
              HasSubstr("folowing_error"));
  EXPECT_THAT(error_of(config_with("", "faults: {reactions: {overrun: brake}}\n")),
              HasSubstr("quick_stop, disable, controlled_stop"));
  EXPECT_THAT(error_of(config_with("", "faults: {controlled_stop_s: 0}\n")), HasSubstr("controlled_stop_s"));
}

TEST(FaultsConfig, TheControlledStopsEndAndTheEnableGuard) {
  const DaemonConfig defaults = load(config_with("", ""));
  EXPECT_EQ(defaults.faults.after_controlled_stop, AfterControlledStop::disable);
  EXPECT_EQ(defaults.faults.max_enable_velocity_rad_s, 0.05);
  EXPECT_EQ(defaults.faults.max_enable_wait_s, 2.0);
  const DaemonConfig c = load(
      config_with("", "faults: {after_controlled_stop: hold, max_enable_velocity_rad_s: 0.1, max_enable_wait_s: 5}\n"));
  EXPECT_EQ(c.faults.after_controlled_stop, AfterControlledStop::hold);
  EXPECT_EQ(c.faults.max_enable_velocity_rad_s, 0.1);
  EXPECT_EQ(c.faults.max_enable_wait_s, 5.0);
  EXPECT_EQ(load(config_with("", "faults: {max_enable_velocity_rad_s: 0}\n")).faults.max_enable_velocity_rad_s, 0.0);
  EXPECT_THAT(error_of(config_with("", "faults: {after_controlled_stop: brake}\n")), HasSubstr("disable, hold"));
  EXPECT_THAT(error_of(config_with("", "faults: {max_enable_velocity_rad_s: -1}\n")),
              HasSubstr("max_enable_velocity_rad_s"));
  EXPECT_THAT(error_of(config_with("", "faults: {max_enable_wait_s: 100}\n")), HasSubstr("max_enable_wait_s"));
}

}  // namespace
}  // namespace jointd
