#pragma once
// SYNC (CiA 301): the empty frame on 0x080 that starts every cycle. The drive samples its state
// and sends its TPDOs on it, and applies the RPDO received after SYNC k at SYNC k+1.
// Real-time safe.

#include <cstdint>

#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"

namespace jointd::can {

Frame encode_sync() noexcept;
/// SYNC with the 1-byte counter of CiA 301 (0x1019 SYNC counter overflow > 0): 1..overflow.
Frame encode_sync(std::uint8_t counter) noexcept;
/// ok only for an empty frame on 0x080 (the optional SYNC counter byte is not used here).
DecodeStatus decode_sync(const Frame& frame) noexcept;

}  // namespace jointd::can
