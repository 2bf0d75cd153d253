#pragma once
// A quintic polynomial segment q(t), 0 ≤ t ≤ T, through given position, velocity and
// acceleration at both ends: the piece of a waypoint path (trajectory/waypoint_path.hpp). Two
// segments that share the position, velocity and acceleration at their common waypoint join C².
// Pure; construction and evaluation are noexcept and allocation-free (real-time safe).

namespace jointd {

/// Position, velocity and acceleration of one joint at one instant.
struct JointMotion {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
};

class Quintic {
 public:
  /// From `start` at t = 0 to `end` at t = duration_s (> 0).
  Quintic(const JointMotion& start, const JointMotion& end, double duration_s) noexcept;

  double duration_s() const noexcept { return duration_s_; }
  /// q, q̇, q̈ at t_s, clamped to [0, duration_s].
  JointMotion at(double t_s) const noexcept;

 private:
  double duration_s_;
  double c_[6];  // q(t) = Σ c_i·tⁱ
};

}  // namespace jointd
