#include "hal/simdrive/object_dictionary.hpp"

#include <array>

#include "hal/can/cia402_objects.hpp"

namespace jointd::simdrive {
namespace {

using can::ObjectAddress;
using can::SdoAbortCode;
namespace cia402 = can::cia402;

constexpr bool kR = true;  // mappable, for the table's readability

struct Entry {
  ObjectAddress address;
  ObjectInfo info;
};

constexpr ObjectInfo ro(std::uint8_t size, bool tx = false) { return {size, Access::read_only, false, tx}; }
constexpr ObjectInfo rw(std::uint8_t size, bool rx = false, bool tx = false) {
  return {size, Access::read_write, rx, tx};
}

// The objects with fixed addresses; the PDO parameters, 0x1003 and 0x1016 are by pattern in
// find_object.
constexpr std::array kEntries{
    Entry{{object::kDeviceType, 0}, ro(4)},
    Entry{{object::kErrorRegister, 0}, ro(1, kR)},
    Entry{{object::kCommunicationCyclePeriod, 0}, rw(4)},
    Entry{{object::kDeviceName, 0}, ro(0)},
    Entry{{object::kConsumerHeartbeat, 0}, ro(1)},
    Entry{{object::kHeartbeatTime, 0}, rw(2)},
    Entry{{object::kIdentity, 0}, ro(1)},
    Entry{{object::kIdentity, 1}, ro(4)},
    Entry{{object::kIdentity, 2}, ro(4)},
    Entry{{object::kIdentity, 3}, ro(4)},
    Entry{{object::kIdentity, 4}, ro(4)},
    Entry{{object::kSyncCounterOverflow, 0}, rw(1)},
    Entry{{object::kAbortConnectionOptionCode, 0}, rw(2)},
    Entry{cia402::kControlword, rw(2, kR)},
    Entry{cia402::kStatusword, ro(2, kR)},
    Entry{{object::kQuickStopOptionCode, 0}, rw(2)},
    Entry{{object::kFaultReactionOptionCode, 0}, rw(2)},
    Entry{cia402::kModesOfOperation, rw(1, kR)},
    Entry{cia402::kModesOfOperationDisplay, ro(1, kR)},
    Entry{cia402::kPositionActual, ro(4, kR)},
    Entry{cia402::kVelocityActual, ro(4, kR)},
    Entry{cia402::kTargetTorque, rw(2, kR, kR)},
    Entry{{object::kMaxTorque, 0}, rw(2, kR)},
    Entry{cia402::kMotorRatedTorque, ro(4)},
    Entry{cia402::kTorqueActual, ro(2, kR)},
    Entry{{object::kSiUnitVelocity, 0}, rw(4)},
    Entry{{object::kInterpolationTimePeriod, 0}, ro(1)},
    Entry{{object::kInterpolationTimePeriod, 1}, rw(1)},
    Entry{{object::kInterpolationTimePeriod, 2}, rw(1)},
    Entry{{object::kSupportedDriveModes, 0}, ro(4)},
};

/// Objects whose sub-indices follow a pattern: the info of `object`, or nullopt (with `exists`
/// set when the index is one of them).
std::optional<ObjectInfo> find_pattern(ObjectAddress object, bool& exists) noexcept {
  const std::uint16_t i = object.index;
  const std::uint8_t s = object.sub_index;
  const auto in = [&](std::uint16_t base) { return i >= base && i < base + can::kMaxPdos; };
  if (in(object::kRpdoCommunication) || in(object::kTpdoCommunication)) {
    exists = true;
    switch (s) {
      case 0: return ro(1);
      case 1: return rw(4);
      case 2: return rw(1);
      case 3:
      case 5: return rw(2);
      default: return std::nullopt;
    }
  }
  if (in(object::kRpdoMapping) || in(object::kTpdoMapping)) {
    exists = true;
    if (s == 0) return rw(1);
    if (s <= can::kMaxMappedObjects) return rw(4);
    return std::nullopt;
  }
  if (i == object::kErrorHistory) {
    exists = true;
    if (s == 0) return rw(1);
    if (s <= kErrorHistoryLength) return ro(4);
    return std::nullopt;
  }
  if (i == object::kConsumerHeartbeat && s >= 1) {
    exists = true;
    if (s <= 4) return rw(4);
  }
  return std::nullopt;
}

}  // namespace

Lookup find_object(ObjectAddress object, bool has_velocity_unit) noexcept {
  if (object.index == object::kSiUnitVelocity && !has_velocity_unit) return {};
  bool index_exists = false;
  if (auto info = find_pattern(object, index_exists)) return {.info = info};
  for (const Entry& e : kEntries) {
    if (e.address == object) return {.info = e.info};
    index_exists = index_exists || e.address.index == object.index;
  }
  return {.info = std::nullopt,
          .missing = index_exists ? SdoAbortCode::sub_index_does_not_exist : SdoAbortCode::object_does_not_exist};
}

std::optional<SdoAbortCode> check_write(const ObjectInfo& info, can::SdoData data) noexcept {
  if (info.access == Access::read_only) return SdoAbortCode::write_of_read_only;
  if (data.size_bytes() > info.size_bytes) return SdoAbortCode::length_too_high;
  if (data.size_bytes() < info.size_bytes) return SdoAbortCode::length_too_low;
  return std::nullopt;
}

std::optional<SdoAbortCode> check_mappable(can::MappedObject entry, PdoDirection direction,
                                           bool has_velocity_unit) noexcept {
  const bool receive = direction == PdoDirection::receive;
  // CiA 301 dummy entries: the data types BOOLEAN..UNSIGNED32 (0x0001..0x0007) skip bytes of an
  // RPDO. Whole bytes only: 0x0002 i8, 0x0003 i16, 0x0004 i32, 0x0005 u8, 0x0006 u16, 0x0007 u32.
  if (receive && entry.sub_index == 0 && entry.index >= 0x0002 && entry.index <= 0x0007) {
    constexpr std::array<std::uint8_t, 6> kDummyBits{8, 16, 32, 8, 16, 32};
    if (entry.bits == kDummyBits[entry.index - 0x0002u]) return std::nullopt;
    return SdoAbortCode::object_not_mappable;
  }
  const Lookup found = find_object({entry.index, entry.sub_index}, has_velocity_unit);
  if (!found.info) return SdoAbortCode::object_not_mappable;
  const ObjectInfo& info = *found.info;
  const bool mappable = receive ? info.rx_mappable : info.tx_mappable;
  if (!mappable || info.size_bytes * 8u != entry.bits) return SdoAbortCode::object_not_mappable;
  return std::nullopt;
}

}  // namespace jointd::simdrive
