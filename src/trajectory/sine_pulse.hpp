#pragma once
// The paper's raw move (section II.B), before smoothing: the acceleration is one full sine
// period A·sin(2π(t−t1)/T) on t1 ≤ t ≤ t1+T and zero elsewhere. With A = 2π·Δθ/T² the
// position rises by exactly Δθ between t1 and t1+T and then stays.

namespace jointd {

struct SinePulse {
  double start_time_s = 0.0;  ///< t1: the pulse begins
  double period_s = 1.0;      ///< T: the pulse lasts one sine period
  double start_position_rad = 0.0;
  double displacement_rad = 1.0;  ///< Δθ = θ_target − θ_start

  /// A = 2π·Δθ/T², in rad/s².
  double amplitude_rad_s2() const noexcept;
  /// Closed forms of the raw (unfiltered) trajectory at time t_s.
  double acceleration_rad_s2(double t_s) const noexcept;
  double velocity_rad_s(double t_s) const noexcept;
  double position_rad(double t_s) const noexcept;
};

}  // namespace jointd
