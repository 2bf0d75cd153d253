// The PDO communication and mapping parameters: CiA 301's procedure to change a mapping and the
// abort codes CANopenNode answers when it is not followed.

#include <gtest/gtest.h>

#include "hal/simdrive/pdo_parameters.hpp"

namespace jointd::simdrive {
namespace {

using can::SdoAbortCode;
using can::SdoData;

const can::NodeId kNode = *can::NodeId::from(5);

class PdoParametersTest : public ::testing::Test {
 protected:
  PdoParameters pdos{kNode, DriveProfile::friendly_rpdos(), DriveProfile::friendly_tpdos()};

  std::optional<SdoAbortCode> write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    return pdos.write({index, sub}, SdoData::of_raw(value, size), false);
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) { return pdos.read({index, sub}); }
};

TEST_F(PdoParametersTest, TheStoredMappingIsThereWithThePredefinedCobIds) {
  EXPECT_EQ(read(0x1400, 0), 5u);
  EXPECT_EQ(read(0x1400, 1), 0x205u);
  EXPECT_EQ(read(0x1400, 2), 1u);
  EXPECT_EQ(read(0x1600, 0), 2u);
  EXPECT_EQ(read(0x1600, 1), 0x60400010u);
  EXPECT_EQ(read(0x1600, 2), 0x60710010u);
  EXPECT_EQ(read(0x1800, 1), 0x185u);
  EXPECT_EQ(read(0x1A00, 0), 3u);
  EXPECT_EQ(read(0x1A00, 2), 0x60640020u);
  EXPECT_EQ(read(0x1801, 1), 0x285u);
  EXPECT_EQ(read(0x1A01, 1), 0x606C0020u);
  EXPECT_EQ(read(0x1A01, 2), 0x60610008u);
  // Not valid: bit 31 set, on the predefined COB-IDs.
  EXPECT_EQ(read(0x1401, 1), 0x80000305u);
  EXPECT_EQ(read(0x1403, 1), 0x80000505u);
  EXPECT_EQ(read(0x1802, 1), 0x80000385u);
  EXPECT_EQ(read(0x1803, 1), 0x80000485u);
  EXPECT_EQ(read(0x1A03, 0), 0u);
}

TEST_F(PdoParametersTest, CiA301sProcedureRemapsAPdo) {
  EXPECT_EQ(write(0x1801, 1, 0x80000285, 4), std::nullopt);  // (1) not valid
  EXPECT_EQ(write(0x1A01, 0, 0, 1), std::nullopt);           // (2) no entries
  EXPECT_EQ(write(0x1A01, 1, 0x60410010, 4), std::nullopt);  // (3) the entries
  EXPECT_EQ(write(0x1A01, 2, 0x60770010, 4), std::nullopt);
  EXPECT_EQ(write(0x1A01, 0, 2, 1), std::nullopt);  // (4) the count
  EXPECT_EQ(write(0x1801, 2, 255, 1), std::nullopt);
  EXPECT_EQ(write(0x1801, 3, 10, 2), std::nullopt);  // inhibit only while not valid
  EXPECT_EQ(write(0x1801, 5, 50, 2), std::nullopt);
  EXPECT_EQ(write(0x1801, 1, 0x00000285, 4), std::nullopt);  // (5) valid
  const PdoParameter& p = pdos.tpdos()[1];
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.count, 2);
  EXPECT_EQ(p.length_bytes(), 4);
  EXPECT_EQ(p.transmission_type, 255);
  EXPECT_EQ(p.inhibit_100us, 10);
  EXPECT_EQ(p.event_timer_ms, 50);
  pdos.restore();
  EXPECT_EQ(read(0x1A01, 1), 0x606C0020u);
  EXPECT_EQ(read(0x1801, 2), 1u);
}

TEST_F(PdoParametersTest, MappingAValidPdoIsUnsupportedAccess) {
  EXPECT_EQ(write(0x1A00, 0, 0, 1), SdoAbortCode::unsupported_access);
  EXPECT_EQ(write(0x1A00, 1, 0x60410010, 4), SdoAbortCode::unsupported_access);
  EXPECT_EQ(write(0x1600, 0, 0, 1), SdoAbortCode::unsupported_access);
  EXPECT_EQ(read(0x1A00, 0), 3u);
}

TEST_F(PdoParametersTest, AnEntryWhileSub0IsNotZeroIsUnsupportedAccess) {
  ASSERT_EQ(write(0x1800, 1, 0x80000185, 4), std::nullopt);
  EXPECT_EQ(write(0x1A00, 1, 0x60410010, 4), SdoAbortCode::unsupported_access);
  EXPECT_EQ(read(0x1A00, 1), 0x60410010u);
}

TEST_F(PdoParametersTest, UnmappableAndTooLongMappingsAreRefused) {
  ASSERT_EQ(write(0x1800, 1, 0x80000185, 4), std::nullopt);
  ASSERT_EQ(write(0x1A00, 0, 0, 1), std::nullopt);
  // Not an object, not TPDO-mappable, the wrong width, a dummy in a TPDO.
  EXPECT_EQ(write(0x1A00, 1, 0x20000010, 4), SdoAbortCode::object_not_mappable);
  EXPECT_EQ(write(0x1A00, 1, 0x60400010, 4), SdoAbortCode::object_not_mappable);
  EXPECT_EQ(write(0x1A00, 1, 0x60410020, 4), SdoAbortCode::object_not_mappable);
  EXPECT_EQ(write(0x1A00, 1, 0x00060010, 4), SdoAbortCode::object_not_mappable);
  EXPECT_EQ(write(0x1A00, 1, 0x10080000, 4), SdoAbortCode::object_not_mappable);
  // 9 entries; 3 × 32 bits = 96 bits > 64.
  EXPECT_EQ(write(0x1A00, 0, 9, 1), SdoAbortCode::pdo_length_exceeded);
  for (std::uint8_t sub = 1; sub <= 3; ++sub) {
    ASSERT_EQ(write(0x1A00, sub, 0x60640020, 4), std::nullopt);
  }
  EXPECT_EQ(write(0x1A00, 0, 3, 1), SdoAbortCode::pdo_length_exceeded);
  EXPECT_EQ(write(0x1A00, 0, 2, 1), std::nullopt);
  // An RPDO takes dummy entries and the RPDO-mappable objects only.
  ASSERT_EQ(write(0x1400, 1, 0x80000205, 4), std::nullopt);
  ASSERT_EQ(write(0x1600, 0, 0, 1), std::nullopt);
  EXPECT_EQ(write(0x1600, 1, 0x00060010, 4), std::nullopt);
  EXPECT_EQ(write(0x1600, 2, 0x60410010, 4), SdoAbortCode::object_not_mappable);
  EXPECT_EQ(write(0x1600, 2, 0x60720010, 4), std::nullopt);
}

TEST_F(PdoParametersTest, CobIdRules) {
  // A valid PDO's CAN-ID cannot change; bits 11..29 must be 0.
  EXPECT_EQ(write(0x1800, 1, 0x00000190, 4), SdoAbortCode::invalid_value);
  EXPECT_EQ(write(0x1800, 1, 0x00000185, 4), std::nullopt);  // the same: fine
  EXPECT_EQ(write(0x1800, 1, 0x80000985, 4), SdoAbortCode::invalid_value);
  ASSERT_EQ(write(0x1800, 1, 0x80000185, 4), std::nullopt);
  EXPECT_EQ(write(0x1800, 1, 0x00000190, 4), std::nullopt);  // not valid → valid, new ID
  // A restricted CAN-ID; an empty mapping cannot become valid.
  ASSERT_EQ(write(0x1800, 1, 0x80000190, 4), std::nullopt);
  EXPECT_EQ(write(0x1800, 1, 0x00000605, 4), SdoAbortCode::invalid_value);
  EXPECT_EQ(write(0x1802, 1, 0x00000385, 4), SdoAbortCode::invalid_value);
  // The inhibit time of a valid PDO is fixed; transmission types 241..253 do not exist.
  EXPECT_EQ(write(0x1801, 3, 5, 2), SdoAbortCode::invalid_value);
  EXPECT_EQ(write(0x1801, 2, 241, 1), SdoAbortCode::invalid_value);
  EXPECT_EQ(write(0x1801, 2, 253, 1), SdoAbortCode::invalid_value);
  EXPECT_EQ(write(0x1801, 2, 254, 1), std::nullopt);
  EXPECT_EQ(write(0x1401, 2, 240, 1), std::nullopt);
}

}  // namespace
}  // namespace jointd::simdrive
