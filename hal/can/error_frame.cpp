#include "hal/can/error_frame.hpp"

#include <linux/can/error.h>

#include <cstdint>

namespace jointd::can {

ErrorFrame decode_error_frame(const can_frame& frame) noexcept {
  const canid_t id = frame.can_id;
  // data[1] holds the controller's details only when the frame has the CAN_ERR_CRTL class.
  const std::uint8_t crtl = (id & CAN_ERR_CRTL) ? frame.data[1] : 0;
  return ErrorFrame{
      .tx_timeout = (id & CAN_ERR_TX_TIMEOUT) != 0,
      .lost_arbitration = (id & CAN_ERR_LOSTARB) != 0,
      .controller = (id & CAN_ERR_CRTL) != 0,
      .rx_overflow = (crtl & CAN_ERR_CRTL_RX_OVERFLOW) != 0,
      .tx_overflow = (crtl & CAN_ERR_CRTL_TX_OVERFLOW) != 0,
      .rx_warning = (crtl & CAN_ERR_CRTL_RX_WARNING) != 0,
      .tx_warning = (crtl & CAN_ERR_CRTL_TX_WARNING) != 0,
      .rx_passive = (crtl & CAN_ERR_CRTL_RX_PASSIVE) != 0,
      .tx_passive = (crtl & CAN_ERR_CRTL_TX_PASSIVE) != 0,
      .back_to_active = (crtl & CAN_ERR_CRTL_ACTIVE) != 0,
      .protocol_violation = (id & CAN_ERR_PROT) != 0,
      .transceiver = (id & CAN_ERR_TRX) != 0,
      .no_ack = (id & CAN_ERR_ACK) != 0,
      .bus_off = (id & CAN_ERR_BUSOFF) != 0,
      .bus_error = (id & CAN_ERR_BUSERROR) != 0,
      .restarted = (id & CAN_ERR_RESTARTED) != 0,
  };
}

}  // namespace jointd::can
