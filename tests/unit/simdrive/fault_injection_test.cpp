// Each injected fault, and when it fires: lockstep by SYNC index from the NMT start, realtime by
// wall time from the NMT start.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::SizeIs;

class FaultInjection : public ::testing::Test, protected DriveHarness {
 protected:
  /// Powered on, operational, SYNC 0 .. SYNC count−1 run; returns the answers to each.
  std::vector<Frames> run_syncs(int count) {
    power_on();
    nmt(can::NmtCommand::start);
    std::vector<Frames> answers;
    for (int k = 0; k < count; ++k) answers.push_back(sync());
    return answers;
  }
};

TEST_F(FaultInjection, DriveFaultFiresAtSyncCeilOfAtOverPeriod) {
  faults.drive_faults.push_back({.at_s = 0.0045, .error_code = 0x4310});  // ⌈4.5⌉ = SYNC 5
  const auto answers = run_syncs(7);
  for (int k = 0; k < 5; ++k) EXPECT_THAT(answers[k], SizeIs(2)) << k;
  EXPECT_THAT(answers[5], Contains(frame(0x081, {0x10, 0x43, 0x09, 0, 0, 0, 0, 0})));  // temperature
  EXPECT_TRUE(is(*tpdo1_statusword(answers[5]), kFaultReactionActive));
  EXPECT_TRUE(is(*tpdo1_statusword(answers[6]), kFault));
}

TEST_F(FaultInjection, ATimeThatIsAWholeNumberOfPeriodsIsThatSync) {
  faults.drive_faults.push_back({.at_s = 4.001});  // 4.001 / 0.001 = 4001.0000000000005
  const auto answers = run_syncs(4002);
  EXPECT_THAT(answers[4000], SizeIs(2));
  EXPECT_THAT(answers[4001], SizeIs(3));  // TPDOs and the EMCY
}

TEST_F(FaultInjection, TheClockStartsAtTheFirstNmtStartAndCountsOnlyProcessedSyncs) {
  faults.drive_faults.push_back({.at_s = 0.002});
  power_on();
  for (int k = 0; k < 5; ++k) sync();  // pre-operational, before any start: not counted
  nmt(can::NmtCommand::start);
  sync();
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  nmt(can::NmtCommand::stop);
  sync();                       // ignored in stopped
  nmt(can::NmtCommand::start);  // a second start does not restart the clock
  sync();                       // SYNC 2
  EXPECT_EQ(drive().power_state(), PowerState::fault);
}

TEST_F(FaultInjection, DriveFaultInRealtimeFiresAtTheWallTimeBetweenSyncs) {
  timing.clock = PlantClock::realtime;
  faults.drive_faults.push_back({.at_s = 0.0025});
  power_on();
  nmt(can::NmtCommand::start);
  EXPECT_EQ(drive().next_deadline(), now + 2500us);
  EXPECT_THAT(wait(2499us), IsEmpty());
  EXPECT_THAT(wait(1us), ElementsAre(frame(0x081, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().next_deadline(), now + sync_timeout());  // the fault reaction's end
}

TEST_F(FaultInjection, GoSilentStopsEveryAnswerButNotTheDrivesOwnSafety) {
  faults.go_silent_at_s.push_back(0.003);
  timing.heartbeat_ms = 10;
  power_on();
  sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
  nmt(can::NmtCommand::start);
  sync();  // SYNC 0
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    rpdo(cw, 100);
    sync();  // SYNCs 1..3; 0x0F latched at SYNC 3 is never applied: silent from SYNC 3 on
  }
  EXPECT_TRUE(drive().silent());
  EXPECT_THAT(sync(), IsEmpty());
  EXPECT_THAT(sdo_read(can::cia402::kStatusword), IsEmpty());
  EXPECT_THAT(nmt(can::NmtCommand::reset_node), IsEmpty());
  EXPECT_THAT(wait(1s), IsEmpty());  // no heartbeat, no EMCY
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(FaultInjection, SilentInOperationEnabledStillQuickStopsOnItsWatchdog) {
  faults.go_silent_at_s.push_back(0.010);
  enable();
  rpdo(0x0F, 300);
  for (int k = 4; k < 10; ++k) sync();
  ASSERT_EQ(drive().applied_torque_permille(), 300);
  EXPECT_THAT(sync(), IsEmpty());  // SYNC 10: silent; the SYNC is not processed
  EXPECT_THAT(wait(sync_timeout()), IsEmpty());
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
}

TEST_F(FaultInjection, MalformedTpdo1WithWrongDlcInPlaceOfTpdo1ForCountSyncs) {
  faults.malformed.push_back({.at_s = 0.002, .frame = MalformedFrame::tpdo1_wrong_dlc, .count = 2});
  const auto answers = run_syncs(5);
  EXPECT_THAT(answers[1], ElementsAre(frame(0x181, {0x70, 0x02, 0, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0})));
  for (const int k : {2, 3}) {
    EXPECT_THAT(answers[k], ElementsAre(frame(0x181, {0x70, 0x02, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0})));
  }
  EXPECT_EQ(answers[4][0].dlc, 8);
}

TEST_F(FaultInjection, NoAnswerForCountConsecutiveSyncs) {
  faults.malformed.push_back({.at_s = 0.002, .frame = MalformedFrame::no_answer, .count = 3});
  const auto answers = run_syncs(6);
  for (const int k : {2, 3, 4}) EXPECT_THAT(answers[k], IsEmpty()) << k;
  EXPECT_THAT(answers[1], SizeIs(2));
  EXPECT_THAT(answers[5], SizeIs(2));
  EXPECT_EQ(drive().counters().syncs_skipped, 3u);
}

TEST_F(FaultInjection, AWarningIsAnEmcyThenStatuswordBit7AndTheDriveKeepsItsState) {
  faults.warnings.push_back({.at_s = 0.002, .error_code = 0x4310});
  const auto answers = run_syncs(4);
  EXPECT_FALSE(*tpdo1_statusword(answers[1]) & 0x0080);
  // SYNC 2: the EMCY (temperature: error register 0x09), then the TPDOs with bit 7.
  EXPECT_THAT(answers[2], Contains(frame(0x081, {0x10, 0x43, 0x09, 0, 0, 0, 0, 0})));
  for (const int k : {2, 3}) {
    EXPECT_TRUE(*tpdo1_statusword(answers[k]) & 0x0080) << k;
    EXPECT_TRUE(is(*tpdo1_statusword(answers[k]), kSwitchOnDisabled)) << k;
  }
  EXPECT_THAT(answers[3], SizeIs(2));  // one EMCY, not repeated
}

TEST_F(FaultInjection, ALateAnswerSendsThatSyncsTpdosDelaySAfterIt) {
  faults.late_answers.push_back({.at_s = 0.002, .delay_s = 0.0007});
  const auto answers = run_syncs(3);
  EXPECT_THAT(answers[1], SizeIs(2));
  EXPECT_THAT(answers[2], IsEmpty());
  EXPECT_THAT(wait(699us), IsEmpty());
  EXPECT_THAT(wait(1us), SizeIs(2));  // TPDO1 and TPDO2 of SYNC 2
  EXPECT_THAT(sync(), SizeIs(2));     // SYNC 3 on time again
}

TEST_F(FaultInjection, MalformedUnsolicitedSdoResponseBesidesTheTpdos) {
  faults.malformed.push_back({.at_s = 0.0, .frame = MalformedFrame::unsolicited_sdo_response});
  const auto answers = run_syncs(2);
  EXPECT_THAT(answers[0], ElementsAre(frame(0x181, {0x70, 0x02, 0, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0}),
                                      frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x70, 0x02, 0, 0})));
  EXPECT_THAT(answers[1], SizeIs(2));
}

TEST_F(FaultInjection, MalformedTpdo1AnsweringForAnotherNode) {
  faults.malformed.push_back({.at_s = 0.0, .frame = MalformedFrame::foreign_node_tpdo1});
  const auto answers = run_syncs(2);
  EXPECT_THAT(answers[0], ElementsAre(frame(0x182, {0x70, 0x02, 0, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0})));
  EXPECT_EQ(answers[1][0].cob_id, 0x181);
}

TEST_F(FaultInjection, ForeignNodeOfNode127IsNode1) {
  settings.node_id = *can::NodeId::from(127);
  faults.malformed.push_back({.at_s = 0.0, .frame = MalformedFrame::foreign_node_tpdo1});
  power_on();
  nmt(can::NmtCommand::start, 127);
  EXPECT_EQ(sync().at(0).cob_id, 0x181);
}

TEST_F(FaultInjection, DropBootUpDropsTheFirstCountBootUps) {
  faults.boot_ups_to_drop = 2;
  EXPECT_THAT(power_on(), IsEmpty());
  EXPECT_EQ(drive().nmt_state(), can::NmtState::pre_operational);  // it boots all the same
  EXPECT_THAT(nmt(can::NmtCommand::reset_communication), IsEmpty());
  EXPECT_THAT(nmt(can::NmtCommand::reset_communication), ElementsAre(frame(0x701, {0x00})));
}

TEST_F(FaultInjection, DropEveryBootUp) {
  faults.boot_ups_to_drop = FaultPlan::kEveryBootUp;
  EXPECT_THAT(power_on(), IsEmpty());
  for (int i = 0; i < 10; ++i) EXPECT_THAT(nmt(can::NmtCommand::reset_node), IsEmpty());
}

TEST_F(FaultInjection, SdoAbortAnswersTheChosenObjectOnlyAndDoesNotWrite) {
  faults.sdo_aborts.push_back({.object = {0x6060, 0}, .code = can::SdoAbortCode::cannot_store_device_state});
  power_on();
  const Frame abort = frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x22, 0x00, 0x00, 0x08});
  EXPECT_THAT(sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10})), ElementsAre(abort));
  EXPECT_THAT(sdo_read(can::cia402::kModesOfOperation), ElementsAre(abort));
  EXPECT_THAT(sdo_read(can::cia402::kModesOfOperationDisplay),
              ElementsAre(frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0, 0, 0, 0})));
}

TEST_F(FaultInjection, RefuseFaultResetKeepsTheFaultThroughResetAndResetNode) {
  faults.drive_faults.push_back({.at_s = 0.0});
  faults.refuse_fault_reset = true;
  run_syncs(2);
  ASSERT_EQ(drive().power_state(), PowerState::fault);
  rpdo(0x00);
  sync();
  rpdo(0x80);
  EXPECT_THAT(sync(), SizeIs(2));  // no EMCY 0: not reset
  EXPECT_EQ(drive().power_state(), PowerState::fault);

  // Reset node: boot-up, then the fault is found again (EMCY) and the drive re-enters fault.
  EXPECT_THAT(nmt(can::NmtCommand::reset_node),
              ElementsAre(frame(0x701, {0x00}), frame(0x081, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().power_state(), PowerState::fault_reaction_active);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::fault);
}

TEST_F(FaultInjection, TheBusiestSyncFitsTheOutputBuffer) {
  // Communication lost and back, a fault and a stray frame due, and a fault reset waiting: all
  // six frames one SYNC can produce, in order.
  faults.drive_faults.push_back({.at_s = 0.004, .error_code = 0x2310});
  faults.malformed.push_back({.at_s = 0.004, .frame = MalformedFrame::unsolicited_sdo_response});
  enable();  // SYNCs 0..3
  wait(sync_timeout());
  wait(sync_timeout());
  ASSERT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  rpdo(0x80);
  EXPECT_THAT(sync(),
              ElementsAre(frame(0x081, {0x10, 0x23, 0x13, 0, 0, 0, 0, 0}),  // fault, comm. error
                          frame(0x181, {0x3F, 0x02, 0, 0, 0, 0, 0, 0}),     // fault reaction
                          frame(0x281, {0, 0, 0, 0, 10}), frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x3F, 0x02, 0, 0}),
                          frame(0x081, {0, 0, 0x03, 0, 0, 0, 0, 0}),  // SYNC back; fault remains
                          frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0})));   // fault reset
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
}

}  // namespace
}  // namespace jointd::simdrive::test
