#include "hal/can/emcy.hpp"

#include <algorithm>
#include <array>

#include "hal/can/little_endian.hpp"

namespace jointd::can {

Frame encode_emcy(NodeId node, const Emcy& emcy) noexcept {
  Frame f{.cob_id = emcy_cob_id(node), .dlc = 8};
  store_le(f.data, 0, emcy.error_code);
  f.data[2] = emcy.error_register;
  std::copy(emcy.vendor.begin(), emcy.vendor.end(), f.data.begin() + 3);
  return f;
}

Decoded<Emcy> decode_emcy(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, emcy_cob_id(node), 8); s != DecodeStatus::ok) {
    return s;
  }
  Emcy e{.error_code = load_le<std::uint16_t>(frame.data, 0), .error_register = frame.data[2]};
  std::copy(frame.data.begin() + 3, frame.data.end(), e.vendor.begin());
  return e;
}

namespace {

// A code matches a row when code & mask == value; the first match wins (specific codes first).
struct EmcyRow {
  std::uint16_t mask;
  std::uint16_t value;
  std::string_view text;
};

constexpr std::array<EmcyRow, 19> kEmcyRows{{
    {0xFFFF, 0x8110, "monitoring, communication: CAN overrun (objects lost)"},
    {0xFFFF, 0x8120, "monitoring, communication: CAN in error passive mode"},
    {0xFFFF, 0x8130, "monitoring, communication: life guard or heartbeat error"},
    {0xFFFF, 0x8140, "monitoring, communication: recovered from bus off"},
    {0xFFFF, 0x8210, "monitoring, protocol: PDO not processed due to length error"},
    {0xFF00, 0x0000, "error reset or no error"},
    {0xFF00, 0x1000, "generic error"},
    {0xF000, 0x2000, "current"},
    {0xF000, 0x3000, "voltage"},
    {0xF000, 0x4000, "temperature"},
    {0xF000, 0x5000, "device hardware"},
    {0xF000, 0x6000, "device software"},
    {0xF000, 0x7000, "additional modules"},
    {0xFF00, 0x8100, "monitoring, communication"},
    {0xFF00, 0x8200, "monitoring, protocol"},
    {0xF000, 0x8000, "monitoring"},
    {0xF000, 0x9000, "external error"},
    {0xFF00, 0xF000, "additional functions"},
    {0xFF00, 0xFF00, "device specific"},
}};

}  // namespace

std::string_view emcy_text(std::uint16_t error_code) noexcept {
  for (const EmcyRow& r : kEmcyRows)
    if ((error_code & r.mask) == r.value) return r.text;
  return "unknown error code class";
}

}  // namespace jointd::can
