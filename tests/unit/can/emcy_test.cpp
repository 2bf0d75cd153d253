#include "hal/can/emcy.hpp"

#include <gtest/gtest.h>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode2 = *NodeId::from(2);

TEST(Emcy, EncodesCodeLittleEndianThenRegisterThenVendorBytes) {
  const Emcy e{.error_code = 0x8130, .error_register = 0x11, .vendor = {1, 2, 3, 4, 5}};
  EXPECT_EQ(encode_emcy(kNode2, e), frame(0x082, {0x30, 0x81, 0x11, 0x01, 0x02, 0x03, 0x04, 0x05}));
}

TEST(Emcy, DecodesAnErrorAndAReset) {
  const Decoded<Emcy> error = decode_emcy(kNode2, frame(0x082, {0x10, 0x23, 0x05, 0xAA, 0x00, 0x00, 0x00, 0xBB}));
  ASSERT_TRUE(error);
  EXPECT_EQ(error->error_code, 0x2310);
  EXPECT_EQ(error->error_register, 0x05);
  EXPECT_EQ(error->vendor, (std::array<std::uint8_t, 5>{0xAA, 0, 0, 0, 0xBB}));
  EXPECT_FALSE(error->is_error_reset());

  const Decoded<Emcy> reset = decode_emcy(kNode2, frame(0x082, {0, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(reset);
  EXPECT_TRUE(reset->is_error_reset());
}

TEST(Emcy, RejectsMalformedFrames) {
  EXPECT_EQ(decode_emcy(kNode2, frame(0x083, {0, 0, 0, 0, 0, 0, 0, 0})).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_emcy(kNode2, frame(0x080, {})).status(), DecodeStatus::wrong_cob_id);  // SYNC
  EXPECT_EQ(decode_emcy(kNode2, frame(0x082, {0, 0, 0, 0, 0, 0, 0})).status(), DecodeStatus::wrong_dlc);
}

}  // namespace
}  // namespace jointd::can
