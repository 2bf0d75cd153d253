#include "trajectory/sine_pulse.hpp"

#include <cmath>
#include <numbers>

namespace jointd {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

double SinePulse::amplitude_rad_s2() const noexcept { return kTwoPi * displacement_rad / (period_s * period_s); }

double SinePulse::acceleration_rad_s2(double t_s) const noexcept {
  const double tau = t_s - start_time_s;
  if (tau < 0.0 || tau > period_s) return 0.0;
  return amplitude_rad_s2() * std::sin(kTwoPi * tau / period_s);
}

double SinePulse::velocity_rad_s(double t_s) const noexcept {
  const double tau = t_s - start_time_s;
  if (tau < 0.0 || tau > period_s) return 0.0;
  return -amplitude_rad_s2() * period_s / kTwoPi * (std::cos(kTwoPi * tau / period_s) - 1.0);
}

double SinePulse::position_rad(double t_s) const noexcept {
  const double tau = t_s - start_time_s;
  if (tau < 0.0) return start_position_rad;
  if (tau > period_s) return start_position_rad + displacement_rad;
  const double a = amplitude_rad_s2();
  return start_position_rad + a * period_s * tau / kTwoPi -
         a * period_s * period_s / (kTwoPi * kTwoPi) * std::sin(kTwoPi * tau / period_s);
}

}  // namespace jointd
