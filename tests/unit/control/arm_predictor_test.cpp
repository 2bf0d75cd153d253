// The whole arm's state predictor: with the plant the model, the prediction is the plant's state d
// ticks later; for pendulums it is each joint's integrate_rk4; the torques in flight are the ones
// sent, oldest first.

#include "control/arm_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "config/arm_config.hpp"
#include "model/lockstep_plant.hpp"
#include "model/pendulum.hpp"
#include "model/pendulum_arm.hpp"
#include "model/urdf_arm.hpp"

namespace jointd {
namespace {

constexpr double kPeriodS = 0.001;

UrdfArm two_link() { return UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "tool"); }

// Runs the two-link arm as the plant (its own delay d, 10 RK4 steps per period as jointsim's) under
// random torques from a moving start, and compares each tick's prediction from the plant's state
// with the plant's state d ticks later. Returns the largest difference (position or velocity).
double largest_prediction_error(ArmPredictor& predictor, const ArmDynamics& plant_arm, int delay) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  const std::vector<JointState> initial{{0.4, 2.0}, {-0.3, -3.0}};
  LockstepPlant plant(plant_arm, initial, kPeriodS, delay, 10);
  constexpr int kTicks = 400;
  std::vector<std::vector<JointState>> actual(kTicks + 1), predicted(kTicks + 1);
  for (int k = 0; k <= kTicks; ++k) {
    actual[k] = {plant.state(0), plant.state(1)};
    predicted[k].resize(2);
    predictor.predict(actual[k], predicted[k]);
    const std::vector<double> u{torque(rng), torque(rng)};
    predictor.sent(u);
    plant.step(u);
  }
  double worst = 0.0;
  for (int k = 0; k + delay <= kTicks; ++k)
    for (std::size_t j = 0; j < 2; ++j) {
      worst = std::max(worst, std::abs(predicted[k][j].position_rad - actual[k + delay][j].position_rad));
      worst = std::max(worst, std::abs(predicted[k][j].velocity_rad_s - actual[k + delay][j].velocity_rad_s));
    }
  return worst;
}

TEST(ArmPredictor, TheTwoLinkArmsPredictionIsThePlantsStateDTicksLater) {
  const UrdfArm arm = two_link();
  for (int delay : {1, 2, 3}) {
    ArmPredictor predictor(arm, delay, kPeriodS);
    EXPECT_LT(largest_prediction_error(predictor, arm, delay), 1e-9) << "delay " << delay;
  }
}

TEST(ArmPredictor, EachJointsOwnPendulumMispredictsTheTwoLinkArm) {
  // What the tolerance above tells apart: the stand-in pendulums per joint (M_jj(0), |g_j| at π/2)
  // are off by far more than 1e-9 on the same run.
  UrdfArm arm = two_link();
  const PendulumArm stand_ins(arm_stand_ins(arm, arm.joints()));
  ArmPredictor predictor(stand_ins, 2, kPeriodS);
  EXPECT_GT(largest_prediction_error(predictor, arm, 2), 1e-4);
}

TEST(ArmPredictor, ForPendulumsItIsEachJointsRk4) {
  const std::vector<PendulumParams> joints{{1.0, 1.0, 1.0}, {1.2, 0.5, 2.0}};
  ArmPredictor predictor(PendulumArm(joints), 2, kPeriodS);
  const std::vector<JointState> x{{0.1, -0.2}, {1.0, 0.5}};
  std::vector<JointState> p(2);
  predictor.sent(std::vector<double>{1.5, -2.0});
  predictor.sent(std::vector<double>{0.5, 3.0});
  predictor.predict(x, p);
  const JointState a = integrate_rk4(joints[0], integrate_rk4(joints[0], x[0], 1.5, kPeriodS, ArmPredictor::kSubsteps),
                                     0.5, kPeriodS, ArmPredictor::kSubsteps);
  const JointState b = integrate_rk4(joints[1], integrate_rk4(joints[1], x[1], -2.0, kPeriodS, ArmPredictor::kSubsteps),
                                     3.0, kPeriodS, ArmPredictor::kSubsteps);
  EXPECT_EQ(p[0].position_rad, a.position_rad);  // the same operations: equal, not near
  EXPECT_EQ(p[0].velocity_rad_s, a.velocity_rad_s);
  EXPECT_EQ(p[1].position_rad, b.position_rad);
  EXPECT_EQ(p[1].velocity_rad_s, b.velocity_rad_s);
}

// A pure inertia I = 2 (b = mgl_e = 0): under a constant torque u over h the state moves exactly
// by θ += θ̇·h + u·h²/(2I), θ̇ += u·h/I, which RK4 reproduces to rounding.
JointState after(JointState x, double u) {
  return {x.position_rad + x.velocity_rad_s * kPeriodS + u * kPeriodS * kPeriodS / 4.0,
          x.velocity_rad_s + u * kPeriodS / 2.0};
}

TEST(ArmPredictor, TheTorquesInFlightAreTheLastDSentOldestFirst) {
  ArmPredictor predictor(PendulumArm({{2.0, 0.0, 0.0}}), 2, kPeriodS);
  const std::vector<JointState> x{{0.1, -0.2}};
  std::vector<JointState> p(1);
  const auto expect_near = [&](JointState want) {
    predictor.predict(x, p);
    EXPECT_NEAR(p[0].position_rad, want.position_rad, 1e-12);
    EXPECT_NEAR(p[0].velocity_rad_s, want.velocity_rad_s, 1e-12);
  };
  expect_near(after(after(x[0], 0.0), 0.0));  // nothing sent yet: zero in flight
  predictor.sent(std::vector<double>{1.0});
  expect_near(after(after(x[0], 0.0), 1.0));
  predictor.sent(std::vector<double>{3.0});
  expect_near(after(after(x[0], 1.0), 3.0));
  predictor.sent(std::vector<double>{-2.0});  // 1.0 has begun to act: it left
  expect_near(after(after(x[0], 3.0), -2.0));
  predictor.clear();
  expect_near(after(after(x[0], 0.0), 0.0));
}

TEST(ArmPredictor, WithoutDelayThePredictionIsTheMeasuredState) {
  ArmPredictor predictor(two_link(), 0, kPeriodS);
  const std::vector<JointState> x{{0.1, -0.2}, {1.0, 0.5}};
  std::vector<JointState> p(2);
  predictor.sent(std::vector<double>{5.0, 5.0});
  predictor.predict(x, p);
  EXPECT_EQ(p[0].position_rad, 0.1);
  EXPECT_EQ(p[1].velocity_rad_s, 0.5);
}

TEST(ArmPredictor, RefusesADelayBeyondItsRing) {
  EXPECT_THROW(ArmPredictor(PendulumArm(std::vector<PendulumParams>(1)), kMaxDelayTicks + 1, kPeriodS),
               std::invalid_argument);
  EXPECT_THROW(ArmPredictor(PendulumArm(std::vector<PendulumParams>(1)), -1, kPeriodS), std::invalid_argument);
  EXPECT_THROW(ArmPredictor(PendulumArm(std::vector<PendulumParams>(1)), 1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace jointd
