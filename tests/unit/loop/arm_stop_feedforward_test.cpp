#include <gtest/gtest.h>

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

}  // namespace
}  // namespace jointd
