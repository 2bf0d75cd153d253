#include "hal/can/sdo.hpp"

#include <algorithm>

#include "hal/can/little_endian.hpp"

namespace jointd::can {
namespace {

// Command specifiers (bits 7..5 of byte 0); the other bits are the transfer's own.
constexpr std::uint8_t kSpecifierMask = 0xE0;
// client → server (ccs)
constexpr std::uint8_t kCcsDownloadSegment = 0x00;
constexpr std::uint8_t kCcsDownloadInitiate = 0x20;
constexpr std::uint8_t kCcsUploadInitiate = 0x40;
constexpr std::uint8_t kCcsUploadSegment = 0x60;
// server → client (scs)
constexpr std::uint8_t kScsUploadSegment = 0x00;
constexpr std::uint8_t kScsDownloadSegment = 0x20;
constexpr std::uint8_t kScsUploadInitiate = 0x40;
constexpr std::uint8_t kScsDownloadInitiate = 0x60;
// both
constexpr std::uint8_t kAbort = 0x80;

// Initiate bits: e = expedited, s = size indicated; bits 3..2 hold n = 4 − data size (e = s = 1).
constexpr std::uint8_t kExpedited = 0x02;
constexpr std::uint8_t kSizeIndicated = 0x01;
constexpr std::uint8_t kExpeditedSizeIndicated = kExpedited | kSizeIndicated;
// Segment bits: t = toggle, bits 3..1 n = 7 − data size, c = last.
constexpr std::uint8_t kToggle = 0x10;
constexpr std::uint8_t kLast = 0x01;

// Byte 0, bytes 1..3 the object: the shortest frame that names an object.
constexpr std::uint8_t kAddressedDlc = 4;
constexpr std::size_t kDataOffset = 4;

constexpr std::uint8_t expedited_command(std::uint8_t base, std::uint8_t size_bytes) noexcept {
  return static_cast<std::uint8_t>(base | ((4 - size_bytes) << 2) | kExpeditedSizeIndicated);
}

/// The data size that `command` announces for an expedited transfer based on `base`, or 0.
/// Exact match: the server side's strict decoding of requests.
constexpr std::uint8_t expedited_size(std::uint8_t base, std::uint8_t command) noexcept {
  for (std::uint8_t size = 1; size <= 4; ++size) {
    if (command == expedited_command(base, size)) return size;
  }
  return 0;
}

constexpr std::uint8_t specifier(std::uint8_t command) noexcept {
  return static_cast<std::uint8_t>(command & kSpecifierMask);
}

constexpr std::uint8_t segment_command(std::uint8_t base, bool toggle, std::size_t size_bytes, bool last) noexcept {
  return static_cast<std::uint8_t>(base | (toggle ? kToggle : 0) | ((kSdoSegmentMaxBytes - size_bytes) << 1) |
                                   (last ? kLast : 0));
}

Frame sdo_frame(std::uint16_t cob_id, std::uint8_t command, ObjectAddress object) noexcept {
  Frame f{.cob_id = cob_id, .dlc = 8};
  f.data[0] = command;
  store_le(f.data, 1, object.index);
  f.data[3] = object.sub_index;
  return f;
}

Frame expedited_frame(std::uint16_t cob_id, std::uint8_t base, ObjectAddress object, SdoData data) noexcept {
  Frame f = sdo_frame(cob_id, expedited_command(base, data.size_bytes()), object);
  // Only the announced bytes: SdoData keeps the bits above its size zero.
  store_le(f.data, kDataOffset, data.raw());
  return f;
}

Frame segment_frame(std::uint16_t cob_id, std::uint8_t base, bool toggle, std::span<const std::uint8_t> bytes,
                    bool last) noexcept {
  assert(bytes.size() <= kSdoSegmentMaxBytes);
  Frame f{.cob_id = cob_id, .dlc = 8};
  f.data[0] = segment_command(base, toggle, bytes.size(), last);
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[1 + i] = bytes[i];
  return f;
}

Frame toggle_frame(std::uint16_t cob_id, std::uint8_t base, bool toggle) noexcept {
  Frame f{.cob_id = cob_id, .dlc = 8};
  f.data[0] = static_cast<std::uint8_t>(base | (toggle ? kToggle : 0));
  return f;
}

ObjectAddress object_of(const Frame& frame) noexcept {
  return {.index = load_le<std::uint16_t>(frame.data, 1), .sub_index = frame.data[3]};
}

SdoData data_of(const Frame& frame, std::uint8_t size_bytes) noexcept {
  return SdoData::of_raw(load_le<std::uint32_t>(frame.data, kDataOffset), size_bytes);
}

/// The little-endian value of the first size_bytes data bytes (1..4), none read past them.
std::uint32_t data_bytes(const Frame& frame, std::uint8_t size_bytes) noexcept {
  std::uint32_t value = 0;
  for (std::uint8_t i = 0; i < size_bytes; ++i) {
    value |= static_cast<std::uint32_t>(frame.data[kDataOffset + i]) << (8 * i);
  }
  return value;
}

/// A segment frame's data: 7 − n bytes after byte 0, which the frame must hold.
Decoded<SdoSegment> segment_of(const Frame& frame) noexcept {
  const std::uint8_t command = frame.data[0];
  const auto size = static_cast<std::uint8_t>(kSdoSegmentMaxBytes - ((command >> 1) & 0x07));
  if (frame.dlc < 1 + size) return DecodeStatus::wrong_dlc;
  SdoSegment s{.size_bytes = size, .toggle = (command & kToggle) != 0, .last = (command & kLast) != 0};
  for (std::size_t i = 0; i < size; ++i) s.bytes[i] = frame.data[1 + i];
  return s;
}

/// The first check of every server-side decoder: a request to `node`, 8 bytes, with `ccs`.
DecodeStatus check_request(NodeId node, const Frame& frame, std::uint8_t ccs) noexcept {
  if (const DecodeStatus s = check_frame(frame, sdo_request_cob_id(node), 8); s != DecodeStatus::ok) {
    return s;
  }
  return specifier(frame.data[0]) == ccs ? DecodeStatus::ok : DecodeStatus::unknown_command;
}

}  // namespace

// --- client side ----------------------------------------------------------------------------

Frame encode_sdo_read_request(NodeId node, ObjectAddress object) noexcept {
  return sdo_frame(sdo_request_cob_id(node), kCcsUploadInitiate, object);
}

Frame encode_sdo_write_request(NodeId node, ObjectAddress object, SdoData data) noexcept {
  return expedited_frame(sdo_request_cob_id(node), kCcsDownloadInitiate, object, data);
}

Frame encode_sdo_upload_segment_request(NodeId node, bool toggle) noexcept {
  return toggle_frame(sdo_request_cob_id(node), kCcsUploadSegment, toggle);
}

Frame encode_sdo_download_initiate_segmented(NodeId node, ObjectAddress object, std::uint32_t size_bytes) noexcept {
  Frame f = sdo_frame(sdo_request_cob_id(node), kCcsDownloadInitiate | kSizeIndicated, object);
  store_le(f.data, kDataOffset, size_bytes);
  return f;
}

Frame encode_sdo_download_segment(NodeId node, bool toggle, std::span<const std::uint8_t> bytes, bool last) noexcept {
  return segment_frame(sdo_request_cob_id(node), kCcsDownloadSegment, toggle, bytes, last);
}

Frame encode_sdo_client_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept {
  Frame f = sdo_frame(sdo_request_cob_id(node), kAbort, object);
  store_le(f.data, kDataOffset, static_cast<std::uint32_t>(code));
  return f;
}

Decoded<SdoResponse> decode_sdo_response(NodeId node, const Frame& frame) noexcept {
  if (frame.cob_id != sdo_response_cob_id(node)) return DecodeStatus::wrong_cob_id;
  if (frame.dlc < kAddressedDlc) return DecodeStatus::wrong_dlc;
  const std::uint8_t command = frame.data[0];
  // 0..4: a frame holds at most 8 bytes whatever its dlc claims.
  const std::uint8_t data_dlc =
      static_cast<std::uint8_t>(std::min<std::size_t>(frame.dlc, kMaxDataBytes) - kDataOffset);
  SdoResponse r{.object = object_of(frame)};
  switch (specifier(command)) {
    case kScsDownloadInitiate: r.kind = SdoResponseKind::write_done; return r;
    case kAbort:
      r.kind = SdoResponseKind::abort;
      // Without its code an abort is still an abort (lely reads it so): a general error.
      r.abort_code = data_dlc == 4 ? static_cast<SdoAbortCode>(data_bytes(frame, 4)) : SdoAbortCode::general_error;
      return r;
    case kScsUploadInitiate:
      if ((command & kExpedited) == 0) {
        r.kind = SdoResponseKind::read_segmented;
        // A size the frame is too short to hold is a size not indicated.
        if ((command & kSizeIndicated) != 0 && data_dlc == 4) r.segmented_size_bytes = data_bytes(frame, 4);
        return r;
      }
      r.kind = SdoResponseKind::read_data;
      if ((command & kSizeIndicated) != 0) {
        const auto size = static_cast<std::uint8_t>(4 - ((command >> 2) & 0x03));
        if (data_dlc < size) return DecodeStatus::wrong_dlc;
        r.data = SdoData::of_raw(data_bytes(frame, size), size);
      } else {
        if (data_dlc == 0) return DecodeStatus::wrong_dlc;
        r.data = SdoData::unsized(data_bytes(frame, data_dlc), data_dlc);
      }
      return r;
    default: return DecodeStatus::unknown_command;
  }
}

Decoded<SdoSegment> decode_sdo_upload_segment(NodeId node, const Frame& frame) noexcept {
  if (frame.cob_id != sdo_response_cob_id(node)) return DecodeStatus::wrong_cob_id;
  if (frame.dlc < 1) return DecodeStatus::wrong_dlc;
  if (specifier(frame.data[0]) != kScsUploadSegment) return DecodeStatus::unknown_command;
  return segment_of(frame);
}

Decoded<SdoToggle> decode_sdo_download_segment_response(NodeId node, const Frame& frame) noexcept {
  if (frame.cob_id != sdo_response_cob_id(node)) return DecodeStatus::wrong_cob_id;
  if (frame.dlc < 1) return DecodeStatus::wrong_dlc;
  if (specifier(frame.data[0]) != kScsDownloadSegment) return DecodeStatus::unknown_command;
  return SdoToggle{.toggle = (frame.data[0] & kToggle) != 0};
}

// --- server side ----------------------------------------------------------------------------

Decoded<SdoRequest> decode_sdo_request(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, sdo_request_cob_id(node), 8); s != DecodeStatus::ok) {
    return s;
  }
  const std::uint8_t command = frame.data[0];
  SdoRequest r{.object = object_of(frame)};
  if (command == kCcsUploadInitiate) {
    r.kind = SdoRequestKind::read;
  } else if (const std::uint8_t size = expedited_size(kCcsDownloadInitiate, command); size != 0) {
    r.kind = SdoRequestKind::write;
    r.data = data_of(frame, size);
  } else {
    return DecodeStatus::unknown_command;
  }
  return r;
}

Decoded<SdoDownloadInitiate> decode_sdo_download_initiate_segmented(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_request(node, frame, kCcsDownloadInitiate); s != DecodeStatus::ok) {
    return s;
  }
  const std::uint8_t command = frame.data[0];
  if ((command & kExpedited) != 0) return DecodeStatus::unknown_command;  // decode_sdo_request's
  SdoDownloadInitiate r{.object = object_of(frame)};
  if ((command & kSizeIndicated) != 0) r.size_bytes = load_le<std::uint32_t>(frame.data, kDataOffset);
  return r;
}

Decoded<SdoSegment> decode_sdo_download_segment(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_request(node, frame, kCcsDownloadSegment); s != DecodeStatus::ok) {
    return s;
  }
  return segment_of(frame);
}

Decoded<SdoToggle> decode_sdo_upload_segment_request(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_request(node, frame, kCcsUploadSegment); s != DecodeStatus::ok) {
    return s;
  }
  return SdoToggle{.toggle = (frame.data[0] & kToggle) != 0};
}

Decoded<SdoAbort> decode_sdo_client_abort(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_request(node, frame, kAbort); s != DecodeStatus::ok) return s;
  return SdoAbort{.object = object_of(frame),
                  .code = static_cast<SdoAbortCode>(load_le<std::uint32_t>(frame.data, kDataOffset))};
}

Frame encode_sdo_read_response(NodeId node, ObjectAddress object, SdoData data) noexcept {
  return expedited_frame(sdo_response_cob_id(node), kScsUploadInitiate, object, data);
}

Frame encode_sdo_read_response_unsized(NodeId node, ObjectAddress object, SdoData data) noexcept {
  Frame f = sdo_frame(sdo_response_cob_id(node), kScsUploadInitiate | kExpedited, object);
  store_le(f.data, kDataOffset, data.raw());
  return f;
}

Frame encode_sdo_upload_initiate_segmented(NodeId node, ObjectAddress object, std::uint32_t size_bytes) noexcept {
  Frame f = sdo_frame(sdo_response_cob_id(node), kScsUploadInitiate | kSizeIndicated, object);
  store_le(f.data, kDataOffset, size_bytes);
  return f;
}

Frame encode_sdo_upload_segment(NodeId node, bool toggle, std::span<const std::uint8_t> bytes, bool last) noexcept {
  return segment_frame(sdo_response_cob_id(node), kScsUploadSegment, toggle, bytes, last);
}

Frame encode_sdo_write_response(NodeId node, ObjectAddress object) noexcept {
  return sdo_frame(sdo_response_cob_id(node), kScsDownloadInitiate, object);
}

Frame encode_sdo_download_segment_response(NodeId node, bool toggle) noexcept {
  return toggle_frame(sdo_response_cob_id(node), kScsDownloadSegment, toggle);
}

Frame encode_sdo_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept {
  Frame f = sdo_frame(sdo_response_cob_id(node), kAbort, object);
  store_le(f.data, kDataOffset, static_cast<std::uint32_t>(code));
  return f;
}

}  // namespace jointd::can
