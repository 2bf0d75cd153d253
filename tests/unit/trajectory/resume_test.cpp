#include <gtest/gtest.h>

#include "trajectory/trajectory_table.hpp"

namespace jointd {
namespace {

// Two moves: 0 → 1 rad in [0.5, 1.5] s, dwell to 2.0; 1 → 0 rad in [2.5, 3.5] s, dwell to 4.0.
const TrajectorySpec kTwoMoves{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.5, 0.5}, MoveSpec{0.0, 1.0, 0.5, 0.5}}};

TEST(ResumeFrom, PlansTheMoveInProgressAgainFromTheMeasuredPosition) {
  const TrajectorySpec r = resume_from(kTwoMoves, 1.2, 0.4);
  EXPECT_EQ(r.initial_position_rad, 0.4);
  ASSERT_EQ(r.moves.size(), 2u);
  EXPECT_EQ(r.moves[0].target_rad, 1.0);
  EXPECT_EQ(r.moves[1].target_rad, 0.0);
  const TrajectoryTable t(r, PendulumParams{}, 0.001);
  EXPECT_DOUBLE_EQ(t.at(0).position_rad, 0.4);  // no step in θ_d
  EXPECT_DOUBLE_EQ(t.at(0).velocity_rad_s, 0.0);
}

TEST(ResumeFrom, DropsTheMovesAlreadyFinished) {
  const TrajectorySpec r = resume_from(kTwoMoves, 2.2, 0.9);
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].target_rad, 0.0);
}

TEST(ResumeFrom, AfterTheEndGoesBackToTheLastTarget) {
  const TrajectorySpec r = resume_from(kTwoMoves, 10.0, 0.3);
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].target_rad, 0.0);
  EXPECT_EQ(r.initial_position_rad, 0.3);
}

}  // namespace
}  // namespace jointd
