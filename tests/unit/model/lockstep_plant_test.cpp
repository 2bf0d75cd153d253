#include "model/lockstep_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "model/pendulum_arm.hpp"

namespace jointd {
namespace {

const PendulumParams kFreeRotor{1.0, 0.0, 0.0};

TEST(LockstepPlant, DelayZeroAppliesTheCommandOverTheSameTick) {
  LockstepPlant p(kFreeRotor, {}, 0.01, 0, 1);
  p.step(2.0);
  EXPECT_DOUBLE_EQ(p.applied_torque_nm(), 2.0);
  EXPECT_NEAR(p.state().velocity_rad_s, 0.02, 1e-15);  // u·dt/I
}

TEST(LockstepPlant, DelayOneAppliesTheCommandOverTheNextTick) {
  LockstepPlant p(kFreeRotor, {}, 0.01, 1, 1);
  p.step(2.0);
  EXPECT_DOUBLE_EQ(p.applied_torque_nm(), 0.0);  // nothing commanded before tick 0
  EXPECT_DOUBLE_EQ(p.state().velocity_rad_s, 0.0);
  p.step(5.0);
  EXPECT_DOUBLE_EQ(p.applied_torque_nm(), 2.0);
  p.step(0.0);
  EXPECT_DOUBLE_EQ(p.applied_torque_nm(), 5.0);
  EXPECT_NEAR(p.state().velocity_rad_s, 0.07, 1e-15);
}

TEST(LockstepPlant, LongDelayWrapsTheRing) {
  const int d = kMaxDelayTicks;
  LockstepPlant p(kFreeRotor, {}, 0.001, d, 1);
  for (int k = 0; k < 100; ++k) {
    p.step(static_cast<double>(k));
    EXPECT_DOUBLE_EQ(p.applied_torque_nm(), k >= d ? static_cast<double>(k - d) : 0.0) << "k = " << k;
  }
}

TEST(LockstepPlant, ACoupledPlantOfPendulumsIsEachJointsRk4BitForBit) {
  const PendulumParams a{1.0, 1.0, 1.0}, b{1.2, 0.3, 2.5};
  LockstepPlant arm(PendulumArm({a, b}), {{0.1, 0.0}, {-0.4, 0.2}}, 0.001, 1, 10);
  JointState xa{0.1, 0.0}, xb{-0.4, 0.2};
  double previous_a = 0.0, previous_b = 0.0;  // delay 1: the command of the tick before acts
  for (int k = 0; k < 2000; ++k) {
    const double ua = 3.0 * std::sin(0.01 * k), ub = -2.0 + 0.001 * k;
    arm.step(std::vector<double>{ua, ub});
    xa = integrate_rk4(a, xa, previous_a, 0.001, 10);
    xb = integrate_rk4(b, xb, previous_b, 0.001, 10);
    previous_a = ua;
    previous_b = ub;
    ASSERT_EQ(arm.state(0).position_rad, xa.position_rad) << k;
    ASSERT_EQ(arm.state(0).velocity_rad_s, xa.velocity_rad_s) << k;
    ASSERT_EQ(arm.state(1).position_rad, xb.position_rad) << k;
    ASSERT_EQ(arm.state(1).velocity_rad_s, xb.velocity_rad_s) << k;
    ASSERT_EQ(arm.applied_torque_nm(1), k == 0 ? 0.0 : -2.0 + 0.001 * (k - 1)) << k;
  }
}

}  // namespace
}  // namespace jointd
