#include "hal/can/sdo.hpp"

#include "hal/can/little_endian.hpp"

namespace jointd::can {
namespace {

constexpr std::uint8_t kReadRequest = 0x40;
constexpr std::uint8_t kWriteResponse = 0x60;
constexpr std::uint8_t kAbort = 0x80;
// Expedited with size indicated (e = s = 1); bits 3..2 hold n = 4 − data size.
constexpr std::uint8_t kWriteRequestBase = 0x20;
constexpr std::uint8_t kReadResponseBase = 0x40;
constexpr std::uint8_t kExpeditedSizeIndicated = 0x03;

constexpr std::uint8_t expedited_command(std::uint8_t base, std::uint8_t size_bytes) noexcept {
  return static_cast<std::uint8_t>(base | ((4 - size_bytes) << 2) | kExpeditedSizeIndicated);
}

/// The data size that `command` announces for an expedited transfer based on `base`, or 0.
constexpr std::uint8_t expedited_size(std::uint8_t base, std::uint8_t command) noexcept {
  for (std::uint8_t size = 1; size <= 4; ++size) {
    if (command == expedited_command(base, size)) return size;
  }
  return 0;
}

Frame sdo_frame(std::uint16_t cob_id, std::uint8_t command, ObjectAddress object) noexcept {
  Frame f{.cob_id = cob_id, .dlc = 8};
  f.data[0] = command;
  store_le(f.data, 1, object.index);
  f.data[3] = object.sub_index;
  return f;
}

Frame expedited_frame(std::uint16_t cob_id, std::uint8_t base, ObjectAddress object,
                      SdoData data) noexcept {
  Frame f = sdo_frame(cob_id, expedited_command(base, data.size_bytes()), object);
  // Only the announced bytes: SdoData keeps the bits above its size zero.
  store_le(f.data, 4, data.raw());
  return f;
}

ObjectAddress object_of(const Frame& frame) noexcept {
  return {.index = load_le<std::uint16_t>(frame.data, 1), .sub_index = frame.data[3]};
}

SdoData data_of(const Frame& frame, std::uint8_t size_bytes) noexcept {
  return SdoData::of_raw(load_le<std::uint32_t>(frame.data, 4), size_bytes);
}

}  // namespace

Frame encode_sdo_read_request(NodeId node, ObjectAddress object) noexcept {
  return sdo_frame(sdo_request_cob_id(node), kReadRequest, object);
}

Frame encode_sdo_write_request(NodeId node, ObjectAddress object, SdoData data) noexcept {
  return expedited_frame(sdo_request_cob_id(node), kWriteRequestBase, object, data);
}

Decoded<SdoResponse> decode_sdo_response(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, sdo_response_cob_id(node), 8);
      s != DecodeStatus::ok) {
    return s;
  }
  const std::uint8_t command = frame.data[0];
  SdoResponse r{.object = object_of(frame)};
  if (command == kWriteResponse) {
    r.kind = SdoResponseKind::write_done;
  } else if (command == kAbort) {
    r.kind = SdoResponseKind::abort;
    r.abort_code = static_cast<SdoAbortCode>(load_le<std::uint32_t>(frame.data, 4));
  } else if (const std::uint8_t size = expedited_size(kReadResponseBase, command); size != 0) {
    r.kind = SdoResponseKind::read_data;
    r.data = data_of(frame, size);
  } else {
    return DecodeStatus::unknown_command;
  }
  return r;
}

Decoded<SdoRequest> decode_sdo_request(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, sdo_request_cob_id(node), 8);
      s != DecodeStatus::ok) {
    return s;
  }
  const std::uint8_t command = frame.data[0];
  SdoRequest r{.object = object_of(frame)};
  if (command == kReadRequest) {
    r.kind = SdoRequestKind::read;
  } else if (const std::uint8_t size = expedited_size(kWriteRequestBase, command); size != 0) {
    r.kind = SdoRequestKind::write;
    r.data = data_of(frame, size);
  } else {
    return DecodeStatus::unknown_command;
  }
  return r;
}

Frame encode_sdo_read_response(NodeId node, ObjectAddress object, SdoData data) noexcept {
  return expedited_frame(sdo_response_cob_id(node), kReadResponseBase, object, data);
}

Frame encode_sdo_write_response(NodeId node, ObjectAddress object) noexcept {
  return sdo_frame(sdo_response_cob_id(node), kWriteResponse, object);
}

Frame encode_sdo_abort(NodeId node, ObjectAddress object, SdoAbortCode code) noexcept {
  Frame f = sdo_frame(sdo_response_cob_id(node), kAbort, object);
  store_le(f.data, 4, static_cast<std::uint32_t>(code));
  return f;
}

}  // namespace jointd::can
