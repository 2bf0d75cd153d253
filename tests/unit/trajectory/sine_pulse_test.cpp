#include "trajectory/sine_pulse.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace jointd {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SinePulse, AmplitudeBringsPositionToTarget) {
  const SinePulse p{0.5, 1.0, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(p.amplitude_rad_s2(), 2.0 * kPi);  // A = 2π·θ_max/T²
  EXPECT_NEAR(p.position_rad(1.5), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.position_rad(0.2), 0.0);
  EXPECT_DOUBLE_EQ(p.position_rad(9.0), 1.0);
}

TEST(SinePulse, ClosedFormsOfSectionIIB) {
  // θ̇(τ) = −(AT/2π)(cos(2πτ/T) − 1), θ(τ) = ATτ/2π − (AT²/4π²) sin(2πτ/T), τ = t − t1.
  const double T = 0.5, A = 2.0 * kPi / (T * T);
  const SinePulse p{T / 2, T, 0.0, 1.0};
  for (double tau : {0.0, 0.05, 0.125, 0.25, 0.4, 0.5}) {
    const double t = T / 2 + tau;
    EXPECT_NEAR(p.acceleration_rad_s2(t), A * std::sin(2 * kPi * tau / T), 1e-12);
    EXPECT_NEAR(p.velocity_rad_s(t), -A * T / (2 * kPi) * (std::cos(2 * kPi * tau / T) - 1), 1e-12);
    EXPECT_NEAR(p.position_rad(t), A * T * tau / (2 * kPi) - A * T * T / (4 * kPi * kPi) * std::sin(2 * kPi * tau / T),
                1e-12);
  }
  EXPECT_NEAR(p.velocity_rad_s(T), A * T / kPi, 1e-12);  // peak velocity at mid-pulse
}

TEST(SinePulse, DerivativesAreConsistent) {
  const SinePulse p{0.3, 0.8, -0.2, 1.5};
  const double h = 1e-6;
  for (double t = 0.31; t < 1.09; t += 0.037) {
    EXPECT_NEAR((p.position_rad(t + h) - p.position_rad(t - h)) / (2 * h), p.velocity_rad_s(t), 1e-6);
    EXPECT_NEAR((p.velocity_rad_s(t + h) - p.velocity_rad_s(t - h)) / (2 * h), p.acceleration_rad_s2(t), 1e-5);
  }
}

TEST(SinePulse, MovesFromItsStartPositionBackwardsToo) {
  const SinePulse p{0.0, 1.0, 2.0, -0.5};
  EXPECT_DOUBLE_EQ(p.position_rad(-1.0), 2.0);
  EXPECT_NEAR(p.position_rad(1.0), 1.5, 1e-15);
  EXPECT_LT(p.velocity_rad_s(0.5), 0.0);
}

}  // namespace
}  // namespace jointd
