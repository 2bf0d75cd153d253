#include "hal/can/error_frame.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace jointd::can {
namespace {

can_frame error_frame(canid_t classes, std::uint8_t controller_details = 0) {
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | classes;
  cf.len = CAN_ERR_DLC;
  cf.data[1] = controller_details;
  return cf;
}

TEST(ErrorFrame, BusOffAndRestart) {
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_BUSOFF)), ErrorFrame{.bus_off = true});
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_RESTARTED)), ErrorFrame{.restarted = true});
}

TEST(ErrorFrame, TxTimeout) {
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_TX_TIMEOUT)), ErrorFrame{.tx_timeout = true});
}

TEST(ErrorFrame, ControllerDetails) {
  const ErrorFrame passive =
      decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(passive, (ErrorFrame{.controller = true, .tx_warning = true, .rx_passive = true}));
  EXPECT_TRUE(passive.error_passive());

  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)),
            (ErrorFrame{.controller = true, .rx_overflow = true}));
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_OVERFLOW)),
            (ErrorFrame{.controller = true, .tx_overflow = true}));
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)),
            (ErrorFrame{.controller = true, .rx_warning = true}));
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)),
            (ErrorFrame{.controller = true, .tx_passive = true}));
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)),
            (ErrorFrame{.controller = true, .back_to_active = true}));
}

TEST(ErrorFrame, ControllerByteMeansNothingWithoutTheControllerClass) {
  const ErrorFrame e = decode_error_frame(error_frame(CAN_ERR_BUSOFF, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(e, ErrorFrame{.bus_off = true});
  EXPECT_FALSE(e.error_passive());
}

TEST(ErrorFrame, OtherClasses) {
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_LOSTARB)), ErrorFrame{.lost_arbitration = true});
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_PROT)), ErrorFrame{.protocol_violation = true});
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_TRX)), ErrorFrame{.transceiver = true});
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_ACK)), ErrorFrame{.no_ack = true});
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_BUSERROR)), ErrorFrame{.bus_error = true});
}

TEST(ErrorFrame, SeveralClassesAtOnce) {
  EXPECT_EQ(decode_error_frame(error_frame(CAN_ERR_BUSOFF | CAN_ERR_TX_TIMEOUT)),
            (ErrorFrame{.tx_timeout = true, .bus_off = true}));
}

}  // namespace
}  // namespace jointd::can
