#include "safety/fault.hpp"

#include <array>

namespace jointd {

namespace {

struct FaultRow {
  FaultKind kind;
  std::string_view name;
  bool controlled_stop_possible;
  FaultReaction default_reaction;
};

// Indexed by FaultKind.
constexpr std::array<FaultRow, kFaultKindCount> kFaults{{
    {FaultKind::stop_requested, "stop_requested", true, FaultReaction::controlled_stop},
    {FaultKind::emergency_stop, "emergency_stop", true, FaultReaction::quick_stop},
    {FaultKind::feedback_lost, "feedback_lost", false, FaultReaction::quick_stop},
    {FaultKind::feedback_stale, "feedback_stale", false, FaultReaction::quick_stop},
    {FaultKind::drive_fault, "drive_fault", false, FaultReaction::disable},
    {FaultKind::drive_left_operation, "drive_left_operation", false, FaultReaction::disable},
    {FaultKind::drive_not_following, "drive_not_following", false, FaultReaction::quick_stop},
    {FaultKind::heartbeat_lost, "heartbeat_lost", false, FaultReaction::quick_stop},
    {FaultKind::bus_off, "bus_off", false, FaultReaction::quick_stop},
    {FaultKind::bus_error_passive, "bus_error_passive", false, FaultReaction::quick_stop},
    {FaultKind::tx_queue_full, "tx_queue_full", false, FaultReaction::quick_stop},
    {FaultKind::controller_overflow, "controller_overflow", false, FaultReaction::quick_stop},
    {FaultKind::overrun, "overrun", true, FaultReaction::quick_stop},
    {FaultKind::position_limit, "position_limit", true, FaultReaction::controlled_stop},
    {FaultKind::velocity_limit, "velocity_limit", true, FaultReaction::quick_stop},
    {FaultKind::following_error, "following_error", true, FaultReaction::controlled_stop},
    {FaultKind::command_not_finite, "command_not_finite", true, FaultReaction::controlled_stop},
    {FaultKind::drive_rebooted, "drive_rebooted", false, FaultReaction::disable},
}};

constexpr bool rows_in_order() {
  for (std::size_t i = 0; i < kFaults.size(); ++i)
    if (static_cast<std::size_t>(kFaults[i].kind) != i) return false;
  return true;
}
static_assert(rows_in_order(), "kFaults must be indexed by FaultKind");

const FaultRow& row(FaultKind kind) noexcept { return kFaults[static_cast<std::size_t>(kind)]; }

}  // namespace

std::string_view to_string(FaultKind kind) noexcept { return row(kind).name; }

std::string_view to_string(FaultReaction reaction) noexcept {
  return kFaultReactionNames[static_cast<std::size_t>(reaction)];
}

std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept {
  for (const FaultRow& r : kFaults)
    if (r.name == name) return r.kind;
  return std::nullopt;
}

std::optional<FaultReaction> fault_reaction_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFaultReactionNames.size(); ++i)
    if (kFaultReactionNames[i] == name) return static_cast<FaultReaction>(i);
  return std::nullopt;
}

bool allows_controlled_stop(FaultKind kind) noexcept { return row(kind).controlled_stop_possible; }

FaultReaction default_reaction(FaultKind kind) noexcept { return row(kind).default_reaction; }

}  // namespace jointd
