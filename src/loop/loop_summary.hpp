#pragma once
// The end-of-run summary of the loop: printed as text, and written as JSON (--summary-json).
// Not real-time.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "control/controller.hpp"
#include "loop/control_loop.hpp"

namespace jointd {

struct LoopSummary {
  LoopOutcome outcome;
  ControllerMode controller = ControllerMode::combined;
  std::string sched_policy;  ///< what the loop thread actually got
  std::vector<std::string> joint_names;
  const LoopStats* stats = nullptr;
};

/// end (describe(outcome)), fault {kind, joint, tick, reaction} or null, cycles, overruns, missed_periods, telemetry_dropped, e_max_rad, rmse_rad, percent_error (worst
/// joint), wake_latency_us and compute_us {p50, p99, max}, minor_faults_in_loop, sched_policy,
/// end, and per joint its tracking metrics.
nlohmann::json summary_to_json(const LoopSummary& summary);

/// The tracking table (one row per joint) and the loop's statistics.
void print_summary(std::ostream& out, const LoopSummary& summary);

}  // namespace jointd
