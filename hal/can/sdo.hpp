#pragma once
// Expedited SDO transfers (CiA 301): one 8-byte request on 0x600 + n, one 8-byte response on
// 0x580 + n, carrying up to 4 data bytes. Byte 0 is the command specifier, bytes 1..3 the object
// (index u16, sub-index u8), bytes 4..7 the data, little-endian, unused bytes zero:
//
//   client → server   read request 0x40;  write request 0x23 / 0x27 / 0x2B / 0x2F (4/3/2/1 bytes)
//   server → client   read response 0x43 / 0x47 / 0x4B / 0x4F (4/3/2/1 bytes);  write response
//                     0x60;  abort 0x80 with a u32 abort code in bytes 4..7
//
// Both sides are here: the master encodes requests and decodes responses, the simulated drive
// decodes requests and encodes responses. Segmented and block transfers are not supported.
// Everything is noexcept and allocation-free (real-time safe).

#include <cassert>
#include <concepts>
#include <cstdint>
#include <optional>
#include <type_traits>

#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

/// An object dictionary entry.
struct ObjectAddress {
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  friend bool operator==(const ObjectAddress&, const ObjectAddress&) = default;
};

/// The 1..4 data bytes of an expedited transfer, as the unsigned little-endian value they form.
class SdoData {
 public:
  SdoData() = default;

  /// The bytes of an integer of 1, 2 or 4 bytes (i8 10 → one byte 0x0A).
  template <std::integral T>
    requires(sizeof(T) <= 4)
  static constexpr SdoData of(T value) noexcept {
    return SdoData(static_cast<std::make_unsigned_t<T>>(value),
                   static_cast<std::uint8_t>(sizeof(T)));
  }
  /// Precondition: 1 <= size_bytes <= 4. Bits above size_bytes are dropped.
  static constexpr SdoData of_raw(std::uint32_t value, std::uint8_t size_bytes) noexcept {
    assert(size_bytes >= 1 && size_bytes <= 4);
    const std::uint32_t mask = size_bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * size_bytes)) - 1u;
    return SdoData(value & mask, size_bytes);
  }

  constexpr std::uint32_t raw() const noexcept { return raw_; }
  constexpr std::uint8_t size_bytes() const noexcept { return size_bytes_; }

  /// The value as T, or std::nullopt when the transfer's size is not sizeof(T): a size mismatch
  /// means master and drive disagree on the object's type.
  template <std::integral T>
    requires(sizeof(T) <= 4)
  constexpr std::optional<T> as() const noexcept {
    if (size_bytes_ != sizeof(T)) return std::nullopt;
    return static_cast<T>(static_cast<std::make_unsigned_t<T>>(raw_));
  }

  friend bool operator==(const SdoData&, const SdoData&) = default;

 private:
  constexpr SdoData(std::uint32_t raw, std::uint8_t size_bytes) noexcept
      : raw_(raw), size_bytes_(size_bytes) {}
  std::uint32_t raw_ = 0;
  std::uint8_t size_bytes_ = 4;
};

// --- client (master) side ------------------------------------------------------------------

/// Read (upload) request 0x40 on 0x600 + n.
Frame encode_sdo_read_request(NodeId node, ObjectAddress object) noexcept;
/// Write (download) request 0x23/0x27/0x2B/0x2F by data size, on 0x600 + n.
Frame encode_sdo_write_request(NodeId node, ObjectAddress object, SdoData data) noexcept;

enum class SdoResponseKind : std::uint8_t { read_data, write_done, abort };

struct SdoResponse {
  SdoResponseKind kind = SdoResponseKind::abort;
  /// As echoed by the server: the caller checks it is the one it asked for.
  ObjectAddress object{};
  SdoData data{};  ///< read_data only
  SdoAbortCode abort_code = SdoAbortCode::general_error;  ///< abort only
  friend bool operator==(const SdoResponse&, const SdoResponse&) = default;
};

/// Expects a response from `node`, 8 bytes, command 0x43/0x47/0x4B/0x4F, 0x60 or 0x80.
Decoded<SdoResponse> decode_sdo_response(NodeId node, const Frame& frame) noexcept;

// --- server (drive) side -------------------------------------------------------------------

enum class SdoRequestKind : std::uint8_t { read, write };

struct SdoRequest {
  SdoRequestKind kind = SdoRequestKind::read;
  ObjectAddress object{};
  SdoData data{};  ///< write only
  friend bool operator==(const SdoRequest&, const SdoRequest&) = default;
};

/// Expects a request to `node`, 8 bytes, command 0x40 or 0x23/0x27/0x2B/0x2F. A server answers
/// unknown_command with an abort (SdoAbortCode::command_specifier_unknown).
Decoded<SdoRequest> decode_sdo_request(NodeId node, const Frame& frame) noexcept;

/// Read response 0x43/0x47/0x4B/0x4F by data size, on 0x580 + n.
Frame encode_sdo_read_response(NodeId node, ObjectAddress object, SdoData data) noexcept;
/// Write response 0x60 on 0x580 + n.
Frame encode_sdo_write_response(NodeId node, ObjectAddress object) noexcept;
/// Abort 0x80 on 0x580 + n.
Frame encode_sdo_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept;

}  // namespace jointd::can
