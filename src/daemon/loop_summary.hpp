#pragma once
// The end-of-run summary of the loop: printed as text, and written as JSON (--summary-json).
// Not real-time.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "control/controller.hpp"
#include "loop/control_loop.hpp"

namespace jointd {

/// What the CAN buses counted over the run (backend can), summed over buses and drives.
struct BusSummary {
  std::uint64_t missed_syncs = 0;         ///< ticks a drive's answer was not in (held, forgiven or not)
  std::uint64_t late_answers = 0;         ///< answers after their tick's deadline
  std::uint64_t duplicate_tpdos = 0;      ///< second answers to one SYNC, dropped
  std::uint64_t pdo_length_exceeded = 0;  ///< TPDOs longer than mapped, used
  std::uint64_t short_tpdos = 0;          ///< TPDOs shorter than mapped, dropped
  std::uint64_t rx_dropped = 0;           ///< frames the kernel dropped, receive queue full (SO_RXQ_OVFL)
  std::uint64_t rx_drop_ticks = 0;        ///< ticks in which it dropped some
};

struct LoopSummary {
  LoopOutcome outcome;
  ControllerMode controller = ControllerMode::combined;
  std::string sched_policy;  ///< what the loop thread actually got
  std::vector<std::string> joint_names;
  const LoopStats* stats = nullptr;
};

/// end (describe(outcome)), fault {kind, joint, tick, reaction} or null, cycles, overruns, missed_periods,
/// telemetry_dropped, e_max_rad, rmse_rad, percent_error (worst joint), wake_latency_us and compute_us {p50, p99, max},
/// minor_faults_in_loop, sched_policy, end, bus {missed_syncs, late_answers, duplicate_tpdos, pdo_length_exceeded,
/// short_tpdos, rx_dropped, rx_drop_ticks} (null without CAN), and per joint its tracking metrics. `bus`: backend can
/// only.
nlohmann::json summary_to_json(const LoopSummary& summary, const std::optional<BusSummary>& bus = std::nullopt);

/// The tracking table (one row per joint), the loop's statistics and, with `drives` (the JSON
/// summary's `drives` field, daemon/drive_report.hpp), one line per drive: its state, last EMCY,
/// the master's counters and latency (service/drive_text.hpp, as `jointctl drives`).
void print_summary(std::ostream& out, const LoopSummary& summary, const std::optional<BusSummary>& bus = std::nullopt,
                   const nlohmann::json& drives = nlohmann::json::array());

}  // namespace jointd
