#include "sim/simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/run_output.hpp"
#include "trajectory/smoothing_filter.hpp"

namespace jointd {
namespace {

const PendulumParams kNominal{1.0, 1.0, 1.0};

SimRun one_joint_run(ControllerMode mode, double period_s, int delay_ticks, int substeps) {
  SimRun run;
  run.scenario = "test";
  run.controller = mode;
  run.control_period_s = period_s;
  run.delay_ticks = delay_ticks;
  run.plant_substeps = substeps;
  run.joints.push_back({kNominal, kNominal, {10.0, 10.0}, {0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 1.0}}}});
  return run;
}

TEST(Simulator, InverseDynamicsRoundTripTracksExactlyBeforeDiscretisation) {
  // The model's inverse dynamics, applied continuously (evaluated at every RK4 stage, no hold,
  // no delay), drives the same model along the desired trajectory: the error is integration
  // error only.
  const double T = 0.5, h = 1e-3, omega_f = 2.0 * std::numbers::pi * 30.0;
  SmoothingFilter desired(omega_f, 0.0);
  desired.set_input_sinusoid(2.0 * std::numbers::pi / (T * T), 2.0 * std::numbers::pi / T);
  auto u_at = [&](const SmoothingFilter& f) {
    return inverse_dynamics_nm(kNominal, f.position_rad(), f.velocity_rad_s(), f.acceleration_rad_s2());
  };
  JointState x{};
  double e_max = 0.0;
  for (int k = 0; k < 2000; ++k) {
    if (k == 500) desired.set_input_zero();  // the pulse ends at t = T
    SmoothingFilter mid = desired, end = desired;
    mid.advance(h / 2);
    end.advance(h);
    const double u1 = u_at(desired), u2 = u_at(mid), u4 = u_at(end);
    auto f = [](const JointState& s, double u) {
      return JointState{s.velocity_rad_s, acceleration_rad_s2(kNominal, s, u)};
    };
    const JointState k1 = f(x, u1);
    const JointState k2 =
        f({x.position_rad + h / 2 * k1.position_rad, x.velocity_rad_s + h / 2 * k1.velocity_rad_s}, u2);
    const JointState k3 =
        f({x.position_rad + h / 2 * k2.position_rad, x.velocity_rad_s + h / 2 * k2.velocity_rad_s}, u2);
    const JointState k4 = f({x.position_rad + h * k3.position_rad, x.velocity_rad_s + h * k3.velocity_rad_s}, u4);
    x.position_rad += h / 6 * (k1.position_rad + 2 * k2.position_rad + 2 * k3.position_rad + k4.position_rad);
    x.velocity_rad_s += h / 6 * (k1.velocity_rad_s + 2 * k2.velocity_rad_s + 2 * k3.velocity_rad_s + k4.velocity_rad_s);
    desired = end;
    e_max = std::max(e_max, std::abs(x.position_rad - desired.position_rad()));
  }
  EXPECT_LT(e_max, 1e-6);
}

TEST(Simulator, HalvingThePlantStepChangesThetaByLessThan1e9) {
  for (ControllerMode mode : {ControllerMode::feedback, ControllerMode::combined}) {
    const SimResult a = simulate(one_joint_run(mode, 0.001, 0, 10), true);
    const SimResult b = simulate(one_joint_run(mode, 0.001, 0, 20), true);
    ASSERT_EQ(a.ticks.size(), b.ticks.size());
    double diff = 0.0;
    for (std::size_t k = 0; k < a.ticks.size(); ++k)
      diff = std::max(diff, std::abs(a.ticks[k].joints[0].position_rad - b.ticks[k].joints[0].position_rad));
    EXPECT_LT(diff, 1e-9) << to_string(mode);
  }
}

TEST(Simulator, MatchedFeedforwardErrorIsTheZeroOrderHoldAndHalvesWithThePeriod) {
  const double e1 =
      simulate(one_joint_run(ControllerMode::feedforward, 0.001, 0, 10), false).joints[0].metrics.e_max_rad();
  const double e2 =
      simulate(one_joint_run(ControllerMode::feedforward, 0.0005, 0, 5), false).joints[0].metrics.e_max_rad();
  // A hold acts like half a period of delay: E_max ≈ max|θ̇_d|·dt/2 = 4 rad/s · 0.5 ms.
  EXPECT_NEAR(e1, 4.0 * 0.0005, 0.1 * e1);
  EXPECT_NEAR(e1 / e2, 2.0, 0.05);
}

TEST(Simulator, CommandDelayDegradesTracking) {
  const double d0 =
      simulate(one_joint_run(ControllerMode::combined, 0.001, 0, 10), false).joints[0].metrics.e_max_rad();
  const double d1 =
      simulate(one_joint_run(ControllerMode::combined, 0.001, 1, 10), false).joints[0].metrics.e_max_rad();
  EXPECT_GT(d1, 1.5 * d0);
}

TEST(Simulator, JointsAreIndependentAndTheRunLastsForTheLongestTrajectory) {
  SimRun two = one_joint_run(ControllerMode::combined, 0.001, 1, 10);
  SimRun second = one_joint_run(ControllerMode::combined, 0.001, 1, 10);
  second.joints[0] = {{1.2, 0.5, 2.0}, {1.0, 0.5, 2.0}, {20.0, 4.0}, {0.3, 30.0, {MoveSpec{-0.4, 1.0, 0.5, 2.0}}}};
  two.joints.push_back(second.joints[0]);
  const SimResult r2 = simulate(two, false);
  const SimResult r0 = simulate(one_joint_run(ControllerMode::combined, 0.001, 1, 10), false);
  const SimResult r1 = simulate(second, false);
  ASSERT_EQ(r2.joints.size(), 2u);
  EXPECT_DOUBLE_EQ(r2.joints[1].metrics.e_max_rad(), r1.joints[0].metrics.e_max_rad());
  EXPECT_DOUBLE_EQ(r2.duration_s, r1.duration_s);
  EXPECT_GT(r2.joints[0].metrics.count(), r0.joints[0].metrics.count());  // joint 0 held its end
  EXPECT_DOUBLE_EQ(r2.joints[0].metrics.e_max_rad(), r0.joints[0].metrics.e_max_rad());
}

TEST(Simulator, AHoldAfterAMoveWithoutDwellKeepsTheMovesTracking) {
  // The hold froze the move's last sample (θ_d −0.39998, u_ff −0.066 N·m with its
  // inertia term) instead of the target at rest: the joint sagged 17 mrad during hold_s.
  SimRun run = one_joint_run(ControllerMode::combined, 0.001, 0, 10);
  run.joints[0].trajectory = {0.0, 30.0, {MoveSpec{-0.4, 0.8, 0.4, 0.0}}};
  run.hold_s = 1.0;
  const SimResult r = simulate(run, true);
  EXPECT_LT(r.joints[0].metrics.e_max_rad(), 1e-3);
  const StepOutput& last = r.ticks.back().joints[0];
  EXPECT_NEAR(last.desired_rad, -0.4, 1e-9);
  EXPECT_NEAR(last.position_rad, -0.4, 1e-5);  // was 17 mrad off
  EXPECT_NEAR(last.feedforward_nm, -std::sin(0.4), 1e-9);
}

TEST(Simulator, AStateLimitIsJointdsFaultWithItsReactionAndJointsimSaysSo) {
  SimRun run = one_joint_run(ControllerMode::combined, 0.001, 0, 4);
  run.joints[0].plant.inertia_kgm2 = 1.5;  // heavier than the model: the error grows during the move
  run.joints[0].limits.max_following_error_rad = 0.01;
  const SimResult r = simulate(run, true);
  ASSERT_TRUE(r.fault);
  EXPECT_EQ(r.fault->kind, FaultKind::following_error);
  EXPECT_EQ(r.fault->reaction, FaultReaction::controlled_stop);
  EXPECT_GT(r.ticks.size(), r.fault->tick + 500);  // the stop (0.5 s) and its hold, then the disable at rest
  EXPECT_LT(std::abs(r.ticks.back().joints[0].velocity_rad_s), 0.01);
  EXPECT_EQ(r.joints[0].metrics.count(), r.fault->tick + 1);  // the stop's ticks are not tracking's
  std::ostringstream text;
  print_tables(text, {run}, {r});
  EXPECT_NE(text.str().find("ended by following_error on joint 0 at tick " + std::to_string(r.fault->tick) +
                            ": controlled_stop"),
            std::string::npos)
      << text.str();
  EXPECT_EQ(runs_to_json({run}, {r})["runs"][0]["fault"],
            "following_error on joint 0 at tick " + std::to_string(r.fault->tick) + ": controlled_stop");
}

}  // namespace
}  // namespace jointd
