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

ControlOutput Controller::compute(const TrajectorySample& desired, const JointState& measured) const noexcept {
  ControlOutput out;
  if (mode_ != ControllerMode::feedback) out.feedforward_nm = desired.feedforward_nm;
  if (mode_ != ControllerMode::feedforward)
    out.feedback_nm = -gains_.kp_nm_per_rad * (measured.position_rad - desired.position_rad) -
                      gains_.kd_nms_per_rad * (measured.velocity_rad_s - desired.velocity_rad_s);
  out.torque_nm = out.feedforward_nm + out.feedback_nm;
  return out;
}

}  // namespace jointd
