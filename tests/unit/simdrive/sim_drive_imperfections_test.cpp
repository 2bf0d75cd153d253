// A real bus's imperfections, each switched on by its DriveProfile key (docs/hil.md): skipped
// and repeated TPDOs, padding, event-only statusword, period-only heartbeat, the strict SYNC
// watchdog, ignored SYNCs after NMT start, late SDO and TPDO answers, 0x60C2:02 and 0x6076 that
// refuse writes, and a reboot mid-run.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using can::SdoData;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::Not;

class SimDriveImperfections : public ::testing::Test, protected DriveHarness {
 protected:
  static std::size_t count_on(const Frames& frames, std::uint16_t cob_id) {
    return static_cast<std::size_t>(
        std::count_if(frames.begin(), frames.end(), [&](const Frame& f) { return f.cob_id == cob_id; }));
  }
  /// Which of `syncs` SYNCs from now on got no TPDO1.
  std::vector<int> unanswered(int syncs) {
    std::vector<int> missing;
    for (int i = 0; i < syncs; ++i) {
      if (count_on(sync(), 0x181) == 0) missing.push_back(i);
    }
    return missing;
  }
};

TEST_F(SimDriveImperfections, SkipsTheSynchronousTpdosOfEveryNthSync) {
  settings.profile.skip_sync_every_n = 5;
  enable();  // SYNCs 1..4 after NMT start
  const Frames fifth = sync();
  EXPECT_EQ(count_on(fifth, 0x181), 0u);
  EXPECT_EQ(count_on(fifth, 0x281), 0u);                   // every synchronous TPDO of that SYNC
  EXPECT_THAT(unanswered(20), ElementsAre(4, 9, 14, 19));  // SYNCs 10, 15, 20, 25
  EXPECT_EQ(drive().counters().syncs_skipped, 5u);
  // A skipped SYNC is a SYNC all the same: the plant moves and the RPDO applies.
  rpdo(0x0F, 500);
  for (int i = 0; i < 5; ++i) sync();  // SYNC 30 is skipped and applies the torque
  EXPECT_EQ(drive().applied_torque_permille(), 500);
}

TEST_F(SimDriveImperfections, SkipsAtRandomWithTheGivenProbabilityAndSeed) {
  settings.profile.skip_sync_probability = 0.1;
  enable();
  const std::vector<int> first = unanswered(10000);
  // Binomial(10000, 0.1): mean 1000, σ = 30.
  EXPECT_GT(first.size(), 880u);
  EXPECT_LT(first.size(), 1120u);
  EXPECT_GE(drive().counters().syncs_skipped, first.size());  // and those of enable()'s SYNCs

  enable();  // the same seed: the same SYNCs
  EXPECT_EQ(unanswered(10000), first);
  settings.profile.random_seed = 2;
  enable();
  EXPECT_NE(unanswered(10000), first);
}

TEST_F(SimDriveImperfections, SendsTpdo1OfEveryNthSyncTwice) {
  settings.profile.duplicate_tpdo_every_n = 4;
  enable();  // SYNC 4 has been answered twice
  EXPECT_EQ(drive().counters().tpdos_duplicated, 1u);
  for (int k = 5; k <= 8; ++k) {
    const Frames answer = sync();
    EXPECT_EQ(count_on(answer, 0x181), k == 8 ? 2u : 1u) << k;
    EXPECT_EQ(count_on(answer, 0x281), 1u) << k;
    if (k == 8) {
      EXPECT_EQ(answer[0], answer[1]);
    }
  }
}

TEST_F(SimDriveImperfections, PadsEveryTpdoToDlc8) {
  enable();
  const Frames plain = sync();
  settings.profile.pad_tpdos = true;
  enable();
  const Frames padded = sync();
  ASSERT_EQ(plain.size(), padded.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(padded[i].dlc, 8) << i;
    EXPECT_TRUE(std::equal(plain[i].data.begin(), plain[i].data.begin() + plain[i].dlc, padded[i].data.begin()));
    EXPECT_TRUE(std::all_of(padded[i].data.begin() + plain[i].dlc, padded[i].data.end(),
                            [](std::uint8_t b) { return b == 0; }));
  }
  EXPECT_EQ(plain[1].dlc, 5);  // TPDO2: 0x606C + 0x6061, padded from 5 bytes
}

TEST_F(SimDriveImperfections, AnEventOnlyStatuswordGoesOutOnAChangeNeverOnEnteringOperational) {
  settings.profile.tpdos = {};
  settings.profile.tpdos[0] = {
      .valid = true, .transmission_type = 255, .count = 1, .objects = {can::MappedObject{0x6041, 0, 16}}};
  for (const bool on_start : {true, false}) {
    settings.profile.event_tpdos_on_start = on_start;
    power_on();
    sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
    EXPECT_EQ(count_on(nmt(can::NmtCommand::start), 0x181), on_start ? 1u : 0u) << on_start;
    EXPECT_THAT(wait(1s), IsEmpty());  // no change, no timer: nothing
    rpdo(0x06);
    const Frames changed = sync();  // shutdown applied at the SYNC: ready to switch on
    ASSERT_EQ(changed.size(), 1u) << on_start;
    ASSERT_EQ(changed[0].cob_id, 0x181);
    EXPECT_TRUE(is(static_cast<std::uint16_t>(changed[0].data[0] | changed[0].data[1] << 8), kReadyToSwitchOn));
  }
}

TEST_F(SimDriveImperfections, TheHeartbeatOnlyOnItsPeriod) {
  timing.heartbeat_ms = 100;
  for (const bool on_change : {true, false}) {
    settings.profile.heartbeat_on_state_change = on_change;
    power_on();
    wait(30ms);
    EXPECT_EQ(count_on(nmt(can::NmtCommand::start), 0x701), on_change ? 1u : 0u);
    if (!on_change) {
      EXPECT_THAT(wait(70ms - 1ns), IsEmpty());
      EXPECT_THAT(wait(1ns), ElementsAre(frame(0x701, {0x05})));  // on the boot's period
    }
  }
}

class StrictSyncWatchdog : public SimDriveImperfections {
 protected:
  /// 0x1006 = 1 ms written, operational, one SYNC seen.
  void start_watching() {
    settings.profile.strict_sync_watchdog = true;
    power_on();
    sdo_write({0x1006, 0}, SdoData::of(std::uint32_t{1000}));
    nmt(can::NmtCommand::start);
    sync();
  }
};

TEST_F(StrictSyncWatchdog, NoSyncFor1Point5CyclePeriodsIsEmcy8100AndPreOperational) {
  start_watching();
  EXPECT_EQ(drive().next_deadline(), now + 1500us);
  EXPECT_THAT(wait(1500us - 1ns), IsEmpty());
  EXPECT_THAT(wait(1ns), ElementsAre(frame(0x081, {0x00, 0x81, 0x11, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().nmt_state(), can::NmtState::pre_operational);
  EXPECT_THAT(wait(1s), IsEmpty());  // once per loss
  // SYNC back: the error is reset (CANopenNode); the node stays pre-operational, so no TPDO.
  EXPECT_THAT(sync(), ElementsAre(frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().error_register(), 0);
}

TEST_F(StrictSyncWatchdog, OrAFaultWhenThatIsItsErrorBehaviour) {
  settings.profile.sync_error_behaviour = SyncErrorBehaviour::fault;
  start_watching();
  EXPECT_THAT(wait(1500us), ElementsAre(frame(0x081, {0x00, 0x81, 0x11, 0, 0, 0, 0, 0})));
  EXPECT_THAT(sync(), Not(Contains(frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0}))));  // a fault stays
  EXPECT_EQ(drive().power_state(), PowerState::fault);
  EXPECT_EQ(drive().nmt_state(), can::NmtState::operational);
}

TEST_F(StrictSyncWatchdog, SyncsOnTimeKeepItQuietAndWithout1006ItNeverFires) {
  start_watching();
  for (int i = 0; i < 100; ++i) {
    EXPECT_THAT(wait(1400us), IsEmpty());
    receive(can::encode_sync());
  }
  EXPECT_EQ(drive().nmt_state(), can::NmtState::operational);

  power_on();  // 0x1006 is 0 after the reset
  nmt(can::NmtCommand::start);
  sync();
  EXPECT_THAT(wait(10s), IsEmpty());
}

TEST_F(SimDriveImperfections, IgnoresSyncsForAWhileAfterNmtStart) {
  settings.profile.ignore_syncs_after_start_s = 0.010;
  power_on();
  nmt(can::NmtCommand::start);
  for (int i = 1; i < 10; ++i) EXPECT_THAT(sync(), IsEmpty()) << i;
  EXPECT_EQ(count_on(sync(), 0x181), 1u);  // 10 ms after the start
  EXPECT_EQ(drive().counters().syncs_ignored, 9u);
}

TEST_F(SimDriveImperfections, AnswersSdoRequestsLate) {
  settings.profile.sdo_answer_delay_s = 0.005;
  power_on();
  EXPECT_THAT(sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10})), IsEmpty());
  EXPECT_EQ(drive().next_deadline(), now + 5ms);
  EXPECT_THAT(wait(5ms - 1ns), IsEmpty());
  EXPECT_THAT(wait(1ns), ElementsAre(write_ok(0x6060, 0)));
  // The write itself took effect at once.
  EXPECT_THAT(sdo_read(can::cia402::kModesOfOperationDisplay), IsEmpty());
  const Frames read = wait(5ms);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].data[4], 10);
}

TEST_F(SimDriveImperfections, AnswersSyncsAtItsNextInternalCycle) {
  settings.profile.sync_answer_delay_min_s = 0.0003;
  settings.profile.sync_answer_delay_max_s = 0.001;
  enable();
  wait(2ms);  // the enabling SYNCs' answers are out
  for (int i = 0; i < 200; ++i) {
    EXPECT_THAT(sync(), IsEmpty());
    const SimDrive::Time sync_at = now;
    const SimDrive::Time due = drive().next_deadline();
    EXPECT_GE(due - sync_at, 300us);
    EXPECT_LE(due - sync_at, 1ms);
    const Frames answer = wait(due - now);
    EXPECT_EQ(count_on(answer, 0x181), 1u);
    EXPECT_EQ(count_on(answer, 0x281), 1u);
    now = sync_at;  // the next SYNC one period after this one
  }
}

TEST_F(SimDriveImperfections, InterpolationExponentReadOnlyOrOnlyMinus3) {
  const can::ObjectAddress exponent{0x60C2, 2};
  settings.profile.interpolation_exponent = InterpolationExponent::read_only;
  power_on();
  EXPECT_THAT(sdo_write(exponent, SdoData::of(std::int8_t{-3})), ElementsAre(abort_frame(0x60C2, 2, 0x06010002)));
  EXPECT_THAT(sdo_write({0x60C2, 1}, SdoData::of(std::uint8_t{1})), ElementsAre(write_ok(0x60C2, 1)));

  settings.profile.interpolation_exponent = InterpolationExponent::only_minus_3;
  power_on();
  EXPECT_THAT(sdo_write(exponent, SdoData::of(std::int8_t{-4})), ElementsAre(abort_frame(0x60C2, 2, 0x06090030)));
  EXPECT_THAT(sdo_write(exponent, SdoData::of(std::int8_t{-3})), ElementsAre(write_ok(0x60C2, 2)));
}

TEST_F(SimDriveImperfections, RatedTorqueIsReadOnlyUnlessTheMasterMustWriteIt) {
  power_on();
  EXPECT_THAT(sdo_write(can::cia402::kMotorRatedTorque, SdoData::of(std::uint32_t{10000})),
              ElementsAre(abort_frame(0x6076, 0, 0x06010002)));
}

TEST_F(SimDriveImperfections, ARebootMidRunSendsBootUpAndComesBackPreOperationalAsStored) {
  faults.reboot_at_s = {0.010};
  power_on();
  sdo_write({0x1800, 2}, SdoData::of(std::uint8_t{2}));  // TPDO1 every 2nd SYNC, not as stored
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  nmt(can::NmtCommand::start);
  sync();
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    rpdo(cw, 300);
    sync();
  }
  for (int k = 4; k < 10; ++k) sync();
  ASSERT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_THAT(sync(), ElementsAre(frame(0x701, {0x00})));  // SYNC 10: the boot-up, nothing else
  EXPECT_EQ(drive().nmt_state(), can::NmtState::pre_operational);
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  EXPECT_EQ(drive().pdo_parameters().tpdos()[0].transmission_type, 1);
  EXPECT_EQ(drive().counters().reboots, 1u);
  EXPECT_THAT(sync(), IsEmpty());  // pre-operational: no PDO
}

}  // namespace
}  // namespace jointd::simdrive::test
