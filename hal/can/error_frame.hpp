#pragma once
// SocketCAN error frames (CAN_ERR_FLAG set, linux/can/error.h): the controller and driver tell
// the application about bus trouble in the identifier's class bits and, for controller problems,
// in data[1]. Decoding is pure, noexcept and allocation-free (real-time safe).

#include <linux/can.h>

namespace jointd::can {

/// Every condition one error frame reports; several can be set at once.
struct ErrorFrame {
  bool tx_timeout = false;          ///< CAN_ERR_TX_TIMEOUT: the driver gave up sending a frame
  bool lost_arbitration = false;    ///< CAN_ERR_LOSTARB
  bool controller = false;          ///< CAN_ERR_CRTL; the details follow
  bool rx_overflow = false;         ///< controller's receive buffer overflowed: frames were lost
  bool tx_overflow = false;         ///< controller's transmit buffer overflowed
  bool rx_warning = false;          ///< receive error counter reached the warning level (96)
  bool tx_warning = false;          ///< transmit error counter reached the warning level (96)
  bool rx_passive = false;          ///< receive error counter reached error passive (128)
  bool tx_passive = false;          ///< transmit error counter reached error passive (128)
  bool back_to_active = false;      ///< recovered to error active
  bool protocol_violation = false;  ///< CAN_ERR_PROT
  bool transceiver = false;         ///< CAN_ERR_TRX
  bool no_ack = false;              ///< CAN_ERR_ACK: nobody acknowledged a transmitted frame
  bool bus_off = false;             ///< CAN_ERR_BUSOFF: the controller left the bus
  bool bus_error = false;           ///< CAN_ERR_BUSERROR
  bool restarted = false;           ///< CAN_ERR_RESTARTED: the controller is back after bus-off

  constexpr bool error_passive() const noexcept { return rx_passive || tx_passive; }
  friend bool operator==(const ErrorFrame&, const ErrorFrame&) = default;
};

/// Precondition: frame.can_id has CAN_ERR_FLAG set (other bits of a data frame are no errors).
ErrorFrame decode_error_frame(const can_frame& frame) noexcept;

}  // namespace jointd::can
