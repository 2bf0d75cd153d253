#pragma once
// The server (drive) side of CiA 301's SDO protocol beyond hal/can/sdo.hpp's expedited codec:
// requests decoded by their command specifier (so that expedited writes without a size, upload
// segments and aborts are recognised), expedited upload responses with or without the size
// indicated (0x43/0x47/0x4B/0x4F or 0x42), and the segmented upload of a value longer than 4
// bytes (initiate 0x41 + u32 size, then segments `0x00 | t<<4 | n<<1 | c` of 7 bytes).
// Frames are 8 bytes, unused bytes zero. Pure, noexcept, real-time safe.

#include <cstdint>
#include <span>

#include "hal/can/cob_id.hpp"
#include "hal/can/frame.hpp"
#include "hal/can/sdo.hpp"

namespace jointd::simdrive {

enum class SdoServerCommand : std::uint8_t {
  initiate_download,  ///< ccs 1 (0x2x)
  download_segment,   ///< ccs 0
  initiate_upload,    ///< ccs 2 (0x40)
  upload_segment,     ///< ccs 3 (0x60 / 0x70)
  abort,              ///< 0x80: the client ends a transfer; no answer
  unsupported,        ///< block transfers (ccs 5, 6) and ccs 7
};

struct SdoServerRequest {
  SdoServerCommand command = SdoServerCommand::unsupported;
  can::ObjectAddress object{};  ///< bytes 1..3 (meaningless in segment requests)
  bool expedited = false;       ///< initiate download: e
  bool size_indicated = false;  ///< initiate download: s
  /// Initiate download, expedited and size indicated: 4 − n data bytes.
  std::uint8_t size_bytes = 0;
  std::uint32_t data = 0;       ///< bytes 4..7, little-endian
  bool toggle = false;          ///< upload segment: t
};

/// Precondition: frame.dlc == 8.
SdoServerRequest decode_sdo_server_request(const can::Frame& frame) noexcept;

/// Expedited upload response: 0x43/0x47/0x4B/0x4F by size, or 0x42 (size not indicated).
can::Frame encode_sdo_upload_expedited(can::NodeId node, can::ObjectAddress object,
                                       can::SdoData data, bool size_indicated) noexcept;
/// Initiate of a segmented upload: 0x41 and the value's size (u32).
can::Frame encode_sdo_upload_initiate_segmented(can::NodeId node, can::ObjectAddress object,
                                                std::uint32_t size_bytes) noexcept;
/// One upload segment: up to 7 bytes, `last` sets c.
can::Frame encode_sdo_upload_segment(can::NodeId node, bool toggle,
                                     std::span<const std::uint8_t> bytes, bool last) noexcept;

}  // namespace jointd::simdrive
