// The coupled arm behind several drives (hal/simdrive/arm_plant.hpp): one step per SYNC cycle
// whichever bus's SYNC comes first, the torques of every joint, a released joint falling, the own
// clock only while no joint tracks; and through DrivePlant, what a SimDrive sees.

#include "hal/simdrive/arm_plant.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <vector>

#include "hal/simdrive/drive_plant.hpp"
#include "model/pendulum.hpp"
#include "model/pendulum_arm.hpp"
#include "model/urdf_arm.hpp"

namespace jointd::simdrive {
namespace {

using namespace std::chrono_literals;
using Time = ArmPlant::Time;

constexpr double kPeriodS = 0.001;
constexpr int kSubsteps = 2;
const std::vector<PendulumParams> kJoints{{1.0, 1.0, 1.0}, {0.5, 0.2, 3.0}, {2.0, 0.5, 0.7}};

std::unique_ptr<ArmPlant> pendulums(const std::vector<double>& initial) {
  return std::make_unique<ArmPlant>(std::make_unique<PendulumArm>(kJoints), initial, kPeriodS, kSubsteps);
}

TEST(ArmPlant, IndependentPendulumsStepExactlyAsTheirOwnDrivePlants) {
  auto arm = pendulums({0.3, -0.2, 0.1});
  std::vector<DrivePlant> own;
  std::vector<DrivePlant> joints;
  const std::vector<double> initial{0.3, -0.2, 0.1};
  for (std::size_t j = 0; j < 3; ++j) {
    own.emplace_back(kJoints[j], JointState{initial[j], 0.0}, PlantClock::lockstep, kPeriodS, kSubsteps);
    joints.emplace_back(*arm, j);
  }
  Time now{};
  for (std::size_t j = 0; j < 3; ++j) {
    own[j].start(now);
    joints[j].start(now);
    joints[j].track();
  }
  for (int k = 0; k < 500; ++k) {
    now += 1ms;
    for (std::size_t j = 0; j < 3; ++j) {
      const double torque = 0.5 * static_cast<double>(j) + 0.001 * k;
      own[j].on_sync(now);
      own[j].set_torque(torque, now);
      joints[j].on_sync(now);  // the first of the cycle steps the arm; the others find it stepped
      joints[j].set_torque(torque, now);
    }
  }
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(joints[j].state().position_rad, own[j].state().position_rad) << "joint " << j;
    EXPECT_EQ(joints[j].state().velocity_rad_s, own[j].state().velocity_rad_s) << "joint " << j;
  }
}

TEST(ArmPlant, OneStepPerCycleWhicheverBusSyncsFirst) {
  // Joints 0 and 1 on one bus, joint 2 on another; the buses' SYNCs of a cycle in either order.
  auto first_a = pendulums({0.3, -0.2, 0.1});
  auto first_b = pendulums({0.3, -0.2, 0.1});
  Time now{};
  for (std::size_t j = 0; j < 3; ++j) {
    first_a->start(j, now), first_b->start(j, now);
    first_a->track(j), first_b->track(j);
    first_a->set_torque(j, 1.0), first_b->set_torque(j, 1.0);
  }
  for (int k = 0; k < 100; ++k) {
    now += 1ms;
    first_a->on_sync(0, now), first_a->on_sync(1, now), first_a->on_sync(2, now);
    first_b->on_sync(2, now), first_b->on_sync(0, now), first_b->on_sync(1, now);
  }
  // 100 cycles, not 300 steps: the same as one pendulum stepped 100 times.
  JointState x{0.3, 0.0};
  for (int k = 0; k < 100; ++k) x = integrate_rk4(kJoints[0], x, 1.0, kPeriodS, kSubsteps);
  EXPECT_EQ(first_a->state(0).position_rad, x.position_rad);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(first_a->state(j).position_rad, first_b->state(j).position_rad);
    EXPECT_EQ(first_a->state(j).velocity_rad_s, first_b->state(j).velocity_rad_s);
  }
}

TEST(ArmPlant, AJointThatStartsTrackingLaterJoinsTheCurrentCycle) {
  auto arm = pendulums({0.0, 0.0, 0.0});
  Time now{};
  for (std::size_t j = 0; j < 3; ++j) arm->start(j, now);
  arm->track(0);
  arm->set_torque(0, 1.0);
  for (int k = 0; k < 10; ++k) arm->on_sync(0, now += 1ms);
  arm->track(1);  // enabled after 10 cycles: its SYNCs count from the arm's cycle 10
  arm->track(2);
  for (int k = 0; k < 10; ++k) {
    now += 1ms;
    arm->on_sync(1, now), arm->on_sync(2, now), arm->on_sync(0, now);
  }
  JointState x{0.0, 0.0};
  for (int k = 0; k < 20; ++k) x = integrate_rk4(kJoints[0], x, 1.0, kPeriodS, kSubsteps);
  EXPECT_EQ(arm->state(0).position_rad, x.position_rad);
}

TEST(ArmPlant, TheOwnClockRunsOnlyWhileNoJointTracks) {
  auto arm = pendulums({0.5, 0.0, 0.0});  // joint 0 out of equilibrium: it falls
  const Time t0{};
  for (std::size_t j = 0; j < 3; ++j) arm->start(j, t0);
  EXPECT_FALSE(arm->at_rest());
  EXPECT_EQ(arm->next_step(), t0 + 1ms);
  arm->step();
  EXPECT_EQ(arm->next_step(), t0 + 2ms);
  const JointState x = integrate_rk4(kJoints[0], JointState{0.5, 0.0}, 0.0, kPeriodS, kSubsteps);
  EXPECT_EQ(arm->state(0).position_rad, x.position_rad);
  arm->track(1);
  EXPECT_EQ(arm->next_step(), Time::max());  // the SYNCs move it now
  arm->step();
  EXPECT_EQ(arm->state(0).position_rad, x.position_rad);
  arm->start(1, t0 + 5ms);  // tracking ends: the own clock restarts there
  EXPECT_EQ(arm->next_step(), t0 + 6ms);
}

TEST(ArmPlant, AtRestOnlyInAnEquilibriumWithTheTorquesApplied) {
  auto arm = pendulums({0.0, 0.0, 0.0});
  EXPECT_TRUE(arm->at_rest());
  arm->set_torque(1, 0.5);
  EXPECT_FALSE(arm->at_rest());
  arm->set_torque(1, 1e-10);  // q̈ = 2e-10 rad/s²: within the rest tolerance
  EXPECT_TRUE(arm->at_rest());
}

TEST(ArmPlant, TheSixJointArmHangingAtTheHilStartIsAtRest) {
  // tests/hil/data/simdrive-arm.yaml's start: g(q) is about 1e-15 N·m there.
  auto model = std::make_unique<UrdfArm>(UrdfArm::from_urdf_file("config/arm.urdf", "base_link", "tool0"));
  const ArmPlant arm(std::move(model), {0.0, 1.5707963267948966, 0.0, -1.7997630478738029, -1.5707963267948966, 0.0},
                     kPeriodS, kSubsteps);
  EXPECT_TRUE(arm.at_rest());
}

TEST(ArmPlant, TheOwnClockPassesOverAnArmAtRest) {
  auto arm = pendulums({0.0, 0.0, 0.0});
  const Time t0{};
  for (std::size_t j = 0; j < 3; ++j) arm->start(j, t0);
  arm->step();
  EXPECT_EQ(arm->next_step(), t0 + 2ms);  // the period passed
  EXPECT_EQ(arm->state(0).position_rad, 0.0);
}

TEST(ArmPlant, AReleasedElbowFallsAndMovesTheShoulder) {
  // The two-link arm, shoulder tracking with zero torque, elbow disabled (zero torque), released
  // at elbow 1 rad: the elbow falls and, coupled, the shoulder moves although nothing drives it.
  auto model = std::make_unique<UrdfArm>(UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "tool"));
  ArmPlant arm(std::move(model), {0.0, 1.0}, kPeriodS, kSubsteps);
  Time now{};
  arm.start(0, now), arm.start(1, now);
  arm.track(0);
  for (int k = 0; k < 100; ++k) arm.on_sync(0, now += 1ms);
  EXPECT_LT(arm.state(1).position_rad, 0.99);
  EXPECT_GT(std::abs(arm.state(0).position_rad), 1e-3);
}

}  // namespace
}  // namespace jointd::simdrive
