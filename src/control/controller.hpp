#pragma once
// The paper's three controllers behind one call (real-time safe, noexcept):
//   feedback     u = u_fb = −k_p·(θ − θ_d) − k_d·(θ̇ − θ̇_d)      (eq. 11 / 25)
//   feedforward  u = u_ff, the table's inverse dynamics             (eq. 24)
//   combined     u = u_ff + u_fb                                    (eq. 26)
//
// Delay compensation (optional, off for the paper): the torque computed at tick k acts over
// [t_{k+d}, t_{k+d+1}). The table then holds the interval-averaged feedforward and the reference
// θ_d(t_{k+d}) (trajectory_table.hpp), and the feedback compares that reference with the state
// predicted at t_{k+d}, which the caller passes instead of the measured one: the whole arm's
// prediction over the torques in flight (control/arm_predictor.hpp).

#include <optional>
#include <string_view>

#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

enum class ControllerMode { feedback, feedforward, combined };

std::string_view to_string(ControllerMode mode) noexcept;
std::optional<ControllerMode> controller_mode_from_string(std::string_view name) noexcept;

struct PdGains {
  double kp_nm_per_rad = 10.0;
  double kd_nms_per_rad = 10.0;
};

struct ControlOutput {
  double feedforward_nm = 0.0;  ///< u_ff as applied (0 in feedback mode)
  double feedback_nm = 0.0;     ///< u_fb as applied (0 in feedforward mode)
  double torque_nm = 0.0;       ///< u = u_ff + u_fb
};

class Controller {
 public:
  /// The paper's controller: no compensation.
  Controller(ControllerMode mode, PdGains gains) noexcept : mode_(mode), gains_(gains) {}
  /// compensated: the feedback compares the table's reference θ_d(t_{k+d}) with the state
  /// predicted at t_{k+d}; the table must be built with the same HoldCompensation.
  Controller(ControllerMode mode, PdGains gains, bool compensated) noexcept
      : mode_(mode), gains_(gains), compensated_(compensated) {}

  /// The loop's per-tick call: real-time safe, allocation-free, no state. `fed_back`: the measured
  /// state, or for a compensated controller the state predicted at t_{k+d}.
  ControlOutput compute(const TrajectorySample& desired, const JointState& fed_back) const noexcept;

  ControllerMode mode() const noexcept { return mode_; }
  const PdGains& gains() const noexcept { return gains_; }
  bool compensated() const noexcept { return compensated_; }

 private:
  ControllerMode mode_;
  PdGains gains_;
  bool compensated_ = false;
};

}  // namespace jointd
