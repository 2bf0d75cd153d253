#pragma once
// What a decoder found wrong with a frame. Decoders never throw and never read past the frame:
// a frame that is not what was asked for comes back as one of these values.

#include <cassert>
#include <cstdint>
#include <string_view>

#include "hal/can/frame.hpp"

namespace jointd::can {

enum class DecodeStatus : std::uint8_t {
  ok,
  wrong_cob_id,     ///< the frame is not the object (or not from the node) the decoder reads
  wrong_dlc,        ///< the data length does not match the object's fixed layout
  unknown_command,  ///< NMT or SDO command specifier not in CiA 301's set (or not expedited)
  unknown_state,    ///< heartbeat byte is not one of the NMT states
  invalid_node_id,  ///< NMT command addressed to a node-ID above 127
};

std::string_view to_string(DecodeStatus status) noexcept;

/// The first check of every decoder: is this the expected object with its fixed length?
constexpr DecodeStatus check_frame(const Frame& frame, std::uint16_t cob_id, std::uint8_t dlc) noexcept {
  if (frame.cob_id != cob_id) return DecodeStatus::wrong_cob_id;
  if (frame.dlc != dlc) return DecodeStatus::wrong_dlc;
  return DecodeStatus::ok;
}

/// A decoded value or the reason there is none (implicitly made from either, so a decoder can
/// `return value;` or `return DecodeStatus::wrong_dlc;`). Real-time safe; T is a small trivial
/// type.
template <typename T>
class Decoded {
 public:
  constexpr Decoded(const T& value) noexcept : value_(value) {}
  constexpr Decoded(DecodeStatus failure) noexcept : status_(failure) { assert(failure != DecodeStatus::ok); }

  constexpr bool has_value() const noexcept { return status_ == DecodeStatus::ok; }
  constexpr explicit operator bool() const noexcept { return has_value(); }
  constexpr DecodeStatus status() const noexcept { return status_; }

  /// Preconditions: has_value().
  constexpr const T& operator*() const noexcept {
    assert(has_value());
    return value_;
  }
  constexpr const T* operator->() const noexcept {
    assert(has_value());
    return &value_;
  }

 private:
  T value_{};
  DecodeStatus status_ = DecodeStatus::ok;
};

}  // namespace jointd::can
