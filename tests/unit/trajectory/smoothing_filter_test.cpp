#include "trajectory/smoothing_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace jointd {
namespace {

constexpr double kOmega = 2.0 * std::numbers::pi * 30.0;

TEST(SmoothingFilter, StepResponseIsAnalytic) {
  // (ω/(s+ω))² driven by a unit step: y(t) = 1 − e^{−ωt}(1 + ωt); integrated once:
  // ∫y = t − 2/ω + e^{−ωt}(t + 2/ω).
  SmoothingFilter f(kOmega, 0.0);
  f.set_input_constant(1.0);
  double t = 0.0;
  for (double h : {0.0001, 0.001, 0.0123, 0.05, 0.2}) {
    f.advance(h);
    t += h;
    const double e = std::exp(-kOmega * t);
    EXPECT_NEAR(f.acceleration_rad_s2(), 1.0 - e * (1.0 + kOmega * t), 1e-12) << "t = " << t;
    EXPECT_NEAR(f.velocity_rad_s(), t - 2.0 / kOmega + e * (t + 2.0 / kOmega), 1e-12) << "t = " << t;
  }
}

TEST(SmoothingFilter, UnitDcGain) {
  SmoothingFilter f(kOmega, 0.0);
  f.set_input_constant(3.5);
  f.advance(2.0);
  EXPECT_NEAR(f.acceleration_rad_s2(), 3.5, 1e-12);
}

TEST(SmoothingFilter, HoldsInitialPositionAtRest) {
  SmoothingFilter f(kOmega, 0.75);
  f.advance(10.0);
  EXPECT_DOUBLE_EQ(f.position_rad(), 0.75);
  EXPECT_DOUBLE_EQ(f.velocity_rad_s(), 0.0);
}

TEST(SmoothingFilter, SinusoidSteadyStateHasTheFilterGainAndPhase) {
  // |G(jΩ)| = ω²/(ω²+Ω²), phase −2·atan(Ω/ω).
  const double Omega = 2.0 * std::numbers::pi * 7.0;
  SmoothingFilter f(kOmega, 0.0);
  f.set_input_sinusoid(1.0, Omega);
  const double t = 3.0;  // transients (e^{−ωt}) long gone
  f.advance(t);
  const double gain = kOmega * kOmega / (kOmega * kOmega + Omega * Omega);
  const double phase = -2.0 * std::atan(Omega / kOmega);
  EXPECT_NEAR(f.acceleration_rad_s2(), gain * std::sin(Omega * t + phase), 1e-12);
}

TEST(SmoothingFilter, ExactWhateverTheStep) {
  // An exact propagator gives the same state however the interval is cut.
  SmoothingFilter a(kOmega, 0.0), b(kOmega, 0.0);
  a.set_input_sinusoid(6.0, 2.0 * std::numbers::pi);
  b.set_input_sinusoid(6.0, 2.0 * std::numbers::pi);
  a.advance(0.8);
  for (int i = 0; i < 80; ++i) b.advance(0.01);
  EXPECT_NEAR(a.position_rad(), b.position_rad(), 1e-13);
  EXPECT_NEAR(a.velocity_rad_s(), b.velocity_rad_s(), 1e-12);
  EXPECT_NEAR(a.acceleration_rad_s2(), b.acceleration_rad_s2(), 1e-11);
}

}  // namespace
}  // namespace jointd
