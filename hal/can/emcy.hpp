#pragma once
// EMCY (CiA 301 emergency) on 0x080 + n: [error code u16][error register 0x1001 u8][5 vendor
// bytes]. A drive sends one when an error occurs and one with code 0 when the errors are reset.
// Real-time safe (emcy_text returns static text).
//
// An EMCY is news, not a fault: drives send warnings too (0x81xx communication, e.g. 0x8110 CAN
// overrun at boot before any error reset was sent). A drive fault is the statusword's fault bit.

#include <array>
#include <cstdint>
#include <string_view>

#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"

namespace jointd::can {

struct Emcy {
  std::uint16_t error_code = 0;     ///< CiA 301/402 emergency error code; 0 = error reset
  std::uint8_t error_register = 0;  ///< object 0x1001 at the time of the error
  std::array<std::uint8_t, 5> vendor{};

  constexpr bool is_error_reset() const noexcept { return error_code == 0; }
  friend bool operator==(const Emcy&, const Emcy&) = default;
};

Frame encode_emcy(NodeId node, const Emcy& emcy) noexcept;
/// Expects the EMCY of `node`; 8 data bytes.
Decoded<Emcy> decode_emcy(NodeId node, const Frame& frame) noexcept;

/// What an emergency error code means, from CiA 301's and CiA 402's code classes, the few codes
/// met in practice by name ("monitoring, communication: CAN overrun (objects lost)"), else the
/// class ("current"); "unknown error code class" for codes outside the table.
std::string_view emcy_text(std::uint16_t error_code) noexcept;

}  // namespace jointd::can
