#pragma once
// Config tests: jointd's config loaded from a text (through a temporary file, as a user's would
// be), and the ConfigError message it gives.

#include <string>
#include <string_view>

#include "config/daemon_config.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd::test {

/// `file_name` is the temporary file's (messages name it).
inline DaemonConfig load_daemon_text(const std::string& text, const std::string& file_name) {
  TempFile f(file_name, text);
  return load_daemon_config(f.path());
}

/// The message of the ConfigError that loading `text` throws, or "(no error)".
inline std::string daemon_config_error_of(const std::string& text, const std::string& file_name) {
  return config_error_of([&] { load_daemon_text(text, file_name); });
}

/// A config of `mode` (oneshot or service) on the in-process plant, as the daemon's tests share
/// it: 1 kHz, no real-time priority, overruns tolerated, no flight records, the plant
/// `delay_ticks` behind; `more` holds the other top-level keys (faults, learning, service) and
/// `joints` the list's entries (kShoulder is the one joint most tests drive).
inline std::string sim_config_text(std::string_view mode, int delay_ticks, std::string_view more,
                                   std::string_view joints) {
  return R"(controller: combined
control_period_s: 0.001
mode: )" +
         std::string(mode) +
         R"(
realtime: {policy: none}
overrun: {max_consecutive: 0, max_in_window: 0}
backend: sim
sim: {delay_ticks: )" +
         std::to_string(delay_ticks) + R"(, plant_substeps: 2}
flight_recorder: {directory: ""}
)" + std::string(more) +
         "joints:\n" + std::string(joints);
}

/// Joint "shoulder": the paper's pendulum (I = 1, b = 1, mgl_e = 1) as plant and model, PD 10 / 10.
inline constexpr std::string_view kShoulder = R"(  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
)";

}  // namespace jointd::test
