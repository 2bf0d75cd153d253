// Reading back a commissioned drive against a scripted drive as it ships, over a socketpair: the
// identity and the mapping it holds, the SDO reads in order (golden frames), and each object a
// drive answers with another value than was written, named.
#include "hal/can/drive_readback.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal/can/drive_commissioning.hpp"
#include "scripted_dictionary.hpp"

namespace jointd::can {
namespace {

using test::DictionaryBus;
using test::ScriptedDictionary;
using ::testing::ElementsAre;

const NodeId kNode = *NodeId::from(1);

Frame r(std::uint16_t index, std::uint8_t sub) { return encode_sdo_read_request(kNode, {index, sub}); }

class ReadBack : public ::testing::Test {
 protected:
  // Commissions the drive as it ships with the default mapping, then reads it back.
  DriveReadBack commission_and_read_back(ScriptedDictionary drive) {
    bus_.emplace(std::vector{std::move(drive)});
    master_sdo_.emplace(*bus_);
    SdoClient& sdo = master_sdo_->sdo;
    (void)commission_drive(sdo, setup_, CommissioningSettings{});
    {
      const auto lock = bus_->lock();
      requests_before_ = bus_->drive(0).sdo_requests.size();
    }
    return read_back(sdo, setup_);
  }
  std::vector<Frame> read_back_requests() {
    const auto lock = bus_->lock();
    const auto& all = bus_->drive(0).sdo_requests;
    return {all.begin() + static_cast<std::ptrdiff_t>(requests_before_), all.end()};
  }

  DriveSetup setup_;
  std::optional<DictionaryBus> bus_;
  std::optional<test::MasterSdo> master_sdo_;
  std::size_t requests_before_ = 0;
};

TEST_F(ReadBack, ADriveThatHoldsWhatWasWrittenShowsTheMappingAndItsIdentity) {
  const DriveReadBack held = commission_and_read_back(ScriptedDictionary::as_shipped(kNode));
  EXPECT_TRUE(held.differences.empty()) << held.differences.front();
  EXPECT_EQ(held.mapping, setup_.mapping);
  EXPECT_EQ(describe_identity(held),
            "vendor-ID 0x0000029C, product code 0x00001234, revision number absent, serial number absent");
  // 0x1018:01..04, then per PDO used: COB-ID, transmission type, count, entries.
  EXPECT_EQ(read_back_requests(),
            (std::vector<Frame>{r(0x1018, 1), r(0x1018, 2), r(0x1018, 3), r(0x1018, 4), r(0x1400, 1),
                                r(0x1400, 2), r(0x1600, 0), r(0x1600, 1), r(0x1600, 2), r(0x1800, 1),
                                r(0x1800, 2), r(0x1A00, 0), r(0x1A00, 1), r(0x1A00, 2), r(0x1A00, 3),
                                r(0x1801, 1), r(0x1801, 2), r(0x1A01, 0), r(0x1A01, 1), r(0x1A01, 2)}));
}

TEST_F(ReadBack, AnEntryTheDriveAnswersDifferentlyIsNamedWithBothValues) {
  ScriptedDictionary drive = ScriptedDictionary::as_shipped(kNode);
  // Acknowledges 0x1A00:02 = 0x60640020 (position actual) and keeps torque actual there.
  drive.read_overrides[ScriptedDictionary::key({0x1A00, 2})] = SdoData::of(std::uint32_t{0x60770010});
  const DriveReadBack held = commission_and_read_back(std::move(drive));
  EXPECT_THAT(held.differences,
              ElementsAre("0x1A00:02 reads 0x60770010 (0x6077:00/16), written 0x60640020 (0x6064:00/32)"));
  EXPECT_EQ(held.mapping.tpdos[0].objects[1], (MappedObject{0x6077, 0, 16}));
}

TEST_F(ReadBack, ACountTransmissionTypeOrCobIdTheDriveDidNotTakeIsNamed) {
  ScriptedDictionary drive = ScriptedDictionary::as_shipped(kNode);
  drive.read_overrides[ScriptedDictionary::key({0x1A01, 0})] = SdoData::of(std::uint8_t{1});
  drive.read_overrides[ScriptedDictionary::key({0x1801, 2})] = SdoData::of(std::uint8_t{255});
  drive.read_overrides[ScriptedDictionary::key({0x1400, 1})] = SdoData::of(std::uint32_t{0x80000201});
  const DriveReadBack held = commission_and_read_back(std::move(drive));
  EXPECT_THAT(held.differences, ElementsAre("0x1400:01 (COB-ID) reads 0x80000201 (not valid), written 0x00000201",
                                            "0x1801:02 (transmission type) reads 255, written 1",
                                            "0x1A01:00 (entries) reads 1, written 2"));
  EXPECT_EQ(held.mapping.tpdos[1].count, 1);
}

TEST_F(ReadBack, AnIdentityWithoutTheOptionalSubsNotesThemAndAnUnreadableOne) {
  ScriptedDictionary drive = ScriptedDictionary::as_shipped(kNode);
  drive.set({0x1018, 3}, SdoData::of(std::uint32_t{0x00010002}), false);
  drive.set({0x1018, 4}, SdoData::of(std::uint32_t{0x12345678}), false);
  drive.silent_objects.insert(ScriptedDictionary::key({0x1018, 2}));
  const DriveReadBack held = commission_and_read_back(std::move(drive));
  EXPECT_EQ(describe_identity(held),
            "vendor-ID 0x0000029C, product code not read (no valid answer), revision number "
            "0x00010002, serial number 0x12345678");
  EXPECT_TRUE(held.differences.empty());
}

}  // namespace
}  // namespace jointd::can
