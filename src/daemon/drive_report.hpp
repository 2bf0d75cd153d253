#pragma once
// The drives for people and programs: the loop snapshot's hal::DriveState of each joint (raw
// words and counters, copied by the real-time side) decoded here, on the reader's side, into the
// `drives` field of status (jointctl drives prints it) and of the JSON summary at exit
// (docs/operating.md, docs/drives.md "Seeing the drives"). Not real-time (allocates).

#include <span>

#include <nlohmann/json.hpp>

#include "config/daemon_config.hpp"
#include "hal/drive_state.hpp"
#include "util/monotonic_clock.hpp"

namespace jointd {

/// One object per joint with a drive (none for the sim backend), in joint order:
///   {"joint", "bus", "node", "power_state" (CiA 402's name), "statusword", "mode_display",
///    "error_register", "last_emcy": null | {"code", "text", "age_s"},
///    "counters": {"missed_answers", "late_answers", "duplicate_tpdos", "long_tpdos", "short_tpdos",
///                 "malformed_frames", "emcys", "warnings", "rx_dropped"},
///    "latency_ms": {"enabling_max", "last", "max"}}
/// `now` dates the last EMCY (age_s).
nlohmann::json drives_json(const DaemonConfig& config, std::span<const hal::DriveState> drives,
                           MonotonicClock::time_point now);

}  // namespace jointd
