#include "hal/can/pdo_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <utility>
#include <vector>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;
namespace po = pdo_object;

const NodeId kNode1 = *NodeId::from(1);
const NodeId kNode5 = *NodeId::from(5);

PdoLayout layout_of(std::uint16_t cob_id, std::initializer_list<MappedObject> objects,
                    std::uint8_t transmission_type = kTransmissionEverySync) {
  PdoLayout l{.cob_id = cob_id, .transmission_type = transmission_type};
  for (const MappedObject& o : objects) EXPECT_TRUE(l.add(o));
  return l;
}

TEST(MappedObject, EntryIsIndexSubIndexBitsAsCiA301HoldsIt) {
  EXPECT_EQ(po::kStatusword.entry(), 0x60410010u);
  EXPECT_EQ(po::kPositionActual.entry(), 0x60640020u);
  EXPECT_EQ(po::kModesOfOperationDisplay.entry(), 0x60610008u);
  EXPECT_EQ(MappedObject::from_entry(0x606C0020u), po::kVelocityActual);
  EXPECT_EQ(MappedObject::from_entry(0x12345608u), (MappedObject{0x1234, 0x56, 8}));
}

// The default layouts give docs/design.md's frames, byte for byte.
TEST(PdoMap, DefaultRpdo1IsControlwordThenTargetTorque) {
  const Frame f = pack_pdo(default_rpdo1(kNode1), {.controlword = 0x000F, .target_torque_permille = -100});
  EXPECT_EQ(f, frame(0x201, {0x0F, 0x00, 0x9C, 0xFF}));
}

TEST(PdoMap, DefaultTpdo1IsStatuswordPositionTorque) {
  const Frame f = pack_pdo(default_tpdo1(kNode1),
                           {.statusword = 0x0637, .position_actual_inc = -2, .torque_actual_permille = 1000});
  EXPECT_EQ(f, frame(0x181, {0x37, 0x06, 0xFE, 0xFF, 0xFF, 0xFF, 0xE8, 0x03}));
}

TEST(PdoMap, DefaultTpdo2IsVelocityThenModeDisplay) {
  const Frame f = pack_pdo(default_tpdo2(kNode5), {.velocity_actual = 0x7FFFFFFF, .modes_of_operation_display = -3});
  EXPECT_EQ(f, frame(0x285, {0xFF, 0xFF, 0xFF, 0x7F, 0xFD}));
}

TEST(PdoMap, UnpackReadsOnlyTheMappedFieldsAndSaysWhich) {
  ProcessData d{.velocity_actual = 42, .torque_actual_permille = 7};
  const Decoded<ProcessFields> r = unpack_pdo(layout_of(0x1A1, {po::kPositionActual, po::kStatusword}),
                                              frame(0x1A1, {0x10, 0x00, 0x00, 0x80, 0x27, 0x16}), d);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, ProcessField::position_actual | ProcessField::statusword);
  EXPECT_EQ(d.position_actual_inc, std::numeric_limits<std::int32_t>::min() + 0x10);
  EXPECT_EQ(d.statusword, 0x1627);
  EXPECT_EQ(d.velocity_actual, 42);  // not in this PDO: untouched
  EXPECT_EQ(d.torque_actual_permille, 7);
}

// Drives map objects jointd does not know (digital inputs, following error...): their bytes are
// skipped, not taken for the next object.
TEST(PdoMap, UnknownObjectsAreSkippedOnReadAndZeroOnWrite) {
  const PdoLayout l =
      layout_of(0x381, {{0x60FD, 0, 32}, po::kStatusword, {0x2000, 1, 8}, po::kModesOfOperationDisplay});
  EXPECT_EQ(l.dlc(), 8);
  ProcessData d;
  const Decoded<ProcessFields> r = unpack_pdo(l, frame(0x381, {0xAA, 0xBB, 0xCC, 0xDD, 0x37, 0x12, 0xEE, 0x0A}), d);
  ASSERT_TRUE(r);
  EXPECT_EQ(d.statusword, 0x1237);
  EXPECT_EQ(d.modes_of_operation_display, 10);
  EXPECT_EQ(pack_pdo(l, d), frame(0x381, {0, 0, 0, 0, 0x37, 0x12, 0, 0x0A}));
}

// The entry-wise packing both sides share (the simulated drive reads any object of its dictionary):
// each entry its low bits / 8 bytes of the raw value, little-endian, from byte 0.
TEST(PdoEntries, PackTakesEachEntrysLowBytesInOrder) {
  const std::array<MappedObject, 4> entries{{{0x2000, 1, 8}, {0x60FD, 0, 32}, po::kStatusword, {0x0005, 0, 8}}};
  FrameData data{};
  const std::uint8_t used = pack_entries(entries, data, [](const MappedObject& o) noexcept -> std::uint32_t {
    if (o.index == 0x2000) return 0x1234AB;  // only the low byte fits an 8-bit entry
    if (o.index == 0x60FD) return 0xDDCCBBAA;
    if (o == po::kStatusword) return 0xFFFF0637;
    return 0x7E;
  });
  EXPECT_EQ(used, 8);
  EXPECT_EQ(data, (FrameData{0xAB, 0xAA, 0xBB, 0xCC, 0xDD, 0x37, 0x06, 0x7E}));
}

TEST(PdoEntries, UnpackGivesEachEntryItsBytesZeroExtended) {
  const std::array<MappedObject, 3> entries{{po::kTargetTorque, {0x2001, 2, 8}, {0x60FE, 1, 32}}};
  std::vector<std::pair<MappedObject, std::uint32_t>> seen;
  unpack_entries(entries, FrameData{0x9C, 0xFF, 0x80, 0x01, 0x02, 0x03, 0x84, 0x55},
                 [&](const MappedObject& o, std::uint32_t raw) noexcept { seen.emplace_back(o, raw); });
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], std::make_pair(po::kTargetTorque, 0xFF9Cu));  // −100 as the drive's i16 bits
  EXPECT_EQ(seen[1], std::make_pair(MappedObject{0x2001, 2, 8}, 0x80u));
  EXPECT_EQ(seen[2], std::make_pair(MappedObject{0x60FE, 1, 32}, 0x84030201u));
}

// Past byte 8 an entry is left out, with those after it, on both sides (check_layout refuses it).
TEST(PdoEntries, AnEntryPastTheEighthByteIsLeftOut) {
  const std::array<MappedObject, 3> entries{{po::kPositionActual, po::kVelocityActual, po::kStatusword}};
  FrameData data{};
  EXPECT_EQ(pack_entries(entries, data, [](const MappedObject&) noexcept { return 0x01020304u; }), 8);
  EXPECT_EQ(data, (FrameData{0x04, 0x03, 0x02, 0x01, 0x04, 0x03, 0x02, 0x01}));
  int visited = 0;
  unpack_entries(entries, data, [&](const MappedObject&, std::uint32_t) noexcept { ++visited; });
  EXPECT_EQ(visited, 2);
}

TEST(PdoMap, WrongLengthOrCobIdIsNotThisPdo) {
  ProcessData d{.statusword = 0x0027};
  const PdoLayout l = default_tpdo1(kNode1);
  EXPECT_EQ(unpack_pdo(l, frame(0x181, {0, 0, 0, 0, 0, 0, 0}), d).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(unpack_pdo(l, frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0}), d).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(d.statusword, 0x0027);  // a frame that is not this PDO changes nothing
}

TEST(PdoMap, RoundTripsEveryField) {
  PdoMapping m;
  m.rpdos[0] = layout_of(0x301, {po::kTargetTorque});
  m.rpdos[1] = layout_of(0x401, {po::kControlword}, kTransmissionEventProfile);
  m.rpdo_count = 2;
  m.tpdos[0] = layout_of(0x1A1, {po::kPositionActual, po::kVelocityActual});
  m.tpdos[1] = layout_of(0x2A1, {po::kStatusword, po::kTorqueActual, po::kModesOfOperationDisplay}, 255);
  m.tpdo_count = 2;
  ASSERT_EQ(check_mapping(m), std::nullopt);
  const ProcessData sent{.controlword = 0x001F,
                         .target_torque_permille = -32768,
                         .statusword = 0x1637,
                         .position_actual_inc = 123456789,
                         .velocity_actual = -98765,
                         .torque_actual_permille = 32767,
                         .modes_of_operation_display = 10};
  ProcessData got;
  for (const PdoLayout& l : m.rx()) ASSERT_TRUE(unpack_pdo(l, pack_pdo(l, sent), got));
  for (const PdoLayout& l : m.tx()) ASSERT_TRUE(unpack_pdo(l, pack_pdo(l, sent), got));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(m.tx_fields(), ProcessField::statusword | ProcessField::position_actual | ProcessField::velocity_actual |
                               ProcessField::torque_actual | ProcessField::modes_of_operation_display);
}

TEST(PdoMap, DefaultMappingIsValidAndCarriesEverything) {
  const PdoMapping m = default_mapping(kNode5);
  EXPECT_EQ(check_mapping(m), std::nullopt);
  EXPECT_EQ(m.rx().size(), 1u);
  EXPECT_EQ(m.tx().size(), 2u);
  EXPECT_EQ(m.tpdos[1].cob_id, 0x285);
  EXPECT_TRUE(m.tpdos[0].maps(0x6064));
  EXPECT_FALSE(m.tpdos[0].maps(0x606C));
}

// The compact mapping (docs/drives.md): its four frames, byte for byte, on node 5's COB-IDs.
TEST(PdoMap, CompactRpdo1IsTargetTorqueAloneEverySync) {
  const PdoMapping m = compact_mapping(kNode5);
  EXPECT_EQ(m.rpdos[0].transmission_type, kTransmissionEverySync);
  EXPECT_EQ(pack_pdo(m.rpdos[0], {.controlword = 0x000F, .target_torque_permille = -100}), frame(0x205, {0x9C, 0xFF}));
}

TEST(PdoMap, CompactRpdo2IsTheControlwordOnChange) {
  const PdoMapping m = compact_mapping(kNode5);
  EXPECT_EQ(m.rpdos[1].transmission_type, kTransmissionEventProfile);
  EXPECT_EQ(pack_pdo(m.rpdos[1], {.controlword = 0x000F, .target_torque_permille = -100}), frame(0x305, {0x0F, 0x00}));
}

TEST(PdoMap, CompactTpdo1IsPositionThenVelocityEverySync) {
  const PdoMapping m = compact_mapping(kNode5);
  EXPECT_EQ(m.tpdos[0].transmission_type, kTransmissionEverySync);
  EXPECT_EQ(pack_pdo(m.tpdos[0], {.statusword = 0x0637, .position_actual_inc = -2, .velocity_actual = 0x01020304}),
            frame(0x185, {0xFE, 0xFF, 0xFF, 0xFF, 0x04, 0x03, 0x02, 0x01}));
}

TEST(PdoMap, CompactTpdo2IsTheStatuswordOnChange) {
  const PdoMapping m = compact_mapping(kNode5);
  EXPECT_EQ(m.tpdos[1].transmission_type, kTransmissionEventProfile);
  EXPECT_EQ(pack_pdo(m.tpdos[1], {.statusword = 0x1637, .position_actual_inc = -2}), frame(0x285, {0x37, 0x16}));
}

TEST(PdoMap, CompactMappingIsValidAndLeavesOutTorqueActualAndTheModeDisplay) {
  const PdoMapping m = compact_mapping(kNode1);
  EXPECT_EQ(check_mapping(m), std::nullopt);
  EXPECT_EQ(m.rx().size(), 2u);
  EXPECT_EQ(m.tx().size(), 2u);
  EXPECT_EQ(m.tx_fields(), ProcessField::statusword | ProcessField::position_actual | ProcessField::velocity_actual);
  EXPECT_TRUE(is_synchronous(m.tpdos[0]));
  EXPECT_FALSE(is_synchronous(m.tpdos[1]));
}

TEST(PdoMapChecks, RefuseWhatADriveCannotCarry) {
  EXPECT_NE(check_layout(layout_of(0x181, {{0x6041, 0, 24}})), std::nullopt);  // not whole bytes
  EXPECT_NE(check_layout(layout_of(0x181, {{0x6064, 0, 16}})), std::nullopt);  // wrong width
  EXPECT_NE(check_layout(layout_of(0x181, {po::kPositionActual, po::kVelocityActual, po::kStatusword})),
            std::nullopt);                                                                      // 80 bits
  EXPECT_NE(check_layout(layout_of(0x181, {po::kStatusword, po::kStatusword})), std::nullopt);  // twice
  EXPECT_NE(check_layout(layout_of(0x081, {po::kStatusword})), std::nullopt);                   // COB-ID
  EXPECT_NE(check_layout(layout_of(0x181, {po::kStatusword}, 0)), std::nullopt);                // acyclic
  EXPECT_NE(check_layout(layout_of(0x181, {po::kStatusword}, 250)), std::nullopt);              // reserved
  EXPECT_NE(check_layout(PdoLayout{.cob_id = 0x181}), std::nullopt);                            // empty
  EXPECT_EQ(check_layout(layout_of(0x181, {po::kStatusword}, 240)), std::nullopt);
  EXPECT_EQ(check_layout(layout_of(0x181, {po::kStatusword}, 254)), std::nullopt);
}

TEST(PdoMapChecks, AnRpdoCarriesOnlyWhatJointdWrites) {
  const auto e = check_rpdo_layout(layout_of(0x201, {po::kControlword, {0x60FF, 0, 32}}));
  ASSERT_NE(e, std::nullopt);
  EXPECT_NE(e->find("0x60FF:00"), std::string::npos) << *e;
}

TEST(PdoMapChecks, TheMappingMustCarryStatuswordPositionControlwordAndTorque) {
  PdoMapping m = default_mapping(kNode1);
  m.tpdos[0] = layout_of(0x181, {po::kTorqueActual});
  const auto e = check_mapping(m);
  ASSERT_NE(e, std::nullopt);
  EXPECT_NE(e->find("statusword"), std::string::npos) << *e;

  m = default_mapping(kNode1);
  m.rpdos[0] = layout_of(0x201, {po::kControlword});
  EXPECT_NE(check_mapping(m), std::nullopt);

  m = default_mapping(kNode1);
  m.tpdos[1].cob_id = m.tpdos[0].cob_id;  // velocity PDO on TPDO1's COB-ID
  EXPECT_NE(check_mapping(m), std::nullopt);

  m = default_mapping(kNode1);
  m.tpdos[1] = layout_of(0x281, {po::kStatusword});  // statusword in two TPDOs
  EXPECT_NE(check_mapping(m), std::nullopt);

  m = default_mapping(kNode1);
  m.tpdo_count = 1;  // velocity left out: the master estimates it
  EXPECT_EQ(check_mapping(m), std::nullopt);
}

TEST(PdoLayout, HoldsAtMostEightEntries) {
  PdoLayout l{.cob_id = 0x181};
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(l.add({0x2000, static_cast<std::uint8_t>(i), 8}));
  EXPECT_FALSE(l.add({0x2000, 8, 8}));
  EXPECT_EQ(l.dlc(), 8);
}

}  // namespace
}  // namespace jointd::can
