#pragma once
// The loop's feedback budget on CAN: how long a tick waits after its SYNC for every drive's
// TPDOs. Fixed once, after the first enabling (whose cycles measure each drive's latency, SYNC on
// the wire → its last TPDO of the cycle) and before the first real-time tick, which only reads it.
//
//   configured (can.feedback_budget_s, or the mapping's bus time + can.drive_latency_s): used as
//     it is; a drive measured slower is named by the latency report (Cia402Arm::latency_report);
//   else: kLatencyMargin × the largest measured latency + kLatencyFixedPart, at most
//     kMaxShareOfPeriod of the period (the rest is the tick's compute and its RPDOs), and never
//     less than the budget of an assumed latency (BudgetRule::floor): a latency measured over the
//     few enabling cycles only raises the budget.
//
// Derived, a measured latency above kMaxShareOfPeriod of the period cannot fit: start-up is
// refused, naming the drive and the figure (on virtual buses, whose timing is not enforced, a
// warning). Start-up only (allocates, throws).

#include <chrono>
#include <optional>
#include <span>
#include <string>

namespace jointd {

/// The largest latency of one drive over the enabling cycles.
struct MeasuredLatency {
  std::string drive;  ///< "bus can0, node 1"
  std::chrono::nanoseconds max{0};
};

struct BudgetRule {
  std::chrono::nanoseconds period{1'000'000};
  /// The budget the config fixes, and the key that fixes it; nullopt: from the measurement.
  std::optional<std::chrono::nanoseconds> configured;
  std::string configured_by;
  /// Derived: at least this (the mapping's bus time + DaemonConfig's kAssumedDriveLatencyS).
  std::chrono::nanoseconds floor{0};
  /// Every bus is virtual (vcan): a latency that cannot fit warns instead of refusing.
  bool virtual_buses = false;
};

struct FeedbackBudget {
  std::chrono::nanoseconds budget{0};
  std::string how;                     ///< for the log: "derived from the measured drive latency ..."
  std::optional<std::string> warning;  ///< virtual buses: what a real bus would refuse
};

inline constexpr double kLatencyMargin = 1.5;
inline constexpr std::chrono::nanoseconds kLatencyFixedPart{100'000};
inline constexpr double kMaxShareOfPeriod = 0.75;

/// The budget by `rule` from the drives' measured latencies. Throws std::runtime_error when it is
/// derived and a latency cannot fit the period on a real bus.
FeedbackBudget fix_feedback_budget(const BudgetRule& rule, std::span<const MeasuredLatency> measured);

}  // namespace jointd
