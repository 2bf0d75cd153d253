#include "hal/joint_bus.hpp"

namespace jointd::hal {

std::string_view to_string(IoStatus status) noexcept {
  switch (status) {
    case IoStatus::ok: return "ok";
    case IoStatus::feedback_late: return "feedback late";
    case IoStatus::send_failed: return "send failed";
    case IoStatus::bus_error: return "bus error";
    case IoStatus::drive_fault: return "drive fault";
  }
  return "unknown";
}

}  // namespace jointd::hal
