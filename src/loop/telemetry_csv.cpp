#include "loop/telemetry_csv.hpp"

#include "control/tracking_csv.hpp"
#include "safety/fault.hpp"

namespace jointd {

void write_telemetry_csv_header(std::FILE* f) {
  std::fprintf(f, "%s,tick,wake_latency_us,compute_us,status,u_cmd_nm,limit_flags,fault\n", kTrackingCsvColumns);
}

void write_telemetry_csv_rows(std::FILE* f, const TelemetrySample& s) {
  const std::string_view fault = telemetry_fault_name(s.fault);
  for (std::uint32_t j = 0; j < s.joint_count; ++j) {
    const TelemetryJoint& q = s.joints[j];
    write_tracking_csv_columns(f, s.time_s, j, q.desired_rad, q.position_rad, q.velocity_rad_s, q.feedforward_nm,
                               q.feedback_nm, q.torque_nm);
    std::fprintf(f, ",%llu,%.3f,%.3f,%u,%.12g,%u,%.*s\n", static_cast<unsigned long long>(s.tick),
                 1e-3 * static_cast<double>(s.wake_latency_ns), 1e-3 * static_cast<double>(s.compute_ns), s.status,
                 q.command_nm, static_cast<unsigned>(q.limit_flags), static_cast<int>(fault.size()), fault.data());
  }
}

std::string_view telemetry_fault_name(std::uint8_t fault) noexcept {
  if (fault == 0) return "none";
  if (fault > kFaultKindCount) return "unknown";
  return to_string(static_cast<FaultKind>(fault - 1));
}

}  // namespace jointd
