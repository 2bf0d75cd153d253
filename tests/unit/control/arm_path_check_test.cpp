#include "control/arm_path_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/pendulum_arm.hpp"
#include "trajectory/arm_trajectory.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

constexpr double kPeriod = 0.001;

std::vector<Waypoint> two_joint_path() {
  return {{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, -0.5}, {}}, {2.0, {1.0, 0.5}, {}}};
}

std::vector<ArmPathJoint> joints(JointLimits shoulder = {}, JointLimits elbow = {}) {
  return {{"shoulder", shoulder}, {"elbow", elbow}};
}

PendulumArm pendulums() { return PendulumArm({{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}}); }

std::string message(const std::vector<Waypoint>& w, const std::vector<ArmPathJoint>& j, ArmDynamics& arm) {
  const auto e = check_waypoints(w, j, arm, kPeriod);
  return e ? e->message : std::string("accepted");
}

TEST(ArmPathCheck, APathWithinItsLimitsIsAccepted) {
  PendulumArm arm = pendulums();
  JointLimits l;
  l.min_position_rad = -1.0;
  l.max_position_rad = 1.0;
  l.max_velocity_rad_s = 3.0;
  l.max_torque_nm = 10.0;  // the shoulder's quintic 0 → 1 rad in 1 s peaks at 5.8 N·m
  EXPECT_EQ(message(two_joint_path(), joints(l, l), arm), "accepted");
}

TEST(ArmPathCheck, AWaypointBeyondAPositionLimitIsNamed) {
  PendulumArm arm = pendulums();
  JointLimits elbow;
  elbow.max_position_rad = 0.4;
  EXPECT_EQ(message(two_joint_path(), joints({}, elbow), arm),
            "waypoint 2 (t_s 2): joint elbow: positions_rad[1] 0.5 is above limits.max_position_rad 0.4; allowed: "
            "positions within [-inf, 0.4]");
}

TEST(ArmPathCheck, AnOvershootBetweenWaypointsIsNamedWithItsSegment) {
  // A given velocity at waypoint 1 carries the path beyond the limit the waypoints keep.
  PendulumArm arm = pendulums();
  std::vector<Waypoint> w{{0.0, {0.0, 0.0}, {}}, {1.0, {0.9, 0.0}, {3.0, 0.0}}, {2.0, {0.9, 0.0}, {}}};
  JointLimits shoulder;
  shoulder.max_position_rad = 1.0;
  EXPECT_THAT(message(w, joints(shoulder), arm),
              HasSubstr("between waypoint 1 (t_s 1) and 2 (t_s 2): joint shoulder: θ_d reaches"));
}

TEST(ArmPathCheck, AVelocityLimitIsChecked) {
  PendulumArm arm = pendulums();
  JointLimits shoulder;
  shoulder.max_velocity_rad_s = 1.0;  // 1 rad in 1 s from rest to rest peaks at 1.875 rad/s
  EXPECT_THAT(message(two_joint_path(), joints(shoulder), arm),
              HasSubstr("between waypoint 0 (t_s 0) and 1 (t_s 1): joint shoulder: |θ̇_d| reaches 1.00"));
}

TEST(ArmPathCheck, TheTorqueIsTheArmModelsInverseDynamics) {
  // Holding the shoulder at 1 rad needs mgl·sin 1 = 0.841 N·m of the pendulum.
  PendulumArm arm = pendulums();
  JointLimits shoulder;
  shoulder.max_torque_nm = 0.8;
  const std::vector<Waypoint> slow{{0.0, {0.0, 0.0}, {}}, {20.0, {1.0, 0.0}, {}}};
  EXPECT_THAT(message(slow, joints(shoulder), arm), HasSubstr("joint shoulder: the arm's inverse dynamics needs 0.8"));
  // A coupled arm: the elbow's torque depends on the shoulder's motion.
  struct Coupled final : ArmDynamics {
    std::size_t dof() const noexcept override { return 2; }
    void inverse_dynamics(std::span<const double> q, std::span<const double>, std::span<const double>,
                          std::span<double> tau) noexcept override {
      tau[0] = 0.0;
      tau[1] = 10.0 * q[0];
    }
    void gravity(std::span<const double>, std::span<double> g) noexcept override { g[0] = g[1] = 0.0; }
    void forward_dynamics(std::span<const double>, std::span<const double>, std::span<const double>,
                          std::span<double> qdd) noexcept override {
      qdd[0] = qdd[1] = 0.0;
    }
    std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<Coupled>(); }
  } coupled;
  JointLimits elbow;
  elbow.max_torque_nm = 5.0;
  EXPECT_THAT(message(two_joint_path(), joints({}, elbow), coupled),
              HasSubstr("between waypoint 0 (t_s 0) and 1 (t_s 1): joint elbow: the arm's inverse dynamics needs 5"));
}

TEST(ArmPathCheck, FormErrorsComeFirst) {
  PendulumArm arm = pendulums();
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0}, {}}}, joints(), arm), HasSubstr("1 positions_rad"));
}

TEST(ArmPathCheck, ArmMovesArriveTogether) {
  const auto specs = arm_move_trajectories({{{1.0, -0.5}, 2.0, 0.25, 0.5}}, {0.0, 0.1}, 30.0);
  ASSERT_EQ(specs.size(), 2u);
  const TrajectoryTable a(specs[0], PendulumParams{}, kPeriod), b(specs[1], PendulumParams{}, kPeriod);
  EXPECT_EQ(specs[1].initial_position_rad, 0.1);
  EXPECT_EQ(specs[1].moves[0].duration_s, 2.0);
  EXPECT_EQ(a.size(), b.size());
  // Both at 0.5 % of their way at the same tick, and at their targets at the end.
  std::size_t ka = 0, kb = 0;
  while (a.at(ka).position_rad < 0.005) ++ka;
  while (b.at(kb).position_rad > 0.1 - 0.005 * 0.6) ++kb;
  EXPECT_NEAR(static_cast<double>(ka), static_cast<double>(kb), 1.0);
  EXPECT_NEAR(a.at(a.size() - 1).position_rad, 1.0, 1e-12);
  EXPECT_NEAR(b.at(b.size() - 1).position_rad, -0.5, 1e-12);
}

}  // namespace
}  // namespace jointd
