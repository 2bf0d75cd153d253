#include "trajectory/quintic.hpp"

#include <algorithm>

namespace jointd {

Quintic::Quintic(const JointMotion& start, const JointMotion& end, double duration_s) noexcept
    : duration_s_(duration_s) {
  // The three free coefficients solve q(T), q̇(T), q̈(T) = end, given c0..c2 from start.
  const double T = duration_s, T2 = T * T, T3 = T2 * T;
  const double p0 = start.position_rad, v0 = start.velocity_rad_s, a0 = start.acceleration_rad_s2;
  const double p1 = end.position_rad, v1 = end.velocity_rad_s, a1 = end.acceleration_rad_s2;
  const double d = p1 - p0;
  c_[0] = p0;
  c_[1] = v0;
  c_[2] = a0 / 2.0;
  c_[3] = (20.0 * d - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  c_[4] = (-30.0 * d + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T3 * T);
  c_[5] = (12.0 * d - 6.0 * (v1 + v0) * T + (a1 - a0) * T2) / (2.0 * T3 * T2);
}

JointMotion Quintic::at(double t_s) const noexcept {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const double* c = c_;
  return {((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0],
          (((5.0 * c[5] * t + 4.0 * c[4]) * t + 3.0 * c[3]) * t + 2.0 * c[2]) * t + c[1],
          ((20.0 * c[5] * t + 12.0 * c[4]) * t + 6.0 * c[3]) * t + 2.0 * c[2]};
}

}  // namespace jointd
