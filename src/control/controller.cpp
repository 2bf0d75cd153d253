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

ControlOutput Controller::compute(const TrajectorySample& desired, const JointState& fed_back) const noexcept {
  ControlOutput out;
  if (mode_ != ControllerMode::feedback) out.feedforward_nm = desired.feedforward_nm;
  if (mode_ != ControllerMode::feedforward) {
    const double position_rad = compensated_ ? desired.reference_position_rad : desired.position_rad;
    const double velocity_rad_s = compensated_ ? desired.reference_velocity_rad_s : desired.velocity_rad_s;
    out.feedback_nm = -gains_.kp_nm_per_rad * (fed_back.position_rad - position_rad) -
                      gains_.kd_nms_per_rad * (fed_back.velocity_rad_s - velocity_rad_s);
  }
  out.torque_nm = out.feedforward_nm + out.feedback_nm;
  return out;
}

}  // namespace jointd
