#include "control/joint_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace jointd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(TorqueLimiter, WithoutLimitsPassesEveryFiniteCommand) {
  TorqueLimiter l({}, 0.001);
  for (double u : {0.0, 1e6, -3.5, 1e-300}) {
    const LimitedTorque t = l.apply(u);
    EXPECT_EQ(t.torque_nm, u);
    EXPECT_EQ(t.flags, 0);
  }
}

TEST(TorqueLimiter, SaturatesBothWaysAndFlagsIt) {
  JointLimits lim;
  lim.max_torque_nm = 5.0;
  TorqueLimiter l(lim, 0.001);
  EXPECT_EQ(l.apply(7.0).torque_nm, 5.0);
  EXPECT_EQ(l.apply(-9.0).torque_nm, -5.0);
  EXPECT_EQ(l.apply(-9.0).flags, kTorqueSaturated);
  EXPECT_EQ(l.apply(4.999).flags, 0);
  EXPECT_EQ(l.apply(5.0).flags, 0);  // the limit itself is allowed
}

TEST(TorqueLimiter, LimitsTheStepPerTickToRateTimesPeriod) {
  JointLimits lim;
  lim.max_torque_rate_nm_s = 1000.0;  // 1 N·m per 1 ms tick
  TorqueLimiter l(lim, 0.001);
  const LimitedTorque a = l.apply(10.0);
  EXPECT_DOUBLE_EQ(a.torque_nm, 1.0);
  EXPECT_EQ(a.flags, kTorqueRateLimited);
  EXPECT_DOUBLE_EQ(l.apply(10.0).torque_nm, 2.0);
  EXPECT_DOUBLE_EQ(l.apply(-10.0).torque_nm, 1.0);
  EXPECT_DOUBLE_EQ(l.apply(1.5).torque_nm, 1.5);  // within a step: exact
  l.reset(-4.0);
  EXPECT_DOUBLE_EQ(l.apply(0.0).torque_nm, -3.0);
}

TEST(TorqueLimiter, SaturationAppliesBeforeTheRateLimit) {
  JointLimits lim;
  lim.max_torque_nm = 2.0;
  lim.max_torque_rate_nm_s = 1000.0;
  TorqueLimiter l(lim, 0.001);
  for (int i = 0; i < 5; ++i) l.apply(100.0);
  const LimitedTorque t = l.apply(100.0);
  EXPECT_DOUBLE_EQ(t.torque_nm, 2.0);
  EXPECT_EQ(t.flags, kTorqueSaturated);
}

TEST(TorqueLimiter, ANonFiniteCommandKeepsTheLastGoodTorque) {
  TorqueLimiter l({}, 0.001);
  l.apply(3.0);
  for (double bad : {kNaN, kInf, -kInf}) {
    const LimitedTorque t = l.apply(bad);
    EXPECT_EQ(t.torque_nm, 3.0);
    EXPECT_EQ(t.flags, kTorqueNotFinite);
  }
}

TEST(CheckState, ReportsTheFirstBrokenLimitInOrder) {
  JointLimits lim;
  lim.min_position_rad = -1.0;
  lim.max_position_rad = 1.0;
  lim.max_velocity_rad_s = 2.0;
  lim.max_following_error_rad = 0.1;
  EXPECT_EQ(check_state(lim, {0.5, 1.0}, 0.45), StateViolation::none);
  EXPECT_EQ(check_state(lim, {1.0, 2.0}, 0.9), StateViolation::none);  // limits are inclusive
  EXPECT_EQ(check_state(lim, {1.01, 0.0}, 1.0), StateViolation::position);
  EXPECT_EQ(check_state(lim, {-1.01, 0.0}, -1.0), StateViolation::position);
  EXPECT_EQ(check_state(lim, {0.0, -2.5}, 0.0), StateViolation::velocity);
  EXPECT_EQ(check_state(lim, {0.0, 0.0}, 0.2), StateViolation::following_error);
  EXPECT_EQ(check_state(lim, {1.5, 5.0}, 0.0), StateViolation::position);  // position first
}

TEST(CheckState, ANonFiniteMeasurementIsAViolationEvenWithoutLimits) {
  EXPECT_EQ(check_state({}, {kNaN, 0.0}, 0.0), StateViolation::position);
  EXPECT_EQ(check_state({}, {0.0, kNaN}, 0.0), StateViolation::velocity);
  EXPECT_EQ(check_state({}, {0.0, 0.0}, 0.0), StateViolation::none);
}

}  // namespace
}  // namespace jointd
