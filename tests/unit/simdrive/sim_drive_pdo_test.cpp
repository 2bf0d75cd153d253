// The drive's PDOs as its mapping says: remapped by SDO in pre-operational (and only there),
// synchronous and event-driven TPDOs (every n-th SYNC, on change, event timer, inhibit time),
// synchronous and event-driven RPDOs, the stored mapping that reset communication restores, and
// the injected mapping refusal.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using can::SdoData;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

constexpr std::uint32_t kStatusword = 0x60410010;
constexpr std::uint32_t kTorqueActual = 0x60770010;
constexpr std::uint32_t kControlword = 0x60400010;
constexpr std::uint32_t kTargetTorque = 0x60710010;

class SimDrivePdo : public ::testing::Test, protected DriveHarness {
 protected:
  Frames write(std::uint16_t index, std::uint8_t sub, SdoData data) { return sdo_write({index, sub}, data); }
  /// CiA 301's procedure on PDO `communication` (0x1400+k or 0x1800+k), every step confirmed.
  void remap(std::uint16_t communication, std::uint16_t cob_id, std::vector<std::uint32_t> entries, std::uint8_t type,
             std::uint16_t inhibit_100us = 0, std::uint16_t timer_ms = 0) {
    const auto mapping = static_cast<std::uint16_t>(communication + 0x200);
    ASSERT_THAT(write(communication, 1, SdoData::of(std::uint32_t{0x80000000u | cob_id})),
                ElementsAre(write_ok(communication, 1)));
    ASSERT_THAT(write(mapping, 0, SdoData::of(std::uint8_t{0})), ElementsAre(write_ok(mapping, 0)));
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto sub = static_cast<std::uint8_t>(i + 1);
      ASSERT_THAT(write(mapping, sub, SdoData::of(entries[i])), ElementsAre(write_ok(mapping, sub)));
    }
    ASSERT_THAT(write(mapping, 0, SdoData::of(static_cast<std::uint8_t>(entries.size()))),
                ElementsAre(write_ok(mapping, 0)));
    ASSERT_THAT(write(communication, 2, SdoData::of(type)), ElementsAre(write_ok(communication, 2)));
    ASSERT_THAT(write(communication, 3, SdoData::of(inhibit_100us)), ElementsAre(write_ok(communication, 3)));
    ASSERT_THAT(write(communication, 5, SdoData::of(timer_ms)), ElementsAre(write_ok(communication, 5)));
    ASSERT_THAT(write(communication, 1, SdoData::of(std::uint32_t{cob_id})), ElementsAre(write_ok(communication, 1)));
  }
  void disable(std::uint16_t communication, std::uint16_t cob_id) {
    ASSERT_THAT(write(communication, 1, SdoData::of(std::uint32_t{0x80000000u | cob_id})),
                ElementsAre(write_ok(communication, 1)));
  }
};

TEST_F(SimDrivePdo, ARemappedTpdoCarriesItsObjectsEveryNthSync) {
  power_on();
  remap(0x1800, 0x181, {kStatusword, kTorqueActual}, 2);
  disable(0x1801, 0x281);
  nmt(can::NmtCommand::start);
  // The first SYNC after start sends, then every 2nd.
  EXPECT_THAT(sync(), ElementsAre(frame(0x181, {0x70, 0x02, 0x00, 0x00})));
  EXPECT_THAT(sync(), IsEmpty());
  EXPECT_THAT(sync(), ElementsAre(frame(0x181, {0x70, 0x02, 0x00, 0x00})));
}

TEST_F(SimDrivePdo, MappingChangesOutsidePreOperationalAreWrongDeviceState) {
  power_on();
  nmt(can::NmtCommand::start);
  EXPECT_THAT(write(0x1800, 1, SdoData::of(std::uint32_t{0x80000181})),
              ElementsAre(abort_frame(0x1800, 1, 0x08000022)));
  EXPECT_THAT(write(0x1A00, 0, SdoData::of(std::uint8_t{0})), ElementsAre(abort_frame(0x1A00, 0, 0x08000022)));
  // Reading is fine in any state.
  EXPECT_THAT(sdo_read({0x1A00, 0}), ElementsAre(frame(0x581, {0x4F, 0x00, 0x1A, 0x00, 3, 0, 0, 0})));
}

TEST_F(SimDrivePdo, TheProcedureIsEnforcedOverSdo) {
  power_on();
  EXPECT_THAT(write(0x1A00, 1, SdoData::of(kStatusword)),
              ElementsAre(abort_frame(0x1A00, 1, 0x06010000)));  // valid PDO
  EXPECT_THAT(write(0x1800, 1, SdoData::of(std::uint32_t{0x190})),
              ElementsAre(abort_frame(0x1800, 1, 0x06090030)));  // a valid PDO's COB-ID
  disable(0x1800, 0x181);
  EXPECT_THAT(write(0x1A00, 1, SdoData::of(kStatusword)),
              ElementsAre(abort_frame(0x1A00, 1, 0x06010000)));  // sub 0 ≠ 0
  write(0x1A00, 0, SdoData::of(std::uint8_t{0}));
  EXPECT_THAT(write(0x1A00, 1, SdoData::of(kControlword)),
              ElementsAre(abort_frame(0x1A00, 1, 0x06040041)));  // not TPDO-mappable
  EXPECT_THAT(write(0x1A00, 0, SdoData::of(std::uint8_t{9})), ElementsAre(abort_frame(0x1A00, 0, 0x06040042)));
}

TEST_F(SimDrivePdo, AnInjectedRefusalAbortsThatEntry) {
  faults.refused_mappings.push_back({.object = {0x6077, 0}, .code = can::SdoAbortCode::object_not_mappable});
  power_on();
  disable(0x1800, 0x181);
  write(0x1A00, 0, SdoData::of(std::uint8_t{0}));
  EXPECT_THAT(write(0x1A00, 1, SdoData::of(kTorqueActual)), ElementsAre(abort_frame(0x1A00, 1, 0x06040041)));
  EXPECT_THAT(write(0x1A00, 1, SdoData::of(kStatusword)), ElementsAre(write_ok(0x1A00, 1)));
}

TEST_F(SimDrivePdo, EventDrivenTpdosGoOutOnChangeAtStartAndOnTheEventTimer) {
  power_on();
  remap(0x1800, 0x181, {kStatusword}, 255, 0, 50);
  disable(0x1801, 0x281);
  // On entering operational: at once.
  EXPECT_THAT(nmt(can::NmtCommand::start), ElementsAre(frame(0x181, {0x70, 0x02})));
  EXPECT_THAT(sync(), IsEmpty());  // nothing changed
  // A change (shutdown by SDO): at once, not at a SYNC.
  EXPECT_THAT(sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{6})),
              ElementsAre(write_ok(0x6040, 0), frame(0x181, {0x31, 0x02})));
  EXPECT_THAT(wait(49ms), IsEmpty());
  EXPECT_EQ(drive().next_deadline(), now + 1ms);
  EXPECT_THAT(wait(1ms), ElementsAre(frame(0x181, {0x31, 0x02})));  // the event timer
}

TEST_F(SimDrivePdo, TheInhibitTimeHoldsAChangeBack) {
  power_on();
  remap(0x1800, 0x181, {kStatusword}, 254, 100, 0);  // 10 ms
  disable(0x1801, 0x281);
  nmt(can::NmtCommand::start);
  wait(2ms);
  EXPECT_THAT(sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{6})), ElementsAre(write_ok(0x6040, 0)));
  EXPECT_EQ(drive().next_deadline(), now + 8ms);
  EXPECT_THAT(wait(8ms), ElementsAre(frame(0x181, {0x31, 0x02})));
}

TEST_F(SimDrivePdo, AnEventDrivenRpdoActsOnReceiptASynchronousOneAtTheNextSync) {
  power_on();
  remap(0x1400, 0x201, {kControlword}, 255);
  remap(0x1401, 0x301, {kTargetTorque}, 1);
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  nmt(can::NmtCommand::start);
  sync();
  receive(frame(0x201, {0x06, 0x00}));
  EXPECT_EQ(drive().power_state(), PowerState::ready_to_switch_on);  // at once
  receive(frame(0x201, {0x0F, 0x00}));
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  receive(frame(0x301, {0xE8, 0x03}));  // 1000 ‰
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 1000);
  // The wrong length is counted and ignored.
  receive(frame(0x301, {0xE8, 0x03, 0x00}));
  EXPECT_EQ(drive().counters().rpdo_wrong_dlc, 1u);
  // A PDO that is not valid is not received: RPDO3 on its predefined COB-ID.
  receive(frame(0x401, {0x00, 0x00}));
  EXPECT_EQ(drive().counters().foreign, 1u);
}

TEST_F(SimDrivePdo, ResetCommunicationRestoresTheStoredMapping) {
  power_on();
  remap(0x1800, 0x181, {kStatusword}, 255);
  nmt(can::NmtCommand::reset_communication);
  EXPECT_THAT(sdo_read({0x1A00, 0}), ElementsAre(frame(0x581, {0x4F, 0x00, 0x1A, 0x00, 3, 0, 0, 0})));
  EXPECT_THAT(sdo_read({0x1800, 2}), ElementsAre(frame(0x581, {0x4F, 0x00, 0x18, 0x02, 1, 0, 0, 0})));
}

TEST_F(SimDrivePdo, TheAsShippedMappingIsEventDriven) {
  settings.profile = DriveProfile::as_shipped();
  power_on();
  EXPECT_THAT(sdo_read({0x1A00, 0}), ElementsAre(frame(0x581, {0x42, 0x00, 0x1A, 0x00, 2, 0, 0, 0})));
  EXPECT_THAT(sdo_read({0x1A01, 2}), ElementsAre(frame(0x581, {0x42, 0x01, 0x1A, 0x02, 0x10, 0x00, 0x77, 0x60})));
  EXPECT_THAT(sdo_read({0x1600, 0}), ElementsAre(frame(0x581, {0x42, 0x00, 0x16, 0x00, 1, 0, 0, 0})));
  // Operational: both TPDOs at once (no SYNC needed), statusword + position, velocity + torque.
  EXPECT_THAT(nmt(can::NmtCommand::start),
              ElementsAre(frame(0x181, {0x70 | 0x80, 0x02, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0, 0})));
  EXPECT_THAT(sync(), IsEmpty());
}

}  // namespace
}  // namespace jointd::simdrive::test
