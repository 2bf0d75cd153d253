#include "control/joint_limits.hpp"

#include <algorithm>
#include <cmath>

namespace jointd {

TorqueLimiter::TorqueLimiter(const JointLimits& limits, double period_s) noexcept
    : max_nm_(limits.max_torque_nm), max_step_nm_(limits.max_torque_rate_nm_s * period_s) {}

LimitedTorque TorqueLimiter::apply(double command_nm) noexcept {
  LimitedTorque out;
  if (!std::isfinite(command_nm)) {
    out.torque_nm = last_nm_;
    out.flags = kTorqueNotFinite;
    return out;
  }
  double u = command_nm;
  if (std::abs(u) > max_nm_) {
    u = std::clamp(u, -max_nm_, max_nm_);
    out.flags |= kTorqueSaturated;
  }
  if (std::abs(u - last_nm_) > max_step_nm_) {
    u = std::clamp(u, last_nm_ - max_step_nm_, last_nm_ + max_step_nm_);
    out.flags |= kTorqueRateLimited;
  }
  out.torque_nm = u;
  last_nm_ = u;
  return out;
}

StateViolation check_state(const JointLimits& limits, const JointState& measured,
                           double desired_position_rad) noexcept {
  const double p = measured.position_rad;
  if (!(p >= limits.min_position_rad && p <= limits.max_position_rad)) return StateViolation::position;
  if (!(std::abs(measured.velocity_rad_s) <= limits.max_velocity_rad_s)) return StateViolation::velocity;
  if (!(std::abs(p - desired_position_rad) <= limits.max_following_error_rad)) return StateViolation::following_error;
  return StateViolation::none;
}

}  // namespace jointd
