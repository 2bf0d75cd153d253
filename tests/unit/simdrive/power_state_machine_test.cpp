// The CiA 402 state machine on its own: every transition, the exact statusword of every state
// (checked against docs/design.md's mask/value table), and what no command can do.

#include "hal/simdrive/power_state_machine.hpp"

#include <gtest/gtest.h>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

constexpr bool kCst = true;
constexpr bool kResetAllowed = true;

class PowerStateMachineTest : public ::testing::Test {
 protected:
  PowerStateMachineTest() {
    psm.reset();
    psm.finish_initialisation(false);
  }
  void command(std::uint16_t cw, bool cst = kCst) { psm.on_controlword(cw, cst, kResetAllowed); }
  void to_operation_enabled() {
    command(0x06);
    command(0x07);
    command(0x0F);
    ASSERT_EQ(psm.state(), PowerState::operation_enabled);
  }
  PowerStateMachine psm;
};

TEST_F(PowerStateMachineTest, EveryStatewordMatchesTheDesignTableAndHasTheDocumentedValue) {
  PowerStateMachine fresh;
  fresh.reset();
  EXPECT_EQ(fresh.statusword(), 0x0000);
  EXPECT_TRUE(is(fresh.statusword(), kNotReadyToSwitchOn));

  EXPECT_EQ(psm.statusword(), 0x0270);
  EXPECT_TRUE(is(psm.statusword(), kSwitchOnDisabled));
  command(0x06);
  EXPECT_EQ(psm.statusword(), 0x0231);
  EXPECT_TRUE(is(psm.statusword(), kReadyToSwitchOn));
  command(0x07);
  EXPECT_EQ(psm.statusword(), 0x0233);
  EXPECT_TRUE(is(psm.statusword(), kSwitchedOn));
  command(0x0F);
  EXPECT_EQ(psm.statusword(), 0x0237);
  EXPECT_TRUE(is(psm.statusword(), kOperationEnabled));
  command(0x02);
  EXPECT_EQ(psm.statusword(), 0x0217);
  EXPECT_TRUE(is(psm.statusword(), kQuickStopActive));
  psm.raise_fault();
  EXPECT_EQ(psm.statusword(), 0x023F);
  EXPECT_TRUE(is(psm.statusword(), kFaultReactionActive));
  psm.complete_transition();
  EXPECT_EQ(psm.statusword(), 0x0238);
  EXPECT_TRUE(is(psm.statusword(), kFault));
}

TEST_F(PowerStateMachineTest, EachStatewordMatchesOnlyItsOwnState) {
  const StatePattern all[] = {kNotReadyToSwitchOn, kSwitchOnDisabled, kReadyToSwitchOn,     kSwitchedOn,
                              kOperationEnabled,   kQuickStopActive,  kFaultReactionActive, kFault};
  const std::uint16_t values[] = {0x0000, 0x0270, 0x0231, 0x0233, 0x0237, 0x0217, 0x023F, 0x0238};
  for (std::size_t v = 0; v < std::size(values); ++v) {
    for (std::size_t p = 0; p < std::size(all); ++p) {
      EXPECT_EQ(is(values[v], all[p]), v == p) << v << " " << p;
    }
  }
}

TEST_F(PowerStateMachineTest, EnableOperationDirectlyFromReadyToSwitchOn) {
  command(0x06);
  command(0x0F);
  EXPECT_EQ(psm.state(), PowerState::operation_enabled);
}

TEST_F(PowerStateMachineTest, EnableOperationFromSwitchOnDisabledDoesNothing) {
  command(0x0F);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);
  command(0x07);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);
}

TEST_F(PowerStateMachineTest, EnablingWithoutCstStopsAtSwitchedOnWithTheWarningBit) {
  command(0x06, !kCst);
  command(0x0F, !kCst);
  EXPECT_EQ(psm.state(), PowerState::switched_on);
  EXPECT_EQ(psm.statusword(), 0x0233 | statusword::kWarning);
  EXPECT_TRUE(is(psm.statusword(), kSwitchedOn));
  command(0x07, !kCst);
  EXPECT_EQ(psm.statusword(), 0x0233);
  command(0x0F, kCst);
  EXPECT_EQ(psm.state(), PowerState::operation_enabled);
}

TEST_F(PowerStateMachineTest, DisableOperationShutdownAndDisableVoltageStepBack) {
  to_operation_enabled();
  command(0x07);
  EXPECT_EQ(psm.state(), PowerState::switched_on);  // 5
  command(0x06);
  EXPECT_EQ(psm.state(), PowerState::ready_to_switch_on);  // 6
  command(0x00);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 7

  to_operation_enabled();
  command(0x06);
  EXPECT_EQ(psm.state(), PowerState::ready_to_switch_on);  // 8
  to_operation_enabled();
  command(0x00);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 9
  command(0x06);
  command(0x07);
  command(0x0D);                                           // bit 1 = 0: disable voltage whatever the other bits
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 10
}

TEST_F(PowerStateMachineTest, QuickStopFromOperationEnabledGoesThroughQuickStopActive) {
  to_operation_enabled();
  command(0x02);
  EXPECT_EQ(psm.state(), PowerState::quick_stop_active);  // 11
  EXPECT_FALSE(psm.operation_enabled());
  command(0x0F);  // option code 2: no way back to operation enabled
  EXPECT_EQ(psm.state(), PowerState::quick_stop_active);
  psm.complete_transition();
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 12
}

TEST_F(PowerStateMachineTest, DisableVoltageCutsAQuickStopShort) {
  to_operation_enabled();
  command(0x02);
  command(0x00);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);
}

TEST_F(PowerStateMachineTest, QuickStopBelowOperationEnabledDisablesAtOnce) {
  command(0x06);
  command(0x02);
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 7
  command(0x06);
  command(0x07);
  command(0x0B);                                           // bit 2 = 0 with bits 0, 1, 3 set is still quick stop
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 10
}

TEST_F(PowerStateMachineTest, FaultResetActsOnlyOnARisingEdgeOfBit7) {
  psm.raise_fault();
  command(0x80);  // bit 7 set while in fault reaction: no effect, and the edge is used up
  psm.complete_transition();
  ASSERT_EQ(psm.state(), PowerState::fault);
  command(0x80);  // still high: no edge
  EXPECT_EQ(psm.state(), PowerState::fault);
  command(0x0F);  // other commands are ignored in fault
  EXPECT_EQ(psm.state(), PowerState::fault);
  command(0x8F);                                           // rising edge
  EXPECT_EQ(psm.state(), PowerState::switch_on_disabled);  // 15, and not further
}

TEST_F(PowerStateMachineTest, FaultResetRefusedKeepsTheFault) {
  psm.raise_fault();
  psm.complete_transition();
  psm.on_controlword(0x00, kCst, !kResetAllowed);
  psm.on_controlword(0x80, kCst, !kResetAllowed);
  EXPECT_EQ(psm.state(), PowerState::fault);
}

TEST_F(PowerStateMachineTest, AFaultFromAnyStateGoesThroughFaultReactionActive) {
  for (const std::uint16_t cw : std::initializer_list<std::uint16_t>{0x00, 0x06, 0x07, 0x0F}) {
    psm.reset();
    psm.finish_initialisation(false);
    command(0x06);
    command(0x07);
    command(cw);
    psm.raise_fault();
    EXPECT_EQ(psm.state(), PowerState::fault_reaction_active);
    command(0x80);
    EXPECT_EQ(psm.state(), PowerState::fault_reaction_active);  // nothing leaves it early
    psm.raise_fault();
    psm.complete_transition();
    EXPECT_EQ(psm.state(), PowerState::fault);
  }
}

TEST_F(PowerStateMachineTest, InitialisationWithAFaultPresentEntersTheFaultReaction) {
  psm.reset();
  EXPECT_EQ(psm.state(), PowerState::not_ready_to_switch_on);
  command(0x06);
  EXPECT_EQ(psm.state(), PowerState::not_ready_to_switch_on);
  psm.finish_initialisation(true);
  EXPECT_EQ(psm.state(), PowerState::fault_reaction_active);
}

}  // namespace
}  // namespace jointd::simdrive::test
