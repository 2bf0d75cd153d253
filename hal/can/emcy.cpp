#include "hal/can/emcy.hpp"

#include <algorithm>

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

}  // namespace jointd::can
