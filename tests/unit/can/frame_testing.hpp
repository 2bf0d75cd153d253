#pragma once
// Test helpers: frames written as hand-made bytes, printed the way candump shows them.

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <initializer_list>
#include <ostream>

#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"

namespace jointd::can {

// Found by GoogleTest through ADL: a failed EXPECT_EQ shows "601#2F6060000A000000".
inline void PrintTo(const Frame& frame, std::ostream* os) { *os << to_candump(frame); }
inline void PrintTo(DecodeStatus status, std::ostream* os) { *os << to_string(status); }

namespace test {

/// The frame with exactly these data bytes (dlc = their count, the rest zero).
inline Frame frame(std::uint16_t cob_id, std::initializer_list<std::uint8_t> bytes) {
  assert(bytes.size() <= kMaxDataBytes);
  Frame f{.cob_id = cob_id, .dlc = static_cast<std::uint8_t>(bytes.size())};
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

}  // namespace test
}  // namespace jointd::can
