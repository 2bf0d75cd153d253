#pragma once
// jointd's config text on the in-process plant, as the daemon's unit tests and its process tests
// share it (text only: loading it is daemon_config_text.hpp's).

#include <string>
#include <string_view>

namespace jointd::test {

/// The plant's and the loop thread's keys of sim_config_text.
struct SimText {
  int delay_ticks = 1;                        ///< sim.delay_ticks: the plant this many ticks behind
  int plant_substeps = 2;                     ///< sim.plant_substeps
  std::string_view realtime_policy = "none";  ///< realtime.policy
};

/// A config of `mode` (oneshot or service) on the in-process plant: 1 kHz, overruns tolerated, no
/// flight records, the plant and the loop's thread as `sim` says; `more` holds the other top-level
/// keys (faults, learning, service), each line ending in a newline, and `joints` the list's
/// entries (kShoulder is the one joint most tests drive).
inline std::string sim_config_text(std::string_view mode, const SimText& sim, std::string_view more,
                                   std::string_view joints) {
  return "controller: combined\ncontrol_period_s: 0.001\nmode: " + std::string(mode) +
         "\nrealtime: {policy: " + std::string(sim.realtime_policy) +
         "}\noverrun: {max_consecutive: 0, max_in_window: 0}\nbackend: sim\nsim: {delay_ticks: " +
         std::to_string(sim.delay_ticks) + ", plant_substeps: " + std::to_string(sim.plant_substeps) +
         "}\nflight_recorder: {directory: \"\"}\n" + std::string(more) + "joints:\n" + std::string(joints);
}

/// Joint "shoulder": the paper's pendulum (I = 1, b = 1, mgl_e = 1) as plant and model, PD 10 / 10.
inline constexpr std::string_view kShoulder = R"(  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
)";

}  // namespace jointd::test
