// The in-process plant released: halted or disabled, the arm falls and swings on the wall clock
// (gravity and damping, no torque); enabling it again waits for it to be at rest, or refuses
// (hal::EnableGuard, hal/joint_bus.hpp).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "hal/sim/sim_bus.hpp"

namespace jointd::hal {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// A quick pendulum: ω_n = 10 rad/s, ζ = 0.5; it swings to its first turning point in ~0.36 s.
const PendulumParams kQuick{0.01, 0.1, 1.0};

JointFeedback read_one(SimBus& bus) {
  JointArray<JointFeedback> fb(1);
  bus.read(Clock::now(), fb);
  return fb[0];
}

// Drives the joint with `torque_nm` for `ticks` lock-step ticks: it is moving at the end.
void push(SimBus& bus, double torque_nm, int ticks) {
  JointArray<double> u(1);
  u[0] = torque_nm;
  for (int i = 0; i < ticks; ++i) bus.write(u);
}

TEST(SimBusReleased, AReleasedJointFallsOnTheWallClock) {
  SimBus bus({{PendulumParams{}, 1.0, "shoulder"}}, 0.001, 0, 2);
  bus.configure();
  bus.activate();
  const JointFeedback before = read_one(bus);
  EXPECT_DOUBLE_EQ(before.state.position_rad, 1.0);
  std::this_thread::sleep_for(100ms);
  EXPECT_DOUBLE_EQ(read_one(bus).state.position_rad, 1.0);  // enabled: lock-step, no write, no motion
  bus.halt(DriveStop::quick_stop);
  std::this_thread::sleep_for(300ms);
  const JointFeedback after = read_one(bus);
  // g·sin(1)/I = 0.84 rad/s², less the damping: after ≥ 0.3 s at least 0.2 rad/s downwards.
  EXPECT_LT(after.state.velocity_rad_s, -0.2);
  EXPECT_LT(after.state.position_rad, 0.97);
  EXPECT_EQ(after.torque_nm, 0.0);
}

TEST(SimBusReleased, EnablingWaitsForASwingingJointToComeToRestThenHoldsWhereItIs) {
  SimBus bus({{kQuick, 0.5, "shoulder"}}, 0.001, 0, 2, EnableGuard{0.05, 3s});
  bus.configure();
  bus.activate();
  push(bus, 2.0, 100);  // swinging up fast
  ASSERT_GT(read_one(bus).state.velocity_rad_s, 1.0);
  bus.halt(DriveStop::disable);
  const auto start = Clock::now();
  bus.activate();
  const auto waited = Clock::now() - start;
  EXPECT_GE(waited, 20ms);  // it did wait
  const JointFeedback now = read_one(bus);
  EXPECT_LE(std::abs(now.state.velocity_rad_s), 0.05);
  // Enabled again, lock-step: it stays where it came to rest until the loop writes.
  std::this_thread::sleep_for(50ms);
  EXPECT_DOUBLE_EQ(read_one(bus).state.position_rad, now.state.position_rad);
}

TEST(SimBusReleased, EnablingAJointStillMovingAfterTheWaitIsRefusedNamingItsVelocity) {
  SimBus bus({{PendulumParams{0.01, 0.0, 1.0}, 0.0, "elbow"}}, 0.001, 0, 2, EnableGuard{0.05, 100ms});
  bus.configure();
  bus.activate();
  push(bus, 3.0, 200);
  bus.halt(DriveStop::disable);
  try {
    bus.activate();
    FAIL() << "enabled a moving joint";
  } catch (const EnableRefused& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint elbow is still moving at "));
    EXPECT_THAT(e.what(), HasSubstr(" rad/s after waiting 0.1 s"));
    EXPECT_THAT(e.what(), HasSubstr("faults.max_enable_velocity_rad_s 0.050"));
  }
  // Refused: still released, still swinging.
  EXPECT_GT(std::abs(read_one(bus).state.velocity_rad_s), 0.05);
}

TEST(SimBusReleased, AGuardOfZeroEnablesAtOnce) {
  SimBus bus({{PendulumParams{0.01, 0.0, 1.0}, 0.0, "elbow"}}, 0.001, 0, 2, EnableGuard{0.0, 5s});
  bus.configure();
  bus.activate();
  push(bus, 3.0, 200);
  bus.halt(DriveStop::disable);
  const auto start = Clock::now();
  bus.activate();
  EXPECT_LT(Clock::now() - start, 100ms);
}

}  // namespace
}  // namespace jointd::hal
