#pragma once
// The drives for a person: the pieces of text made from one drive's JSON (the `drives` field of
// status and of the end-of-run summary, daemon/drive_report.hpp), shared by `jointctl drives`
// (src/ctl/) and jointd's text summary at exit (daemon/loop_summary.hpp). Pure functions; not
// real-time (they allocate). A field that is missing prints as 0 or "-", never throws.

#include <string>

#include <nlohmann/json.hpp>

namespace jointd::service {

/// The last EMCY of a drive: "0x8110 monitoring, communication: CAN overrun (objects lost), 3.2 s
/// ago", or "none".
std::string drive_emcy_text(const nlohmann::json& drive);

/// The master's counters and the latency of a drive: "answers missed 0, late 1, duplicate 0,
/// long 0, short 0, malformed 0; EMCYs 1, warnings 1; kernel drops 0; latency ms enabling 0.412,
/// last 0.301, max 0.533".
std::string drive_counters_text(const nlohmann::json& drive);

}  // namespace jointd::service
