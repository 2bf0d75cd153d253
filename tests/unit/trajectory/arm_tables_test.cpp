#include "trajectory/arm_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "model/pendulum_arm.hpp"

namespace jointd {
namespace {

const PendulumParams kNominal{1.0, 1.0, 1.0};
const PendulumParams kOther{0.5, 0.2, 2.0};

TrajectorySpec move(double target_rad, double T, double dwell_s) {
  return {0.0, 30.0, {MoveSpec{target_rad, T, T / 2, dwell_s}}};
}

// PendulumArm's dynamics, but not a PendulumArm: the builder takes the arm's general path.
class OpaquePendulums final : public ArmDynamics {
 public:
  explicit OpaquePendulums(std::vector<PendulumParams> p) : arm_(std::move(p)) {}
  std::size_t dof() const noexcept override { return arm_.dof(); }
  void inverse_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> qdd,
                        std::span<double> tau) noexcept override {
    arm_.inverse_dynamics(q, qd, qdd, tau);
  }
  void gravity(std::span<const double> q, std::span<double> g) noexcept override { arm_.gravity(q, g); }
  void forward_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> tau,
                        std::span<double> qdd) noexcept override {
    arm_.forward_dynamics(q, qd, tau, qdd);
  }
  std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<OpaquePendulums>(*this); }

 private:
  PendulumArm arm_;
};

// Joint 0's torque is joint 1's position (a coupling no pendulum has), joint 1's its own acceleration.
class Coupled final : public ArmDynamics {
 public:
  std::size_t dof() const noexcept override { return 2; }
  void inverse_dynamics(std::span<const double> q, std::span<const double>, std::span<const double> qdd,
                        std::span<double> tau) noexcept override {
    tau[0] = q[1];
    tau[1] = qdd[1];
  }
  void gravity(std::span<const double> q, std::span<double> g) noexcept override {
    g[0] = q[1];
    g[1] = 0.0;
  }
  void forward_dynamics(std::span<const double>, std::span<const double>, std::span<const double>,
                        std::span<double> qdd) noexcept override {
    qdd[0] = qdd[1] = 0.0;
  }
  std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<Coupled>(*this); }
};

void expect_same(const TrajectoryTable& a, const TrajectoryTable& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.max_excursion_rad(), b.max_excursion_rad());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.at(k).position_rad, b.at(k).position_rad);
    EXPECT_EQ(a.at(k).feedforward_nm, b.at(k).feedforward_nm);
    EXPECT_EQ(a.at(k).reference_position_rad, b.at(k).reference_position_rad);
  }
}

TEST(ArmTables, APendulumArmGivesEachJointsOwnTableExactly) {
  const std::vector<TrajectorySpec> specs{move(1.0, 1.0, 2.5), move(-0.5, 0.5, 0.0)};
  PendulumArm arm({kNominal, kOther});
  for (const HoldCompensation c : {HoldCompensation{}, HoldCompensation{true, 1}}) {
    const std::vector<TrajectoryTable> t = build_arm_tables(specs, arm, 0.001, c);
    ASSERT_EQ(t.size(), 2u);
    expect_same(t[0], TrajectoryTable(specs[0], kNominal, 0.001, c));
    expect_same(t[1], TrajectoryTable(specs[1], kOther, 0.001, c));
  }
}

TEST(ArmTables, TheArmsFeedforwardIsItsInverseDynamicsAtEveryTick) {
  const std::vector<TrajectorySpec> specs{move(1.0, 1.0, 2.5), move(-0.5, 0.5, 0.0)};
  OpaquePendulums arm({kNominal, kOther});
  const std::vector<TrajectoryTable> t = build_arm_tables(specs, arm, 0.001, {});
  const TrajectoryTable own0(specs[0], kNominal, 0.001), own1(specs[1], kOther, 0.001);
  // Every joint's table is the longest's length; the short one holds its target at rest.
  ASSERT_EQ(t[0].size(), own0.size());
  ASSERT_EQ(t[1].size(), own0.size());
  ASSERT_LT(own1.size(), own0.size());
  for (std::size_t k = 0; k < own0.size(); ++k) {
    EXPECT_NEAR(t[0].at(k).position_rad, own0.at(k).position_rad, 1e-12) << k;
    EXPECT_NEAR(t[0].at(k).feedforward_nm, own0.at(k).feedforward_nm, 1e-9) << k;
    EXPECT_NEAR(t[1].at(k).position_rad, own1.at(k).position_rad, 1e-12) << k;
    EXPECT_NEAR(t[1].at(k).feedforward_nm, own1.at(k).feedforward_nm, 1e-9) << k;
  }
  EXPECT_EQ(t[1].at(own0.size() - 1).velocity_rad_s, 0.0);
  EXPECT_EQ(t[1].at(own0.size() - 1).position_rad, -0.5);
  EXPECT_EQ(t[0].max_excursion_rad(), 1.0);
  EXPECT_EQ(t[1].max_excursion_rad(), 0.5);
}

TEST(ArmTables, CompensatedSimpsonMeanMatchesThePendulumsExactMean) {
  const std::vector<TrajectorySpec> specs{move(1.0, 0.5, 1.0), move(0.7, 1.0, 0.5)};
  OpaquePendulums arm({kNominal, kOther});
  for (const int d : {0, 1, 3}) {
    const HoldCompensation c{true, d};
    const std::vector<TrajectoryTable> t = build_arm_tables(specs, arm, 0.001, c);
    const TrajectoryTable own0(specs[0], kNominal, 0.001, c), own1(specs[1], kOther, 0.001, c);
    // Ticks of joint 0's pulse edges (start 0.25 s, end 0.75 s) and the filter's transient after each.
    auto near_edge = [](std::size_t k) { return (k >= 245 && k < 320) || (k >= 745 && k < 820); };
    for (std::size_t k = 0; k < own0.size(); ++k) {
      // The quadrature's error: up to ~1.3e-6 N·m where a pulse begins or ends (the desired
      // motion's third derivative has a kink there) and while the filter's fast transient after
      // it lasts, 1e-9 N·m elsewhere.
      EXPECT_NEAR(t[0].at(k).feedforward_nm, own0.at(k).feedforward_nm, near_edge(k + d) ? 2e-6 : 1e-9)
          << d << " " << k;
      EXPECT_NEAR(t[0].at(k).reference_position_rad, own0.at(k).reference_position_rad, 1e-12) << d << " " << k;
      EXPECT_NEAR(t[1].at(k).feedforward_nm, own1.at(k).feedforward_nm, 2e-6) << d << " " << k;
      EXPECT_NEAR(t[1].at(k).reference_velocity_rad_s, own1.at(k).reference_velocity_rad_s, 1e-12) << d << " " << k;
    }
  }
}

TEST(ArmTables, AJointThatHasArrivedFeelsTheOthersMotion) {
  const std::vector<TrajectorySpec> specs{move(0.2, 0.2, 0.0), move(1.0, 1.0, 0.5)};
  Coupled arm;
  const std::vector<TrajectoryTable> t = build_arm_tables(specs, arm, 0.001, {});
  ASSERT_EQ(t[0].size(), t[1].size());
  const std::size_t k = 1000;  // joint 0 at rest at 0.2 since 0.3 s, joint 1 mid-move
  EXPECT_NEAR(t[0].at(k).position_rad, 0.2, 1e-9);
  EXPECT_EQ(t[0].at(k).feedforward_nm, t[1].at(k).position_rad);
  EXPECT_GT(t[1].at(k).position_rad, 0.3);
  EXPECT_EQ(t[0].at(t[0].size() + 5).feedforward_nm, 1.0);  // held: g(q) at both targets
}

TEST(ArmTables, HalfPeriodPathEndsAtTheTargetAtRest) {
  const HalfPeriodPath p = half_period_path(move(1.0, 1.0, 0.0), 0.001);
  const std::size_t ticks = trajectory_ticks(move(1.0, 1.0, 0.0), 0.001);
  ASSERT_EQ(p.position_rad.size(), 2 * ticks - 1);
  EXPECT_EQ(p.position_rad.back(), 1.0);
  EXPECT_EQ(p.velocity_rad_s.back(), 0.0);
  EXPECT_EQ(p.acceleration_rad_s2.back(), 0.0);
}

}  // namespace
}  // namespace jointd
