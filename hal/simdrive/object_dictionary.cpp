#include "hal/simdrive/object_dictionary.hpp"

#include <array>

#include "hal/can/cia402_objects.hpp"

namespace jointd::simdrive {
namespace {

using can::ObjectAddress;
using can::SdoAbortCode;
namespace cia402 = can::cia402;

enum class Access : std::uint8_t { read_only, read_write };

struct Entry {
  ObjectAddress address;
  std::uint8_t size_bytes;
  Access access;
};

constexpr std::array kEntries{
    Entry{{object::kDeviceType, 0}, 4, Access::read_only},
    Entry{{object::kErrorRegister, 0}, 1, Access::read_only},
    Entry{{object::kHeartbeatTime, 0}, 2, Access::read_write},
    Entry{{object::kIdentity, 0}, 1, Access::read_only},
    Entry{{object::kIdentity, 1}, 4, Access::read_only},
    Entry{{object::kIdentity, 2}, 4, Access::read_only},
    Entry{{object::kIdentity, 3}, 4, Access::read_only},
    Entry{{object::kIdentity, 4}, 4, Access::read_only},
    Entry{cia402::kControlword, 2, Access::read_write},
    Entry{cia402::kStatusword, 2, Access::read_only},
    Entry{{object::kQuickStopOptionCode, 0}, 2, Access::read_write},
    Entry{{object::kFaultReactionOptionCode, 0}, 2, Access::read_write},
    Entry{cia402::kModesOfOperation, 1, Access::read_write},
    Entry{cia402::kModesOfOperationDisplay, 1, Access::read_only},
    Entry{cia402::kPositionActual, 4, Access::read_only},
    Entry{cia402::kVelocityActual, 4, Access::read_only},
    Entry{cia402::kTargetTorque, 2, Access::read_write},
    Entry{cia402::kMotorRatedTorque, 4, Access::read_only},
    Entry{cia402::kTorqueActual, 2, Access::read_only},
    Entry{{object::kSupportedDriveModes, 0}, 4, Access::read_only},
};

/// The entry, or the abort that says which part of the address is unknown.
struct Lookup {
  const Entry* entry = nullptr;
  SdoAbortCode missing = SdoAbortCode::object_does_not_exist;
};

Lookup find(ObjectAddress object) noexcept {
  bool index_exists = false;
  for (const Entry& e : kEntries) {
    if (e.address == object) return {.entry = &e};
    index_exists = index_exists || e.address.index == object.index;
  }
  return {.missing = index_exists ? SdoAbortCode::sub_index_does_not_exist
                                  : SdoAbortCode::object_does_not_exist};
}

}  // namespace

std::optional<SdoAbortCode> check_read(ObjectAddress object) noexcept {
  const Lookup found = find(object);
  if (found.entry == nullptr) return found.missing;
  return std::nullopt;
}

std::optional<SdoAbortCode> check_write(ObjectAddress object, can::SdoData data) noexcept {
  const Lookup found = find(object);
  if (found.entry == nullptr) return found.missing;
  if (found.entry->access == Access::read_only) return SdoAbortCode::write_of_read_only;
  if (data.size_bytes() > found.entry->size_bytes) return SdoAbortCode::length_too_high;
  if (data.size_bytes() < found.entry->size_bytes) return SdoAbortCode::length_too_low;
  return std::nullopt;
}

}  // namespace jointd::simdrive
