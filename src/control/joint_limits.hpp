#pragma once
// Per-joint limits, enforced every tick after the controller (real-time safe, noexcept).
//   torque   |u| ≤ max_torque_nm (saturation) and |u_k − u_{k−1}| ≤ max_torque_rate_nm_s·Δt;
//            a non-finite command is refused (the last good torque is kept) and reported.
//   state    θ outside [min_position_rad, max_position_rad], |θ̇| > max_velocity_rad_s or
//            |θ − θ_d| > max_following_error_rad is a violation, which the loop turns into a fault.
// Saturation and rate limiting are not faults: they are counted and shown in telemetry.
// An infinite limit is "off".

#include <cstdint>
#include <limits>

#include "model/pendulum.hpp"

namespace jointd {

struct JointLimits {
  static constexpr double kOff = std::numeric_limits<double>::infinity();
  double max_torque_nm = kOff;            ///< |u| is saturated to this, N·m
  double max_torque_rate_nm_s = kOff;     ///< |du/dt| is limited to this, N·m/s
  double min_position_rad = -kOff;        ///< soft limit: θ below is a fault
  double max_position_rad = kOff;         ///< soft limit: θ above is a fault
  double max_velocity_rad_s = kOff;       ///< |θ̇| above is a fault
  double max_following_error_rad = kOff;  ///< |θ − θ_d| above is a fault
};

/// What the torque stage did to one command (bits of LimitedTorque::flags).
enum TorqueLimitFlag : std::uint8_t {
  kTorqueSaturated = 1u << 0,    ///< |u| was above max_torque_nm
  kTorqueRateLimited = 1u << 1,  ///< the step was above max_torque_rate_nm_s·Δt
  kTorqueNotFinite = 1u << 2,    ///< the command was NaN or infinite: the last good torque was kept
};

struct LimitedTorque {
  double torque_nm = 0.0;  ///< what may be sent
  std::uint8_t flags = 0;  ///< TorqueLimitFlag bits
};

/// The torque stage of one joint. Holds the last torque sent, for the rate limit.
class TorqueLimiter {
 public:
  TorqueLimiter(const JointLimits& limits, double period_s) noexcept;

  LimitedTorque apply(double command_nm) noexcept;
  /// Starts the rate limit from `torque_nm` (the torque the drive applies now, e.g. 0 on enable).
  void reset(double torque_nm) noexcept { last_nm_ = torque_nm; }
  double last_nm() const noexcept { return last_nm_; }

 private:
  double max_nm_;
  double max_step_nm_;
  double last_nm_ = 0.0;
};

enum class StateViolation : std::uint8_t { none, position, velocity, following_error };

/// The first limit the measured state breaks, in the order position, velocity, following error.
/// A non-finite measurement breaks the position limit.
StateViolation check_state(const JointLimits& limits, const JointState& measured, double desired_position_rad) noexcept;

}  // namespace jointd
