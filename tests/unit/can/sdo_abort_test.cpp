#include "hal/can/sdo_abort.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace jointd::can {
namespace {

TEST(SdoAbort, NamesTheCodesOfDesignMd) {
  EXPECT_EQ(sdo_abort_message(SdoAbortCode::object_does_not_exist), "object does not exist in the object dictionary");
  EXPECT_EQ(sdo_abort_message(SdoAbortCode::invalid_value), "invalid value for parameter (download only)");
  EXPECT_EQ(sdo_abort_message(SdoAbortCode::protocol_timed_out), "SDO protocol timed out");
  EXPECT_EQ(sdo_abort_message(SdoAbortCode::cannot_store_device_state),
            "data cannot be transferred or stored to the application because of the present "
            "device state");
}

TEST(SdoAbort, EnumeratorsHaveCiA301Values) {
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::object_does_not_exist), 0x06020000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::invalid_value), 0x06090030u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::protocol_timed_out), 0x05040000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::cannot_store_device_state), 0x08000022u);
}

TEST(SdoAbort, EveryCommonCodeHasItsOwnMessage) {
  const std::uint32_t common[] = {0x05030000, 0x05040000, 0x05040001, 0x06010000, 0x06010001, 0x06010002, 0x06020000,
                                  0x06040041, 0x06040042, 0x06070010, 0x06070012, 0x06070013, 0x06090011, 0x06090030,
                                  0x06090031, 0x06090032, 0x08000000, 0x08000020, 0x08000021, 0x08000022};
  std::set<std::string> seen;
  for (const std::uint32_t code : common) {
    const std::string_view text = sdo_abort_message(static_cast<SdoAbortCode>(code));
    EXPECT_NE(text, "unknown SDO abort code") << std::hex << code;
    EXPECT_TRUE(seen.emplace(text).second) << "duplicate message for " << std::hex << code;
  }
}

TEST(SdoAbort, UnlistedCodeIsUnknown) {
  EXPECT_EQ(sdo_abort_message(static_cast<SdoAbortCode>(0x12345678)), "unknown SDO abort code");
  EXPECT_EQ(sdo_abort_message(static_cast<SdoAbortCode>(0)), "unknown SDO abort code");
}

}  // namespace
}  // namespace jointd::can
