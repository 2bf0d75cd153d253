// The drive's CiA 402 behaviour over the bus: the enable sequence with the statuswords of the
// TPDOs, quick stop, fault and fault reset with their EMCYs, and that torque acts only in
// operation enabled.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal/can/emcy.hpp"
#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

class SimDriveCia402 : public ::testing::Test, protected DriveHarness {
 protected:
  void start_with_cst() {
    power_on();
    sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
    nmt(can::NmtCommand::start);
  }
};

TEST_F(SimDriveCia402, EnableSequenceWithTheStatuswordsOfDesignMd) {
  start_with_cst();
  // SYNC 0: switch on disabled. TPDO1 = statusword 0x0270, position 0, torque 0; TPDO2 = velocity
  // 0, mode display 10.
  EXPECT_THAT(sync(), ElementsAre(frame(0x181, {0x70, 0x02, 0, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 10})));
  struct Step {
    std::uint16_t controlword;
    StatePattern expected;
    std::uint16_t statusword;
  };
  for (const Step& s : {Step{0x06, kReadyToSwitchOn, 0x0231},
                        {0x07, kSwitchedOn, 0x0233},
                        {0x0F, kOperationEnabled, 0x1237}}) {  // bit 12: follows the command
    rpdo(s.controlword);
    sync();  // applies the RPDO after sampling: the next SYNC reports it
    const auto statusword = tpdo1_statusword(sync());
    ASSERT_TRUE(statusword);
    EXPECT_EQ(*statusword, s.statusword);
    EXPECT_TRUE(is(*statusword, s.expected));
  }
}

TEST_F(SimDriveCia402, TheStatewordOfAnRpdoAppearsInTheTpdoOfTheNextSync) {
  start_with_cst();
  sync();
  rpdo(0x06);
  EXPECT_EQ(tpdo1_statusword(sync()), 0x0270);  // sampled before the RPDO is applied
  EXPECT_EQ(tpdo1_statusword(sync()), 0x0231);
}

TEST_F(SimDriveCia402, EnablingWithoutCstIsRefusedAndWarned) {
  power_on();
  nmt(can::NmtCommand::start);
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x0F}}) {
    rpdo(cw, 100);
    sync();
  }
  EXPECT_EQ(drive().power_state(), PowerState::switched_on);
  EXPECT_EQ(tpdo1_statusword(sync()), 0x0233 | statusword::kWarning);
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveCia402, TorqueActsOnlyInOperationEnabled) {
  start_with_cst();
  sync();
  for (const std::uint16_t cw : {std::uint16_t{0x00}, std::uint16_t{0x06}, std::uint16_t{0x07}}) {
    rpdo(cw, 1000);
    sync();
    EXPECT_EQ(drive().applied_torque_permille(), 0) << cw;
  }
  rpdo(0x0F, 1000);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 1000);
  rpdo(0x07, 1000);  // disable operation
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveCia402, SdoControlwordTakesEffectAtOnceButTorqueOnlyFromTheNextSync) {
  start_with_cst();
  sync();
  sdo_write(can::cia402::kTargetTorque, can::SdoData::of(std::int16_t{200}));
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    sdo_write(can::cia402::kControlword, can::SdoData::of(cw));
  }
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 200);
  // Leaving operation enabled removes the torque at once, not at the next SYNC.
  sdo_write(can::cia402::kControlword, can::SdoData::of(std::uint16_t{0x06}));
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveCia402, QuickStopRemovesTorqueReportsQuickStopActiveOnceThenSwitchOnDisabled) {
  enable();
  rpdo(0x0F, 800);
  sync();
  ASSERT_EQ(drive().applied_torque_permille(), 800);
  rpdo(0x02, 800);
  sync();  // applied after this SYNC's sample
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  EXPECT_EQ(drive().applied_torque_permille(), 0);

  const Frames reported = sync();
  ASSERT_TRUE(tpdo1_statusword(reported));
  EXPECT_EQ(*tpdo1_statusword(reported), 0x0217);
  EXPECT_TRUE(is(*tpdo1_statusword(reported), kQuickStopActive));
  EXPECT_EQ(process_data(reported[0]).torque_actual_permille, 0);

  rpdo(0x0F, 800);  // no way back from the quick stop
  EXPECT_TRUE(is(*tpdo1_statusword(sync()), kSwitchOnDisabled));
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveCia402, QuickStopWithoutSyncEndsAfterTheSyncTimeout) {
  enable();
  sdo_write(can::cia402::kControlword, can::SdoData::of(std::uint16_t{0x02}));
  ASSERT_EQ(drive().power_state(), PowerState::quick_stop_active);
  wait(sync_timeout() - 1ns);
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  wait(1ns);
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
}

TEST_F(SimDriveCia402, DriveFaultGoesToFaultWithEmcyAndRisingEdgeResetsIt) {
  faults.drive_faults.push_back({.at_s = 0.010, .error_code = 0x2310});
  enable();  // the fault fires at SYNC 10 after NMT start; enable() has used SYNCs 0..3
  rpdo(0x0F, 300);
  for (int k = 4; k < 10; ++k) sync();
  ASSERT_EQ(drive().applied_torque_permille(), 300);

  const Frames at_fault = sync();  // SYNC 10
  EXPECT_THAT(at_fault, ::testing::Contains(frame(0x081, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0})));
  EXPECT_TRUE(is(*tpdo1_statusword(at_fault), kFaultReactionActive));
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  EXPECT_EQ(drive().error_register(), 0x03);  // generic + current

  EXPECT_TRUE(is(*tpdo1_statusword(sync()), kFault));
  rpdo(0x0F, 300);  // nothing but a fault reset leaves fault
  sync();
  rpdo(0x80, 300);
  const Frames reset = sync();
  EXPECT_THAT(reset, ::testing::Contains(frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  EXPECT_EQ(drive().error_register(), 0);
  EXPECT_EQ(drive().applied_torque_permille(), 0);

  // Bit 7 held high, then the state machine works normally again (bit 7 is ignored outside fault).
  rpdo(0x86);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::ready_to_switch_on);
}

TEST_F(SimDriveCia402, FaultResetHeldHighBeforeTheFaultDoesNotReset) {
  faults.drive_faults.push_back({.at_s = 0.005});
  enable();
  rpdo(0x80);  // fault reset bit already high when the fault comes
  for (int k = 4; k < 8; ++k) sync();
  ASSERT_EQ(drive().power_state(), PowerState::fault);
  rpdo(0x80);
  sync();
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::fault);
  rpdo(0x00);
  sync();
  rpdo(0x80);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
}

TEST_F(SimDriveCia402, ResetNodeClearsAFault) {
  faults.drive_faults.push_back({.at_s = 0.0});
  enable();
  ASSERT_TRUE(drive().power_state() == PowerState::fault || drive().power_state() == PowerState::fault_reaction_active);
  EXPECT_THAT(nmt(can::NmtCommand::reset_node), ElementsAre(frame(0x701, {0x00})));
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  EXPECT_EQ(drive().error_register(), 0);
}

TEST_F(SimDriveCia402, AFaultWhileStoppedSendsNoEmcy) {
  timing.clock = PlantClock::realtime;  // so that the fault fires without SYNC
  faults.drive_faults.push_back({.at_s = 0.010});
  power_on();
  nmt(can::NmtCommand::start);
  nmt(can::NmtCommand::stop);
  EXPECT_EQ(drive().next_deadline(), now + 10ms);
  EXPECT_THAT(wait(10ms), IsEmpty());
  EXPECT_EQ(drive().power_state(), PowerState::fault_reaction_active);
  EXPECT_EQ(drive().error_register(), 0x03);
}

}  // namespace
}  // namespace jointd::simdrive::test
