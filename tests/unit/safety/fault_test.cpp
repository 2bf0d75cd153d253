#include "safety/fault.hpp"

#include <gtest/gtest.h>

#include <set>

namespace jointd {
namespace {

TEST(Fault, EveryKindHasAUniqueNameThatParsesBack) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    EXPECT_TRUE(names.insert(to_string(kind)).second) << to_string(kind);
    EXPECT_EQ(fault_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_FALSE(fault_kind_from_string("following-error"));
  for (FaultReaction r : {FaultReaction::quick_stop, FaultReaction::disable, FaultReaction::controlled_stop})
    EXPECT_EQ(fault_reaction_from_string(to_string(r)), r);
  EXPECT_FALSE(fault_reaction_from_string("brake"));
}

TEST(Fault, ExitCodesGroupTheFaults) {
  EXPECT_EQ(exit_code(FaultKind::stop_requested), kExitOk);
  EXPECT_EQ(exit_code(FaultKind::overrun), kExitOverrunFault);
  for (FaultKind k : {FaultKind::drive_fault, FaultKind::drive_left_operation, FaultKind::drive_not_following})
    EXPECT_EQ(exit_code(k), kExitDriveFault);
  for (FaultKind k : {FaultKind::feedback_lost, FaultKind::feedback_stale, FaultKind::heartbeat_lost, FaultKind::bus_off,
                      FaultKind::bus_error_passive, FaultKind::tx_queue_full, FaultKind::controller_overflow})
    EXPECT_EQ(exit_code(k), kExitBusFault);
  for (FaultKind k : {FaultKind::position_limit, FaultKind::velocity_limit, FaultKind::following_error,
                      FaultKind::command_not_finite})
    EXPECT_EQ(exit_code(k), kExitLimitFault);
}

TEST(Fault, ControlledStopOnlyWhereFeedbackAndCommandsStillWork) {
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    const ExitCode e = exit_code(kind);
    EXPECT_EQ(allows_controlled_stop(kind), e != kExitBusFault && e != kExitDriveFault) << to_string(kind);
    // The defaults never ask for what is impossible.
    if (!allows_controlled_stop(kind)) {
      EXPECT_NE(default_reaction(kind), FaultReaction::controlled_stop);
    }
  }
}

TEST(FaultSettings, StartsFromTheDefaultTable) {
  const FaultSettings f;
  EXPECT_EQ(f.reaction(FaultKind::stop_requested), FaultReaction::controlled_stop);
  EXPECT_EQ(f.reaction(FaultKind::drive_fault), FaultReaction::disable);
  EXPECT_EQ(f.reaction(FaultKind::drive_not_following), FaultReaction::quick_stop);
  EXPECT_EQ(f.reaction(FaultKind::feedback_lost), FaultReaction::quick_stop);
  EXPECT_EQ(f.reaction(FaultKind::following_error), FaultReaction::controlled_stop);
  EXPECT_EQ(f.auto_retries, 0u);
  EXPECT_EQ(f.stale_feedback_ticks, 0u);
}

}  // namespace
}  // namespace jointd
