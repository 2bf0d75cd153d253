// The simulated drive's EDS (hal/simdrive/eds_writer.hpp): what jointd-simdrive --write-eds writes
// reads back with the EDS reader as the drive's own object dictionary, every entry with the keys
// CiA 306 gives it (a name, a DefaultValue), and jointd's default mapping passes the check against
// both profiles' EDS.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/eds.hpp"
#include "hal/can/eds_check.hpp"
#include "hal/simdrive/drive_profile.hpp"
#include "hal/simdrive/eds_writer.hpp"
#include "hal/simdrive/object_dictionary.hpp"

namespace jointd::simdrive {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

TEST(SimDriveEds, EveryObjectOfTheDictionaryIsInTheEdsWithItsSizeAccessAndMapping) {
  for (const DriveProfile& profile : {DriveProfile{}, DriveProfile::as_shipped()}) {
    const bool velocity_unit = profile.velocity_unit != 0;
    const can::Eds eds = can::parse_eds(write_eds(profile, {}), "sim.eds");
    for (std::uint32_t index = 0x1000; index <= 0x6FFF; ++index)
      for (unsigned sub = 0; sub <= 0xFE; ++sub) {
        const can::ObjectAddress a{static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub)};
        const Lookup l = find_object(a, velocity_unit);
        const can::EdsEntry* e = eds.find(a.index, a.sub_index);
        ASSERT_EQ(e != nullptr, l.info.has_value()) << std::hex << index << ":" << sub;
        if (!e) continue;
        EXPECT_EQ(can::data_type_bits(e->data_type), l.info->size_bytes * 8u) << e->section;
        EXPECT_EQ(e->pdo_mapping, l.info->rx_mappable || l.info->tx_mappable) << e->section;
        if (a == can::cia402::kMotorRatedTorque) continue;  // rw when the master must write it
        EXPECT_EQ(e->access == can::EdsAccess::rw, l.info->access == Access::read_write) << e->section;
      }
    EXPECT_EQ(eds.rx_pdos, can::kMaxPdos);
    EXPECT_EQ(eds.tx_pdos, can::kMaxPdos);
  }
}

TEST(SimDriveEds, TheRatedTorqueIsWritableOnlyWhereTheMasterMustWriteIt) {
  const can::Eds friendly = can::parse_eds(write_eds(DriveProfile{}, {}), "friendly.eds");
  const can::Eds shipped = can::parse_eds(write_eds(DriveProfile::as_shipped(), {}), "shipped.eds");
  EXPECT_EQ(friendly.find(0x6076, 0)->access, can::EdsAccess::ro);
  EXPECT_EQ(shipped.find(0x6076, 0)->access,
            DriveProfile::as_shipped().rated_torque_written_by_master ? can::EdsAccess::rw : can::EdsAccess::ro);
}

TEST(SimDriveEds, EveryEntryHasANameAndADefaultValue) {
  for (const DriveProfile& profile : {DriveProfile{}, DriveProfile::as_shipped()}) {
    const can::Eds eds = can::parse_eds(write_eds(profile, {}), "sim.eds");
    for (const can::EdsEntry& e : eds.entries) {
      EXPECT_FALSE(e.default_value.empty()) << e.section;
      EXPECT_NE(e.name, e.section) << e.section;
    }
    const can::NodeId n = *can::NodeId::from(3);
    // A RECORD's or ARRAY's sub 0 is its highest sub-index.
    EXPECT_EQ(can::default_number(eds.find(0x1018, 0)->default_value, n), 4u);
    EXPECT_EQ(can::default_number(eds.find(0x1016, 0)->default_value, n), 4u);
    EXPECT_EQ(can::default_number(eds.find(0x1800, 0)->default_value, n), 5u);
    EXPECT_EQ(can::default_number(eds.find(0x60C2, 0)->default_value, n), 2u);
    EXPECT_EQ(can::default_number(eds.find(0x1018, 4)->default_value, n), 3u);  // the serial number: the node-ID
    EXPECT_EQ(eds.find(0x6041, 0)->name, "Statusword");
    EXPECT_EQ(eds.find(0x1A00, 1)->name, "Mapped object 1");
  }
}

TEST(SimDriveEds, TheRatedTorquesDefaultIsTheNodesOrZeroWhereTheMasterMustWriteIt) {
  const can::NodeId n = *can::NodeId::from(1);
  const can::Eds friendly = can::parse_eds(write_eds(DriveProfile{}, {12345, 100}), "friendly.eds");
  const can::Eds shipped = can::parse_eds(write_eds(DriveProfile::as_shipped(), {12345, 100}), "shipped.eds");
  EXPECT_EQ(can::default_number(friendly.find(0x6076, 0)->default_value, n), 12345u);
  EXPECT_EQ(can::default_number(shipped.find(0x6076, 0)->default_value, n), 0u);
  EXPECT_EQ(can::default_number(friendly.find(0x1017, 0)->default_value, n), 100u);
  // So --check-config says, before the bus, that the drive as shipped needs drive.rated_torque_mnm.
  can::DriveSetup setup;
  EXPECT_THAT(can::check_against_eds(shipped, setup, {}).notes,
              Contains(HasSubstr("shipped.eds: [6076] 'Motor rated torque' has DefaultValue=0: a drive that still "
                                 "holds it is refused at start (motor rated torque 0); give drive.rated_torque_mnm")));
  EXPECT_THAT(can::check_against_eds(friendly, setup, {}).notes, Not(Contains(HasSubstr("[6076]"))));
}

TEST(SimDriveEds, JointdsDefaultMappingFitsBothProfiles) {
  can::DriveSetup setup;
  const can::EdsReview friendly =
      can::check_against_eds(can::parse_eds(write_eds(DriveProfile{}, {}), "friendly.eds"), setup, {});
  EXPECT_THAT(friendly.errors, IsEmpty());
  EXPECT_THAT(friendly.notes,
              ElementsAre("friendly.eds: no [1015] (0x1015:00): the drive keeps its EMCY inhibit time",
                          "friendly.eds: no [60A9] (0x60A9:00): 0x606C is taken in drive.velocity_unit"));
  const can::EdsReview shipped =
      can::check_against_eds(can::parse_eds(write_eds(DriveProfile::as_shipped(), {}), "shipped.eds"), setup, {});
  EXPECT_THAT(shipped.errors, IsEmpty());
}

TEST(SimDriveEds, TheDefaultMappingIsTheProfilesStoredOne) {
  const can::NodeId n = *can::NodeId::from(1);
  EXPECT_EQ(can::describe_eds_default_mapping(can::parse_eds(write_eds(DriveProfile{}, {}), "f.eds"), n),
            can::describe_mapping(can::default_mapping(n)));
}

}  // namespace
}  // namespace jointd::simdrive
