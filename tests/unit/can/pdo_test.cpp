#include "hal/can/pdo.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode1 = *NodeId::from(1);

TEST(Rpdo1, ControlwordThenTargetTorqueLittleEndian) {
  EXPECT_EQ(encode_rpdo1(kNode1, {.controlword = 0x000F, .target_torque_permille = 250}),
            frame(0x201, {0x0F, 0x00, 0xFA, 0x00}));
  EXPECT_EQ(encode_rpdo1(kNode1, {.controlword = 0x0006, .target_torque_permille = -100}),
            frame(0x201, {0x06, 0x00, 0x9C, 0xFF}));
}

TEST(Tpdo1, StatuswordPositionTorqueLittleEndian) {
  EXPECT_EQ(encode_tpdo1(kNode1, {.statusword = 0x0637,
                                  .position_actual_inc = 0x12345678,
                                  .torque_actual_permille = 0x0102}),
            frame(0x181, {0x37, 0x06, 0x78, 0x56, 0x34, 0x12, 0x02, 0x01}));
  EXPECT_EQ(
      encode_tpdo1(kNode1,
                   {.statusword = 0x0237, .position_actual_inc = -2, .torque_actual_permille = -1}),
      frame(0x181, {0x37, 0x02, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(Tpdo2, VelocityThenModeDisplay) {
  EXPECT_EQ(
      encode_tpdo2(kNode1, {.velocity_actual_inc_s = -1000, .modes_of_operation_display = 10}),
      frame(0x281, {0x18, 0xFC, 0xFF, 0xFF, 0x0A}));
}

TEST(Pdo, DecodesHandWrittenBytes) {
  const Decoded<Rpdo1> r = decode_rpdo1(kNode1, frame(0x201, {0x0F, 0x00, 0x9C, 0xFF}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->controlword, 0x000F);
  EXPECT_EQ(r->target_torque_permille, -100);

  const Decoded<Tpdo1> t1 =
      decode_tpdo1(kNode1, frame(0x181, {0x37, 0x06, 0x00, 0x00, 0x00, 0x80, 0xE8, 0x03}));
  ASSERT_TRUE(t1);
  EXPECT_EQ(t1->statusword, 0x0637);
  EXPECT_EQ(t1->position_actual_inc, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(t1->torque_actual_permille, 1000);

  const Decoded<Tpdo2> t2 = decode_tpdo2(kNode1, frame(0x281, {0xFF, 0xFF, 0xFF, 0x7F, 0xFD}));
  ASSERT_TRUE(t2);
  EXPECT_EQ(t2->velocity_actual_inc_s, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(t2->modes_of_operation_display, -3);
}

TEST(Pdo, RoundTrips) {
  const NodeId n = *NodeId::from(42);
  const Rpdo1 r{.controlword = 0x1234, .target_torque_permille = -32768};
  const Tpdo1 t1{
      .statusword = 0xFFFF, .position_actual_inc = -123456789, .torque_actual_permille = 32767};
  const Tpdo2 t2{.velocity_actual_inc_s = 987654, .modes_of_operation_display = 10};
  EXPECT_EQ(*decode_rpdo1(n, encode_rpdo1(n, r)), r);
  EXPECT_EQ(*decode_tpdo1(n, encode_tpdo1(n, t1)), t1);
  EXPECT_EQ(*decode_tpdo2(n, encode_tpdo2(n, t2)), t2);
}

TEST(Pdo, RejectsWrongLengthAndWrongObject) {
  EXPECT_EQ(decode_rpdo1(kNode1, frame(0x201, {0x0F, 0x00, 0x00})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_rpdo1(kNode1, frame(0x201, {0, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_tpdo1(kNode1, frame(0x181, {0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_tpdo2(kNode1, frame(0x281, {0, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_dlc);
  // Another node's TPDO1, and a TPDO2 handed to the TPDO1 decoder.
  EXPECT_EQ(decode_tpdo1(kNode1, frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_tpdo1(kNode1, frame(0x281, {0, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_rpdo1(kNode1, frame(0x181, {0, 0, 0, 0})).status(), DecodeStatus::wrong_cob_id);
}

}  // namespace
}  // namespace jointd::can
