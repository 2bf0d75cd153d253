#include "hal/can/frame.hpp"

#include <cstdio>

namespace jointd::can {

std::string to_candump(const Frame& frame) {
  // "7FF#" plus two hex digits per byte, and the terminating NUL snprintf writes.
  char text[4 + 2 * kMaxDataBytes + 1];
  int at = std::snprintf(text, sizeof text, "%03X#", frame.cob_id & kMaxCobId);
  for (std::size_t i = 0; i < frame.dlc && i < kMaxDataBytes; ++i) {
    at += std::snprintf(text + at, sizeof text - static_cast<std::size_t>(at), "%02X", frame.data[i]);
  }
  return text;
}

}  // namespace jointd::can
