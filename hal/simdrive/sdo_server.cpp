#include "hal/simdrive/sdo_server.hpp"

#include <algorithm>

#include "hal/can/little_endian.hpp"

namespace jointd::simdrive {
namespace {

constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t kSegmentBytes = 7;

can::Frame response(can::NodeId node, std::uint8_t command) noexcept {
  can::Frame f{};
  f.cob_id = can::sdo_response_cob_id(node);
  f.dlc = 8;
  f.data[0] = command;
  return f;
}

void put_object(can::Frame& f, can::ObjectAddress object) noexcept {
  can::store_le(f.data, 1, object.index);
  f.data[3] = object.sub_index;
}

}  // namespace

SdoServerRequest decode_sdo_server_request(const can::Frame& frame) noexcept {
  SdoServerRequest r;
  const std::uint8_t cs = frame.data[0];
  r.object = {can::load_le<std::uint16_t>(frame.data, 1), frame.data[3]};
  r.data = can::load_le<std::uint32_t>(frame.data, 4);
  if (cs == kAbort) {
    r.command = SdoServerCommand::abort;
    return r;
  }
  switch (cs >> 5) {
    case 0: r.command = SdoServerCommand::download_segment; break;
    case 1:
      r.command = SdoServerCommand::initiate_download;
      r.expedited = (cs & 0x02) != 0;
      r.size_indicated = (cs & 0x01) != 0;
      if (r.expedited && r.size_indicated) r.size_bytes = static_cast<std::uint8_t>(4 - ((cs >> 2) & 0x03));
      break;
    case 2: r.command = SdoServerCommand::initiate_upload; break;
    case 3:
      r.command = SdoServerCommand::upload_segment;
      r.toggle = (cs & 0x10) != 0;
      break;
    default: r.command = SdoServerCommand::unsupported; break;
  }
  return r;
}

can::Frame encode_sdo_upload_expedited(can::NodeId node, can::ObjectAddress object,
                                       can::SdoData data, bool size_indicated) noexcept {
  const auto unused = static_cast<std::uint8_t>(4 - data.size_bytes());
  can::Frame f = response(node, size_indicated ? static_cast<std::uint8_t>(0x43 | unused << 2) : 0x42);
  put_object(f, object);
  can::store_le(f.data, 4, data.raw());
  return f;
}

can::Frame encode_sdo_upload_initiate_segmented(can::NodeId node, can::ObjectAddress object,
                                                std::uint32_t size_bytes) noexcept {
  can::Frame f = response(node, 0x41);
  put_object(f, object);
  can::store_le(f.data, 4, size_bytes);
  return f;
}

can::Frame encode_sdo_upload_segment(can::NodeId node, bool toggle,
                                     std::span<const std::uint8_t> bytes, bool last) noexcept {
  const std::size_t n = std::min<std::size_t>(bytes.size(), kSegmentBytes);
  const auto unused = static_cast<std::uint8_t>(kSegmentBytes - n);
  can::Frame f = response(node, static_cast<std::uint8_t>((toggle ? 0x10 : 0x00) | unused << 1 |
                                                          (last ? 0x01 : 0x00)));
  std::copy_n(bytes.begin(), n, f.data.begin() + 1);
  return f;
}

}  // namespace jointd::simdrive
