#include "hal/can/sync.hpp"

#include <gtest/gtest.h>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;

TEST(Sync, IsAnEmptyFrameOn0x080) {
  EXPECT_EQ(encode_sync(), frame(0x080, {}));
  EXPECT_EQ(decode_sync(frame(0x080, {})), DecodeStatus::ok);
}

TEST(Sync, RejectsMalformedFrames) {
  EXPECT_EQ(decode_sync(frame(0x081, {})), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sync(frame(0x080, {0x01})), DecodeStatus::wrong_dlc);  // counter: not used
}

}  // namespace
}  // namespace jointd::can
