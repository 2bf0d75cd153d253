#include "control/torque_feasibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace jointd {
namespace {

const PendulumParams kNominal{1.0, 1.0, 1.0};
constexpr double kPeriod = 0.001;

TrajectorySpec paper_move(double T, TorqueLimitPolicy policy = TorqueLimitPolicy::refuse) {
  TrajectorySpec s{0.0, 30.0, {MoveSpec{1.0, T, T / 2, 1.0}}};
  s.torque_limit_policy = policy;
  return s;
}

JointLimits limit(double max_torque_nm) {
  JointLimits l;
  l.max_torque_nm = max_torque_nm;
  return l;
}

double peak_nm(double T) { return TrajectoryTable(paper_move(T), kNominal, kPeriod).peak_feedforward_nm(); }

TEST(TorqueFeasibility, ThePapersFastMoveNeedsMoreThan25Nm) {
  // I·A = 2π·θ_max/T² is 25.1 N·m at T = 0.5 s; damping and gravity add to it.
  EXPECT_GT(peak_nm(0.5), 25.0);
  EXPECT_LT(peak_nm(0.5), 30.0);
  EXPECT_GT(peak_nm(1.0), 2.0 * std::acos(-1.0));
}

TEST(TorqueFeasibility, PeakFeedforwardFallsMonotonicallyWithTheDuration) {
  // What the bisection relies on, on the real table: from 0.1 s to 8 s in 1 % steps. From about
  // 6 s on the peak is the gravity torque at the target, mgl_e·sin(1), to rounding.
  double previous = peak_nm(0.1);
  for (double T = 0.101; T < 8.0; T *= 1.01) {
    const double p = peak_nm(T);
    EXPECT_LE(p, previous + 1e-12) << "T = " << T;
    previous = p;
  }
  EXPECT_NEAR(previous, std::sin(1.0), 1e-12);
}

TEST(TorqueFeasibility, AMoveWithinTheLimitFitsAsGiven) {
  const TorqueFeasibility f = check_torque_feasibility(paper_move(0.5), kNominal, limit(30.0), kPeriod);
  EXPECT_EQ(f.verdict, TorqueVerdict::fits);
  EXPECT_DOUBLE_EQ(f.needed_nm, peak_nm(0.5));
  EXPECT_DOUBLE_EQ(f.spec.moves[0].duration_s, 0.5);
}

TEST(TorqueFeasibility, TooFastIsRefusedUnlessAskedToScaleOrSaturate) {
  EXPECT_EQ(check_torque_feasibility(paper_move(0.5), kNominal, limit(10.0), kPeriod).verdict, TorqueVerdict::too_fast);
  const TorqueFeasibility s =
      check_torque_feasibility(paper_move(0.5, TorqueLimitPolicy::saturate), kNominal, limit(10.0), kPeriod);
  EXPECT_EQ(s.verdict, TorqueVerdict::saturates);
  EXPECT_DOUBLE_EQ(s.spec.moves[0].duration_s, 0.5);
}

TEST(TorqueFeasibility, TheFeedbackReserveCountsAgainstTheLimit) {
  TrajectorySpec spec = paper_move(0.5);
  spec.feedback_reserve_nm = 5.0;
  const TorqueFeasibility f = check_torque_feasibility(spec, kNominal, limit(30.0), kPeriod);
  EXPECT_DOUBLE_EQ(f.allowed_nm, 25.0);
  EXPECT_EQ(f.verdict, TorqueVerdict::too_fast);
}

TEST(TorqueFeasibility, TimeScalingFindsTheShortestDurationThatFits) {
  const TorqueFeasibility f =
      check_torque_feasibility(paper_move(0.5, TorqueLimitPolicy::time_scale), kNominal, limit(10.0), kPeriod);
  ASSERT_EQ(f.verdict, TorqueVerdict::scaled);
  const double T = f.spec.moves[0].duration_s;
  auto peak_at = [&](double duration_s) {
    TrajectorySpec s = f.spec;
    s.moves[0].duration_s = duration_s;
    return TrajectoryTable(s, kNominal, kPeriod).peak_feedforward_nm();
  };
  EXPECT_GT(T, 0.5);
  EXPECT_LE(peak_at(T), 10.0);
  EXPECT_GT(peak_at(T * (1.0 - 1e-5)), 10.0);  // the shortest, to the bisection's tolerance
  EXPECT_DOUBLE_EQ(f.scaled_needed_nm, peak_at(T));
  // The rest before the move and the dwell are kept.
  EXPECT_DOUBLE_EQ(f.spec.moves[0].start_delay_s, 0.25);
  EXPECT_DOUBLE_EQ(f.spec.moves[0].dwell_s, 1.0);
}

TEST(TorqueFeasibility, OnlyTheMovesThatDoNotFitAreSlowed) {
  TrajectorySpec spec{0.0, 30.0, {MoveSpec{1.0, 2.0, 0.5, 1.0}, MoveSpec{0.0, 0.5, 0.5, 1.0}}};
  spec.torque_limit_policy = TorqueLimitPolicy::time_scale;
  const TorqueFeasibility f = check_torque_feasibility(spec, kNominal, limit(10.0), kPeriod);
  ASSERT_EQ(f.verdict, TorqueVerdict::scaled);
  EXPECT_DOUBLE_EQ(f.spec.moves[0].duration_s, 2.0);
  EXPECT_GT(f.spec.moves[1].duration_s, 0.5);
  EXPECT_LE(TrajectoryTable(f.spec, kNominal, kPeriod).peak_feedforward_nm(), 10.0);
}

TEST(TorqueFeasibility, ALimitBelowTheGravityTorqueOfThePathIsUnreachable) {
  // Holding 1 rad takes mgl_e·sin(1) = 0.84 N·m, however slow the move.
  const TorqueFeasibility f =
      check_torque_feasibility(paper_move(0.5, TorqueLimitPolicy::time_scale), kNominal, limit(0.8), kPeriod);
  EXPECT_EQ(f.verdict, TorqueVerdict::unreachable);
  EXPECT_FALSE(f.accepted());
}

}  // namespace
}  // namespace jointd
