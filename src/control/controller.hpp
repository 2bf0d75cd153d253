#pragma once
// The paper's three controllers behind one call (real-time safe, noexcept):
//   feedback     u = u_fb = −k_p·(θ − θ_d) − k_d·(θ̇ − θ̇_d)      (eq. 11 / 25)
//   feedforward  u = u_ff, the table's inverse dynamics             (eq. 24)
//   combined     u = u_ff + u_fb                                    (eq. 26)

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
  Controller(ControllerMode mode, PdGains gains) noexcept : mode_(mode), gains_(gains) {}

  ControlOutput compute(const TrajectorySample& desired, const JointState& measured) const noexcept;

  ControllerMode mode() const noexcept { return mode_; }
  const PdGains& gains() const noexcept { return gains_; }

 private:
  ControllerMode mode_;
  PdGains gains_;
};

}  // namespace jointd
