#pragma once
// CANopen numbers as the logs, reports and EDS files print them: "0x" and upper-case hex digits,
// zero-padded to `digits` (0: no padding). Start-up and report code: allocates.

#include <cstdint>
#include <cstdio>
#include <string>

namespace jointd::can {

inline std::string hex(std::uint32_t value, int digits = 0) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*X", digits, static_cast<unsigned>(value));
  return text;
}

}  // namespace jointd::can
