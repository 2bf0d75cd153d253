#pragma once
// SDO frames (CiA 301 §7.2.4): the expedited and segmented transfers of a CiA 402 master's
// set-up. Requests go on 0x600 + n, responses on 0x580 + n. Byte 0 is the command specifier
// (bits 7..5: ccs from the client, scs from the server), bytes 1..3 the object (index u16,
// sub-index u8), bytes 4..7 data or a size, little-endian; the segment frames carry no object,
// bytes 1..7 are segment data. See docs/design.md, "Real drives".
//
//   client → server                           server → client
//   read request (upload initiate)  0x40      expedited answer 0x40 | n<<2 | e<<1 | s:
//                                             0x43/0x47/0x4B/0x4F = 4/3/2/1 bytes; 0x42 = 4
//                                             bytes, size not indicated; 0x41 = segmented, u32
//                                             size follows (0x40: segmented, no size)
//   upload segment request  0x60 | t<<4       upload segment 0x00 | t<<4 | n<<1 | c, 7 − n data
//                                             bytes, c = last
//   write request (expedited download)        write response 0x60
//     0x23/0x27/0x2B/0x2F = 4/3/2/1 bytes
//   segmented download initiate 0x21 + u32    write response 0x60
//   download segment 0x00 | t<<4 | n<<1 | c   download segment response 0x20 | t<<4
//   abort 0x80 + u32 code                     abort 0x80 + u32 code
//
// t (the toggle) is 0 in a transfer's first segment and alternates; the answer to a segment
// repeats its toggle. Block transfers (ccs/scs 5 and 6) are not supported: they decode as
// DecodeStatus::unknown_command, and a server answers them with an abort.
//
// How tolerant each side is. The client side's decoders take what real drives send (as lely and
// CANopenNode do): only the command specifier's own bits count (reserved bits are ignored), a
// frame may be shorter than 8 bytes when it still holds the object and the data it announces
// (an abort without its code is general_error, as lely reads it), and bytes past the DLC are
// never read. The server side's decoders (what the simulated drive runs) want 8 bytes: jointd's
// client always sends 8, and a drive that counts short requests is what the tests expect.
//
// Both sides are here: the master encodes requests and decodes responses, the simulated drive
// decodes requests and encodes responses. Everything is noexcept and allocation-free (real-time
// safe).

#include <array>
#include <cassert>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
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
/// Normally the transfer indicates its size (size_indicated()); an expedited upload answer may
/// not (0x42), and then size_bytes() is how many data bytes the frame held (4 in an 8-byte
/// frame) and the reader's type says how many of them count.
class SdoData {
 public:
  SdoData() = default;

  /// The bytes of an integer of 1, 2 or 4 bytes (i8 10 → one byte 0x0A).
  template <std::integral T>
  requires(sizeof(T) <= 4) static constexpr SdoData of(T value) noexcept {
    return SdoData(static_cast<std::make_unsigned_t<T>>(value), static_cast<std::uint8_t>(sizeof(T)), true);
  }
  /// Precondition: 1 <= size_bytes <= 4. Bits above size_bytes are dropped.
  static constexpr SdoData of_raw(std::uint32_t value, std::uint8_t size_bytes) noexcept {
    return SdoData(value & mask(size_bytes), size_bytes, true);
  }
  /// size_bytes data bytes whose meaningful size the transfer did not say (an 0x42 answer).
  /// Precondition: 1 <= size_bytes <= 4. Bits above size_bytes are dropped.
  static constexpr SdoData unsized(std::uint32_t value, std::uint8_t size_bytes) noexcept {
    return SdoData(value & mask(size_bytes), size_bytes, false);
  }

  constexpr std::uint32_t raw() const noexcept { return raw_; }
  constexpr std::uint8_t size_bytes() const noexcept { return size_bytes_; }
  constexpr bool size_indicated() const noexcept { return size_indicated_; }

  /// The value as T. With the size indicated: std::nullopt when it is not sizeof(T), since a size
  /// mismatch means master and drive disagree on the object's type. Without: T's low bytes, or
  /// std::nullopt when the frame held fewer than sizeof(T) bytes.
  template <std::integral T>
  requires(sizeof(T) <= 4) constexpr std::optional<T> as() const noexcept {
    if (size_indicated_ ? size_bytes_ != sizeof(T) : size_bytes_ < sizeof(T)) return std::nullopt;
    return static_cast<T>(static_cast<std::make_unsigned_t<T>>(raw_ & mask(sizeof(T))));
  }

  friend bool operator==(const SdoData&, const SdoData&) = default;

 private:
  static constexpr std::uint32_t mask(std::size_t size_bytes) noexcept {
    assert(size_bytes >= 1 && size_bytes <= 4);
    return size_bytes >= 4 ? 0xFFFFFFFFu : (1u << (8 * size_bytes)) - 1u;
  }
  constexpr SdoData(std::uint32_t raw, std::uint8_t size_bytes, bool size_indicated) noexcept
      : raw_(raw), size_bytes_(size_bytes), size_indicated_(size_indicated) {}
  std::uint32_t raw_ = 0;
  std::uint8_t size_bytes_ = 4;
  bool size_indicated_ = true;
};

/// The most data bytes one segment carries.
inline constexpr std::size_t kSdoSegmentMaxBytes = 7;

/// One segment of a segmented upload or download: its data and its protocol bits.
struct SdoSegment {
  std::array<std::uint8_t, kSdoSegmentMaxBytes> bytes{};  ///< past size_bytes: zero
  std::uint8_t size_bytes = 0;                            ///< 0..7
  bool toggle = false;
  bool last = false;  ///< c: no segment follows

  /// Precondition: data.size() <= kSdoSegmentMaxBytes.
  static constexpr SdoSegment of(std::span<const std::uint8_t> data, bool toggle, bool last) noexcept {
    assert(data.size() <= kSdoSegmentMaxBytes);
    SdoSegment s{.size_bytes = static_cast<std::uint8_t>(data.size()), .toggle = toggle, .last = last};
    for (std::size_t i = 0; i < data.size(); ++i) s.bytes[i] = data[i];
    return s;
  }
  constexpr std::span<const std::uint8_t> data() const noexcept { return {bytes.data(), size_bytes}; }
  friend bool operator==(const SdoSegment&, const SdoSegment&) = default;
};

/// The toggle of a frame that carries nothing else: an upload segment request, a download
/// segment response.
struct SdoToggle {
  bool toggle = false;
  friend bool operator==(const SdoToggle&, const SdoToggle&) = default;
};

/// An abort (either direction): the transfer of `object` ends.
struct SdoAbort {
  ObjectAddress object{};
  SdoAbortCode code = SdoAbortCode::general_error;
  friend bool operator==(const SdoAbort&, const SdoAbort&) = default;
};

// --- client (master) side ------------------------------------------------------------------

/// Read (upload initiate) request 0x40 on 0x600 + n.
Frame encode_sdo_read_request(NodeId node, ObjectAddress object) noexcept;
/// Write (expedited download) request 0x23/0x27/0x2B/0x2F by data size, on 0x600 + n.
Frame encode_sdo_write_request(NodeId node, ObjectAddress object, SdoData data) noexcept;
/// Upload segment request 0x60 | t<<4 on 0x600 + n: "send the next segment".
Frame encode_sdo_upload_segment_request(NodeId node, bool toggle) noexcept;
/// Segmented download initiate 0x21 with the u32 size, on 0x600 + n.
Frame encode_sdo_download_initiate_segmented(NodeId node, ObjectAddress object, std::uint32_t size_bytes) noexcept;
/// Download segment 0x00 | t<<4 | n<<1 | c with the bytes (n = 7 − their count), on 0x600 + n.
/// Precondition: bytes.size() <= kSdoSegmentMaxBytes.
Frame encode_sdo_download_segment(NodeId node, bool toggle, std::span<const std::uint8_t> bytes, bool last) noexcept;
/// A client's abort 0x80 on 0x600 + n (e.g. protocol_timed_out when the server went silent).
Frame encode_sdo_client_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept;

enum class SdoResponseKind : std::uint8_t {
  read_data,       ///< expedited upload answer (data; its size indicated or not)
  read_segmented,  ///< the server starts a segmented upload (segmented_size_bytes if it said)
  write_done,      ///< download initiate answer 0x60 (expedited: the write is done)
  abort,
};

/// A server's answer that names an object: everything but the segment frames.
struct SdoResponse {
  SdoResponseKind kind = SdoResponseKind::abort;
  /// As echoed by the server: the caller checks it is the one it asked for.
  ObjectAddress object{};
  SdoData data{};                                         ///< read_data only
  std::optional<std::uint32_t> segmented_size_bytes{};    ///< read_segmented only: the announced size
  SdoAbortCode abort_code = SdoAbortCode::general_error;  ///< abort only
  friend bool operator==(const SdoResponse&, const SdoResponse&) = default;
};

/// Expects a response from `node` with scs 2 (upload initiate: expedited with or without size,
/// or segmented), 3 (0x60) or 4 (0x80), at least the 4 bytes of command and object and the data
/// the command announces. Segment frames (scs 0 and 1) are unknown_command here: they have
/// their own decoders, since only the client's state tells them from nonsense.
Decoded<SdoResponse> decode_sdo_response(NodeId node, const Frame& frame) noexcept;
/// Expects an upload segment (scs 0) from `node` holding the 7 − n data bytes it announces.
Decoded<SdoSegment> decode_sdo_upload_segment(NodeId node, const Frame& frame) noexcept;
/// Expects a download segment response (scs 1, 0x20 | t<<4) from `node`, at least 1 byte.
Decoded<SdoToggle> decode_sdo_download_segment_response(NodeId node, const Frame& frame) noexcept;

// --- server (drive) side -------------------------------------------------------------------

enum class SdoRequestKind : std::uint8_t { read, write };

struct SdoRequest {
  SdoRequestKind kind = SdoRequestKind::read;
  ObjectAddress object{};
  SdoData data{};  ///< write only
  friend bool operator==(const SdoRequest&, const SdoRequest&) = default;
};

/// Expects an initiate request to `node`, 8 bytes, command 0x40 or 0x23/0x27/0x2B/0x2F. Anything
/// else (a segmented download initiate, a segment, an abort) is unknown_command here and has
/// its own decoder below; a server answers a request none of them takes with an abort
/// (SdoAbortCode::command_specifier_unknown).
Decoded<SdoRequest> decode_sdo_request(NodeId node, const Frame& frame) noexcept;

/// A segmented download's start: the object and the size, if the client said (0x21; 0x20 not).
struct SdoDownloadInitiate {
  ObjectAddress object{};
  std::optional<std::uint32_t> size_bytes{};
  friend bool operator==(const SdoDownloadInitiate&, const SdoDownloadInitiate&) = default;
};

/// Expects a segmented download initiate (ccs 1, e = 0) to `node`, 8 bytes.
Decoded<SdoDownloadInitiate> decode_sdo_download_initiate_segmented(NodeId node, const Frame& frame) noexcept;
/// Expects a download segment (ccs 0) to `node`, 8 bytes.
Decoded<SdoSegment> decode_sdo_download_segment(NodeId node, const Frame& frame) noexcept;
/// Expects an upload segment request (ccs 3, 0x60 | t<<4) to `node`, 8 bytes.
Decoded<SdoToggle> decode_sdo_upload_segment_request(NodeId node, const Frame& frame) noexcept;
/// Expects a client's abort (ccs 4, 0x80) to `node`, 8 bytes. A server does not answer it.
Decoded<SdoAbort> decode_sdo_client_abort(NodeId node, const Frame& frame) noexcept;

/// Expedited read response 0x43/0x47/0x4B/0x4F by data size, on 0x580 + n.
Frame encode_sdo_read_response(NodeId node, ObjectAddress object, SdoData data) noexcept;
/// Expedited read response without size indication 0x42, on 0x580 + n: data's value in the 4
/// data bytes, zero-extended (what some drives send; the client goes by the object's type).
Frame encode_sdo_read_response_unsized(NodeId node, ObjectAddress object, SdoData data) noexcept;
/// Segmented upload initiate response 0x41 with the u32 size, on 0x580 + n.
Frame encode_sdo_upload_initiate_segmented(NodeId node, ObjectAddress object, std::uint32_t size_bytes) noexcept;
/// Upload segment 0x00 | t<<4 | n<<1 | c with the bytes (n = 7 − their count), on 0x580 + n.
/// Precondition: bytes.size() <= kSdoSegmentMaxBytes.
Frame encode_sdo_upload_segment(NodeId node, bool toggle, std::span<const std::uint8_t> bytes, bool last) noexcept;
/// Write response 0x60 on 0x580 + n: an expedited write is done, or a segmented download may
/// start.
Frame encode_sdo_write_response(NodeId node, ObjectAddress object) noexcept;
/// Download segment response 0x20 | t<<4 on 0x580 + n, with the toggle of the segment it answers.
Frame encode_sdo_download_segment_response(NodeId node, bool toggle) noexcept;
/// Abort 0x80 on 0x580 + n.
Frame encode_sdo_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept;

}  // namespace jointd::can
