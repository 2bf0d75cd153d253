#include "model/pendulum.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace jointd {
namespace {

TEST(Pendulum, AccelerationIsEquationOne) {
  const PendulumParams p{2.0, 0.5, 3.0};
  const JointState x{0.3, -1.5};
  // I·θ̈ = u − b·θ̇ − mgl·sin θ
  EXPECT_DOUBLE_EQ(acceleration_rad_s2(p, x, 4.0), (4.0 + 0.5 * 1.5 - 3.0 * std::sin(0.3)) / 2.0);
}

TEST(Pendulum, InverseDynamicsInvertsTheForwardModel) {
  const PendulumParams p{1.2, 1.0, 1.0};
  for (double a : {-30.0, -1.0, 0.0, 2.5, 40.0}) {
    const JointState x{0.7, 2.0};
    EXPECT_NEAR(acceleration_rad_s2(p, x, inverse_dynamics_nm(p, x.position_rad, x.velocity_rad_s, a)), a, 1e-12);
  }
}

TEST(Pendulum, InverseDynamicsIsEquation24) {
  const PendulumParams p{1.0, 1.0, 1.0};
  EXPECT_DOUBLE_EQ(inverse_dynamics_nm(p, 0.5, 2.0, 3.0), 3.0 + 2.0 + std::sin(0.5));
}

TEST(Pendulum, Rk4MatchesClosedFormOfDampedRotorUnderConstantTorque) {
  // No gravity: I·θ̈ + b·θ̇ = u from rest → θ̇(t) = (u/b)(1 − e^{−bt/I}),
  // θ(t) = (u/b)·(t − (I/b)(1 − e^{−bt/I})).
  const PendulumParams p{1.5, 0.8, 0.0};
  const double u = 2.0, t = 2.0;
  const JointState x = integrate_rk4(p, {}, u, t, 2000);
  const double tau = p.inertia_kgm2 / p.damping_nms;
  EXPECT_NEAR(x.velocity_rad_s, u / p.damping_nms * (1.0 - std::exp(-t / tau)), 1e-12);
  EXPECT_NEAR(x.position_rad, u / p.damping_nms * (t - tau * (1.0 - std::exp(-t / tau))), 1e-12);
}

TEST(Pendulum, Rk4HoldsTheGravityEquilibrium) {
  const PendulumParams p{1.0, 1.0, 2.0};
  const double theta = 0.4;
  const JointState x = integrate_rk4(p, {theta, 0.0}, 2.0 * std::sin(theta), 5.0, 500);
  EXPECT_NEAR(x.position_rad, theta, 1e-12);
  EXPECT_NEAR(x.velocity_rad_s, 0.0, 1e-12);
}

}  // namespace
}  // namespace jointd
