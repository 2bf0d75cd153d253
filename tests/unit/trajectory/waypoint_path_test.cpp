#include "trajectory/waypoint_path.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::vector<Waypoint> three_points() {
  return {{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, -0.5}, {}}, {2.5, {0.2, 0.5}, {}}, {3.0, {0.4, 0.6}, {}}};
}

TEST(WaypointPath, KnotsHoldTheWaypointsAndRestAtTheEnds) {
  const auto w = three_points();
  ASSERT_FALSE(check_waypoint_form(w, 2, 0.001));
  const auto k = joint_knots(w, 0);
  ASSERT_EQ(k.size(), 4u);
  EXPECT_EQ(k[0].motion.velocity_rad_s, 0.0);
  EXPECT_EQ(k[0].motion.acceleration_rad_s2, 0.0);
  EXPECT_EQ(k[3].motion.velocity_rad_s, 0.0);
  EXPECT_EQ(k[3].motion.acceleration_rad_s2, 0.0);
  EXPECT_EQ(k[1].motion.velocity_rad_s, 0.0);  // a local maximum: slopes 1 and −0.533 differ in sign
  // Joint 1 rises through waypoints 2: slopes (1.0/1.5) and (0.1/0.5): their mean.
  const auto k1 = joint_knots(w, 1);
  EXPECT_DOUBLE_EQ(k1[2].motion.velocity_rad_s, 0.5 * (1.0 / 1.5 + 0.1 / 0.5));
  // Inside, the central difference of the velocities.
  EXPECT_DOUBLE_EQ(k1[2].motion.acceleration_rad_s2, (0.0 - k1[1].motion.velocity_rad_s) / 2.0);
}

TEST(WaypointPath, TheSplineIsC2AcrossWaypoints) {
  const auto w = three_points();
  for (std::size_t j = 0; j < 2; ++j) {
    const auto k = joint_knots(w, j);
    for (std::size_t i = 1; i + 1 < k.size(); ++i) {
      std::size_t seg = 0;
      const double t = k[i].t_s, e = 1e-9;
      const JointMotion before = spline_at(k, t - e, seg), after = spline_at(k, t + e, seg), at = spline_at(k, t, seg);
      EXPECT_NEAR(at.position_rad, w[i].positions_rad[j], 1e-12);
      EXPECT_NEAR(before.position_rad, after.position_rad, 1e-8);
      EXPECT_NEAR(before.velocity_rad_s, after.velocity_rad_s, 1e-7);
      EXPECT_NEAR(before.acceleration_rad_s2, after.acceleration_rad_s2, 1e-6);
      EXPECT_NEAR(at.acceleration_rad_s2, k[i].motion.acceleration_rad_s2, 1e-12);
    }
  }
}

TEST(WaypointPath, GivenConstantVelocitiesInsideGiveAStraightLine) {
  // Waypoints 1..4 on the line q = 0.5·t with velocity 0.5: the accelerations of 2 and 3 are 0
  // (the central difference of equal velocities), so the segment 2 → 3 is that line exactly.
  const std::vector<Waypoint> w{{0.0, {0.0}, {0.0}}, {1.0, {0.5}, {0.5}}, {2.0, {1.0}, {0.5}},
                                {3.0, {1.5}, {0.5}}, {4.0, {2.0}, {0.5}}, {5.0, {2.5}, {0.0}}};
  ASSERT_FALSE(check_waypoint_form(w, 1, 0.001));
  const auto k = joint_knots(w, 0);
  std::size_t seg = 0;
  for (double t = 2.0; t <= 3.0; t += 0.0625) {
    const JointMotion m = spline_at(k, t, seg);
    EXPECT_NEAR(m.position_rad, 0.5 * t, 1e-14) << t;
    EXPECT_NEAR(m.velocity_rad_s, 0.5, 1e-14) << t;
    EXPECT_NEAR(m.acceleration_rad_s2, 0.0, 1e-13) << t;
  }
}

TEST(WaypointPath, TheTableEndsExactlyAtTheLastWaypointAtRest) {
  for (const double last_s : {3.0, 3.0004}) {  // on a tick, and between two
    auto w = three_points();
    w.back().t_s = last_s;
    TrajectorySpec spec;
    spec.knots = joint_knots(w, 1);
    spec.initial_position_rad = spec.knots.front().motion.position_rad;
    const TrajectoryTable t(spec, PendulumParams{1.0, 1.0, 1.0}, 0.001);
    EXPECT_EQ(t.size(), last_s == 3.0 ? 3001u : 3002u);
    const TrajectorySample& end = t.at(t.size() - 1);
    EXPECT_EQ(end.position_rad, 0.6);
    EXPECT_EQ(end.velocity_rad_s, 0.0);
    EXPECT_NEAR(end.feedforward_nm, std::sin(0.6), 1e-15);
    // Every sample is the spline at its tick, the feedforward eq. 24 of it.
    std::size_t seg = 0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const JointMotion m = spline_at(spec.knots, 0.001 * static_cast<double>(i), seg);
      ASSERT_EQ(t.at(i).position_rad, m.position_rad);
      ASSERT_EQ(t.at(i).acceleration_rad_s2, m.acceleration_rad_s2);
      ASSERT_NEAR(t.at(i).feedforward_nm, m.acceleration_rad_s2 + m.velocity_rad_s + std::sin(m.position_rad), 1e-12);
    }
    EXPECT_NEAR(t.at(t.size() - 2).position_rad, 0.6, 1e-6);
  }
}

TEST(WaypointPath, BadFormsAreNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto message = [](std::vector<Waypoint> w, std::size_t joints = 2) {
    const auto e = check_waypoint_form(w, joints, 0.001);
    return e ? e->message : std::string("accepted");
  };
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}}), HasSubstr("at least 2"));
  EXPECT_THAT(message({{0.5, {0.0, 0.0}, {}}, {1.0, {1.0, 1.0}, {}}}),
              HasSubstr("waypoint 0 (t_s 0.5): the first waypoint's t_s is 0.5; allowed: 0"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, 1.0}, {}}, {0.8, {1.0, 1.0}, {}}}),
              HasSubstr("waypoint 2 (t_s 0.8): t_s is not at least one control period"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0}, {}}}),
              HasSubstr("waypoint 1 (t_s 1): 1 positions_rad; allowed: 2 (one per joint)"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, nan}, {}}}), HasSubstr("positions_rad[1] is nan"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, 1.0}, {0.0}}}), HasSubstr("1 velocities_rad_s"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1.0, {1.0, 1.0}, {0.0, 0.3}}}),
              HasSubstr("velocities_rad_s[1] is 0.3; allowed: 0 at the first and the last waypoint"));
  EXPECT_THAT(message({{0.0, {0.0, 0.0}, {}}, {1e6, {1.0, 1.0}, {}}}, 2), HasSubstr("allowed: at most"));
  EXPECT_EQ(message({{0.0, {0.0, 0.0}, {}}, {nan, {1.0, 1.0}, {}}}), "waypoint 1: t_s is not finite");
}

TEST(WaypointPath, APathResumesAsOneMoveToItsLastWaypoint) {
  TrajectorySpec spec;
  spec.knots = joint_knots(three_points(), 0);
  spec.initial_position_rad = 0.0;
  const TrajectorySpec resumed = resume_from(spec, 1.2, 0.7);
  EXPECT_TRUE(resumed.knots.empty());
  ASSERT_EQ(resumed.moves.size(), 1u);
  EXPECT_EQ(resumed.initial_position_rad, 0.7);
  EXPECT_EQ(resumed.moves[0].target_rad, 0.4);
  EXPECT_EQ(resumed.moves[0].duration_s, 3.0);
}

TEST(WaypointPath, SegmentOfNamesTheWaypointBeforeTheTime) {
  const auto w = three_points();
  EXPECT_EQ(segment_of(w, 0.0), 0u);
  EXPECT_EQ(segment_of(w, 1.2), 1u);
  EXPECT_EQ(segment_of(w, 2.9), 2u);
  EXPECT_EQ(segment_of(w, 9.0), 2u);
}

}  // namespace
}  // namespace jointd
