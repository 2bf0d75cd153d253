// hal/can/pdo.hpp, the fixed default-mapping codec, is retired in favour of pdo_map.hpp (the master
// packs and unpacks by the configured layouts); it stays while jointd-simdrive still uses it. Until
// then its frames must be pdo_map's default layouts' frames, byte for byte, both ways: the
// simulated drive and the master speak the same default mapping. pdo_map_test.cpp has the golden
// bytes.
#include "hal/can/pdo.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "frame_testing.hpp"
#include "hal/can/pdo_map.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode1 = *NodeId::from(1);

TEST(LegacyPdo, EncodesWhatTheDefaultLayoutsPack) {
  for (const NodeId n : {kNode1, *NodeId::from(42), *NodeId::from(127)}) {
    for (const std::int16_t torque : {std::int16_t{-32768}, std::int16_t{-100}, std::int16_t{0}, std::int16_t{32767}}) {
      EXPECT_EQ(encode_rpdo1(n, {0x000F, torque}),
                pack_pdo(default_rpdo1(n), {.controlword = 0x000F, .target_torque_permille = torque}));
      EXPECT_EQ(encode_tpdo1(n, {0x0637, -123456789, torque}),
                pack_pdo(default_tpdo1(n), {.statusword = 0x0637,
                                            .position_actual_inc = -123456789,
                                            .torque_actual_permille = torque}));
    }
    EXPECT_EQ(encode_tpdo2(n, {std::numeric_limits<std::int32_t>::max(), -3}),
              pack_pdo(default_tpdo2(n), {.velocity_actual = std::numeric_limits<std::int32_t>::max(),
                                          .modes_of_operation_display = -3}));
  }
}

TEST(LegacyPdo, DecodesWhatTheDefaultLayoutsUnpack) {
  const Frame t1 = frame(0x181, {0x37, 0x06, 0x00, 0x00, 0x00, 0x80, 0xE8, 0x03});
  ProcessData d;
  ASSERT_TRUE(unpack_pdo(default_tpdo1(kNode1), t1, d));
  const Decoded<Tpdo1> legacy = decode_tpdo1(kNode1, t1);
  ASSERT_TRUE(legacy);
  EXPECT_EQ(legacy->statusword, d.statusword);
  EXPECT_EQ(legacy->position_actual_inc, d.position_actual_inc);
  EXPECT_EQ(legacy->torque_actual_permille, d.torque_actual_permille);

  const Frame t2 = frame(0x281, {0xFF, 0xFF, 0xFF, 0x7F, 0xFD});
  ASSERT_TRUE(unpack_pdo(default_tpdo2(kNode1), t2, d));
  EXPECT_EQ(decode_tpdo2(kNode1, t2)->velocity_actual_inc_s, d.velocity_actual);
  EXPECT_EQ(decode_tpdo2(kNode1, t2)->modes_of_operation_display, d.modes_of_operation_display);

  const Frame r1 = frame(0x201, {0x0F, 0x00, 0x9C, 0xFF});
  ASSERT_TRUE(unpack_pdo(default_rpdo1(kNode1), r1, d));
  EXPECT_EQ(decode_rpdo1(kNode1, r1)->controlword, d.controlword);
  EXPECT_EQ(decode_rpdo1(kNode1, r1)->target_torque_permille, d.target_torque_permille);
}

TEST(LegacyPdo, RejectsTheFramesTheDefaultLayoutsReject) {
  const std::initializer_list<Frame> frames = {
      frame(0x201, {0x0F, 0x00, 0x00}),          frame(0x201, {0, 0, 0, 0, 0, 0, 0, 0}),
      frame(0x181, {0, 0, 0, 0, 0, 0, 0}),       frame(0x281, {0, 0, 0, 0, 0, 0, 0, 0}),
      frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0}),    frame(0x281, {0, 0, 0, 0, 0})};
  for (const Frame& f : frames) {
    ProcessData d;
    EXPECT_EQ(decode_rpdo1(kNode1, f).status(), unpack_pdo(default_rpdo1(kNode1), f, d).status()) << to_candump(f);
    EXPECT_EQ(decode_tpdo1(kNode1, f).status(), unpack_pdo(default_tpdo1(kNode1), f, d).status()) << to_candump(f);
    EXPECT_EQ(decode_tpdo2(kNode1, f).status(), unpack_pdo(default_tpdo2(kNode1), f, d).status()) << to_candump(f);
  }
}

}  // namespace
}  // namespace jointd::can
