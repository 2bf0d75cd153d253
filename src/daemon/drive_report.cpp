#include "daemon/drive_report.hpp"

#include <string>

#include "hal/can/cia402_state.hpp"
#include "hal/can/emcy.hpp"

namespace jointd {

nlohmann::json drives_json(const DaemonConfig& config, std::span<const hal::DriveState> drives,
                           MonotonicClock::time_point now) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t j = 0; j < drives.size() && j < config.joints.size(); ++j) {
    const hal::DriveState& d = drives[j];
    if (d.node == 0) continue;
    nlohmann::json emcy = nullptr;
    if (d.last_emcy_at_ns != 0)
      emcy = {
          {"code", d.last_emcy_code},
          {"text", d.last_emcy_code == 0 ? std::string("error reset") : std::string(can::emcy_text(d.last_emcy_code))},
          {"age_s", 1e-9 * static_cast<double>(now.time_since_epoch().count() - d.last_emcy_at_ns)}};
    std::string bus = std::to_string(d.bus);
    if (d.bus < config.can.buses.size())
      bus = config.can.buses[d.bus].name.empty() ? config.can.buses[d.bus].interface : config.can.buses[d.bus].name;
    out.push_back({{"joint", config.joints[j].name},
                   {"bus", bus},
                   {"node", d.node},
                   {"power_state", std::string(can::cia402::to_string(can::cia402::decode_power_state(d.statusword)))},
                   {"statusword", d.statusword},
                   {"mode_display", d.mode_display},
                   {"error_register", d.error_register},
                   {"last_emcy", emcy},
                   {"counters",
                    {{"missed_answers", d.missed_answers},
                     {"late_answers", d.late_answers},
                     {"duplicate_tpdos", d.duplicate_tpdos},
                     {"long_tpdos", d.long_tpdos},
                     {"short_tpdos", d.short_tpdos},
                     {"malformed_frames", d.malformed_frames},
                     {"emcys", d.emcys},
                     {"warnings", d.warnings},
                     {"rx_dropped", d.rx_dropped}}},
                   {"latency_ms",
                    {{"enabling_max", 1e-6 * static_cast<double>(d.enabling_latency_max_ns)},
                     {"last", 1e-6 * static_cast<double>(d.latency_last_ns)},
                     {"max", 1e-6 * static_cast<double>(d.latency_max_ns)}}}});
  }
  return out;
}

}  // namespace jointd
