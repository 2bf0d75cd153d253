#include "hal/can/frame.hpp"

#include <gtest/gtest.h>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;

TEST(Frame, PrintsInCandumpCompactForm) {
  EXPECT_EQ(to_candump(frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00})), "601#2F6060000A000000");
  EXPECT_EQ(to_candump(frame(0x080, {})), "080#");
  EXPECT_EQ(to_candump(frame(0x7FF, {0xAB})), "7FF#AB");
}

TEST(Frame, EqualityComparesIdLengthAndEveryByte) {
  EXPECT_EQ(frame(0x181, {1, 2}), frame(0x181, {1, 2}));
  EXPECT_NE(frame(0x181, {1, 2}), frame(0x182, {1, 2}));
  EXPECT_NE(frame(0x181, {1, 2}), frame(0x181, {1, 2, 0}));
  EXPECT_NE(frame(0x181, {1, 2}), frame(0x181, {1, 3}));
}

}  // namespace
}  // namespace jointd::can
