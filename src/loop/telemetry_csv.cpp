#include "loop/telemetry_csv.hpp"

#include "control/adaptive_feedforward.hpp"
#include "io/tracking_csv.hpp"
#include "safety/fault.hpp"

namespace jointd {

void write_telemetry_csv_header(std::FILE* f) {
  std::fprintf(f,
               "%s,tick,wake_latency_us,compute_us,status,u_cmd_nm,limit_flags,fault,"
               "inertia_hat_kgm2,damping_hat_nms,gravity_torque_hat_nm,adaptation,u_learn_nm\n",
               kTrackingCsvColumns);
}

void write_telemetry_csv_rows(std::FILE* f, const TelemetrySample& s) {
  const std::string_view fault = telemetry_fault_name(s.fault);
  for (std::uint32_t j = 0; j < s.joint_count; ++j) {
    const TelemetryJoint& t = s.joints[j];
    const StepOutput& q = t.step;
    write_tracking_csv_columns(f, s.time_s, j, q.desired_rad, q.position_rad, q.velocity_rad_s, q.feedforward_nm,
                               q.feedback_nm, q.torque_nm);
    std::fprintf(f, ",%llu,%.3f,%.3f,%u,%.12g,%u,%.*s", static_cast<unsigned long long>(s.tick),
                 1e-3 * static_cast<double>(s.wake_latency_ns), 1e-3 * static_cast<double>(s.compute_ns), s.status,
                 q.command_nm, static_cast<unsigned>(q.limit_flags), static_cast<int>(fault.size()), fault.data());
    // Columns of what a joint does not do stay empty (not 0: an estimate of 0 is a value).
    if (t.adaptation != 0) {
      const std::string_view state = telemetry_adaptation_name(t.adaptation);
      std::fprintf(f, ",%.9g,%.9g,%.9g,%.*s", q.estimate.inertia_kgm2, q.estimate.damping_nms,
                   q.estimate.gravity_torque_nm, static_cast<int>(state.size()), state.data());
    } else {
      std::fputs(",,,,", f);
    }
    if (t.learning)
      std::fprintf(f, ",%.12g\n", t.learning_nm);
    else
      std::fputs(",\n", f);
  }
}

std::string_view telemetry_fault_name(std::uint8_t fault) noexcept {
  if (fault == 0) return "none";
  const std::optional<FaultKind> kind = decode_optional<FaultKind>(fault);
  return kind ? to_string(*kind) : "unknown";
}

std::string_view telemetry_adaptation_name(std::uint8_t adaptation) noexcept {
  const std::optional<AdaptationState> state = decode_optional<AdaptationState>(adaptation);
  if (!state) return adaptation == 0 ? "" : "unknown";
  switch (*state) {
    case AdaptationState::adapting: return "adapting";
    case AdaptationState::fallen_back: return "fallen_back";
  }
  return "unknown";
}

}  // namespace jointd
