#pragma once
// jointd's `flight_recorder:` block (docs/config.md): where the telemetry around a fault is kept
// and how much of it. Start-up only; throws ConfigError.

#include <string>

#include "config/yaml_reader.hpp"

namespace jointd {

struct FlightRecorderSettings {
  /// Where each fault's file goes; empty: no flight recorder. The default is under the
  /// service's StateDirectory= (systemd/jointd.service), so a daemon that runs for days keeps it.
  std::string directory = "/var/lib/jointd/flight";
  double pre_fault_s = 5.0;   ///< telemetry kept from before the fault's tick, s
  double post_fault_s = 0.5;  ///< recording goes on this long after it, s
};

/// {directory, pre_fault_s in [0, 60], post_fault_s in [0, 10]}, each optional.
FlightRecorderSettings read_flight_recorder_settings(YamlMap map);

}  // namespace jointd
