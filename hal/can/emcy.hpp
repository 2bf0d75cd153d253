#pragma once
// EMCY (CiA 301 emergency) on 0x080 + n: [error code u16][error register 0x1001 u8][5 vendor
// bytes]. A drive sends one when an error occurs and one with code 0 when the errors are reset.
// Real-time safe.

#include <array>
#include <cstdint>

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

}  // namespace jointd::can
