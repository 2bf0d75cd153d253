#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "loop/stop_profile.hpp"
#include "model/pendulum_arm.hpp"

namespace jointd {
namespace {

TEST(ArmStopFeedforward, ForPendulumsItIsEachStopsOwnFeedforward) {
  const std::vector<PendulumParams> p{{1.0, 1.0, 1.0}, {0.3, 0.2, 2.0}};
  PendulumArm arm(p);
  JointArray<StopProfile> stops(2);
  stops[0] = StopProfile(TrajectorySample{0.4, 1.2, -3.0}, 0.5);
  stops[1] = StopProfile(TrajectorySample{-0.2, -0.7, 1.0}, 0.3);
  JointArray<double> ff(2);
  for (const HoldCompensation c : {HoldCompensation{}, HoldCompensation{true, 1}, HoldCompensation{true, 3}})
    for (std::size_t k = 0; k < 700; k += 7) {
      arm_stop_feedforward(arm, stops, k, 0.001, c, ff);
      for (std::size_t j = 0; j < 2; ++j) {
        // Simpson's rule is exact for the stop's cubic velocity and quadratic acceleration: only
        // ⟨sin θ⟩ is a quadrature, the same one as sample()'s.
        const double own = stops[j].sample(k, 0.001, p[j], c).feedforward_nm;
        if (c.enabled)
          EXPECT_NEAR(ff[j], own, 1e-12) << j << " " << k;
        else
          EXPECT_EQ(ff[j], own) << j << " " << k;
      }
    }
}

// Joint 0's torque is joint 1's position: a stop's feedforward follows the other joint's stop.
class Coupled final : public ArmDynamics {
 public:
  std::size_t dof() const noexcept override { return 2; }
  void inverse_dynamics(std::span<const double> q, std::span<const double>, std::span<const double>,
                        std::span<double> tau) noexcept override {
    tau[0] = q[1];
    tau[1] = 0.0;
  }
  void gravity(std::span<const double> q, std::span<double> g) noexcept override { g[0] = q[1], g[1] = 0.0; }
  void forward_dynamics(std::span<const double>, std::span<const double>, std::span<const double>,
                        std::span<double> qdd) noexcept override {
    qdd[0] = qdd[1] = 0.0;
  }
  std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<Coupled>(*this); }
};

TEST(ArmStopFeedforward, FollowsTheOtherJointsStop) {
  Coupled arm;
  JointArray<StopProfile> stops(2);
  stops[0] = StopProfile(TrajectorySample{0.0, 0.0, 0.0}, 0.5);
  stops[1] = StopProfile(TrajectorySample{1.0, 2.0, 0.0}, 0.5);
  JointArray<double> ff(2);
  arm_stop_feedforward(arm, stops, 100, 0.001, {}, ff);
  EXPECT_EQ(ff[0], stops[1].position_rad(0.1));
  arm_stop_feedforward(arm, stops, 10'000, 0.001, {}, ff);
  EXPECT_EQ(ff[0], stops[1].rest_position_rad());  // at rest: g(q) of the rest positions
}

// Independent pendulums: each joint's own bound, with the gravity load at the start position (at
// π/2 the worst, stop_deceleration_rad_s2's); an unlimited joint has none.
TEST(ArmStopDecelerations, ForPendulumsAtTheWorstGravityItIsEachJointsOwnBound) {
  const std::vector<PendulumParams> p{{1.0, 1.0, 1.0}, {0.3, 0.2, 2.0}, {2.0, 0.0, 1.0}};
  PendulumArm arm(p);
  JointArray<TrajectorySample> from(3);
  from[0] = {std::numbers::pi / 2.0, 3.0, 0.0};
  from[1] = {-std::numbers::pi / 2.0, -2.0, 0.0};
  from[2] = {0.0, 1.0, 0.0};
  JointArray<double> limit(3), out(3);
  limit[0] = 5.0, limit[1] = 3.0, limit[2] = std::numeric_limits<double>::infinity();
  arm_stop_decelerations(arm, from, limit, 0.01, out);
  JointLimits l;
  for (std::size_t j = 0; j < 2; ++j) {
    l.max_torque_nm = limit[j];
    EXPECT_NEAR(out[j], stop_deceleration_rad_s2(l, p[j]), 1e-9) << j;
  }
  EXPECT_EQ(out[2], 0.0);
}

// M = [[1, 0.5], [0.5, 1]], no gravity: joint 1's deceleration asks joint 0 for 0.5·q̈_1 too.
class Inertia final : public ArmDynamics {
 public:
  std::size_t dof() const noexcept override { return 2; }
  void inverse_dynamics(std::span<const double>, std::span<const double>, std::span<const double> qdd,
                        std::span<double> tau) noexcept override {
    tau[0] = qdd[0] + 0.5 * qdd[1];
    tau[1] = 0.5 * qdd[0] + qdd[1];
  }
  void gravity(std::span<const double>, std::span<double> g) noexcept override { g[0] = g[1] = 0.0; }
  void forward_dynamics(std::span<const double>, std::span<const double>, std::span<const double>,
                        std::span<double>) noexcept override {}
  std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<Inertia>(*this); }
};

TEST(ArmStopDecelerations, TheCouplingKeepsEveryJointsInertialTorqueWithinHalfItsLimit) {
  Inertia arm;
  JointArray<TrajectorySample> from(2);
  from[0] = {0.0, 10.0, 0.0};
  from[1] = {0.0, 10.0, 0.0};
  JointArray<double> limit(2), out(2);
  limit[0] = 1.0, limit[1] = 10.0;
  arm_stop_decelerations(arm, from, limit, 0.01, out);
  // Alone: 0.5 and 5 rad/s². Together, one scale s: 1·s·1 + 0.5·s·10 ≤ 0.5 → s = 1/12.
  EXPECT_NEAR(out[0], 1.0 / 12.0, 1e-9);
  EXPECT_NEAR(out[1], 10.0 / 12.0, 1e-9);
  EXPECT_LE(out[0] + 0.5 * out[1], 0.5 * limit[0] * (1.0 + 1e-9));
  EXPECT_LE(0.5 * out[0] + out[1], 0.5 * limit[1] * (1.0 + 1e-9));
}

}  // namespace
}  // namespace jointd
