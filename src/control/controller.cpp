#include "control/controller.hpp"

#include <array>
#include <utility>

namespace jointd {

namespace {
constexpr std::array<std::pair<ControllerMode, std::string_view>, 3> kNames{{
    {ControllerMode::feedback, "feedback"},
    {ControllerMode::feedforward, "feedforward"},
    {ControllerMode::combined, "combined"},
}};
}  // namespace

std::string_view to_string(ControllerMode mode) noexcept {
  for (const auto& [m, name] : kNames)
    if (m == mode) return name;
  return "unknown";
}

std::optional<ControllerMode> controller_mode_from_string(std::string_view name) noexcept {
  for (const auto& [m, n] : kNames)
    if (n == name) return m;
  return std::nullopt;
}

ControlOutput Controller::compute(const TrajectorySample& desired, const JointState& measured) noexcept {
  ControlOutput out;
  if (mode_ != ControllerMode::feedback) out.feedforward_nm = desired.feedforward_nm;
  const int d = predicted_ticks();
  if (mode_ != ControllerMode::feedforward) {
    if (compensation_.hold.enabled) {
      // The state at t_{k+d}: the torques still in flight act first, oldest first.
      JointState predicted = measured;
      for (int i = 0; i < d; ++i)
        predicted = integrate_rk4(compensation_.model, predicted, sent_nm_[(head_ + i) % d], compensation_.period_s,
                                  kPredictorSubsteps);
      out.feedback_nm = -gains_.kp_nm_per_rad * (predicted.position_rad - desired.reference_position_rad) -
                        gains_.kd_nms_per_rad * (predicted.velocity_rad_s - desired.reference_velocity_rad_s);
    } else {
      out.feedback_nm = -gains_.kp_nm_per_rad * (measured.position_rad - desired.position_rad) -
                        gains_.kd_nms_per_rad * (measured.velocity_rad_s - desired.velocity_rad_s);
    }
  }
  out.torque_nm = out.feedforward_nm + out.feedback_nm;
  if (d > 0) {
    sent_nm_[head_] = out.torque_nm;  // the oldest has just started to act: it leaves the ring
    head_ = (head_ + 1) % d;
  }
  return out;
}

void Controller::torque_sent(double torque_nm) noexcept {
  const int d = predicted_ticks();
  if (d > 0) sent_nm_[(head_ + d - 1) % d] = torque_nm;
}

}  // namespace jointd
