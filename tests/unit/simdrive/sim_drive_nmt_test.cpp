// NMT: boot-up, state transitions, node 0, heartbeat, and what each NMT state lets through.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using can::NmtCommand;
using can::NmtState;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

class SimDriveNmt : public ::testing::Test, protected DriveHarness {};

TEST_F(SimDriveNmt, AnUnpoweredDriveIgnoresEverything) {
  SimDrive unpowered(settings, timing, faults);
  EXPECT_EQ(unpowered.nmt_state(), NmtState::boot_up);
  EXPECT_THAT(unpowered.on_frame(can::encode_nmt_all(NmtCommand::reset_node), now), IsEmpty());
  EXPECT_THAT(unpowered.on_time(now + 1s), IsEmpty());
  EXPECT_EQ(unpowered.nmt_state(), NmtState::boot_up);
  EXPECT_EQ(unpowered.next_deadline(), SimDrive::Time::max());
}

TEST_F(SimDriveNmt, PowerOnSendsBootUpAndEntersPreOperational) {
  EXPECT_THAT(power_on(), ElementsAre(frame(0x701, {0x00})));
  EXPECT_EQ(drive().nmt_state(), NmtState::pre_operational);
  EXPECT_TRUE(is(drive().statusword(), kSwitchOnDisabled));
}

TEST_F(SimDriveNmt, StartStopPreOperationalFollowTheCommands) {
  power_on();
  nmt(NmtCommand::start);
  EXPECT_EQ(drive().nmt_state(), NmtState::operational);
  nmt(NmtCommand::stop);
  EXPECT_EQ(drive().nmt_state(), NmtState::stopped);
  nmt(NmtCommand::start);
  EXPECT_EQ(drive().nmt_state(), NmtState::operational);
  nmt(NmtCommand::enter_pre_operational);
  EXPECT_EQ(drive().nmt_state(), NmtState::pre_operational);
  nmt(NmtCommand::stop);
  nmt(NmtCommand::enter_pre_operational);
  EXPECT_EQ(drive().nmt_state(), NmtState::pre_operational);
}

TEST_F(SimDriveNmt, ResetCommunicationAndResetNodeBootAgainFromEveryState) {
  power_on();
  for (const NmtCommand reset : {NmtCommand::reset_communication, NmtCommand::reset_node}) {
    for (const NmtCommand before : {NmtCommand::start, NmtCommand::stop, NmtCommand::enter_pre_operational}) {
      nmt(before);
      EXPECT_THAT(nmt(reset), ElementsAre(frame(0x701, {0x00})));
      EXPECT_EQ(drive().nmt_state(), NmtState::pre_operational);
    }
  }
}

TEST_F(SimDriveNmt, NodeZeroAddressesEveryNodeAndOtherNodesAreIgnored) {
  power_on();
  nmt(NmtCommand::start, 2);
  EXPECT_EQ(drive().nmt_state(), NmtState::pre_operational);
  nmt(NmtCommand::start, 0);
  EXPECT_EQ(drive().nmt_state(), NmtState::operational);
  EXPECT_THAT(nmt(NmtCommand::reset_communication, 0), ElementsAre(frame(0x701, {0x00})));
}

TEST_F(SimDriveNmt, ResetNodeAlsoResetsTheApplicationButResetCommunicationDoesNot) {
  enable();
  ASSERT_TRUE(is(drive().statusword(), kOperationEnabled));
  nmt(NmtCommand::reset_communication);
  // Leaving operational stopped the drive (quick stop), but the mode is kept.
  EXPECT_TRUE(is(drive().statusword(), kQuickStopActive));
  EXPECT_THAT(sdo_read(can::cia402::kModesOfOperation),
              ElementsAre(frame(0x581, {0x4F, 0x60, 0x60, 0x00, 10, 0, 0, 0})));

  nmt(NmtCommand::reset_node);
  EXPECT_TRUE(is(drive().statusword(), kSwitchOnDisabled));
  EXPECT_THAT(sdo_read(can::cia402::kModesOfOperation),
              ElementsAre(frame(0x581, {0x4F, 0x60, 0x60, 0x00, 0, 0, 0, 0})));
  EXPECT_THAT(sdo_read(can::cia402::kControlword), ElementsAre(frame(0x581, {0x4B, 0x40, 0x60, 0x00, 0, 0, 0, 0})));
}

TEST_F(SimDriveNmt, PdosOnlyInOperational) {
  power_on();
  sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
  // Pre-operational: SYNC gives no TPDOs, RPDOs are ignored (the state machine does not move).
  rpdo(0x06);
  EXPECT_THAT(sync(), IsEmpty());
  EXPECT_TRUE(is(drive().statusword(), kSwitchOnDisabled));

  nmt(NmtCommand::start);
  rpdo(0x06);
  EXPECT_EQ(sync().size(), 2u);  // TPDO1 + TPDO2
  EXPECT_TRUE(is(drive().statusword(), kReadyToSwitchOn));

  nmt(NmtCommand::stop);
  rpdo(0x07);
  EXPECT_THAT(sync(), IsEmpty());
  EXPECT_TRUE(is(drive().statusword(), kReadyToSwitchOn));
}

TEST_F(SimDriveNmt, SdoInPreOperationalAndOperationalButNotInStopped) {
  power_on();
  const Frame answer = frame(0x581, {0x43, 0x76, 0x60, 0x00, 0x10, 0x27, 0x00, 0x00});  // 10000 mN·m
  EXPECT_THAT(sdo_read(can::cia402::kMotorRatedTorque), ElementsAre(answer));
  nmt(NmtCommand::start);
  EXPECT_THAT(sdo_read(can::cia402::kMotorRatedTorque), ElementsAre(answer));
  nmt(NmtCommand::stop);
  EXPECT_THAT(sdo_read(can::cia402::kMotorRatedTorque), IsEmpty());
}

TEST_F(SimDriveNmt, LeavingOperationalWhileEnabledIsAQuickStop) {
  for (const NmtCommand leave : {NmtCommand::enter_pre_operational, NmtCommand::stop}) {
    enable();
    rpdo(0x0F, 500);
    sync();
    ASSERT_EQ(drive().applied_torque_permille(), 500);
    nmt(leave);
    EXPECT_EQ(drive().applied_torque_permille(), 0);
    EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
    wait(sync_timeout());
    EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  }
}

class SimDriveHeartbeat : public ::testing::Test, protected DriveHarness {
 protected:
  SimDriveHeartbeat() { timing.heartbeat_ms = 100; }
};

TEST_F(SimDriveHeartbeat, ProducedEveryPeriodWithTheNmtState) {
  power_on();
  EXPECT_EQ(drive().next_deadline(), now + 100ms);
  EXPECT_THAT(wait(99ms), IsEmpty());
  EXPECT_THAT(wait(1ms), ElementsAre(frame(0x701, {0x7F})));
  EXPECT_THAT(wait(100ms), ElementsAre(frame(0x701, {0x7F})));
}

TEST_F(SimDriveHeartbeat, SentAtOnceOnEveryNmtStateChange) {
  power_on();
  wait(30ms);
  EXPECT_THAT(nmt(NmtCommand::start), ElementsAre(frame(0x701, {0x05})));
  EXPECT_THAT(nmt(NmtCommand::start), IsEmpty());  // no change, no heartbeat
  EXPECT_THAT(wait(99ms), IsEmpty());              // the period restarted at the change
  EXPECT_THAT(wait(1ms), ElementsAre(frame(0x701, {0x05})));
  EXPECT_THAT(nmt(NmtCommand::stop), ElementsAre(frame(0x701, {0x04})));
  EXPECT_THAT(wait(100ms), ElementsAre(frame(0x701, {0x04})));  // also in stopped
  EXPECT_THAT(nmt(NmtCommand::enter_pre_operational), ElementsAre(frame(0x701, {0x7F})));
}

TEST_F(SimDriveHeartbeat, ObjectOneThousandSeventeenSetsThePeriodAndZeroTurnsItOff) {
  power_on();
  EXPECT_THAT(sdo_read({0x1017, 0}), ElementsAre(frame(0x581, {0x4B, 0x17, 0x10, 0x00, 100, 0, 0, 0})));
  EXPECT_THAT(sdo_write({0x1017, 0}, can::SdoData::of(std::uint16_t{250})),
              ElementsAre(frame(0x581, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0})));
  EXPECT_THAT(wait(249ms), IsEmpty());
  EXPECT_THAT(wait(1ms), ElementsAre(frame(0x701, {0x7F})));
  sdo_write({0x1017, 0}, can::SdoData::of(std::uint16_t{0}));
  EXPECT_EQ(drive().next_deadline(), SimDrive::Time::max());
  EXPECT_THAT(wait(10s), IsEmpty());
  EXPECT_THAT(nmt(NmtCommand::start), IsEmpty());
}

TEST_F(SimDriveHeartbeat, ResetCommunicationRestoresTheConfiguredPeriod) {
  power_on();
  sdo_write({0x1017, 0}, can::SdoData::of(std::uint16_t{0}));
  nmt(NmtCommand::reset_communication);
  EXPECT_THAT(sdo_read({0x1017, 0}), ElementsAre(frame(0x581, {0x4B, 0x17, 0x10, 0x00, 100, 0, 0, 0})));
  EXPECT_THAT(wait(100ms), ElementsAre(frame(0x701, {0x7F})));
}

TEST_F(SimDriveHeartbeat, ALateCallSendsOneHeartbeatNotABurst) {
  power_on();
  EXPECT_THAT(wait(1s), ElementsAre(frame(0x701, {0x7F})));
  EXPECT_EQ(drive().next_deadline(), now + 100ms);
}

}  // namespace
}  // namespace jointd::simdrive::test
