#include "model/lockstep_plant.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace jointd
