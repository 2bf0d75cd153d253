#include "trajectory/trajectory_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "trajectory/sine_pulse.hpp"

namespace jointd {
namespace {

const PendulumParams kNominal{1.0, 1.0, 1.0};

TrajectorySpec paper_move(double T) { return {0.0, 30.0, {MoveSpec{1.0, T, T / 2, 3.0}}}; }

TEST(TrajectoryTable, CoversTheWholeTrajectoryAtTheControlPeriod) {
  const TrajectoryTable t(paper_move(1.0), kNominal, 0.001);
  EXPECT_EQ(t.size(), 4501u);  // 0.5 + 1 + 3 s, both ends included
  EXPECT_DOUBLE_EQ(t.max_excursion_rad(), 1.0);
  EXPECT_EQ(&t.at(10'000), &t.at(4500));  // past the end it holds the last sample
}

TEST(TrajectoryTable, ReachesTheTargetAndStays) {
  const TrajectoryTable t(paper_move(0.5), kNominal, 0.001);
  const TrajectorySample& end = t.at(t.size() - 1);
  EXPECT_NEAR(end.position_rad, 1.0, 1e-12);
  EXPECT_NEAR(end.velocity_rad_s, 0.0, 1e-12);
  EXPECT_NEAR(end.feedforward_nm, std::sin(1.0), 1e-12);  // holding against gravity
}

TEST(TrajectoryTable, DerivativesAreConsistentWithEachOther) {
  const double dt = 0.001;
  const TrajectoryTable t(paper_move(0.5), kNominal, dt);
  for (std::size_t k = 1; k + 1 < t.size(); ++k) {
    // Central differences are O(dt²): |θ'''|·dt²/6 with |θ'''| ≲ 2e3 rad/s³ here.
    EXPECT_NEAR((t.at(k + 1).position_rad - t.at(k - 1).position_rad) / (2 * dt), t.at(k).velocity_rad_s, 5e-4);
    EXPECT_NEAR((t.at(k + 1).velocity_rad_s - t.at(k - 1).velocity_rad_s) / (2 * dt), t.at(k).acceleration_rad_s2, 0.1);
  }
}

TEST(TrajectoryTable, FeedforwardIsTheModelsInverseDynamics) {
  const PendulumParams model{1.3, 0.7, 2.0};
  const TrajectoryTable t(paper_move(1.0), model, 0.001);
  for (std::size_t k = 0; k < t.size(); k += 97) {
    const TrajectorySample& s = t.at(k);
    EXPECT_DOUBLE_EQ(s.feedforward_nm,
                     inverse_dynamics_nm(model, s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2));
  }
}

TEST(TrajectoryTable, FastFilterFollowsTheRawClosedFormDelayedByTheFilterLag) {
  // With ω_f far above the move's bandwidth the filtered trajectory is the raw closed form of
  // section II.B delayed by the filter's group delay 2/ω_f, to O((1/ω_f)²·θ''').
  const double cutoff_hz = 2000.0, dt = 1e-4;
  const TrajectorySpec spec{0.0, cutoff_hz, {MoveSpec{1.0, 1.0, 0.5, 0.5}}};
  const TrajectoryTable t(spec, kNominal, dt);
  const SinePulse raw{0.5, 1.0, 0.0, 1.0};
  const double lag_s = 2.0 / (2.0 * std::numbers::pi * cutoff_hz);
  for (std::size_t k = 0; k < t.size(); k += 50) {
    const double time = static_cast<double>(k) * dt;
    EXPECT_NEAR(t.at(k).position_rad, raw.position_rad(time - lag_s), 1e-6) << "t = " << time;
    EXPECT_NEAR(t.at(k).velocity_rad_s, raw.velocity_rad_s(time - lag_s), 1e-4) << "t = " << time;
  }
}

TEST(TrajectoryTable, ExactEvenWhenAPulseStartsBetweenTicks) {
  // t1 = 0.2505 s is not on the 1 ms grid: splitting the tick must keep the result exact,
  // so the 1 ms table equals every other sample of the 0.5 ms table.
  const TrajectorySpec spec{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.2505, 1.0}}};
  const TrajectoryTable coarse(spec, kNominal, 0.001), fine(spec, kNominal, 0.0005);
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    EXPECT_NEAR(coarse.at(k).position_rad, fine.at(2 * k).position_rad, 1e-12);
    EXPECT_NEAR(coarse.at(k).acceleration_rad_s2, fine.at(2 * k).acceleration_rad_s2, 1e-9);
  }
}

TEST(TrajectoryTable, SequenceOfMovesVisitsEachTarget) {
  const TrajectorySpec spec{0.2, 30.0, {MoveSpec{1.0, 0.5, 0.1, 0.5}, MoveSpec{-0.5, 1.0, 0.0, 1.0}}};
  const TrajectoryTable t(spec, kNominal, 0.001);
  EXPECT_DOUBLE_EQ(t.at(0).position_rad, 0.2);
  EXPECT_NEAR(t.at(1100).position_rad, 1.0, 1e-6);  // end of the first move's dwell
  EXPECT_NEAR(t.at(t.size() - 1).position_rad, -0.5, 1e-9);
  EXPECT_DOUBLE_EQ(t.max_excursion_rad(), 0.8);
}

TEST(TrajectoryTable, CompensatedFeedforwardIsTheInverseDynamicsAveragedOverTheHoldInterval) {
  // A pure inertia (b = mgl_e = 0): the mean of I·θ̈_d over [t_j, t_{j+1}) is I·Δθ̇_d/Δt exactly.
  // The pulse starts between ticks (0.2505 s), so the split intervals are covered too.
  const PendulumParams inertia{2.0, 0.0, 0.0};
  const double dt = 0.001;
  const TrajectorySpec spec{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.2505, 0.5}}};
  const TrajectoryTable paper(spec, inertia, dt);
  for (int d : {0, 1, 3}) {
    const TrajectoryTable t(spec, inertia, dt, {true, d});
    ASSERT_EQ(t.size(), paper.size());
    for (std::size_t k = 0; k + d + 1 < t.size(); ++k) {
      const std::size_t j = k + static_cast<std::size_t>(d);
      EXPECT_NEAR(t.at(k).feedforward_nm, 2.0 * (paper.at(j + 1).velocity_rad_s - paper.at(j).velocity_rad_s) / dt,
                  1e-9)
          << "d = " << d << ", k = " << k;
      EXPECT_NEAR(t.at(k).position_rad, paper.at(k).position_rad, 1e-12);  // the metrics still see θ_d(t_k)
      EXPECT_NEAR(t.at(k).reference_position_rad, paper.at(j).position_rad, 1e-12);
      EXPECT_NEAR(t.at(k).reference_velocity_rad_s, paper.at(j).velocity_rad_s, 1e-12);
    }
  }
}

TEST(TrajectoryTable, CompensatedFeedforwardAveragesTheGravityTermToo) {
  // Gravity only (I = b = 0): the mean of mgl_e·sin θ_d over each interval, against a 64-step
  // midpoint sum on a 1/64 ms table of the same trajectory.
  const PendulumParams gravity{1e-12, 0.0, 3.0};
  const TrajectorySpec spec{0.3, 30.0, {MoveSpec{1.5, 0.5, 0.2505, 0.5}}};
  const TrajectoryTable t(spec, gravity, 0.001, {true, 0});
  const TrajectoryTable fine(spec, gravity, 0.001 / 64);
  for (std::size_t k = 200; k < 800; k += 7) {
    double mean = 0.0;
    for (std::size_t i = 0; i < 64; ++i)
      mean += 0.5 * (std::sin(fine.at(64 * k + i).position_rad) + std::sin(fine.at(64 * k + i + 1).position_rad)) / 64;
    EXPECT_NEAR(t.at(k).feedforward_nm, 3.0 * mean, 1e-6) << "k = " << k;
  }
}

TEST(TrajectoryTable, UncompensatedSamplesReferToTheirOwnTick) {
  const TrajectoryTable t(paper_move(0.5), kNominal, 0.001);
  for (std::size_t k = 0; k < t.size(); k += 100) {
    EXPECT_EQ(t.at(k).reference_position_rad, t.at(k).position_rad);
    EXPECT_EQ(t.at(k).reference_velocity_rad_s, t.at(k).velocity_rad_s);
  }
}

// A move without dwell ends while the smoothing filter still lags (θ_d −0.39998 for a
// target of −0.4); what the loop then holds must be the target at rest, with the static torque.
const TrajectorySpec kNoDwell{0.0, 30.0, {MoveSpec{-0.4, 0.8, 0.4, 0.0}}};

TEST(TrajectoryTable, AMoveWithoutDwellRunsTheFilterTailOutToTheTarget) {
  const TrajectoryTable t(kNoDwell, kNominal, 0.001);
  EXPECT_EQ(t.size(), trajectory_ticks(kNoDwell, 0.001));
  EXPECT_GT(t.size(), 1201u);  // the 1.2 s of the move, plus the tail
  const TrajectorySample& end = t.at(t.size() - 1);
  EXPECT_NEAR(end.position_rad, -0.4, 1e-9);
  EXPECT_EQ(end.velocity_rad_s, 0.0);
  EXPECT_EQ(end.acceleration_rad_s2, 0.0);
  EXPECT_DOUBLE_EQ(end.feedforward_nm, inverse_dynamics_nm(kNominal, end.position_rad, 0.0, 0.0));
  EXPECT_NEAR(end.feedforward_nm, -std::sin(0.4), 1e-9);
  EXPECT_EQ(end.reference_position_rad, end.position_rad);
  EXPECT_EQ(end.reference_velocity_rad_s, 0.0);
}

TEST(TrajectoryTable, TheTailIsTheFilterItselfAndStopsWhereItHasSettled) {
  // The same move with a long dwell: the tail's samples are the filter's, and from the table's
  // end on the filter stays within 1e-9 rad of the target.
  TrajectorySpec dwell = kNoDwell;
  dwell.moves[0].dwell_s = 1.0;
  const TrajectoryTable t(kNoDwell, kNominal, 0.001), longer(dwell, kNominal, 0.001);
  ASSERT_LT(t.size(), longer.size());
  for (std::size_t k = 0; k + 1 < t.size(); ++k)
    ASSERT_NEAR(t.at(k).position_rad, longer.at(k).position_rad, 1e-12) << "k = " << k;
  for (std::size_t k = t.size() - 1; k < longer.size(); ++k)
    ASSERT_NEAR(longer.at(k).position_rad, -0.4, 1e-9) << "k = " << k;
  EXPECT_GT(std::abs(longer.at(t.size() - 20).position_rad + 0.4), 1e-9);  // not settled much earlier
  // A trajectory that has settled within its dwell is not lengthened.
  EXPECT_EQ(longer.size(), 2201u);
}

TEST(TrajectoryTable, ACompensatedTableHoldsTheStaticTorqueAtTheTargetToo) {
  for (int d : {0, 1, 3}) {
    const TrajectoryTable t(kNoDwell, kNominal, 0.001, {true, d});
    EXPECT_EQ(t.size(), trajectory_ticks(kNoDwell, 0.001));
    const TrajectorySample& end = t.at(t.size() - 1);
    EXPECT_NEAR(end.position_rad, -0.4, 1e-9) << "d = " << d;
    EXPECT_EQ(end.velocity_rad_s, 0.0);
    EXPECT_EQ(end.reference_position_rad, end.position_rad);
    EXPECT_EQ(end.reference_velocity_rad_s, 0.0);
    EXPECT_DOUBLE_EQ(end.feedforward_nm, inverse_dynamics_nm(kNominal, end.position_rad, 0.0, 0.0)) << "d = " << d;
  }
}

TEST(TrajectoryTable, AHoldIsTheStaticTorqueAtTheHeldPosition) {
  // hold_at is what every hold is built from (service mode's start, stop and fault reset).
  const PendulumParams model{1.3, 0.7, 2.0};
  for (bool compensated : {false, true}) {
    const TrajectoryTable t(hold_at(0.7), model, 0.001, {compensated, 1});
    for (std::size_t k = 0; k < t.size(); ++k) {
      ASSERT_EQ(t.at(k).position_rad, 0.7);
      ASSERT_EQ(t.at(k).velocity_rad_s, 0.0);
      ASSERT_EQ(t.at(k).acceleration_rad_s2, 0.0);
      ASSERT_NEAR(t.at(k).feedforward_nm, 2.0 * std::sin(0.7), 1e-12);  // Simpson's sum when compensated
    }
    EXPECT_DOUBLE_EQ(t.at(t.size()).feedforward_nm, 2.0 * std::sin(0.7));
  }
}

}  // namespace
}  // namespace jointd
