#pragma once
// jointd's flight recorder set-up (loop/flight_recorder.hpp) from its config, and the log line of
// each record. Start-up and writer thread only; logs through spdlog.

#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "loop/flight_recorder.hpp"

namespace jointd {

/// The recorder of flight_recorder: in the config, or none when its directory is empty. Hashes
/// the config file and logs what the recorder keeps. A directory records cannot be written to is
/// a warning (each fault will try and log its failure), never a start-up error; it is created
/// by the first record, not here.
std::optional<FlightRecorder> make_flight_recorder(const DaemonConfig& config,
                                                   const std::vector<std::string>& joint_names);

/// TelemetryWriter's RecordHandler: a written record is a warning (it follows a fault), a
/// failed one an error.
void log_flight_record(const FlightRecord& record);

}  // namespace jointd
