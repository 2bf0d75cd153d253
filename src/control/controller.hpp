#pragma once
// The paper's three controllers behind one call (real-time safe, noexcept):
//   feedback     u = u_fb = −k_p·(θ − θ_d) − k_d·(θ̇ − θ̇_d)      (eq. 11 / 25)
//   feedforward  u = u_ff, the table's inverse dynamics             (eq. 24)
//   combined     u = u_ff + u_fb                                    (eq. 26)
//
// Delay compensation (optional, off for the paper): the torque computed at tick k acts over
// [t_{k+d}, t_{k+d+1}). The table then holds the interval-averaged feedforward and the reference
// θ_d(t_{k+d}) (trajectory_table.hpp), and the feedback acts on the state predicted at t_{k+d}:
// the measured state integrated with the model over the d torques already sent and not yet
// applied (a Smith-predictor-style state predictor). The controller keeps those torques in a
// fixed ring; when a limiter changes a command, the caller reports the torque actually sent
// through torque_sent(), otherwise the prediction assumes the command went out unchanged.

#include <array>
#include <optional>
#include <string_view>

#include "model/command_delay.hpp"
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

/// What a compensating controller needs beyond the gains: the delay it predicts over and the
/// model it predicts with. The table must be built with the same HoldCompensation.
struct ControllerCompensation {
  HoldCompensation hold;  ///< enabled, delay_ticks ≤ kMaxDelayTicks
  PendulumParams model;   ///< the controller's model (as for the feedforward)
  double period_s = 0.001;
};

class Controller {
 public:
  /// RK4 steps per period of the prediction: its error is ~1e-15 rad at 1 ms on the paper's arm.
  static constexpr int kPredictorSubsteps = 4;

  /// The paper's controller: no compensation.
  Controller(ControllerMode mode, PdGains gains) noexcept : mode_(mode), gains_(gains) {}
  /// Precondition: 0 ≤ compensation.hold.delay_ticks ≤ kMaxDelayTicks (checked by config loading).
  Controller(ControllerMode mode, PdGains gains, const ControllerCompensation& compensation) noexcept
      : mode_(mode), gains_(gains), compensation_(compensation) {}

  /// The loop's per-tick call: real-time safe, allocation-free. Records its output as sent.
  ControlOutput compute(const TrajectorySample& desired, const JointState& measured) noexcept;
  /// The torque actually sent for the last compute() (after the limits). Real-time safe; only a
  /// delay-compensating controller reads it, and without the call it takes its own command as sent.
  void torque_sent(double torque_nm) noexcept;

  ControllerMode mode() const noexcept { return mode_; }
  const PdGains& gains() const noexcept { return gains_; }

 private:
  int predicted_ticks() const noexcept {
    return compensation_.hold.enabled ? compensation_.hold.delay_ticks : 0;
  }

  ControllerMode mode_;
  PdGains gains_;
  ControllerCompensation compensation_{};
  std::array<double, kMaxDelayTicks> sent_nm_{};  // ring of the last d torques sent, oldest at head_
  int head_ = 0;
};

}  // namespace jointd
