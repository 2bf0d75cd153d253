#pragma once
// Reads a fuzz input as a script of CAN frames: each step is [cob_id lo][cob_id hi][dlc][aux],
// then dlc % 9 data bytes. The COB-ID keeps its low 11 bits; bytes past the dlc are zero, as in
// every frame the socket layer delivers. `aux` is the caller's (a time step, a cycle boundary).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "hal/can/frame.hpp"

namespace jointd::fuzz {

struct ScriptStep {
  can::Frame frame;
  std::uint8_t aux = 0;
};

class FrameScript {
 public:
  FrameScript(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// The next step, or std::nullopt at the end of the input (a partial step ends it).
  std::optional<ScriptStep> next() {
    if (size_ - pos_ < 4) return std::nullopt;
    ScriptStep s;
    s.frame.cob_id = static_cast<std::uint16_t>((data_[pos_] | data_[pos_ + 1] << 8) & can::kMaxCobId);
    s.frame.dlc = static_cast<std::uint8_t>(data_[pos_ + 2] % (can::kMaxDataBytes + 1));
    s.aux = data_[pos_ + 3];
    pos_ += 4;
    for (std::size_t i = 0; i < s.frame.dlc && pos_ < size_; ++i) s.frame.data[i] = data_[pos_++];
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace jointd::fuzz
