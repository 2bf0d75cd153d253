#include "trajectory/quintic.hpp"

#include <gtest/gtest.h>

namespace jointd {
namespace {

TEST(Quintic, MatchesTheGivenStatesAtBothEnds) {
  const JointMotion start{0.3, -1.2, 4.0}, end{-0.7, 2.5, -3.0};
  for (const double T : {0.01, 0.37, 1.0, 2.5}) {
    const Quintic q(start, end, T);
    const JointMotion a = q.at(0.0), b = q.at(T);
    EXPECT_NEAR(a.position_rad, start.position_rad, 1e-12);
    EXPECT_NEAR(a.velocity_rad_s, start.velocity_rad_s, 1e-12);
    EXPECT_NEAR(a.acceleration_rad_s2, start.acceleration_rad_s2, 1e-12);
    EXPECT_NEAR(b.position_rad, end.position_rad, 1e-12) << T;
    EXPECT_NEAR(b.velocity_rad_s, end.velocity_rad_s, 1e-12 / T) << T;
    EXPECT_NEAR(b.acceleration_rad_s2, end.acceleration_rad_s2, 1e-12 / (T * T)) << T;
  }
}

TEST(Quintic, AConstantVelocityIsAStraightLineExactly) {
  const Quintic q({1.0, 0.5, 0.0}, {2.0, 0.5, 0.0}, 2.0);
  for (double t = 0.0; t <= 2.0; t += 0.125) {
    EXPECT_NEAR(q.at(t).position_rad, 1.0 + 0.5 * t, 1e-15);
    EXPECT_NEAR(q.at(t).velocity_rad_s, 0.5, 1e-15);
    EXPECT_NEAR(q.at(t).acceleration_rad_s2, 0.0, 1e-14);
  }
}

TEST(Quintic, RestToRestIsTheMinimumJerkClosedForm) {
  // 10s³ − 15s⁴ + 6s⁵, s = t/T.
  const double T = 1.5, d = 0.8;
  const Quintic q({0.0, 0.0, 0.0}, {d, 0.0, 0.0}, T);
  for (double t = 0.0; t <= T; t += 0.1) {
    const double s = t / T;
    EXPECT_NEAR(q.at(t).position_rad, d * (10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s), 1e-14);
    EXPECT_NEAR(q.at(t).velocity_rad_s, d / T * (30 * s * s - 60 * s * s * s + 30 * s * s * s * s), 1e-13);
  }
}

TEST(Quintic, ClampsOutsideItsInterval) {
  const Quintic q({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  EXPECT_EQ(q.at(-1.0).position_rad, 0.0);
  EXPECT_NEAR(q.at(5.0).position_rad, 1.0, 1e-15);
}

}  // namespace
}  // namespace jointd
